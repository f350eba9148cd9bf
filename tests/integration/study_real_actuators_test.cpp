// The real-actuators study end to end (src/study/remus100_real_actuators.cpp): it runs every case
// on every arm, writes a complete report in which every named check was evaluated (its pass or
// fail is the study's result, docs/studies/remus100-real-actuators.md, not asserted here), and
// what holds whatever the criteria say holds:
//  - a generalized force without limits on the DOFs a controller commands removes nothing from
//    them (the seed-001 arms with the paper's five-DOF force: zero sway and heave shortfall);
//  - a controller that commands no moment (seed 002) leaves the fins at zero;
//  - fractions of time are fractions.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include "test_utilities/cli_runner.hpp"
#include "test_utilities/study_plan.hpp"
#include "uvtrack/study/study.hpp"

namespace uvtrack {
namespace {

namespace fs = std::filesystem;

double Number(const YAML::Node& n) { return n.IsNull() ? std::nan("") : n.as<double>(); }

TEST(StudyRealActuators, RunsEveryCaseOnEveryArmAndEvaluatesTheChecks) {
  testing::TempDir tmp;
  const fs::path out = tmp.path() / "real";
  study::StudyOptions opt;
  opt.plots = false;
  const study::StudyOutcome o = study::Reproduce("remus100-real-actuators", out, opt);
  testing::ExpectPlanMatches(o);
  // 7 cases: spiral, cosine (2 controllers x 3 arms), virtual_vehicle (1 x 3), helix_current (3 x 3),
  // stmpc_line, inner_outer_helix (3 x 4), survey (2 x 3).
  EXPECT_EQ(o.runs, 54u);
  const std::vector<std::string> names = {"fins_runs_complete",           "allocation_round_trip_inside_limits",
                                          "seed003_tracking_transfers",   "seed004_tracking_transfers",
                                          "seed001_tracking_transfers",   "seed002_tracking_transfers",
                                          "autopilot_tracking_transfers"};
  ASSERT_EQ(o.checks.size(), names.size());
  for (const auto& name : names) {
    const study::Check* c = o.Find(name);
    ASSERT_NE(c, nullptr) << name;
    EXPECT_FALSE(std::isnan(c->ours)) << name << ": not evaluated (" << c->note << ")";
    EXPECT_FALSE(c->tolerance.empty()) << name;
    EXPECT_FALSE(c->note.empty()) << name;
  }
  // A count is a count.
  EXPECT_EQ(o.Find("fins_runs_complete")->ours, std::floor(o.Find("fins_runs_complete")->ours));

  const YAML::Node j = YAML::LoadFile((out / "report.json").string());
  EXPECT_EQ(j["study"].as<std::string>(), "remus100-real-actuators");
  EXPECT_EQ(j["summary"]["runs"].as<std::size_t>(), 54u);
  const YAML::Node runs = j["details"]["runs"];
  ASSERT_EQ(runs.size(), 54u);
  std::set<std::string> arms;
  std::size_t diverged = 0;
  for (const auto& r : runs) {
    const std::string id = r["case"].as<std::string>() + "/" + r["arm"].as<std::string>() + "/" +
                           r["controller"].as<std::string>();
    const std::string arm = r["arm"].as<std::string>();
    arms.insert(arm);
    const bool ok = r["status"].as<std::string>() == "reached_end";
    diverged += ok ? 0 : 1;
    ASSERT_EQ(r["residual_rms"].size(), 6u) << id;
    const double sat = Number(r["saturated_fraction_run"]);
    EXPECT_GE(sat, 0.0) << id;
    EXPECT_LE(sat, 1.0) << id;
    if (!ok) continue;
    EXPECT_TRUE(std::isfinite(Number(r["tracking"]))) << id;
    if (arm == "remus100_fins") {
      ASSERT_TRUE(r["round_trip_unsaturated"].IsMap()) << id;
      for (const char* fin : {"rudder", "stern_plane"}) {
        const double f = Number(r["fin_at_limit_fraction"][fin]);
        EXPECT_GE(f, 0.0) << id << " " << fin;
        EXPECT_LE(f, 1.0) << id << " " << fin;
      }
      // The seed-002 laws command no moment: the allocation leaves every fin at zero.
      if (r["case"].as<std::string>() == "inner_outer_helix") {
        for (const char* fin : {"rudder", "stern_plane"}) EXPECT_EQ(Number(r["fin_at_limit_fraction"][fin]), 0.0) << id;
      }
    } else {
      EXPECT_FALSE(r["round_trip_unsaturated"].IsDefined()) << id;
    }
    if (r["case"].as<std::string>() == "stmpc_line" && (arm == "remus100" || arm == "remus100_full")) {
      EXPECT_EQ(Number(r["shortfall_rms"][1]), 0.0) << id << ": unlimited sway force removed something";
      EXPECT_EQ(Number(r["shortfall_rms"][2]), 0.0) << id << ": unlimited heave force removed something";
    }
  }
  EXPECT_EQ(diverged, o.diverged_runs);
  EXPECT_EQ(arms, (std::set<std::string>{"remus100", "remus100_full", "remus100_full_spy", "remus100_fins"}));

  const std::string md = testing::ReadFile(out / "report.md");
  for (const char* s : {"## Case `spiral`", "## Case `survey`", "## Generalized force vs fins, per controller",
                        "`seed002_tracking_transfers`"}) {
    EXPECT_NE(md.find(s), std::string::npos) << s;
  }
  for (const char* f : {"runs/spiral_remus100_fins/ntsmc_tanh/log.csv", "runs/survey_remus100/autopilot/metrics.json",
                        "runs/stmpc_line_remus100_full_spy/resolved_scenario.yaml",
                        "runs/inner_outer_helix_remus100_fins/atsmc/log.csv"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
}

}  // namespace
}  // namespace uvtrack
