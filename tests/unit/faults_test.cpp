// Scheduled faults (include/uvtrack/sim/faults.hpp, docs/faults.md): what each fault type does to
// the applied force, the actuator states and the controller's readings; the events; and the
// refusals of bad fault definitions with their file, line and key.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "uvtrack/common/error.hpp"
#include "test_utilities/scenario_errors.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/sim/faults.hpp"

namespace uvtrack {
namespace {

// REMUS 100 with its generalized force, constant surge force 40 N (inside its 41.2 N limit) and a
// yaw moment.
const char* kGf = R"(name: faults_gf
vehicle: remus100
reference: {trajectory: {type: constant, position: [0, 0, 0]}}
controllers:
  - name: push
    type: open_loop
    terms: [{dof: surge, value: 40.0}, {dof: yaw, value: 2.0}]
simulation: {dt: 0.01, duration: 4}
)";

sim::RunResult RunText(const std::string& text, std::size_t i = 0) {
  const scenario::RunSetup r = scenario::Scenario::FromText(text, "test.yaml", ".", {}).Build(i);
  return r.simulator->Run(r.initial_state, r.seed);
}

/// Row index of time t in a log with step 0.01 s.
std::size_t Row(const sim::Log& log, double t) {
  const auto& tc = log.column("t");
  for (std::size_t k = 0; k < tc.size(); ++k) {
    if (std::abs(tc[k] - t) < 1e-9) return k;
  }
  ADD_FAILURE() << "no row at t = " << t;
  return 0;
}

double At(const sim::Log& log, const std::string& col, double t) { return log.column(col)[Row(log, t)]; }

TEST(Faults, NoFaultsAddNoColumnsAndNoEvents) {
  const sim::RunResult r = RunText(kGf);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd) << r.reason;
  EXPECT_FALSE(r.log.has("faults_active"));
  EXPECT_FALSE(r.log.has("meas.x"));
  EXPECT_TRUE(r.events.empty());
}

TEST(Faults, EffectivenessScalesAGeneralizedForceDofFromItsOnsetToItsEnd) {
  const std::string text = std::string(kGf) +
                           "faults:\n  - {type: effectiveness, actuator: X, at: 1.0, until: 2.5, factor: 0.25}\n";
  const sim::RunResult r = RunText(text);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd) << r.reason;
  EXPECT_DOUBLE_EQ(At(r.log, "tau.X", 0.99), 40.0);
  EXPECT_DOUBLE_EQ(At(r.log, "tau.X", 1.0), 10.0);
  EXPECT_DOUBLE_EQ(At(r.log, "act.X", 1.0), 10.0);  // the channel shows the applied force
  EXPECT_DOUBLE_EQ(At(r.log, "tau_cmd.X", 1.0), 40.0);  // the controller is not told
  EXPECT_DOUBLE_EQ(At(r.log, "tau.N", 1.0), 2.0);   // other DOFs untouched
  EXPECT_DOUBLE_EQ(At(r.log, "tau.X", 2.49), 10.0);
  EXPECT_DOUBLE_EQ(At(r.log, "tau.X", 2.5), 40.0);
  EXPECT_DOUBLE_EQ(At(r.log, "faults_active", 0.99), 0.0);
  EXPECT_DOUBLE_EQ(At(r.log, "faults_active", 1.0), 1.0);
  EXPECT_DOUBLE_EQ(At(r.log, "faults_active", 2.5), 0.0);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_DOUBLE_EQ(r.events[0].t, 1.0);
  EXPECT_TRUE(r.events[0].onset);
  EXPECT_DOUBLE_EQ(r.events[1].t, 2.5);
  EXPECT_FALSE(r.events[1].onset);
}

TEST(Faults, OverlappingFaultsOnOneActuatorMultiply) {
  const std::string text = std::string(kGf) +
                           "faults:\n"
                           "  - {type: effectiveness, actuator: N, at: 1.0, factor: 0.5}\n"
                           "  - {type: effectiveness, actuator: N, at: 2.0, factor: 0.5}\n"
                           "  - {type: failed, actuator: N, at: 3.0, until: 3.5}\n";
  const sim::RunResult r = RunText(text);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd) << r.reason;
  EXPECT_DOUBLE_EQ(At(r.log, "tau.N", 1.5), 1.0);
  EXPECT_DOUBLE_EQ(At(r.log, "tau.N", 2.5), 0.5);
  EXPECT_DOUBLE_EQ(At(r.log, "tau.N", 3.2), 0.0);
  EXPECT_DOUBLE_EQ(At(r.log, "tau.N", 3.6), 0.5);
  EXPECT_DOUBLE_EQ(At(r.log, "faults_active", 3.2), 3.0);
  EXPECT_EQ(r.events.size(), 4u);
}

