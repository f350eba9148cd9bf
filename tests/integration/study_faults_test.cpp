// The fault study end to end (src/study/remus100_faults.cpp): it writes every named check and
// the full matrix (REMUS and BlueROV2 cases), every fault case's metrics carry its events, and
// the resolved scenarios keep the faults. Pass or fail of the checks is not asserted: they are
// the study's findings (docs/studies/remus100-faults.md).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "test_utilities/cli_runner.hpp"
#include "test_utilities/study_plan.hpp"
#include "uvtrack/study/study.hpp"

namespace uvtrack {
namespace {

namespace fs = std::filesystem;

TEST(StudyFaults, RunsEveryCaseAndEvaluatesEveryCheck) {
  testing::TempDir tmp;
  const fs::path out = tmp.path() / "faults";
  study::StudyOptions opt;
  opt.plots = false;
  const study::StudyOutcome o = study::Reproduce("remus100-faults", out, opt);
  testing::ExpectPlanMatches(o);
  for (const char* name : {"fault_free_tracks_autopilot_los", "fault_free_tracks_ntsmc", "fault_free_tracks_backstepping",
                           "rudder_stuck_neutral_loses_the_helix", "propeller_half_holds_speed",
                           "position_dropout_recovers"}) {
    ASSERT_NE(o.Find(name), nullptr) << name;
    EXPECT_FALSE(o.Find(name)->tolerance.empty()) << name;
  }
  const std::string json = testing::ReadFile(out / "report.json");
  for (const char* v : {"\"remus100_fins\"", "\"bluerov2_heavy\"", "\"rudder_stuck_neutral\"", "\"heading_bias\"",
                        "\"bluerov2_T1_failed\"", "\"keeps_tracking\""}) {
    EXPECT_NE(json.find(v), std::string::npos) << v;
  }
  // Each fault case's metrics carry the onset event (and the dropout its end).
  const std::string drop = testing::ReadFile(out / "runs/position_dropout/ntsmc/metrics.json");
  EXPECT_NE(drop.find("\"event\": \"onset\""), std::string::npos) << drop;
  EXPECT_NE(drop.find("\"event\": \"end\""), std::string::npos) << drop;
  EXPECT_NE(testing::ReadFile(out / "runs/rudder_stuck_neutral/resolved_scenario.yaml").find("faults:"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(out / "runs/fault_free/autopilot_los/log.csv"));
  EXPECT_TRUE(fs::exists(out / "report.md"));
}

}  // namespace
}  // namespace uvtrack
