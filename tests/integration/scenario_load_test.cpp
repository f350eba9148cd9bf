// In-process tests of scenario loading (include/uvtrack/scenario/scenario.hpp): shipped scenarios
// load and resolve to a fixed point, every controller of a scenario gets identical conditions,
// the plant perturbation touches only the plant, --set overrides apply before validation, effects
// are echoed, and the error messages list exactly what the `list` commands list. The CLI-level
// bad-input contract (exit codes, nothing written) is tests/integration/cli_test.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "test_utilities/cli_runner.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack {
namespace {

namespace fs = std::filesystem;
using scenario::Scenario;
using testing::SourceDir;
using testing::TempDir;
using testing::WriteFile;

const std::string kBase =
    "name: load_test\n"
    "vehicle: bluerov2_heavy\n"
    "reference:\n"
    "  trajectory: {type: helix, centre: [0, 0, 1], radius: 2.0, omega: 0.1}\n"
    "controllers:\n"
    "  - {name: pid, type: pid, kp: [60, 60, 60, 20, 20, 20], kd: [80, 80, 80, 8, 8, 8]}\n"
    "  - {name: ct, type: computed_torque, kp: [1, 1, 1, 4, 4, 4], kd: [2, 2, 2, 4, 4, 4]}\n"
    "simulation: {dt: 0.01, control_period: 0.02, duration: 3.0}\n"
    "seed: 3\n";

Scenario FromText(const std::string& text, const std::vector<std::string>& sets = {}) {
  return Scenario::FromText(text, "test.yaml", SourceDir(), sets);
}

/// what() of the uvtrack::Error thrown by loading `text` ("" and a test failure if none is thrown).
std::string LoadError(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    FromText(text, sets);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no uvtrack::Error for\n" << text;
  return "";
}

TEST(ScenarioLoad, EveryShippedScenarioLoadsAndResolvesToAFixedPoint) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(SourceDir() / "scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    ++n;
    const Scenario s = Scenario::Load(e.path());
    EXPECT_GE(s.num_controllers(), 1u);
    const std::string resolved = s.ResolvedYaml();
    // The resolved scenario loads again, describes the same plant and resolves to itself.
    const Scenario again = Scenario::FromText(resolved, "resolved.yaml", e.path().parent_path());
    EXPECT_EQ(again.ResolvedYaml(), resolved);
    EXPECT_EQ(again.plant_params().M_A, s.plant_params().M_A);
    EXPECT_EQ(again.plant_params().D_lin, s.plant_params().D_lin);
    EXPECT_EQ(again.plant_params().mass, s.plant_params().mass);
    EXPECT_EQ(again.num_controllers(), s.num_controllers());
  }
  EXPECT_GE(n, 1) << "no shipped scenario found";
}

TEST(ScenarioLoad, EveryControllerRunsUnderIdenticalConditions) {
  const Scenario s = FromText(kBase);
  ASSERT_EQ(s.num_controllers(), 2u);
  EXPECT_EQ(s.controller_name(0), "pid");
  EXPECT_EQ(s.controller_name(1), "ct");
  const scenario::RunSetup a = s.Build(0);
  const scenario::RunSetup b = s.Build(1);
  EXPECT_EQ(a.controller_type, "pid");
  EXPECT_EQ(b.controller_type, "computed_torque");
  EXPECT_EQ(&a.simulator->plant(), &b.simulator->plant()) << "one plant object shared by every run";
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.seed, 3u);
  EXPECT_EQ(a.initial_state.p_N, b.initial_state.p_N);
  EXPECT_EQ(a.initial_state.rpy, b.initial_state.rpy);
  EXPECT_EQ(a.initial_state.nu, b.initial_state.nu);
  EXPECT_EQ(a.simulator->config().dt, b.simulator->config().dt);
  EXPECT_EQ(a.simulator->config().control_period, 0.02);
  EXPECT_EQ(a.simulator->config().duration, 3.0);
  EXPECT_THROW(s.Build(2), Error);
}

