// The seed-000 reproduction study end to end (src/study/jhu_ambc.cpp): it runs, writes a complete
// report with every named check, and the behaviour that must hold whatever the paper's numbers
// (the comparisons with the paper are the study's own checks, which may fail honestly:
// docs/studies/jhu-ambc.md).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

#include "test_utilities/cli_runner.hpp"
#include "test_utilities/study_plan.hpp"
#include "uvtrack/study/study.hpp"

namespace uvtrack {
namespace {

namespace fs = std::filesystem;

TEST(StudyJhu, RunsAndWritesACompleteReport) {
  testing::TempDir tmp;
  const fs::path out = tmp.path() / "jhu";
  study::StudyOptions opt;
  opt.plots = false;
  const study::StudyOutcome o = study::Reproduce("jhu-ambc", out, opt);
  testing::ExpectPlanMatches(o);

  for (const char* name : {"ambc_drift_with_reversals", "ambc_stable_without_reversals", "two_step_gravity_error",
                           "two_step_dynamic_error", "position_mne_ratio", "velocity_mne_ratio",
                           "cross_validation_mae_decreasing"}) {
    const study::Check* c = o.Find(name);
    ASSERT_NE(c, nullptr) << name;
    EXPECT_TRUE(std::isfinite(c->ours)) << name;
    EXPECT_FALSE(c->tolerance.empty()) << name;
    EXPECT_FALSE(c->paper_text.empty()) << name;
    EXPECT_FALSE(c->description.empty()) << name;
  }
  // Theorem 2.1 (Lyapunov): with the paper's gains and epsilon below the bound no closed-loop run
  // may diverge, real thrusters or not.
  EXPECT_EQ(o.diverged_runs, 0u);
  EXPECT_GE(o.runs, 50u);  // 11 experiments x (default + 4 readings)
  // On a plant of exactly the model's form, the same PD gains plus a model-based feedforward with
  // identified parameters must track position better than the PD alone (Fig. 4's direction).
  EXPECT_LT(o.Find("position_mne_ratio")->ours, 1.0);

  const YAML::Node j = YAML::LoadFile((out / "report.json").string());
  EXPECT_EQ(j["study"].as<std::string>(), "jhu-ambc");
  ASSERT_EQ(j["checks"].size(), 9u);
  for (const auto& c : j["checks"]) {
    for (const char* key : {"name", "paper", "ours", "tolerance", "pass"}) EXPECT_TRUE(c[key].IsDefined()) << key;
  }
  // Step 1, plant model (12): with position and depth held, the heave equation is quasi-static
  // (no inertia or drag to alias into g), so g is recovered to a few percent of the truth 3.63 N.
  const YAML::Node s1 = j["details"]["sec_III_D"]["step1_estimates"];
  EXPECT_NEAR(s1["g"].as<double>(), 3.63, 0.05 * 3.63);
  // Step 2 starts from zero masses. The translational DOFs have no restoring term that a biased
  // step-1 b could alias into (only the constant g in heave), and RefTraj1 excites each of them, so
  // after 4.5 h their mass estimates must be positive (the truth is 628-1043 kg). The rotational
  // ones are not asserted: a biased b3 aliases into m4, m5 (docs/studies/jhu-ambc.md §4).
  const YAML::Node s2 = j["details"]["sec_III_D"]["step2_final"];
  for (const char* m : {"m1", "m2", "m3"}) EXPECT_GT(s2[m].as<double>(), 0.0) << m;

  // Every reading carries all nine checks; the readings' re-runs keep metrics, not logs.
  ASSERT_EQ(j["details"]["readings"].size(), 5u);
  for (const auto& r : j["details"]["readings"]) EXPECT_EQ(r["checks"].size(), 9u) << r["name"].as<std::string>();
  EXPECT_TRUE(fs::exists(out / "runs/reading_regressor_pose_desired/reftraj1_real/ambc/metrics.json"));
  ASSERT_EQ(j["details"]["sensitivity"].size(), 5u);
  for (const auto& e : j["details"]["sensitivity"]) EXPECT_TRUE(e["reached_end"].as<bool>()) << e["name"].as<std::string>();
  EXPECT_FALSE(fs::exists(out / "runs/reading_regressor_pose_desired/reftraj1_real/ambc/log.csv"));
  const std::string md = testing::ReadFile(out / "report.md");
  EXPECT_NE(md.find("## Readings side by side"), std::string::npos);
  EXPECT_NE(md.find("## Checks"), std::string::npos);
  EXPECT_NE(md.find("Where we differ"), std::string::npos);
  for (const char* run : {"runs/reftraj1_real/ambc/log.csv", "runs/reftraj1_ideal/ambc/log.csv",
                          "runs/pitch_zero_real/ambc/log.csv", "runs/step1_gravity/ambc_step1/log.csv",
                          "runs/step2_dynamic/ambc_step2/log.csv", "runs/converged_vs_pdc/pdc/log.csv",
                          "runs/reftraj2_pd/pd/log.csv", "runs/step2_dynamic/resolved_scenario.yaml"}) {
    EXPECT_TRUE(fs::exists(out / run)) << run;
  }
}

TEST(StudyJhu, IsListed) {
  bool found = false;
  for (const auto& s : study::ListStudies()) found = found || s.name == "jhu-ambc";
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace uvtrack
