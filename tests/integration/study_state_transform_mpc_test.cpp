// The seed-001 reproduction study end to end (src/study/state_transform_mpc.cpp): it runs every
// case, writes every named check with a finite value and a criterion, and
// what must hold whatever the paper's figures say holds: the QPs rebuilt from the log are the ones
// the controller solved and the active-set solver is at least as good as Ipopt and SLSQP on them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "test_utilities/cli_runner.hpp"
#include "test_utilities/study_plan.hpp"
#include "uvtrack/study/study.hpp"

namespace uvtrack {
namespace {

namespace fs = std::filesystem;

TEST(StudyStateTransformMpc, RunsEveryCaseAndTheSolverCrossCheckHolds) {
  testing::TempDir tmp;
  const fs::path out = tmp.path() / "stmpc";
  study::StudyOptions opt;
  opt.plots = false;
  const study::StudyOutcome o = study::Reproduce("state-transform-mpc", out, opt);
  testing::ExpectPlanMatches(o);
  EXPECT_EQ(o.runs, 72u);  // 6 cases x 3 controllers x 4 readings of the MPC-SMC interface
  // Some runs of the held-command readings diverge (the limit cycles of docs/studies/state-transform-mpc.md
  // §5): a result the report carries, not a failure of the study.
  EXPECT_LT(o.diverged_runs, o.runs);
  for (const char* name :
       {"robustness_convergence_time", "robustness_convergence_time_acceleration_reading", "transform_reduces_z_overshoot",
        "optimization_time_saving_line", "optimization_time_saving_sine", "optimization_time_saving_search",
        "observer_prescribed_time", "qp_matches_reference_solvers"}) {
    ASSERT_NE(o.Find(name), nullptr) << name;
    EXPECT_FALSE(o.Find(name)->tolerance.empty()) << name;
    EXPECT_FALSE(o.Find(name)->paper_text.empty()) << name;
  }
  for (const char* suffix : {"_ramp", "_measured", "_measured_ramp"}) {
    EXPECT_NE(o.Find(std::string("robustness_convergence_time") + suffix), nullptr) << suffix;
    EXPECT_NE(o.Find(std::string("observer_prescribed_time") + suffix), nullptr) << suffix;
  }
  // Deterministic (not timing) values are finite.
  for (const char* name : {"transform_reduces_z_overshoot", "observer_prescribed_time", "qp_matches_reference_solvers"}) {
    EXPECT_TRUE(std::isfinite(o.Find(name)->ours)) << name;
  }
  EXPECT_TRUE(o.Find("qp_matches_reference_solvers")->pass) << o.Find("qp_matches_reference_solvers")->note;

  const std::string json = testing::ReadFile(out / "report.json");
  EXPECT_NE(json.find("\"study\": \"state-transform-mpc\""), std::string::npos);
  EXPECT_NE(json.find("\"qp_cross_check\""), std::string::npos);
  for (const char* f : {"report.md", "runs/hold_command/robustness/proposed/log.csv", "runs/ramp_command/transform/mpc_smc/log.csv",
                        "runs/ramp_measured/search/mpc/metrics.json", "runs/hold_measured/line/resolved_scenario.yaml"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
}

}  // namespace
}  // namespace uvtrack