TEST(ScenarioLoad, PerturbationChangesOnlyThePlant) {
  const std::string text = kBase + "perturbation: {fraction: 0.2, parameters: [added_mass]}\n";
  const Scenario s = FromText(text);
  const model::VehicleParams shipped = scenario::LoadVehicle("bluerov2_heavy").params;
  // The controllers' nominal model is the vehicle as described.
  EXPECT_EQ(s.nominal_params().M_A, shipped.M_A);
  // The plant's added mass is scaled per DOF by 1 + U(-0.2, 0.2); nothing else changes.
  int changed = 0;
  for (int i = 0; i < 6; ++i) {
    const double ratio = s.plant_params().M_A(i, i) / shipped.M_A(i, i);
    EXPECT_GE(ratio, 0.8) << i;
    EXPECT_LE(ratio, 1.2) << i;
    changed += ratio != 1.0;
  }
  EXPECT_GE(changed, 5) << "a continuous draw hits exactly 1 with probability 0";
  EXPECT_EQ(s.plant_params().mass, shipped.mass);
  EXPECT_EQ(s.plant_params().D_lin, shipped.D_lin);
  EXPECT_EQ(s.plant_params().D_quad, shipped.D_quad);
  // The realised factors are written into the resolved scenario, whose vehicle stays nominal.
  const std::string resolved = s.ResolvedYaml();
  EXPECT_NE(resolved.find("#   added_mass[0]: "), std::string::npos) << resolved;
  const Scenario again = FromText(resolved);
  EXPECT_EQ(again.nominal_params().M_A, shipped.M_A);
  EXPECT_EQ(again.plant_params().M_A, s.plant_params().M_A);
}

TEST(ScenarioLoad, PerturbationSeedOverridesTheScenarioSeed) {
  const std::string own_seed = kBase + "perturbation: {fraction: 0.2, parameters: [added_mass], seed: 11}\n";
  EXPECT_EQ(FromText(own_seed).plant_params().M_A, FromText(own_seed, {"seed=4"}).plant_params().M_A);
  const std::string scenario_seed = kBase + "perturbation: {fraction: 0.2, parameters: [added_mass]}\n";
  EXPECT_NE(FromText(scenario_seed).plant_params().M_A, FromText(scenario_seed, {"seed=4"}).plant_params().M_A);
  EXPECT_EQ(FromText(scenario_seed, {"seed=4"}).Build(0).seed, 4u);
}

TEST(ScenarioLoad, SetOverridesApplyBeforeValidation) {
  const Scenario s = FromText(kBase, {"simulation.duration=5", "simulation.log_period=0.1"});
  EXPECT_EQ(s.Build(0).simulator->config().duration, 5.0);
  EXPECT_EQ(s.Build(0).simulator->config().log_period, 0.1);
  // An override can make an invalid scenario valid ...
  const std::string invalid = kBase + "perturbation: {fraction: 2.0, parameters: [mass]}\n";
  EXPECT_NE(LoadError(invalid).find("perturbation.fraction"), std::string::npos);
  EXPECT_NO_THROW(FromText(invalid, {"perturbation.fraction=0.1"}));
  // ... and a valid one invalid, with the override named.
  const std::string msg = LoadError(kBase, {"simulation.control_period=0.015"});
  EXPECT_NE(msg.find("--set simulation.control_period=0.015"), std::string::npos) << msg;
  EXPECT_NE(msg.find("simulation.control_period: "), std::string::npos) << msg;
}

TEST(ScenarioLoad, UnknownTypeMessagesListExactlyTheRegisteredTypes) {
  auto joined = [](const std::vector<std::pair<std::string, std::string>>& types) {
    std::string s;
    for (const auto& [k, d] : types) s += (s.empty() ? "" : ", ") + k;
    return s;
  };
  const std::string controllers = joined(scenario::ListComponentTypes("controllers"));
  const std::string trajectories = joined(scenario::ListComponentTypes("trajectories"));
  std::string text = kBase;
  text.replace(text.find("type: computed_torque"), 21, "type: lqr");
  const std::string cmsg = LoadError(text);
  ASSERT_GE(cmsg.size(), controllers.size());
  EXPECT_EQ(cmsg.substr(cmsg.size() - controllers.size() - 8), "one of: " + controllers)
      << cmsg << "\nvs `list controllers`: " << controllers;
  std::string traj = kBase;
  traj.replace(traj.find("type: helix"), 11, "type: spiral");
  const std::string msg = LoadError(traj);
  ASSERT_GE(msg.size(), trajectories.size() + 8);
  EXPECT_EQ(msg.substr(msg.size() - trajectories.size() - 8), "one of: " + trajectories)
      << msg << "\nvs `list trajectories`: " << trajectories;
}

