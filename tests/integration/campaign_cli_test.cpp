// `uvtrack campaign` and `uvtrack campaign-report` as a child process (docs/campaigns.md):
//  - bad campaign files exit 2 with file:line and write nothing;
//  - a campaign runs to completion, writes its database and summaries, and campaign-report
//    re-renders the same summary from the database alone;
//  - a different campaign against an existing folder exits 2;
//  - resume: a real `uvtrack campaign` killed with SIGKILL once some runs are stored, started
//    again with the same command, ends with every run exactly once and the same numbers as an
//    uninterrupted campaign;
//  - Ctrl-C (SIGINT) stops with exit 130 and a consistent database, and the command resumes;
//  - progress: plain lines on a non-terminal stderr, nothing with -q.
#include <gtest/gtest.h>

#include <algorithm>
#include <sqlite3.h>
#include <signal.h>
#include <spawn.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <sstream>
#include <stdexcept>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "test_utilities/cli_runner.hpp"
#include "uvtrack/output/plots.hpp"

extern char** environ;

namespace uvtrack {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::ReadFile;
using testing::RunCli;
using testing::TempDir;
using testing::WriteFile;

const std::string kScenario =
    "name: campaign_cli\n"
    "vehicle: bluerov2_heavy\n"
    "perturbation: {fraction: 0.2, parameters: [added_mass, damping.linear]}\n"
    "environment:\n"
    "  current: {type: gauss_markov, speed: {mean: 0.1, mu: 0.5, sigma: 0.05}}\n"
    "reference:\n"
    "  trajectory: {type: helix, centre: [0, 0, 1], radius: 2.0, omega: 0.1}\n"
    "controllers:\n"
    "  - {name: pid, type: pid, kp: [60, 60, 60, 20, 20, 20], ki: [6, 6, 6, 2, 2, 2], kd: [80, 80, 80, 8, 8, 8]}\n"
    "  - {name: ct, type: computed_torque, kp: [1, 1, 1, 4, 4, 4], kd: [2, 2, 2, 4, 4, 4]}\n"
    "simulation: {dt: 0.01, control_period: 0.02, duration: DURATION}\n"
    "seed: 3\n";

std::string Scenario(double duration) {
  std::string s = kScenario;
  s.replace(s.find("DURATION"), 8, std::to_string(duration));
  return s;
}

const std::string kCampaign =
    "name: cli\n"
    "scenario: base.yaml\n"
    "vary:\n"
    "  - path: controllers[0].kp[0]\n"
    "    values: [30, 60]\n"
    "  - path: environment.current.speed.mean\n"
    "    uniform: {low: 0.0, high: 0.2}\n"
    "samples: 2\n"
    "seeds: 2\n";  // 2 controllers x 2 x 2 x 2 = 16 runs

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// SELECT count(*), count(DISTINCT run_index) FROM runs; -1 when the database cannot be read yet.
std::pair<long long, long long> RunCounts(const fs::path& db_file) {
  sqlite3* db = nullptr;
  std::pair<long long, long long> out{-1, -1};
  if (sqlite3_open_v2(db_file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(db, 2000);
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT count(*), count(DISTINCT run_index) FROM runs", -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      out = {sqlite3_column_int64(st, 0), sqlite3_column_int64(st, 1)};
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return out;
}

/// "run_index:metric=value;..." of every deterministic metric, ordered: equal strings = equal numbers.
std::string DeterministicMetrics(const fs::path& db_file) {
  sqlite3* db = nullptr;
  std::string out;
  EXPECT_EQ(sqlite3_open_v2(db_file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db,
                     "SELECT m.run_index, m.name, quote(m.value) FROM metrics m JOIN metric_info i ON i.name = m.name "
                     "WHERE i.deterministic = 1 ORDER BY m.run_index, m.name",
                     -1, &st, nullptr);
  while (sqlite3_step(st) == SQLITE_ROW) {
    out += std::to_string(sqlite3_column_int64(st, 0));
    out += ':';
    out += reinterpret_cast<const char*>(sqlite3_column_text(st, 1));
    out += '=';
    out += reinterpret_cast<const char*>(sqlite3_column_text(st, 2));
    out += ';';
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

TEST(CampaignCliTest, BadCampaignExits2WithFileLineAndWritesNothing) {
  TempDir dir("uvtrack_campaign_cli");
  WriteFile(dir / "base.yaml", Scenario(1.0));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"name: t\nscenario: base.yaml\nvary:\n  - path: controllers[0].kp[0]\n    values: []\n", "campaign.yaml:5:"},
      {"name: t\nscenario: base.yaml\nseedz: 2\n", "campaign.yaml:3:"},
      {"name: t\nscenario: base.yaml\nsamples: 2\nvary:\n  - path: controllers[0].kp[0]\n"
       "    normal: {mean: 1, std: -1}\n",
       "campaign.yaml:6:"},
      {"name: t\nscenario: base.yaml\nvary:\n  - path: controllers[0].kpp[0]\n    values: [1]\n", "campaign.yaml:4:"},
  };
  for (const auto& [text, where] : cases) {
    WriteFile(dir / "campaign.yaml", text);
    const fs::path out = dir / "missing" / "out";
    const CliResult r = RunCli({"campaign", (dir / "campaign.yaml").string(), "--out", out.string()});
    EXPECT_EQ(r.exit_code, 2) << r.Describe();
    EXPECT_TRUE(Contains(r.err, where)) << text << r.Describe();
    EXPECT_EQ(r.out, "") << r.Describe();
    EXPECT_FALSE(fs::exists(dir / "missing")) << text;
  }
}

TEST(CampaignCliTest, RunsWritesSummariesAndReportReRendersThem) {
  TempDir dir("uvtrack_campaign_cli");
  WriteFile(dir / "base.yaml", Scenario(1.0));
  WriteFile(dir / "campaign.yaml", kCampaign);
  const fs::path out = dir / "out";
  const CliResult r = RunCli({"campaign", (dir / "campaign.yaml").string(), "--out", out.string(), "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "16/16 runs")) << r.Describe();  // the last progress line (stderr is not a terminal)
  EXPECT_FALSE(Contains(r.err, "\r")) << r.Describe();
  EXPECT_TRUE(Contains(r.out, "## pos_rmse (m)")) << r.Describe();
  EXPECT_EQ(RunCounts(out / "campaign.sqlite"), std::make_pair(16LL, 16LL));
  const std::string md = ReadFile(out / "summary.md");
  const std::string json = ReadFile(out / "summary.json");
  EXPECT_TRUE(Contains(md, "16 of 16 runs stored")) << md;
  EXPECT_TRUE(Contains(json, "\"controllers[0].kp[0]\": 30")) << json;
  // The robustness matrix of the first report metric (when gnuplot can draw it).
  if (output::GnuplotAvailable()) {
    EXPECT_GT(fs::file_size(out / "plots" / "robustness_pos_rmse.png"), 1000u);
    EXPECT_TRUE(Contains(ReadFile(out / "plots" / "robustness_pos_rmse.gp"), "kp[0] = 30"));
    // The distribution plot: one data block per group (a label line, then one value per run).
    const std::string dat = ReadFile(out / "plots" / "distribution_pos_rmse.dat");
    std::size_t values = 0, blocks = 0;
    std::istringstream lines(dat);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("# ", 0) == 0) {
        ++blocks;
      } else if (!line.empty()) {
        ++values;
      }
    }
    EXPECT_EQ(values, 16u) << dat;
    EXPECT_GE(blocks, 2u) << dat;
    EXPECT_GT(fs::file_size(out / "plots" / "distribution_pos_rmse.svg"), 1000u);
    EXPECT_TRUE(Contains(ReadFile(out / "plots" / "distribution_pos_rmse.gp"), "kp[0] = 30 (n = "));
  }
  // Re-rendered from the database alone (the campaign and scenario files gone).
  fs::remove(out / "summary.md");
  fs::remove(out / "summary.json");
  fs::remove(dir / "campaign.yaml");
  fs::remove(dir / "base.yaml");
  const CliResult rep = RunCli({"campaign-report", out.string()});
  ASSERT_EQ(rep.exit_code, 0) << rep.Describe();
  EXPECT_EQ(ReadFile(out / "summary.md"), md);
  EXPECT_EQ(ReadFile(out / "summary.json"), json);
  // campaign-report of a folder without a database.
  const CliResult none = RunCli({"campaign-report", (dir / "nothing").string()});
  EXPECT_EQ(none.exit_code, 2) << none.Describe();
}

TEST(CampaignCliTest, KeepLogsAndKeepWorst) {
  TempDir dir("uvtrack_campaign_cli");
  WriteFile(dir / "base.yaml", Scenario(1.0));
  WriteFile(dir / "campaign.yaml", "name: logs\nscenario: base.yaml\nseeds: 3\n");  // 6 runs
  const fs::path out = dir / "out";
  const CliResult r = RunCli({"campaign", (dir / "campaign.yaml").string(), "--out", out.string(), "-q", "--keep-logs",
                              "--keep-worst", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  EXPECT_EQ(testing::ListDir(out / "logs"), (std::vector<std::string>{"run_0.csv", "run_1.csv", "run_2.csv", "run_3.csv",
                                                                       "run_4.csv", "run_5.csv"}));
  const std::vector<std::string> worst = testing::ListDir(out / "worst");
  ASSERT_EQ(worst.size(), 2u);
  // A re-simulated worst run is the same log as the one kept during the campaign.
  EXPECT_EQ(ReadFile(out / "worst" / worst[0]), ReadFile(out / "logs" / worst[0]));
}

TEST(CampaignCliTest, FailedRunsAreResultsNotErrors) {
  TempDir dir("uvtrack_campaign_cli");
  // Unlimited generalized force and a 0.05 s control period: a surge derivative gain of 5000
  // multiplies the surge velocity error by about 1 - 5000 * 0.05 / 19.86 = -11.6 per sample (the
  // diverging scenario of cli_test.cpp); 80 is stable.
  std::string base = Scenario(2.0);
  base.replace(base.find("control_period: 0.02"), 20, "control_period: 0.05");
  base += "actuation: {type: generalized_force}\n";
  WriteFile(dir / "base.yaml", base);
  WriteFile(dir / "campaign.yaml",
            "name: div\nscenario: base.yaml\ncontrollers: [pid]\nseeds: 2\n"
            "vary:\n  - path: controllers[0].kd[0]\n    values: [80, 5000]\n");
  const fs::path out = dir / "out";
  const CliResult r = RunCli({"campaign", (dir / "campaign.yaml").string(), "--out", out.string(), "--no-plots"});
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "4/4 runs")) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "2 failed")) << r.Describe();
  const std::string json = ReadFile(out / "summary.json");
  // Groups in grid order: kd 80 (no failure), kd 5000 (both runs diverged).
  const auto first = json.find("\"failure_rate\": 0,");
  const auto second = json.find("\"failure_rate\": 1,");
  EXPECT_NE(first, std::string::npos) << json;
  EXPECT_NE(second, std::string::npos) << json;
  EXPECT_LT(first, second) << json;
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2((out / "campaign.sqlite").c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "SELECT run_index, status FROM runs ORDER BY run_index", -1, &st, nullptr);
  std::vector<std::string> status;
  while (sqlite3_step(st) == SQLITE_ROW) status.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(st, 1)));
  sqlite3_finalize(st);
  sqlite3_close(db);
  // The unstable runs stop early: diverged, or stopped at the simulator's state bounds first.
  ASSERT_EQ(status.size(), 4u);
  EXPECT_EQ(status[0], "reached_end");
  EXPECT_EQ(status[1], "reached_end");
  for (std::size_t i = 2; i < 4; ++i) EXPECT_TRUE(status[i] == "diverged" || status[i] == "bound_reached") << status[i];
}

