// `uvtrack identify` (apps/uvtrack/main.cpp over include/uvtrack/estimation/cross_validation.hpp):
// cross-validation from two log.csv files written by `uvtrack run`.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_utilities/cli_runner.hpp"

namespace uvtrack {
namespace {

namespace fs = std::filesystem;
using testing::RunCli;

const std::string kScenario =
    "name: identify_test\n"
    "vehicle: jhu_rov\n"
    "reference:\n"
    "  trajectory:\n"
    "    type: sum_of_sinusoids\n"
    "    x: {terms: [{amplitude: 0.5, omega: 0.242, phase: 1.5707963267948966}]}\n"
    "    z: {offset: 2.0, terms: [{amplitude: 0.3, omega: 0.185, phase: 1.5707963267948966}]}\n"
    "    theta: {terms: [{amplitude: 0.15, omega: 0.6, phase: 1.5707963267948966}]}\n"
    "    psi: {terms: [{amplitude: 1.0, omega: 0.21, phase: 1.5707963267948966}]}\n"
    "controllers:\n"
    "  - name: ambc\n"
    "    type: se3_ambc\n"
    "    epsilon: 0.05\n"
    "    gains: {m: [1000, 1000, 1000, 1000, 1000, 1000], d: [5000, 5000, 5000, 5000, 5000, 5000]}\n"
    "simulation: {dt: 0.01, duration: 20.0}\n"
    "initial_state: {position: [0.5, 0, 2.3], attitude: [0, 0.15, 1.0]}\n";

TEST(CliIdentify, ReplaysTheLoggedEstimatesAndWritesTheirMae) {
  testing::TempDir tmp;
  testing::WriteFile(tmp / "s.yaml", kScenario);
  const auto run = RunCli({"run", (tmp / "s.yaml").string(), "--out", (tmp / "run").string(), "--no-plots", "-q"});
  ASSERT_EQ(run.exit_code, 0) << run.Describe();
  const std::string log = (tmp / "run" / "log.csv").string();
  // The run predicts itself: its estimates start at the plant's true values (from: nominal).
  const auto id = RunCli({"identify", "--estimates", log, "--recorded", log, "--times", "0,10", "--out",
                          (tmp / "id").string()});
  ASSERT_EQ(id.exit_code, 0) << id.Describe();
  EXPECT_NE(id.out.find("mae_phi"), std::string::npos) << id.out;
  const std::string json = testing::ReadFile(tmp / "id" / "identify.json");
  EXPECT_NE(json.find("\"model\": \"uncoupled16\""), std::string::npos);
  EXPECT_NE(json.find("\"t_estimate\": 10"), std::string::npos) << json;
  EXPECT_NE(json.find("\"status\": \"reached_end\""), std::string::npos) << json;
  EXPECT_TRUE(fs::exists(tmp / "id" / "replay_0_t0.000.csv"));
  EXPECT_TRUE(fs::exists(tmp / "id" / "replay_1_t10.000.csv"));
}

TEST(CliIdentify, ALogWithoutEstimatesIsBadInputAndWritesNothing) {
  testing::TempDir tmp;
  testing::WriteFile(tmp / "s.yaml",
                     "name: t\nvehicle: jhu_rov\nreference: {trajectory: {type: constant, position: [0, 0, 1]}}\n"
                     "controllers: [{name: pd, type: se3_pd}]\nsimulation: {duration: 1.0}\n");
  const auto run = RunCli({"run", (tmp / "s.yaml").string(), "--out", (tmp / "run").string(), "--no-plots", "-q"});
  ASSERT_EQ(run.exit_code, 0) << run.Describe();
  const std::string log = (tmp / "run" / "log.csv").string();
  const auto id = RunCli({"identify", "--estimates", log, "--recorded", log, "--times", "0.5", "--out",
                          (tmp / "a" / "b").string()});
  EXPECT_EQ(id.exit_code, 2) << id.Describe();
  EXPECT_NE(id.err.find("tel.theta."), std::string::npos) << id.err;
  EXPECT_FALSE(fs::exists(tmp / "a"));
}

TEST(CliIdentify, AForeignOutFolderIsRefusedBeforeAnyOutput) {
  testing::TempDir tmp;
  testing::WriteFile(tmp / "s.yaml", kScenario);
  const auto run = RunCli({"run", (tmp / "s.yaml").string(), "--out", (tmp / "run").string(), "--no-plots", "-q"});
  ASSERT_EQ(run.exit_code, 0) << run.Describe();
  testing::WriteFile(tmp / "mine" / "notes.txt", "keep");
  const std::string log = (tmp / "run" / "log.csv").string();
  const auto id = RunCli({"identify", "--estimates", log, "--recorded", log, "--times", "1", "--out",
                          (tmp / "mine").string()});
  EXPECT_EQ(id.exit_code, 2) << id.Describe();
  EXPECT_EQ(id.out, "");
  EXPECT_EQ(testing::ReadFile(tmp / "mine" / "notes.txt"), "keep");
}

}  // namespace
}  // namespace uvtrack
