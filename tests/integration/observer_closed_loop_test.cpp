// Disturbance observers in the loop (docs/observers.md §4): computed torque with and without the
// nonlinear disturbance observer, read from the scenario format, on a BlueROV2 Heavy with a
// constant and a sinusoidal disturbance force. Exact nominal model, no current: the lumped
// disturbance the observer sees is the environment's tau_d alone.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test_utilities/cli_runner.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack {
namespace {

const std::string kScenario = R"(name: ndob_test
vehicle: bluerov2_heavy
actuation: {type: generalized_force}
environment:
  disturbances:
    - {dof: surge, constant: 15.0}
    - {dof: sway, amplitude: 10.0, omega: 0.2}
    - {dof: yaw, constant: 2.0}
reference:
  trajectory: {type: constant, position: [0.0, 0.0, 2.0], attitude: [0.0, 0.0, 0.5]}
controllers:
  - name: ct
    type: computed_torque
    kp: [4.0, 4.0, 4.0, 25.0, 25.0, 25.0]
    kd: [4.0, 4.0, 4.0, 10.0, 10.0, 10.0]
  - name: ct_ndob
    type: computed_torque
    kp: [4.0, 4.0, 4.0, 25.0, 25.0, 25.0]
    kd: [4.0, 4.0, 4.0, 10.0, 10.0, 10.0]
    disturbance_observer: {type: nonlinear_disturbance_observer, gain: [2, 2, 2, 2, 2, 2]}
simulation: {dt: 0.01, control_period: 0.02, duration: 60.0}
initial_state: {position: [0.0, 0.0, 2.0], attitude: [0.0, 0.0, 0.5]}
)";

scenario::Scenario Load(const std::string& text) {
  return scenario::Scenario::FromText(text, "ndob.yaml", testing::SourceDir());
}

struct Tail {
  double pos_err_max = 0.0;  ///< max |p - p_ref| over the last 20 s, m
  double yaw_err_max = 0.0;  ///< rad
};

Tail TailErrors(const sim::Log& log) {
  Tail t;
  const auto& time = log.column("t");
  for (std::size_t k = 0; k < log.rows(); ++k) {
    if (time[k] < 40.0) continue;
    const double ex = log.column("x")[k] - log.column("ref.x")[k];
    const double ey = log.column("y")[k] - log.column("ref.y")[k];
    const double ez = log.column("z")[k] - log.column("ref.z")[k];
    t.pos_err_max = std::max(t.pos_err_max, std::sqrt(ex * ex + ey * ey + ez * ez));
    t.yaw_err_max = std::max(t.yaw_err_max, std::abs(log.column("psi")[k] - log.column("ref.psi")[k]));
  }
  return t;
}

TEST(ObserverClosedLoop, NdobRemovesTheSteadyStateErrorOfComputedTorque) {
  const auto s = Load(kScenario);
  ASSERT_EQ(s.num_controllers(), 2u);
  const auto plain_setup = s.Build(0);
  const auto ndob_setup = s.Build(1);
  const auto plain = plain_setup.simulator->Run(plain_setup.initial_state, plain_setup.seed);
  const auto ndob = ndob_setup.simulator->Run(ndob_setup.initial_state, ndob_setup.seed);
  ASSERT_EQ(plain.status, sim::RunStatus::kReachedEnd);
  ASSERT_EQ(ndob.status, sim::RunStatus::kReachedEnd);
  const Tail a = TailErrors(plain.log), b = TailErrors(ndob.log);
  // Without compensation a constant force F on a DOF with kp leaves an offset of about
  // F / (m kp): 15 N / (~25 kg * 4 1/s^2) ~ 0.1 m in surge. With the observer it is the
  // residual of a first-order estimate of a 0.2 rad/s sinusoid, far smaller.
  EXPECT_GT(a.pos_err_max, 0.05);
  EXPECT_LT(b.pos_err_max, 0.1 * a.pos_err_max) << a.pos_err_max << " vs " << b.pos_err_max;
  EXPECT_GT(a.yaw_err_max, 10.0 * b.yaw_err_max) << a.yaw_err_max << " vs " << b.yaw_err_max;

  // The estimate is logged as telemetry and matches the constant parts of tau_d at the end.
  ASSERT_TRUE(ndob.log.has("tel.dhat.surge"));
  EXPECT_FALSE(plain.log.has("tel.dhat.surge"));
  const std::size_t last = ndob.log.rows() - 1;
  EXPECT_NEAR(ndob.log.column("tel.dhat.surge")[last], 15.0, 0.3);
  EXPECT_NEAR(ndob.log.column("tel.dhat.yaw")[last], 2.0, 0.05);
}

TEST(ObserverClosedLoop, ResolvedScenarioEchoesTheObserverAndReloads) {
  const auto s = Load(kScenario);
  const std::string resolved = s.ResolvedYaml();
  EXPECT_NE(resolved.find("type: nonlinear_disturbance_observer"), std::string::npos) << resolved;
  EXPECT_NO_THROW(Load(resolved));
}

TEST(ObserverClosedLoop, BadObserverInputIsLocated) {
  std::string text = kScenario;
  text.replace(text.find("gain: [2, 2, 2, 2, 2, 2]"), 24, "gain: [2, 2, 2, -1, 2, 2]");
  try {
    Load(text);
    ADD_FAILURE() << "negative gain accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ndob.yaml:"), std::string::npos) << m;
    EXPECT_NE(m.find("disturbance_observer.gain"), std::string::npos) << m;
  }
  std::string unknown = kScenario;
  unknown.replace(unknown.find("type: nonlinear_disturbance_observer"), 36, "type: kalman");
  try {
    Load(unknown);
    ADD_FAILURE() << "unknown observer type accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nonlinear_disturbance_observer"), std::string::npos) << e.what();
  }
  // The alias is accepted.
  std::string alias = kScenario;
  alias.replace(alias.find("type: nonlinear_disturbance_observer"), 36, "type: ndob");
  EXPECT_NO_THROW(Load(alias));
}

}  // namespace
}  // namespace uvtrack