TEST(CampaignCliTest, QuietAndADifferentCampaignAgainstTheSameFolder) {
  TempDir dir("uvtrack_campaign_cli");
  WriteFile(dir / "base.yaml", Scenario(1.0));
  WriteFile(dir / "campaign.yaml", "name: small\nscenario: base.yaml\nseeds: 2\n");
  const fs::path out = dir / "out";
  const CliResult r = RunCli({"campaign", (dir / "campaign.yaml").string(), "--out", out.string(), "-q", "--no-plots"});
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  EXPECT_EQ(r.err, "") << r.Describe();
  EXPECT_FALSE(fs::exists(out / "plots"));
  // Edited (one more seed): refused, the database untouched.
  WriteFile(dir / "campaign.yaml", "name: small\nscenario: base.yaml\nseeds: 3\n");
  const CliResult again = RunCli({"campaign", (dir / "campaign.yaml").string(), "--out", out.string(), "-q"});
  EXPECT_EQ(again.exit_code, 2) << again.Describe();
  EXPECT_TRUE(Contains(again.err, "different campaign")) << again.Describe();
  EXPECT_EQ(RunCounts(out / "campaign.sqlite"), std::make_pair(4LL, 4LL));
  // An unrelated non-empty folder.
  WriteFile(dir / "busy" / "x.txt", "x");
  const CliResult busy = RunCli({"campaign", (dir / "campaign.yaml").string(), "--out", (dir / "busy").string(), "-q"});
  EXPECT_EQ(busy.exit_code, 2) << busy.Describe();
}