TEST(Faults, AFailedThrusterMakesNoThrustAndItsShareOfTheForceIsLost) {
  const char* text = R"(name: faults_thrusters
vehicle: bluerov2_heavy
reference: {trajectory: {type: constant, position: [0, 0, 0]}}
controllers:
  - name: push
    type: open_loop
    terms: [{dof: surge, value: 20.0}]
simulation: {dt: 0.01, duration: 4}
faults:
  - {type: failed, actuator: T1, at: 3.0}
)";
  const sim::RunResult r = RunText(text);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd) << r.reason;
  const double f1 = At(r.log, "act.T1", 2.99);
  EXPECT_GT(std::abs(f1), 1.0);
  EXPECT_DOUBLE_EQ(At(r.log, "act.T1", 3.0), 0.0);
  EXPECT_DOUBLE_EQ(At(r.log, "act.T1", 3.99), 0.0);
  // The other thrusters go on (first-order lags near steady state): surge loses T1's 0.7071 f1.
  EXPECT_NEAR(At(r.log, "tau.X", 3.0), At(r.log, "tau.X", 2.99) - 0.7071 * f1, 1e-3);
  EXPECT_NEAR(At(r.log, "act.T2", 3.0), At(r.log, "act.T2", 2.99), 1e-3);
}

const char* kFins = R"(name: faults_fins
vehicle: remus100_fins
initial_state: {velocity: [1.5, 0, 0, 0, 0, 0]}
reference: {trajectory: {type: constant, position: [0, 0, 0]}}
controllers:
  - name: turn
    type: open_loop
    terms: [{dof: surge, value: 10.0}, {dof: yaw, value: -3.0}]
simulation: {dt: 0.01, duration: 6}
)";

TEST(Faults, AStuckFinHoldsItsAngleWhateverTheCommand) {
  const sim::RunResult free_run = RunText(kFins);
  ASSERT_EQ(free_run.status, sim::RunStatus::kReachedEnd) << free_run.reason;
  // Without the fault the rudder settles away from zero (a yaw moment is commanded).
  const double rudder_free = At(free_run.log, "act.rudder.angle_deg", 5.0);
  EXPECT_GT(std::abs(rudder_free), 1.0);

  const std::string at_value = std::string(kFins) + "faults:\n  - {type: stuck, actuator: rudder, at: 0.5, value: 0.05}\n";
  const sim::RunResult r = RunText(at_value);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd) << r.reason;
  const double deg = 0.05 * 180.0 / 3.14159265358979323846;
  for (double t : {0.5, 1.0, 3.0, 5.99}) EXPECT_DOUBLE_EQ(At(r.log, "act.rudder.angle_deg", t), deg) << t;
  // Before the onset the run is the fault-free one.
  EXPECT_DOUBLE_EQ(At(r.log, "act.rudder.angle_deg", 0.49), At(free_run.log, "act.rudder.angle_deg", 0.49));

  // Without a value it sticks where it is at the onset.
  const std::string where = std::string(kFins) + "faults:\n  - {type: stuck, actuator: rudder, at: 0.1}\n";
  const sim::RunResult w = RunText(where);
  ASSERT_EQ(w.status, sim::RunStatus::kReachedEnd) << w.reason;
  const double onset = At(w.log, "act.rudder.angle_deg", 0.1);
  EXPECT_DOUBLE_EQ(onset, At(free_run.log, "act.rudder.angle_deg", 0.1));
  EXPECT_DOUBLE_EQ(At(w.log, "act.rudder.angle_deg", 5.0), onset);
  EXPECT_LT(std::abs(onset), std::abs(rudder_free));
}

TEST(Faults, AStuckPropellerHoldsItsSpeedAndReleasesAtTheEnd) {
  const std::string text =
      std::string(kFins) + "faults:\n  - {type: stuck, actuator: propeller, at: 1.0, until: 3.0, value: 600}\n";
  const sim::RunResult r = RunText(text);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd) << r.reason;
  EXPECT_DOUBLE_EQ(At(r.log, "act.propeller.rpm", 1.0), 600.0);
  EXPECT_DOUBLE_EQ(At(r.log, "act.propeller.rpm", 2.99), 600.0);
  EXPECT_NE(At(r.log, "act.propeller.rpm", 3.5), 600.0);  // its lag moves it again
}

