// The REMUS 100 manoeuvring study end to end (src/study/remus100_manoeuvres.cpp): it runs on the
// three models, writes every named check, and what holds regardless of the criteria holds: every
// turning circle turns through 180 deg, every zig-zag reverses at least three times, and the
// simulated steady speeds are finite and ordered as the drag laws say (the full hull's faded
// linear damping makes it faster than the constant-coefficient hull under the same force).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "test_utilities/cli_runner.hpp"
#include "test_utilities/study_plan.hpp"
#include "uvtrack/study/study.hpp"

namespace uvtrack {
namespace {

namespace fs = std::filesystem;

TEST(StudyManoeuvres, RunsOnTheThreeModelsAndTheTestsAreComplete) {
  testing::TempDir tmp;
  const fs::path out = tmp.path() / "man";
  study::StudyOptions opt;
  opt.plots = false;
  const study::StudyOutcome o = study::Reproduce("remus100-manoeuvres", out, opt);
  testing::ExpectPlanMatches(o);
  EXPECT_EQ(o.diverged_runs, 0u);
  for (const char* name :
       {"steady_speed_at_1525_rpm", "steady_speed_matches_force_balance", "speed_against_rpm_matches_force_balance",
        "fin_moment_follows_speed_squared",
        "depth_step_filter_reduces_overshoot", "heading_step_filter_reduces_overshoot",
        "unfiltered_heading_step_slower_on_fins"}) {
    ASSERT_NE(o.Find(name), nullptr) << name;
    EXPECT_TRUE(std::isfinite(o.Find(name)->ours)) << name;
    EXPECT_FALSE(o.Find(name)->tolerance.empty()) << name;
  }
  const std::string json = testing::ReadFile(out / "report.json");
  for (const char* v : {"\"remus100\"", "\"remus100_full\"", "\"remus100_fins\"", "\"tactical_diameter\"",
                        "\"zigzag20_overshoots_deg\"", "\"fin_moment_ratio\"", "\"speed_against_rpm\"",
                        "\"hull_derivatives_at_2.5_mps\"", "\"remus100_prestero\""}) {
    EXPECT_NE(json.find(v), std::string::npos) << v;
  }
  EXPECT_EQ(json.find("\"tactical_diameter\": null"), std::string::npos) << "a turn did not reach 180 deg";
  // Every measure is defined except a step's settling time, which is null when the response is
  // still outside its band at the end (the depth steps: docs/studies/remus100-manoeuvres.md §4).
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t p = json.find(what); p != std::string::npos; p = json.find(what, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("null"), count("\"settling_time\": null")) << "a zig-zag, turn or step measure is undefined";
  EXPECT_EQ(count("\"rise_time\": null"), 0u) << "a step never reached 90 %";
  for (const char* f : {"report.md", "runs/remus100_fins_turning/open_loop/log.csv",
                        "runs/remus100_zigzag10/resolved_scenario.yaml",
                        "runs/remus100_fins_depth_step_unfiltered/autopilot/log.csv"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
}

}  // namespace
}  // namespace uvtrack
