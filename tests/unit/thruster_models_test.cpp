// Unit tests of the physical thruster models of ThrusterActuation: `one_state` (Yoerger, Cooke &
// Slotine 1990) and `two_state` (propeller speed + axial fluid velocity with sinusoidal lift/drag,
// Healey et al. 1995 / Bachmayer, Whitcomb & Grosenbaugh 2000). docs/actuation.md §3.12.
//
// The parameter values below are round test values chosen for the arithmetic, NOT the
// identification of any thruster.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "test_utilities/alloc_counter.hpp"
#include "uvtrack/actuation/thrusters.hpp"
#include "uvtrack/common/error.hpp"

namespace uvtrack::actuation {
namespace {

using Dynamics = ThrusterParams::Dynamics;

ThrusterSpec Thruster(std::string name, Vector3 r, Vector3 e, double f_min, double f_max) {
  ThrusterSpec s;
  s.name = std::move(name);
  s.position = r;
  s.direction = e;
  s.f_min = f_min;
  s.f_max = f_max;
  return s;
}

// Test values (one_state): J = 0.01 kg m^2, K_q = 0.001 N m s^2/rad^2, k = 0.01 N s^2/rad^2.
constexpr double kJ = 0.01, kKq = 0.001, kK = 0.01;

// One surge thruster at the origin (T = e_X: the allocated thrust is the commanded X), +-100 N.
ThrusterParams OneStateSurge(double coulomb = 0.0, std::optional<double> stiction = std::nullopt) {
  ThrusterParams p;
  p.thrusters.push_back(Thruster("S", Vector3::Zero(), Vector3::UnitX(), -100.0, 100.0));
  p.dynamics = Dynamics::kOneState;
  p.thrust_coefficient = kK;
  p.rotor_inertia = kJ;
  p.torque_coefficient = kKq;
  if (coulomb > 0.0) p.coulomb_friction = coulomb;
  p.static_friction = stiction;
  return p;
}

// Test values (two_state): a 0.1 m radius propeller, section at 0.07 m, 20 deg pitch.
ThrusterParams TwoStateSurge() {
  ThrusterParams p;
  p.thrusters.push_back(Thruster("S", Vector3::Zero(), Vector3::UnitX(), -100.0, 100.0));
  p.dynamics = Dynamics::kTwoState;
  p.rotor_inertia = kJ;
  p.fluid_density = 1000.0;
  p.blade_area = 0.01;
  p.section_radius = 0.07;
  p.blade_pitch = 20.0 * 3.14159265358979323846 / 180.0;
  p.lift_coefficient = 1.0;
  p.drag_coefficient = 0.1;
  p.fluid_mass = 2.0;
  p.fluid_drag = 31.0;
  return p;
}

Vector6 SurgeCommand(double X) {
  Vector6 tau = Vector6::Zero();
  tau[0] = X;
  return tau;
}

// Classic RK4 of the actuator states over `duration` (step h) under the held command.
void Integrate(const ThrusterActuation& a, const ActuationState& s, double duration, double h, Eigen::VectorXd* x) {
  const int n = a.num_states();
  Eigen::VectorXd k1(n), k2(n), k3(n), k4(n);
  Vector6 tau;
  auto f = [&](const Eigen::VectorXd& xs, Eigen::VectorXd* xd) {
    a.Evaluate(xs.data(), s, Vector6::Zero(), xd->data(), &tau, nullptr);
  };
  const long steps = std::lround(duration / h);
  for (long k = 0; k < steps; ++k) {
    f(*x, &k1);
    f(*x + 0.5 * h * k1, &k2);
    f(*x + 0.5 * h * k2, &k3);
    f(*x + h * k3, &k4);
    *x += (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
  }
}

struct Out {
  double applied, command;
};
Out Output(const ThrusterActuation& a, const ActuationState& s, const Eigen::VectorXd& x) {
  Vector6 tau;
  std::vector<double> ch(a.channel_names().size());
  Eigen::VectorXd xd(a.num_states());
  a.Evaluate(x.data(), s, Vector6::Zero(), xd.data(), &tau, ch.data());
  EXPECT_EQ(ch[0], tau[0]);
  return {tau[0], ch[1]};
}

std::string ErrorMessage(const ThrusterParams& p) {
  try {
    ThrusterActuation a(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Time for the propeller speed to cover 1 - e^-1 of a small step of the command from the steady
// state at speed w0 (state index 0): the measured local time constant, s.
double MeasuredTimeConstant(const ThrusterActuation& a, const Eigen::VectorXd& x0, double f1, double h) {
  auto s = a.CreateState();
  a.SetCommand(0.0, SurgeCommand(f1), Vector6::Zero(), s.get());
  Eigen::VectorXd x = x0;
  const double w0 = x0[0];
  // The final speed of the step, from a long run (the model's own steady state).
  Eigen::VectorXd x_end = x0;
  Integrate(a, *s, 40.0 / std::abs(w0) * 10.0, h * 10.0, &x_end);
  const double target = w0 + (1.0 - std::exp(-1.0)) * (x_end[0] - w0);
  double t = 0.0, w_prev = w0;
  for (int k = 0; k < 10000000; ++k) {
    Integrate(a, *s, h, h, &x);
    t += h;
    if ((x[0] - target) * (x_end[0] - w0) >= 0.0) {
      return t - h * (x[0] - target) / (x[0] - w_prev);  // linear interpolation within the step
    }
    w_prev = x[0];
  }
  ADD_FAILURE() << "step response never reached 63 %";
  return 0.0;
}

// ---------------------------------------------------------------------------------------------
// one_state

TEST(ThrusterOneState, ConfigurationNamesAndStateLayout) {
  EXPECT_EQ(ToString(Dynamics::kOneState), "one_state");
  EXPECT_EQ(ToString(Dynamics::kTwoState), "two_state");
  EXPECT_TRUE(EnumFromName<Dynamics>("one_state") == Dynamics::kOneState);
  EXPECT_TRUE(EnumFromName<Dynamics>("two_state") == Dynamics::kTwoState);
  const ThrusterActuation a(OneStateSurge());
  EXPECT_EQ(a.num_states(), 1);
  EXPECT_TRUE(a.has_command_channels());
  EXPECT_EQ(a.channel_names(), (std::vector<std::string>{"S", "S.cmd"}));
  const ThrusterActuation b(TwoStateSurge());
  EXPECT_EQ(b.num_states(), 2);
  EXPECT_EQ(b.channel_names(), (std::vector<std::string>{"S", "S.cmd"}));
  Eigen::VectorXd x = Eigen::VectorXd::Constant(2, 7.0);
  b.InitialStates(x.data());
  EXPECT_EQ(x, Eigen::VectorXd::Zero(2));
}

TEST(ThrusterOneState, TorqueCommandIsTheFrictionlessSteadyStateTorque) {
  const ThrusterActuation a(OneStateSurge());
  EXPECT_DOUBLE_EQ(a.TorqueCommand(0, 40.0), kKq / kK * 40.0);
  EXPECT_DOUBLE_EQ(a.TorqueCommand(0, -25.0), kKq / kK * -25.0);
}

TEST(ThrusterOneState, FollowsTheClosedFormFromRestAndSettlesOnTheCommand) {
  // Frictionless: J w_dot = K_q (w_c^2 - w^2) from rest gives w = w_c tanh(w_c K_q t / J).
  const ThrusterActuation a(OneStateSurge());
  auto s = a.CreateState();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  const double F = 40.0, w_c = std::sqrt(F / kK);
  a.SetCommand(0.0, SurgeCommand(F), Vector6::Zero(), s.get());
  EXPECT_EQ(Output(a, *s, x).applied, 0.0);
  Integrate(a, *s, 0.1, 1e-4, &x);
  EXPECT_NEAR(x[0], w_c * std::tanh(w_c * kKq * 0.1 / kJ), 1e-9 * w_c);
  Integrate(a, *s, 20.0, 1e-3, &x);  // tanh(126) = 1
  Out o = Output(a, *s, x);
  EXPECT_NEAR(o.applied, F, 1e-9 * F);
  EXPECT_EQ(o.command, F);
  EXPECT_NEAR(x[0], w_c, 1e-9 * w_c);
  // Reverse: the shaft turns the other way and T = k w|w| settles on the command.
  a.SetCommand(0.0, SurgeCommand(-25.0), Vector6::Zero(), s.get());
  Integrate(a, *s, 20.0, 1e-3, &x);
  o = Output(a, *s, x);
  EXPECT_LT(x[0], 0.0);
  EXPECT_NEAR(o.applied, -25.0, 1e-9 * 25.0);
  EXPECT_EQ(o.applied, kK * x[0] * std::abs(x[0]));
}

TEST(ThrusterOneState, StaticFrictionHoldsTheShaftUntilTheTorqueExceedsIt) {
  // tau_cmd = (K_q / k) f = 0.1 f N m; breakaway 1 N m, sliding (Coulomb) 0.5 N m.
  const ThrusterActuation a(OneStateSurge(0.5, 1.0));
  auto s = a.CreateState();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  // 9.5 N -> 0.95 N m < 1 N m: no motion at all, exactly.
  a.SetCommand(0.0, SurgeCommand(9.5), Vector6::Zero(), s.get());
  Integrate(a, *s, 5.0, 1e-3, &x);
  EXPECT_EQ(x[0], 0.0);
  EXPECT_EQ(Output(a, *s, x).applied, 0.0);
  // 11 N -> 1.1 N m > 1 N m: breaks away; steady state K_q w^2 = 1.1 - 0.5, T = k w^2 = 6 N.
  a.SetCommand(0.0, SurgeCommand(11.0), Vector6::Zero(), s.get());
  Integrate(a, *s, 0.01, 1e-4, &x);
  EXPECT_GT(x[0], 0.0);
  Integrate(a, *s, 30.0, 1e-3, &x);
  EXPECT_NEAR(Output(a, *s, x).applied, kK * (1.1 - 0.5) / kKq, 1e-6);
  // Once turning only the Coulomb torque acts: 9.5 N (0.95 N m) keeps it turning, T = 4.5 N.
  a.SetCommand(0.0, SurgeCommand(9.5), Vector6::Zero(), s.get());
  Integrate(a, *s, 30.0, 1e-3, &x);
  EXPECT_GT(x[0], 0.0);
  EXPECT_NEAR(Output(a, *s, x).applied, kK * (0.95 - 0.5) / kKq, 1e-6);
  // Same in reverse from rest: -9.5 N stays, -11 N breaks away backwards.
  auto r = a.CreateState();
  Eigen::VectorXd y = Eigen::VectorXd::Zero(1);
  a.SetCommand(0.0, SurgeCommand(-9.5), Vector6::Zero(), r.get());
  Integrate(a, *r, 5.0, 1e-3, &y);
  EXPECT_EQ(y[0], 0.0);
  a.SetCommand(0.0, SurgeCommand(-11.0), Vector6::Zero(), r.get());
  Integrate(a, *r, 30.0, 1e-3, &y);
  EXPECT_LT(y[0], 0.0);
  EXPECT_NEAR(Output(a, *r, y).applied, -kK * (1.1 - 0.5) / kKq, 1e-6);
}

TEST(ThrusterOneState, SpinDownUnderCoulombFrictionChattersBelowTheBound) {
  // A shaft that spins down under Coulomb friction does not land exactly on w = 0 in a fixed-step
  // integrator: it chatters about zero. The documented bound: |f| <= k (2 h tau_c / J)^2.
  const double tau_c = 0.5, h = 1e-3;
  const ThrusterActuation a(OneStateSurge(tau_c, 1.0));
  auto s = a.CreateState();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  a.SetCommand(0.0, SurgeCommand(30.0), Vector6::Zero(), s.get());
  Integrate(a, *s, 10.0, h, &x);
  ASSERT_GT(Output(a, *s, x).applied, 10.0);
  a.SetCommand(0.0, SurgeCommand(0.0), Vector6::Zero(), s.get());
  Integrate(a, *s, 5.0, h, &x);  // stops within ~0.5 s (deceleration >= tau_c / J = 50 rad/s^2)
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    Integrate(a, *s, h, h, &x);
    worst = std::max(worst, std::abs(Output(a, *s, x).applied));
  }
  EXPECT_LE(worst, kK * std::pow(2.0 * h * tau_c / kJ, 2));
}

TEST(ThrusterOneState, WithoutStaticFrictionTheCoulombTorqueIsTheBreakaway) {
  const ThrusterActuation a(OneStateSurge(0.5));
  auto s = a.CreateState();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  a.SetCommand(0.0, SurgeCommand(4.5), Vector6::Zero(), s.get());  // 0.45 N m < 0.5 N m
  Integrate(a, *s, 2.0, 1e-3, &x);
  EXPECT_EQ(x[0], 0.0);
  a.SetCommand(0.0, SurgeCommand(6.0), Vector6::Zero(), s.get());  // 0.6 N m
  Integrate(a, *s, 30.0, 1e-3, &x);
  EXPECT_NEAR(Output(a, *s, x).applied, kK * (0.6 - 0.5) / kKq, 1e-6);
}

TEST(ThrusterOneState, TimeConstantNearZeroSpeedIsLargerThanAtSpeed) {
  // Linearised about w0: J dw_dot = -2 K_q |w0| dw, so T(w0) = J / (2 K_q |w0|): it grows like
  // 1/|w0| towards zero speed. Measured on 1 % steps of the speed at w0 = 5 and 50 rad/s.
  const ThrusterActuation a(OneStateSurge());
  double measured[2], predicted[2];
  const double speeds[2] = {5.0, 50.0};
  for (int k = 0; k < 2; ++k) {
    const double w0 = speeds[k];
    Eigen::VectorXd x0 = Eigen::VectorXd::Constant(1, w0);  // steady state of f0 = k w0^2
    const double f1 = kK * std::pow(1.01 * w0, 2);
    predicted[k] = kJ / (2.0 * kKq * w0);
    measured[k] = MeasuredTimeConstant(a, x0, f1, predicted[k] / 2000.0);
    EXPECT_NEAR(measured[k], predicted[k], 0.02 * predicted[k]) << "w0 = " << w0;
  }
  EXPECT_GT(measured[0], 5.0 * measured[1]);
  EXPECT_NEAR(measured[0] / measured[1], 10.0, 0.2);
}

TEST(ThrusterOneState, ReversalGateStillHoldsTheCommandAtZero) {
  ThrusterParams p = OneStateSurge();
  p.reversal_threshold = 5.0;
  const ThrusterActuation a(p);
  ASSERT_TRUE(a.has_reversal_gate());
  auto s = a.CreateState();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  a.SetCommand(0.0, SurgeCommand(3.0), Vector6::Zero(), s.get());  // from rest below 5 N: nothing
  Integrate(a, *s, 2.0, 1e-3, &x);
  EXPECT_EQ(x[0], 0.0);
  a.SetCommand(0.0, SurgeCommand(20.0), Vector6::Zero(), s.get());
  Integrate(a, *s, 20.0, 1e-3, &x);
  ASSERT_NEAR(Output(a, *s, x).applied, 20.0, 1e-9 * 20.0);
  // -4 N after +20 N: the thruster is not driven backwards, it only spins down (no reverse thrust).
  a.SetCommand(0.0, SurgeCommand(-4.0), Vector6::Zero(), s.get());
  for (int k = 0; k < 200; ++k) {
    Integrate(a, *s, 0.01, 1e-3, &x);
    const Out o = Output(a, *s, x);
    ASSERT_GE(o.applied, 0.0) << "sample " << k;
    ASSERT_EQ(o.command, -4.0);
  }
  EXPECT_LT(Output(a, *s, x).applied, 0.5);
  a.SetCommand(0.0, SurgeCommand(-20.0), Vector6::Zero(), s.get());
  Integrate(a, *s, 20.0, 1e-3, &x);
  EXPECT_NEAR(Output(a, *s, x).applied, -20.0, 1e-6 * 20.0);
}

// ---------------------------------------------------------------------------------------------
// two_state

TEST(ThrusterTwoState, SteadyStateCoefficientsSolveTheFluidBalance) {
  const ThrusterActuation a(TwoStateSurge());
  const auto& ss = a.steady_state_coefficients();
  ASSERT_GT(ss.c_t, 0.0);
  ASSERT_GT(ss.c_q, 0.0);
  ASSERT_GT(ss.a_u, 0.0);
  // d_f u^2 = T(1, u) at u = a_u, and the model is homogeneous of degree 2: the same at 37 rad/s.
  double t = 0.0, q = 0.0;
  a.LiftDragThrustTorque(1.0, ss.a_u, &t, &q);
  EXPECT_NEAR(t, 31.0 * ss.a_u * ss.a_u, 1e-12);
  EXPECT_DOUBLE_EQ(t, ss.c_t);
  EXPECT_DOUBLE_EQ(q, ss.c_q);
  a.LiftDragThrustTorque(37.0, 37.0 * ss.a_u, &t, &q);
  EXPECT_NEAR(t, ss.c_t * 37.0 * 37.0, 1e-10 * t);
  EXPECT_NEAR(q, ss.c_q * 37.0 * 37.0, 1e-10 * q);
  EXPECT_DOUBLE_EQ(a.TorqueCommand(0, 10.0), ss.c_q / ss.c_t * 10.0);
}

TEST(ThrusterTwoState, SteadyThrustEqualsTheCommandForwardAndReverse) {
  const ThrusterActuation a(TwoStateSurge());
  const auto& ss = a.steady_state_coefficients();
  auto s = a.CreateState();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  for (double F : {40.0, -25.0, 5.0}) {
    a.SetCommand(0.0, SurgeCommand(F), Vector6::Zero(), s.get());
    Integrate(a, *s, 150.0, 5e-4, &x);
    const Out o = Output(a, *s, x);
    EXPECT_NEAR(o.applied, F, 1e-7 * std::abs(F)) << F;
    EXPECT_EQ(o.command, F);
    const double w = std::copysign(std::sqrt(std::abs(F) / ss.c_t), F);
    EXPECT_NEAR(x[0], w, 1e-7 * std::abs(w)) << F;
    EXPECT_NEAR(x[1], ss.a_u * w, 1e-7 * std::abs(ss.a_u * w)) << F;
  }
}

TEST(ThrusterTwoState, FourQuadrantSigns) {
  const ThrusterActuation a(TwoStateSurge());
  double t = 0.0, q = 0.0, t2 = 0.0, q2 = 0.0;
  // Odd symmetry: reversing both the shaft and the flow reverses thrust and torque.
  for (double w : {-60.0, -3.0, 0.0, 2.0, 50.0}) {
    for (double u : {-2.0, -0.1, 0.0, 0.3, 1.5}) {
      a.LiftDragThrustTorque(w, u, &t, &q);
      a.LiftDragThrustTorque(-w, -u, &t2, &q2);
      EXPECT_NEAR(t2, -t, 1e-12 * (1.0 + std::abs(t))) << w << " " << u;
      EXPECT_NEAR(q2, -q, 1e-12 * (1.0 + std::abs(q))) << w << " " << u;
    }
  }
  // Bollard (no flow): thrust and the torque that resists the shaft have the sign of omega.
  a.LiftDragThrustTorque(50.0, 0.0, &t, &q);
  EXPECT_GT(t, 0.0);
  EXPECT_GT(q, 0.0);
  a.LiftDragThrustTorque(-50.0, 0.0, &t, &q);
  EXPECT_LT(t, 0.0);
  EXPECT_LT(q, 0.0);
  // Quadrant 1 at the steady advance (omega > 0, u_a = a_u omega > 0): forward thrust.
  const double a_u = a.steady_state_coefficients().a_u;
  a.LiftDragThrustTorque(50.0, a_u * 50.0, &t, &q);
  EXPECT_GT(t, 0.0);
  // Forward shaft against a strong flow through it from the front (u_a >> r omega): the blade
  // section stalls negative, thrust reverses (alpha = theta - beta < 0).
  a.LiftDragThrustTorque(5.0, 3.0, &t, &q);
  EXPECT_LT(t, 0.0);
  // Forward shaft with the flow coming from behind (u_a < 0): more thrust than at bollard.
  double t0 = 0.0;
  a.LiftDragThrustTorque(20.0, 0.0, &t0, &q);
  a.LiftDragThrustTorque(20.0, -0.3, &t, &q);
  EXPECT_GT(t, t0);
  // No speed, no flow: nothing.
  a.LiftDragThrustTorque(0.0, 0.0, &t, &q);
  EXPECT_EQ(t, 0.0);
  EXPECT_EQ(q, 0.0);
}

TEST(ThrusterTwoState, ReversalDrivesShaftAndFlowThroughZeroToTheReverseSteadyState) {
  const ThrusterActuation a(TwoStateSurge());
  auto s = a.CreateState();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  a.SetCommand(0.0, SurgeCommand(30.0), Vector6::Zero(), s.get());
  Integrate(a, *s, 60.0, 5e-4, &x);
  ASSERT_GT(x[0], 0.0);
  ASSERT_GT(x[1], 0.0);
  a.SetCommand(0.0, SurgeCommand(-30.0), Vector6::Zero(), s.get());
  bool shaft_reversed = false, flow_reversed = false, thrust_reversed = false;
  for (int k = 0; k < 6000; ++k) {
    Integrate(a, *s, 0.01, 5e-4, &x);
    shaft_reversed |= x[0] < 0.0;
    flow_reversed |= x[1] < 0.0;
    thrust_reversed |= Output(a, *s, x).applied < 0.0;
  }
  EXPECT_TRUE(shaft_reversed && flow_reversed && thrust_reversed);
  EXPECT_NEAR(Output(a, *s, x).applied, -30.0, 1e-7 * 30.0);
}

TEST(ThrusterTwoState, TimeConstantScalesInverselyWithSpeed) {
  // Frictionless, the right-hand side is homogeneous of degree 2 in (omega, u_a): a response at
  // speed s w0 is the response at w0 run s times faster. Measured at 5 and 50 rad/s.
  const ThrusterActuation a(TwoStateSurge());
  const auto& ss = a.steady_state_coefficients();
  double measured[2];
  const double speeds[2] = {5.0, 50.0};
  for (int k = 0; k < 2; ++k) {
    const double w0 = speeds[k];
    Eigen::VectorXd x0(2);
    x0 << w0, ss.a_u * w0;  // steady state of c_T w0^2
    measured[k] = MeasuredTimeConstant(a, x0, ss.c_t * std::pow(1.01 * w0, 2), 1e-3 / w0);
  }
  EXPECT_GT(measured[0], 5.0 * measured[1]);
  EXPECT_NEAR(measured[0] / measured[1], 10.0, 0.05);
}

TEST(ThrusterTwoState, StaticFrictionHoldsTheShaftAtRest) {
  ThrusterParams p = TwoStateSurge();
  p.coulomb_friction = 0.05;
  p.static_friction = 0.1;
  const ThrusterActuation a(p);
  const double ratio = a.steady_state_coefficients().c_q / a.steady_state_coefficients().c_t;
  auto s = a.CreateState();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  a.SetCommand(0.0, SurgeCommand(0.9 * 0.1 / ratio), Vector6::Zero(), s.get());  // 0.09 N m
  Integrate(a, *s, 5.0, 1e-3, &x);
  EXPECT_EQ(x[0], 0.0);
  EXPECT_EQ(x[1], 0.0);
  EXPECT_EQ(Output(a, *s, x).applied, 0.0);
  a.SetCommand(0.0, SurgeCommand(1.5 * 0.1 / ratio), Vector6::Zero(), s.get());  // 0.15 N m
  Integrate(a, *s, 5.0, 1e-3, &x);
  EXPECT_GT(x[0], 0.0);
  EXPECT_GT(Output(a, *s, x).applied, 0.0);
}

TEST(ThrusterTwoState, ReversalGateHoldsTheDriveAtZero) {
  ThrusterParams p = TwoStateSurge();
  p.reversal_threshold = 5.0;
  const ThrusterActuation a(p);
  auto s = a.CreateState();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  a.SetCommand(0.0, SurgeCommand(20.0), Vector6::Zero(), s.get());
  Integrate(a, *s, 60.0, 5e-4, &x);
  ASSERT_NEAR(Output(a, *s, x).applied, 20.0, 1e-6 * 20.0);
  // -4 N: no reverse torque is applied, so the shaft never turns backwards.
  a.SetCommand(0.0, SurgeCommand(-4.0), Vector6::Zero(), s.get());
  for (int k = 0; k < 300; ++k) {
    Integrate(a, *s, 0.01, 5e-4, &x);
    ASSERT_GE(x[0], 0.0) << "sample " << k;
  }
  a.SetCommand(0.0, SurgeCommand(-20.0), Vector6::Zero(), s.get());
  Integrate(a, *s, 60.0, 5e-4, &x);
  EXPECT_LT(x[0], 0.0);
  EXPECT_NEAR(Output(a, *s, x).applied, -20.0, 1e-6 * 20.0);
}

// ---------------------------------------------------------------------------------------------
// validation and allocation

TEST(ThrusterPhysicalModels, BadParametersNameTheKey) {
  auto expect = [](const ThrusterParams& p, const std::string& start) {
    const std::string m = ErrorMessage(p);
    EXPECT_EQ(m.rfind(start, 0), 0u) << "got: " << m;
  };
  ThrusterParams p = OneStateSurge();
  EXPECT_EQ(ErrorMessage(p), "");
  EXPECT_EQ(p.time_constant, 0.0);  // not needed by the physical models
  p.rotor_inertia.reset();
  expect(p, "rotor_inertia: one_state dynamics need rotor_inertia > 0");
  p = OneStateSurge();
  p.rotor_inertia = -1.0;
  expect(p, "rotor_inertia: rotor_inertia must be a finite number > 0");
  p = OneStateSurge();
  p.torque_coefficient.reset();
  expect(p, "torque_coefficient: one_state dynamics need torque_coefficient > 0");
  p = OneStateSurge();
  p.thrust_coefficient = 0.0;
  expect(p, "thrust_coefficient: one_state dynamics need thrust_coefficient > 0");
  p = OneStateSurge(0.5, 0.2);
  expect(p, "static_friction: static_friction 0.2 N m is below coulomb_friction 0.5 N m");
  p = OneStateSurge();
  p.coulomb_friction = -0.1;
  expect(p, "coulomb_friction: coulomb_friction must be a finite number >= 0");
  p = OneStateSurge();
  p.viscous_friction = std::numeric_limits<double>::quiet_NaN();
  expect(p, "viscous_friction: viscous_friction must be a finite number >= 0");

  ThrusterParams q = TwoStateSurge();
  EXPECT_EQ(ErrorMessage(q), "");
  q.fluid_drag.reset();
  expect(q, "fluid_drag: two_state dynamics need fluid_drag > 0");
  q = TwoStateSurge();
  q.fluid_mass = 0.0;
  expect(q, "fluid_mass: fluid_mass must be a finite number > 0");
  q = TwoStateSurge();
  q.blade_pitch = 1.6;
  expect(q, "blade_pitch: blade_pitch must be in (0, pi/2) rad");
  q = TwoStateSurge();
  q.drag_coefficient = -0.1;
  expect(q, "drag_coefficient: drag_coefficient must be a finite number >= 0");
  q = TwoStateSurge();
  q.drag_coefficient = 0.0;  // allowed: a lift-only section
  EXPECT_EQ(ErrorMessage(q), "");
  q = TwoStateSurge();
  q.fluid_density.reset();
  expect(q, "fluid_density: two_state dynamics need fluid_density > 0");
  q = TwoStateSurge();
  q.thrust_coefficient = 0.0;  // two_state does not use k
  EXPECT_EQ(ErrorMessage(q), "");
  // The Error carries the key for the scenario layer.
  try {
    ThrusterParams r = TwoStateSurge();
    r.section_radius.reset();
    ThrusterActuation bad(r);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "section_radius");
  }
}

TEST(ThrusterPhysicalModels, SetCommandAndEvaluateDoNotAllocate) {
  // Eight thrusters of a BlueROV2-Heavy-like layout, redistribution, friction and reversal gate.
  const double c = 0.7071;
  for (Dynamics d : {Dynamics::kOneState, Dynamics::kTwoState}) {
    ThrusterParams p = d == Dynamics::kOneState ? OneStateSurge(0.02, 0.05) : TwoStateSurge();
    p.thrusters.clear();
    const Vector3 pos[8] = {{0.156, 0.111, 0.085}, {0.156, -0.111, 0.085}, {-0.156, 0.111, 0.085},
                            {-0.156, -0.111, 0.085}, {0.12, 0.218, 0.0},    {0.12, -0.218, 0.0},
                            {-0.12, 0.218, 0.0},     {-0.12, -0.218, 0.0}};
    const Vector3 dir[8] = {{c, -c, 0}, {c, c, 0}, {-c, -c, 0}, {-c, c, 0},
                            {0, 0, -1}, {0, 0, -1}, {0, 0, -1}, {0, 0, -1}};
    const char* names[8] = {"T1", "T2", "T3", "T4", "T5", "T6", "T7", "T8"};
    for (int i = 0; i < 8; ++i) p.thrusters.push_back(Thruster(names[i], pos[i], dir[i], -30, 30));
    p.saturation = ThrusterParams::Saturation::kRedistribute;
    p.reversal_threshold = 2.0;
    if (d == Dynamics::kTwoState) {
      p.coulomb_friction = 0.01;
      p.static_friction = 0.02;
      p.viscous_friction = 1e-4;
    }
    const ThrusterActuation a(p);
    auto s = a.CreateState();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(a.num_states()), xd(a.num_states());
    std::vector<double> ch(a.channel_names().size());
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-80.0, 80.0);
    std::vector<Vector6> cmds(300);
    for (auto& cmd : cmds) {
      for (int j = 0; j < 6; ++j) cmd[j] = u(rng);
    }
    Vector6 tau;
    double sum = 0.0;
    std::uint64_t count = 0;
    {
      uvtrack::testing::AllocationGuard guard;
      for (const auto& cmd : cmds) {
        a.SetCommand(0.0, cmd, Vector6::Zero(), s.get());
        for (int sub = 0; sub < 20; ++sub) {
          a.Evaluate(x.data(), *s, Vector6::Zero(), xd.data(), &tau, ch.data());
          for (int i = 0; i < x.size(); ++i) x[i] += 2.5e-4 * xd[i];  // explicit Euler: no temporaries
          sum += tau.sum();
        }
      }
      count = guard.count();
    }
    EXPECT_EQ(count, 0u) << ToString(d);
    EXPECT_TRUE(std::isfinite(sum)) << ToString(d);
    EXPECT_NE(sum, 0.0) << ToString(d);
  }
}

}  // namespace
}  // namespace uvtrack::actuation