/// A `uvtrack campaign` child (stdout and stderr to files in `dir`), signalled with `sig` once at
/// least `min_runs` runs are in its database. Returns the wait status; *ended_first is set when
/// the child exited before that (the test could not interrupt it).
int RunAndSignalMidway(const std::vector<std::string>& args, const fs::path& db, long long min_runs, int sig,
                       const fs::path& dir, bool* ended_first) {
  const std::string cli = testing::CliPath().string();
  std::vector<std::string> all = {cli};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out_file = (dir / "child.out").string(), err_file = (dir / "child.err").string();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, cli.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + cli);
  *ended_first = false;
  int status = 0;
  // A safety limit of 60 s, not a timing assertion.
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      *ended_first = true;
      return status;
    }
    if (RunCounts(db).first >= min_runs) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, sig);
  waitpid(pid, &status, 0);
  return status;
}

// 2 controllers x 60 seeds = 120 runs of 20 s simulated: long enough to be interrupted mid-way.
const std::string kLongCampaign = "name: long\nscenario: base.yaml\nseeds: 60\n";

TEST(CampaignCliTest, ResumesAfterSigkillWithEveryRunExactlyOnce) {
  TempDir dir("uvtrack_campaign_cli");
  WriteFile(dir / "base.yaml", Scenario(20.0));
  WriteFile(dir / "campaign.yaml", kLongCampaign);
  const std::string campaign_file = (dir / "campaign.yaml").string();
  const std::string out = (dir / "out").string();
  const fs::path db = dir / "out" / "campaign.sqlite";
  bool ended_first = false;
  const int status = RunAndSignalMidway({"campaign", campaign_file, "--out", out, "-q", "--threads", "2"}, db, 10,
                                        SIGKILL, dir.path(), &ended_first);
  ASSERT_FALSE(ended_first) << "the campaign ended before it could be killed";
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  const auto after_kill = RunCounts(db);
  EXPECT_GE(after_kill.first, 10);
  EXPECT_LT(after_kill.first, 120) << "killed after the last run: the test did not interrupt anything";
  EXPECT_EQ(after_kill.first, after_kill.second);

  // The same command again: resumes, skips what is stored.
  const CliResult r = RunCli({"campaign", campaign_file, "--out", out, "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  // (built with append: GCC 12 warns falsely (-Wrestrict) on "(" + std::string temporaries)
  std::string resumed(1, '(');
  resumed.append(std::to_string(after_kill.first)).append(" resumed)");
  std::string split(1, '(');
  split.append(std::to_string(120 - after_kill.first)).append(" this session, ");
  split.append(std::to_string(after_kill.first)).append(" already stored)");
  EXPECT_TRUE(Contains(r.err, resumed)) << r.Describe();
  EXPECT_TRUE(Contains(r.out, split)) << r.Describe();
  EXPECT_EQ(RunCounts(db), std::make_pair(120LL, 120LL));
  // The numbers equal those of an uninterrupted campaign.
  const CliResult fresh = RunCli({"campaign", campaign_file, "--out", (dir / "fresh").string(), "-q", "--threads", "1"});
  ASSERT_EQ(fresh.exit_code, 0) << fresh.Describe();
  const std::string a = DeterministicMetrics(db), b = DeterministicMetrics(dir / "fresh" / "campaign.sqlite");
  EXPECT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "the resumed campaign's metrics differ from an uninterrupted one's";
}

TEST(CampaignCliTest, SigintStopsCleanlyAndTheCommandResumes) {
  TempDir dir("uvtrack_campaign_cli");
  WriteFile(dir / "base.yaml", Scenario(20.0));
  WriteFile(dir / "campaign.yaml", kLongCampaign);
  const std::string campaign_file = (dir / "campaign.yaml").string();
  const std::string out = (dir / "out").string();
  const fs::path db = dir / "out" / "campaign.sqlite";
  bool ended_first = false;
  const int status =
      RunAndSignalMidway({"campaign", campaign_file, "--out", out, "--threads", "2"}, db, 5, SIGINT, dir.path(), &ended_first);
  ASSERT_FALSE(ended_first) << "the campaign ended before it could be interrupted";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string err = ReadFile(dir / "child.err");
  EXPECT_TRUE(Contains(err, "run the same command again to resume")) << err;
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.md"));  // summaries only once every run is stored
  const auto stored = RunCounts(db);
  EXPECT_GE(stored.first, 5);
  EXPECT_EQ(stored.first, stored.second);
  const CliResult r = RunCli({"campaign", campaign_file, "--out", out, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  EXPECT_EQ(RunCounts(db), std::make_pair(120LL, 120LL));
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.md"));
}

TEST(CampaignCliTest, ShippedSmallestExampleIsValid) {
  // Every shipped campaign loads and plans (exit 2 would mean a broken example); the run itself is
  // exercised by the tests above.
  for (const auto& e : fs::directory_iterator(testing::SourceDir() / "campaigns")) {
    if (e.path().extension() != ".yaml") continue;
    TempDir dir("uvtrack_campaign_cli");
    // A folder that is not empty and holds no database: refused after the campaign was checked,
    // so exit 2 with the folder message proves the campaign itself was valid.
    WriteFile(dir / "busy" / "x.txt", "x");
    const CliResult r = RunCli({"campaign", e.path().string(), "--out", (dir / "busy").string(), "-q"});
    EXPECT_EQ(r.exit_code, 2) << e.path() << r.Describe();
    EXPECT_TRUE(Contains(r.err, "holds no campaign.sqlite")) << e.path() << r.Describe();
  }
}

}  // namespace
}  // namespace uvtrack