TEST(Faults, EffectivenessScalesAPropellersThrustAndTorqueAndAFinsLiftAndDrag) {
  const sim::RunResult free_run = RunText(kFins);
  const std::string text = std::string(kFins) +
                           "faults:\n"
                           "  - {type: effectiveness, actuator: propeller, at: 2.0, factor: 0.5}\n"
                           "  - {type: effectiveness, actuator: rudder, at: 2.0, factor: 0.25}\n";
  const sim::RunResult r = RunText(text);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd) << r.reason;
  // Up to the onset the runs are identical; at the onset row the state is still the same, so the
  // channels are the fault-free values times the factor.
  EXPECT_DOUBLE_EQ(At(r.log, "act.propeller.thrust", 1.99), At(free_run.log, "act.propeller.thrust", 1.99));
  EXPECT_DOUBLE_EQ(At(r.log, "act.propeller.thrust", 2.0), 0.5 * At(free_run.log, "act.propeller.thrust", 2.0));
  EXPECT_DOUBLE_EQ(At(r.log, "act.rudder.lift", 2.0), 0.25 * At(free_run.log, "act.rudder.lift", 2.0));
  EXPECT_DOUBLE_EQ(At(r.log, "act.rudder.drag", 2.0), 0.25 * At(free_run.log, "act.rudder.drag", 2.0));
  EXPECT_DOUBLE_EQ(At(r.log, "act.stern_plane.lift", 2.0), At(free_run.log, "act.stern_plane.lift", 2.0));
  // The propeller torque (roll) halves with the thrust: only the propeller makes roll force.
  EXPECT_NEAR(At(r.log, "tau.K", 2.0), 0.5 * At(free_run.log, "tau.K", 2.0), 1e-12);
  // The angles are what the allocation commands (it is not told): same angle at the onset.
  EXPECT_DOUBLE_EQ(At(r.log, "act.rudder.angle_deg", 2.0), At(free_run.log, "act.rudder.angle_deg", 2.0));
}

TEST(Faults, SensorDropoutHoldsTheReadingAndBiasOffsetsIt) {
  // The controller's readings are logged as meas.* when a sensor fault is scheduled.
  const std::string text = std::string(kGf) +
                           "faults:\n"
                           "  - {type: sensor_dropout, sensor: position, at: 1.0, until: 2.0}\n"
                           "  - {type: sensor_bias, sensor: linear_velocity, at: 0.5, bias: [0.1, 0, -0.2]}\n"
                           "  - {type: sensor_bias, sensor: attitude, at: 3.0, bias: [0, 0, 0.3]}\n";
  const sim::RunResult r = RunText(text);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd) << r.reason;
  ASSERT_TRUE(r.log.has("meas.x"));
  EXPECT_DOUBLE_EQ(At(r.log, "meas.x", 0.5), At(r.log, "x", 0.5));
  const double held = At(r.log, "meas.x", 1.0);
  EXPECT_DOUBLE_EQ(held, At(r.log, "x", 1.0));
  EXPECT_DOUBLE_EQ(At(r.log, "meas.x", 1.99), held);
  EXPECT_GT(At(r.log, "x", 1.99), held + 0.1);  // the vehicle moved on
  EXPECT_DOUBLE_EQ(At(r.log, "meas.x", 2.5), At(r.log, "x", 2.5));
  EXPECT_DOUBLE_EQ(At(r.log, "meas.u", 0.49), At(r.log, "u", 0.49));
  EXPECT_NEAR(At(r.log, "meas.u", 1.5), At(r.log, "u", 1.5) + 0.1, 1e-12);
  EXPECT_NEAR(At(r.log, "meas.w", 1.5), At(r.log, "w", 1.5) - 0.2, 1e-12);
  EXPECT_NEAR(At(r.log, "meas.psi", 3.5), At(r.log, "psi", 3.5) + 0.3, 1e-12);
  EXPECT_EQ(r.events.size(), 4u);
}

TEST(Faults, TheResolvedScenarioKeepsTheFaultsAndReadsBack) {
  const std::string text = std::string(kGf) +
                           "faults:\n  - {type: effectiveness, actuator: X, at: 1.0, factor: 0.25}\n"
                           "  - {type: sensor_bias, sensor: position, at: 2, bias: [1, 2, 3]}\n";
  const scenario::Scenario sc = scenario::Scenario::FromText(text, "test.yaml", ".", {});
  const std::string resolved = sc.ResolvedYaml();
  EXPECT_NE(resolved.find("faults:"), std::string::npos) << resolved;
  const scenario::Scenario again = scenario::Scenario::FromText(resolved, "resolved.yaml", ".", {});
  EXPECT_EQ(again.ResolvedYaml(), resolved);
  ASSERT_EQ(again.spec().simulation.faults.size(), 2u);
  EXPECT_EQ(*again.spec().simulation.faults[0].factor, 0.25);
  // The effect summary names them.
  std::string effects;
  for (const auto& e : sc.EffectSummary()) effects += e + "\n";
  EXPECT_NE(effects.find("faults: X effectiveness 0.25 from t = 1 s"), std::string::npos) << effects;
}

