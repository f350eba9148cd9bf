#include "test_utilities/cli_runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

#ifndef UVTRACK_CLI
#error "UVTRACK_CLI (path of the uvtrack executable) must be defined by the build"
#endif
#ifndef UVTRACK_SOURCE_DIR
#error "UVTRACK_SOURCE_DIR must be defined by the build"
#endif

namespace uvtrack::testing {

namespace fs = std::filesystem;

fs::path CliPath() { return fs::path(UVTRACK_CLI); }
fs::path SourceDir() { return fs::path(UVTRACK_SOURCE_DIR); }

std::string CliResult::Describe() const {
  std::ostringstream os;
  os << "exit code " << exit_code << (signaled ? " (killed by a signal)" : "")
     << (timed_out ? " (killed after the RunCli time limit)" : "") << "\n--- stdout ---\n"
     << out << "\n--- stderr ---\n"
     << err << "\n--------------";
  return os.str();
}

namespace {

/// Owns a posix_spawn_file_actions_t.
class FileActions {
 public:
  FileActions() { posix_spawn_file_actions_init(&fa_); }
  ~FileActions() { posix_spawn_file_actions_destroy(&fa_); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
  posix_spawn_file_actions_t* get() { return &fa_; }

 private:
  posix_spawn_file_actions_t fa_;
};

void Check(int rc, const char* what) {
  if (rc != 0) throw std::runtime_error(std::string("RunCli: ") + what + ": " + std::strerror(rc));
}

}  // namespace

CliResult RunCli(const std::vector<std::string>& args, const CliOptions& options) {
  TempDir io("uvtrack_cli_io");
  const std::string out_file = (io / "stdout").string();
  const std::string err_file = (io / "stderr").string();

  FileActions fa;
  Check(posix_spawn_file_actions_addopen(fa.get(), STDIN_FILENO, "/dev/null", O_RDONLY, 0), "stdin");
  Check(posix_spawn_file_actions_addopen(fa.get(), STDOUT_FILENO, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
        "stdout");
  Check(posix_spawn_file_actions_addopen(fa.get(), STDERR_FILENO, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
        "stderr");
  std::string cwd;
  if (options.cwd) {
    cwd = options.cwd->string();
    Check(posix_spawn_file_actions_addchdir_np(fa.get(), cwd.c_str()), "chdir");
  }

  // argv
  const std::string exe = CliPath().string();
  std::vector<std::string> argv_s;
  argv_s.push_back(exe);
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);

  // environment: inherited, minus UVTRACK_DATA_DIR (optionally), with `env` applied
  std::vector<std::string> env_s;
  for (char** e = environ; e && *e; ++e) {
    const std::string kv(*e);
    const std::string key = kv.substr(0, kv.find('='));
    if (options.env.count(key)) continue;
    if (options.clear_data_dir && key == "UVTRACK_DATA_DIR") continue;
    env_s.push_back(kv);
  }
  for (const auto& [k, v] : options.env) env_s.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& kv : env_s) envp.push_back(kv.data());
  envp.push_back(nullptr);

  pid_t pid = 0;
  Check(posix_spawn(&pid, exe.c_str(), fa.get(), nullptr, argv.data(), envp.data()), "posix_spawn");
  // Wait, polling, so that a hung child is killed instead of hanging the test binary. The limit
  // is a safety net far above any test's run time, not a timing assertion.
  int status = 0;
  bool timed_out = false;
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + std::chrono::seconds(options.timeout_seconds);
  bool signal_sent = false;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (!signal_sent && options.signal_after_seconds > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= options.signal_after_seconds) {
      kill(pid, options.signal_number);
      signal_sent = true;
    }
    if (w < 0 && errno != EINTR) throw std::runtime_error(std::string("RunCli: waitpid: ") + std::strerror(errno));
    if (!timed_out && std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      timed_out = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  CliResult r;
  r.timed_out = timed_out;
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.signaled = true;
    r.exit_code = 128 + WTERMSIG(status);
  }
  r.out = ReadFile(out_file);
  r.err = ReadFile(err_file);
  return r;
}

TempDir::TempDir(const std::string& prefix) {
  std::string templ = (fs::temp_directory_path() / (prefix + "_XXXXXX")).string();
  if (!mkdtemp(templ.data())) throw std::runtime_error("TempDir: mkdtemp failed: " + std::string(std::strerror(errno)));
  path_ = templ;
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteFile(const fs::path& path, const std::string& text) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::vector<std::string> ListDir(const fs::path& dir, bool recursive) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return names;
  if (recursive) {
    for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(fs::relative(e.path(), dir).string());
  } else {
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace uvtrack::testing
