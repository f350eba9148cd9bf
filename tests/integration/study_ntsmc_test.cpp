// The seed-003 reproduction study end to end (src/study/underactuated_ntsmc.cpp): it runs, writes
// a complete report, and the behaviour the paper claims and we reproduce holds. The checks that
// compare with the paper's figures are reported by the study itself (they may fail honestly:
// see docs/studies/underactuated-ntsmc.md); this test asserts what must hold regardless.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "test_utilities/cli_runner.hpp"
#include "test_utilities/study_plan.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/study/study.hpp"

namespace uvtrack {
namespace {

namespace fs = std::filesystem;

TEST(StudyNtsmc, RunsAndWritesACompleteReport) {
  testing::TempDir tmp;
  const fs::path out = tmp.path() / "ntsmc";
  study::StudyOptions opt;
  opt.plots = false;
  const study::StudyOutcome o = study::Reproduce("underactuated-ntsmc", out, opt);
  testing::ExpectPlanMatches(o);

  // The named checks of issue 4, each with a criterion and a finite value of ours.
  for (const char* name : {"spiral_convergence_time", "spiral_steady_error", "cosine_convergence_time",
                           "cosine_steady_error", "sway_velocity_bounded", "no_chattering"}) {
    const study::Check* c = o.Find(name);
    ASSERT_NE(c, nullptr) << name;
    EXPECT_TRUE(std::isfinite(c->ours)) << name;
    EXPECT_FALSE(c->tolerance.empty()) << name;
    EXPECT_FALSE(c->paper_text.empty()) << name;
  }
  // Both cases converge and then track to within 5 cm (a tracking controller's job, whatever the
  // paper's figures say), and tanh removes the chattering of sign() by orders of magnitude.
  EXPECT_LT(o.Find("spiral_steady_error")->ours, 0.05);
  EXPECT_LT(o.Find("cosine_steady_error")->ours, 0.05);
  EXPECT_LT(o.Find("spiral_convergence_time")->ours, 150.0);
  EXPECT_LT(o.Find("cosine_convergence_time")->ours, 300.0);
  EXPECT_TRUE(o.Find("no_chattering")->pass);
  // Exactly one run diverges: the literal (uncoupled) inversion the report documents.
  EXPECT_EQ(o.diverged_runs, 1u);

  ASSERT_TRUE(fs::exists(out / "report.json"));
  ASSERT_TRUE(fs::exists(out / "report.md"));
  const std::string json = testing::ReadFile(out / "report.json");
  EXPECT_NE(json.find("\"study\": \"underactuated-ntsmc\""), std::string::npos);
  EXPECT_NE(json.find("\"checks\": ["), std::string::npos);
  for (const char* key : {"\"name\"", "\"paper\"", "\"ours\"", "\"tolerance\"", "\"pass\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  // The readings of issue 13, each with every check.
  for (const char* reading : {"\"tanh_e_over_beta\"", "\"perturb_zh\""}) {
    EXPECT_NE(json.find(reading), std::string::npos) << reading;
  }
  EXPECT_TRUE(fs::exists(out / "runs/reading_perturb_zh/cosine_resolved_scenario.yaml"));
  const std::string md = testing::ReadFile(out / "report.md");
  EXPECT_NE(md.find("## Readings side by side"), std::string::npos);
  EXPECT_NE(md.find("## Checks"), std::string::npos);
  EXPECT_NE(md.find("Where we differ"), std::string::npos);
  for (const char* run : {"runs/spiral/ntsmc_tanh/log.csv", "runs/spiral/ntsmc_sign/log.csv",
                          "runs/cosine/ntsmc_tanh/log.csv", "runs/spiral_literal/literal_tanh/log.csv",
                          "runs/spiral/resolved_scenario.yaml"}) {
    EXPECT_TRUE(fs::exists(out / run)) << run;
  }
}

TEST(StudyNtsmc, UnknownStudyIsAnErrorAndWritesNothing) {
  testing::TempDir tmp;
  const fs::path out = tmp.path() / "a" / "b";
  try {
    study::Reproduce("no-such-study", out, {});
    FAIL() << "expected uvtrack::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("underactuated-ntsmc"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(tmp.path() / "a"));
}

TEST(StudyNtsmc, RefusesToReplaceAForeignFolder) {
  testing::TempDir tmp;
  const fs::path out = tmp.path() / "mine";
  fs::create_directories(out);
  testing::WriteFile(out / "notes.txt", "keep me");
  study::StudyOptions opt;
  opt.plots = false;
  EXPECT_THROW(study::Reproduce("underactuated-ntsmc", out, opt), Error);
  EXPECT_EQ(testing::ReadFile(out / "notes.txt"), "keep me");
}

TEST(StudyNtsmc, CliListsStudiesAndRejectsMissingArguments) {
  const testing::CliResult list = testing::RunCli({"reproduce", "--list"});
  EXPECT_EQ(list.exit_code, 0) << list.Describe();
  EXPECT_NE(list.out.find("underactuated-ntsmc"), std::string::npos);
  const testing::CliResult missing = testing::RunCli({"reproduce", "underactuated-ntsmc"});
  EXPECT_EQ(missing.exit_code, 2) << missing.Describe();
  EXPECT_NE(missing.err.find("--out"), std::string::npos);
  const testing::CliResult unknown = testing::RunCli({"reproduce", "nope", "--out", "x"});
  EXPECT_EQ(unknown.exit_code, 2) << unknown.Describe();
  EXPECT_NE(unknown.err.find("unknown study"), std::string::npos);
}

}  // namespace
}  // namespace uvtrack