TEST(ScenarioLoad, EffectSummaryEchoesEveryEffectOnOrOff) {
  auto has = [](const std::vector<std::string>& lines, const std::string& l) {
    for (const auto& x : lines) {
      if (x == l) return true;
    }
    return false;
  };
  const auto off = FromText(kBase).EffectSummary();
  for (const char* l : {"vehicle: bluerov2_heavy", "locked DOFs: none", "actuation: thrusters", "current: none",
                        "disturbances: none", "plant perturbation: none"}) {
    EXPECT_TRUE(has(off, l)) << l;
  }
  const auto on = FromText(kBase +
                           "locked_dofs: [roll]\n"
                           "perturbation: {fraction: 0.1, parameters: [added_mass, damping.linear]}\n"
                           "environment:\n"
                           "  current: {type: constant, velocity: [0.1, 0, 0]}\n"
                           "  disturbances: [{dof: yaw, constant: 0.5}]\n"
                           "actuation: {type: generalized_force}\n")
                      .EffectSummary();
  for (const char* l : {"locked DOFs: roll", "actuation: generalized_force", "current: constant",
                        "disturbances: term", "plant perturbation: +-10 % on added_mass, damping.linear"}) {
    EXPECT_TRUE(has(on, l)) << l;
  }
}

TEST(ScenarioLoad, RelativeVehiclePathsResolveAgainstTheScenarioFolder) {
  TempDir dir("uvtrack_load_test");
  std::string v = testing::ReadFile(SourceDir() / "vehicles" / "bluerov2_heavy.yaml");
  v.replace(v.find("  mass: 13.5\n"), 13, "  mass: 14.5\n");
  WriteFile(dir / "study" / "vehicles" / "heavier.yaml", v);
  std::string text = kBase;
  text.replace(text.find("vehicle: bluerov2_heavy"), 23, "vehicle: vehicles/heavier.yaml");
  WriteFile(dir / "study" / "s.yaml", text);
  const Scenario s = Scenario::Load(dir / "study" / "s.yaml");  // not relative to the working directory
  EXPECT_EQ(s.nominal_params().mass, 14.5);
  EXPECT_THROW(Scenario::FromText(text, "elsewhere.yaml", dir.path()), Error);
}

TEST(ScenarioLoad, MetricWindowComesFromTheScenario) {
  const scenario::MetricWindow d = FromText(kBase).metric_window();
  EXPECT_FALSE(d.t_from.has_value());
  EXPECT_FALSE(d.t_to.has_value());
  EXPECT_EQ(d.settling_band, 0.1);
  const scenario::MetricWindow w = FromText(kBase + "metrics: {t_from: 1, t_to: 2.5, settling_band: 0.2}\n").metric_window();
  EXPECT_EQ(w.t_from, 1.0);
  EXPECT_EQ(w.t_to, 2.5);
  EXPECT_EQ(w.settling_band, 0.2);
}

TEST(ScenarioLoad, MissingScenarioFileIsAnError) {
  try {
    Scenario::Load("/nonexistent/dir/scenario.yaml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/scenario.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uvtrack

namespace uvtrack {
namespace {

// A reference integrated on a finite horizon (the seed-004 virtual vehicle) must cover the run:
// a longer run is bad input, reported at the trajectory's duration key, not a silent extrapolation.
TEST(ScenarioLoad, RunLongerThanTheVirtualVehicleHorizonIsRejected) {
  const auto file = testing::SourceDir() / "scenarios/studies/adaptive-backstepping/helix.yaml";
  EXPECT_NO_THROW(scenario::Scenario::Load(file));
  try {
    scenario::Scenario::Load(file, {"simulation.duration=700"});
    FAIL() << "expected uvtrack::Error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("reference.trajectory.duration"), std::string::npos) << m;
    EXPECT_NE(m.find("helix.yaml:"), std::string::npos) << m;
    EXPECT_NE(m.find("700"), std::string::npos) << m;
  }
  // Extending the trajectory's horizon with the run is accepted.
  EXPECT_NO_THROW(scenario::Scenario::Load(file, {"simulation.duration=700", "reference.trajectory.duration=700"}));
}

}  // namespace
}  // namespace uvtrack
