// The seed-002 reproduction study end to end (src/study/inner_outer_atsmc.cpp): every case runs,
// every named check has a value and a criterion, the readings are reported side by side, and what
// must hold whatever the paper says holds: the tuner never returns a point worse than its start,
// the tuned scenario it writes loads and carries the tuned gains, and the 1 kHz reading keeps its
// metrics but not its (large) logs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "test_utilities/cli_runner.hpp"
#include "test_utilities/study_plan.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/scenario/vector_archive.hpp"
#include "uvtrack/study/study.hpp"

namespace uvtrack {
namespace {

namespace fs = std::filesystem;

TEST(StudyInnerOuterAtsmc, RunsEveryCaseReportsEveryReadingAndWritesARunnableTunedScenario) {
  testing::TempDir tmp;
  const fs::path out = tmp.path() / "ioa";
  study::StudyOptions opt;
  opt.plots = false;
  const study::StudyOutcome o = study::Reproduce("inner-outer-atsmc", out, opt);
  testing::ExpectPlanMatches(o);
  EXPECT_EQ(o.runs, 30u);  // 4 starts x 3 laws + 5 readings x 3 laws + the diagnostic case (tuning evaluations not counted)
  EXPECT_EQ(o.diverged_runs, 0u);
  ASSERT_EQ(o.checks.size(), 7u);
  for (const char* name : {"atsmc_best_tracking", "disturbance_recovery_time", "converges_from_four_starts",
                           "atsmc_less_chattering_than_smc", "adaptive_gains_bounded", "tuning_improves_objective",
                           "computation_cost"}) {
    const study::Check* c = o.Find(name);
    ASSERT_NE(c, nullptr) << name;
    EXPECT_FALSE(c->tolerance.empty()) << name;
    EXPECT_FALSE(c->paper_text.empty()) << name;
  }
  // Deterministic values are finite (recovery and convergence are NaN only when never reached).
  for (const char* name : {"atsmc_best_tracking", "atsmc_less_chattering_than_smc", "adaptive_gains_bounded",
                           "tuning_improves_objective"}) {
    EXPECT_TRUE(std::isfinite(o.Find(name)->ours)) << name;
  }

  const std::string json = testing::ReadFile(out / "report.json");
  EXPECT_NE(json.find("\"study\": \"inner-outer-atsmc\""), std::string::npos);
  for (const char* reading : {"\"default\"", "\"window_text_30_50\"", "\"fourth_row_yaw_moment\"", "\"literal_sign\"",
                              "\"literal_sign_1kHz\""}) {
    EXPECT_NE(json.find(reading), std::string::npos) << reading;
  }
  const std::string md = testing::ReadFile(out / "report.md");
  EXPECT_NE(md.find("### Readings side by side"), std::string::npos);
  for (const char* f : {"runs/tuning/history.csv", "runs/start_4/atsmc/log.csv", "runs/disturbance/smc/log.csv",
                        "runs/reading_literal_sign/atsmc/log.csv", "runs/reading_literal_sign_1kHz/atsmc/metrics.json",
                        "runs/reading_literal_sign_1kHz/resolved_scenario.yaml"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_FALSE(fs::exists(out / "runs/reading_literal_sign_1kHz/atsmc/log.csv"));

  // The tuner's result is never worse than its start (the start is its first evaluation) ...
  const std::string tuning = json.substr(json.find("\"tuning\""));
  const auto number_after = [&](const std::string& key) {
    const std::size_t k = tuning.find("\"" + key + "\": ");
    EXPECT_NE(k, std::string::npos) << key;
    return std::stod(tuning.substr(k + key.size() + 4));
  };
  EXPECT_LE(number_after("objective_tuned"), number_after("objective_initial"));
  // ... and the tuned scenario it wrote loads as is, with gains inside the tuning bounds.
  const scenario::Scenario tuned = scenario::Scenario::Load(out / "runs/tuning/tuned_scenario.yaml");
  const scenario::VectorArchive a(tuned.spec(), {{"controllers[0].outer.kp", 0.05, 1.0}});
  const Eigen::VectorXd kp = a.Get(tuned.spec());
  ASSERT_EQ(kp.size(), 3);
  for (Eigen::Index i = 0; i < 3; ++i) {
    EXPECT_GE(kp[i], 0.05);
    EXPECT_LE(kp[i], 1.0);
  }
}

}  // namespace
}  // namespace uvtrack