TEST(Faults, BadFaultDefinitionsAreRefusedWithFileLineKeyAndWhatToChange) {
  const std::string base = kGf;
  struct Case {
    std::string fault;
    std::string key;
    std::string says;
  };
  const Case cases[] = {
      {"{type: failed, actuator: T9, at: 1}", "faults[0].actuator", "unknown actuator 'T9'; this generalized_force actuation has: X, M, N"},
      {"{type: failed, at: 1}", "faults[0].actuator", "needs 'actuator'"},
      {"{type: failed, sensor: position, at: 1}", "faults[0].sensor", "use 'actuator', not 'sensor'"},
      {"{type: failed, actuator: X, at: 4}", "faults[0].at", "0 <= at < simulation.duration = 4 s"},
      {"{type: failed, actuator: X, at: -1}", "faults[0].at", "0 <= at"},
      {"{type: failed, actuator: X, at: 1, until: 5}", "faults[0].until", "until <= simulation.duration = 4 s"},
      {"{type: failed, actuator: X, at: 1, until: 1}", "faults[0].until", "after the onset"},
      {"{type: effectiveness, actuator: X, at: 1}", "faults[0].factor", "needs 'factor'"},
      {"{type: effectiveness, actuator: X, at: 1, factor: 1.5}", "faults[0].factor", "must be in [0, 1)"},
      {"{type: failed, actuator: X, at: 1, factor: 0.5}", "faults[0].factor", "does not use 'factor'"},
      {"{type: stuck, actuator: X, at: 1}", "faults[0].actuator", "no position that could stick"},
      {"{type: sensor_bias, sensor: sonar, at: 1, bias: [0, 0, 0]}", "faults[0].sensor", "unknown sensor group 'sonar'"},
      {"{type: sensor_bias, sensor: position, at: 1}", "faults[0].bias", "needs 'bias'"},
      {"{type: sensor_dropout, actuator: X, at: 1}", "faults[0].actuator", "use 'sensor', not 'actuator'"},
      {"{type: broken, actuator: X, at: 1}", "faults[0].type", "unknown fault type 'broken'"},
      {"{type: failed, actuator: X, at: 1, when: 2}", "when", "unknown key"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.fault);
    const std::string err = uvtrack::testing::ScenarioLoadError(base + "faults:\n  - " + c.fault + "\n");
    EXPECT_NE(err.find("test.yaml:10:"), std::string::npos) << err;  // the fault's line
    EXPECT_NE(err.find(c.key), std::string::npos) << err;
    EXPECT_NE(err.find(c.says), std::string::npos) << err;
  }
  // A stuck value outside the fin's or propeller's limits.
  const std::string fins = kFins;
  const std::string fin = uvtrack::testing::ScenarioLoadError(fins + "faults:\n  - {type: stuck, actuator: rudder, at: 1, value: 30}\n");
  EXPECT_NE(fin.find("faults[0].value"), std::string::npos) << fin;
  EXPECT_NE(fin.find("cannot stick at 30 rad"), std::string::npos) << fin;
  const std::string prop = uvtrack::testing::ScenarioLoadError(fins + "faults:\n  - {type: stuck, actuator: propeller, at: 1, value: 3000}\n");
  EXPECT_NE(prop.find("n_max_rpm"), std::string::npos) << prop;
  const std::string names = uvtrack::testing::ScenarioLoadError(fins + "faults:\n  - {type: failed, actuator: rudder_top, at: 1}\n");
  EXPECT_NE(names.find("has: propeller, rudder, stern_plane"), std::string::npos) << names;
}

TEST(Faults, TheScheduleRefusesAnActuatorItsActuationDoesNotHave) {
  const scenario::RunSetup r = scenario::Scenario::FromText(kGf, "test.yaml", ".", {}).Build(0);
  sim::SimulationConfig cfg = r.simulator->config();
  sim::FaultSpec f;
  f.type = sim::FaultSpec::Type::kFailed;
  f.actuator = "Y";  // remus100's generalized force acts on X, M, N only
  f.at = 1.0;
  cfg.faults.push_back(f);
  const sim::FaultSchedule ok({}, r.simulator->plant().actuation(), 4.0);
  EXPECT_TRUE(ok.empty());
  try {
    const sim::FaultSchedule bad(cfg.faults, r.simulator->plant().actuation(), 4.0);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "faults[0].actuator");
    EXPECT_NE(std::string(e.what()).find("unknown actuator 'Y'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uvtrack
