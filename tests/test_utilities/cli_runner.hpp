// Runs the uvtrack command-line tool as a child process for the CLI integration tests
// (tests/integration/cli_test.cpp), capturing its exit code, stdout and stderr, plus small
// file-system helpers (self-deleting temporary folders, whole-file reads and writes).
//
// The CLI binary is the compile definition UVTRACK_CLI and the source tree UVTRACK_SOURCE_DIR
// (tests/CMakeLists.txt). Output streams are redirected to files in a private temporary folder,
// so arbitrarily large outputs cannot dead-lock the child on a full pipe.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace uvtrack::testing {

/// Path of the uvtrack CLI executable under test.
std::filesystem::path CliPath();
/// The source tree (vehicles/, scenarios/, docs/).
std::filesystem::path SourceDir();

struct CliResult {
  int exit_code = -1;       ///< the child's exit status; 128 + signal number when it was killed by a signal
  bool signaled = false;    ///< true when the child died from a signal (a crash, or the time limit)
  bool timed_out = false;   ///< true when the child was killed for exceeding CliOptions::timeout_seconds
  std::string out;          ///< everything written to stdout
  std::string err;          ///< everything written to stderr
  /// "exit code, stdout and stderr" for assertion messages.
  std::string Describe() const;
};

struct CliOptions {
  /// Working directory of the child (default: inherited).
  std::optional<std::filesystem::path> cwd;
  /// Variables added to (or replacing in) the child's environment.
  std::map<std::string, std::string> env;
  /// UVTRACK_DATA_DIR is removed from the inherited environment (unless set in `env`) so that
  /// the tests always see the shipped data of the source tree.
  bool clear_data_dir = true;
  /// The child is killed (SIGKILL) after this many seconds so that a hang fails the test instead
  /// of blocking the test binary. A safety net, not a timing assertion.
  int timeout_seconds = 120;
  /// When > 0: send `signal_number` to the child after this many seconds (Ctrl-C / SIGTERM tests;
  /// the child must still be busy then, so use work that takes far longer).
  double signal_after_seconds = 0.0;
  int signal_number = 0;
};

/// Runs `CliPath() args...` and waits for it. Throws std::runtime_error when the child cannot be started.
CliResult RunCli(const std::vector<std::string>& args, const CliOptions& options = {});

/// A fresh, empty folder under the system temporary directory, removed (recursively) on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "uvtrack_test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  /// path() / relative.
  std::filesystem::path operator/(const std::filesystem::path& relative) const { return path_ / relative; }

 private:
  std::filesystem::path path_;
};

/// Whole file as bytes; throws std::runtime_error when it cannot be read.
std::string ReadFile(const std::filesystem::path& path);
/// Writes `text` to `path` (parent folders created); throws std::runtime_error on failure.
void WriteFile(const std::filesystem::path& path, const std::string& text);
/// Names of the entries of a folder (sorted; empty when it does not exist), recursively as
/// relative paths when `recursive` is set.
std::vector<std::string> ListDir(const std::filesystem::path& dir, bool recursive = false);

}  // namespace uvtrack::testing
