// Fin-and-propeller actuation (include/uvtrack/actuation/fins_propeller.hpp, docs/actuation.md
// §3.13): propeller and fin forces against hand-computed numbers, equivalence with the model of
// T. I. Fossen's Python Vehicle Simulator (vehicles/remus100.py, commit c717e073d7a8), the
// allocation (round trip, saturation, residuals, zero speed), spec errors, the shipped layout
// files and a closed-loop / open-loop smoke run on the REMUS 100 hull.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "uvtrack/actuation/fins_propeller.hpp"
#include "uvtrack/actuation/registry.hpp"
#include "uvtrack/common/error.hpp"
#include "test_utilities/scenario_errors.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/sim/simulator.hpp"

namespace uvtrack::actuation {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

FinsPropellerSpec Example(const std::string& name) {
  for (const ActuationExample& e : ActuationExamples()) {
    if (e.name == name) return std::get<FinsPropellerSpec>(e.spec);
  }
  ADD_FAILURE() << "no example " << name;
  return {};
}

Vector6 Forward(double u) {
  Vector6 nu = Vector6::Zero();
  nu[0] = u;
  return nu;
}

// Applied force with the actuator states set directly (n in rev/s, fin angles in rad).
Vector6 ForceAt(const FinsPropellerActuation& a, double n, const std::vector<double>& delta, const Vector6& nu_r,
                std::vector<double>* channels = nullptr) {
  auto st = a.CreateState();
  std::vector<double> x(a.num_states(), 0.0), xd(a.num_states(), 0.0);
  x[0] = n;
  for (std::size_t i = 0; i < delta.size(); ++i) x[1 + i] = delta[i];
  std::vector<double> ch(a.channel_names().size());
  Vector6 tau;
  a.Evaluate(x.data(), *st, nu_r, xd.data(), &tau, ch.data());
  if (channels) *channels = ch;
  return tau;
}

int Channel(const Actuation& a, const std::string& name) {
  const auto& n = a.channel_names();
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (n[i] == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no channel " << name;
  return 0;
}

// ---- hand-computed numbers ----

TEST(FinsPropeller, PropellerMatchesTheCheckNumbers) {
  const FinsPropellerActuation a(Example("remus100_fins_cross"));
  double x = 0.0, k = 0.0;
  // n = 1525 rpm, U = 2.5 m/s, V_a = 0.944 * 2.5 = 2.36 m/s (docs/vehicles/remus100.md §2):
  // rho D^4 = 1026 * 0.14^4 = 0.394148; K_T0 n^2 = 0.4566 * 25.41667^2 = 294.967;
  // (K_Tmax - K_T0)/J_max (V_a/D) n = -0.417370 * 16.85714 * 25.41667 = -178.821  ->  45.7777 N.
  a.PropellerForces(1525.0 / 60.0, 0.944 * 2.5, &x, &k);
  EXPECT_NEAR(x, 45.7777, 1e-4);
  EXPECT_NEAR(0.9 * x, 41.20, 5e-3);
  EXPECT_NEAR(k, 1.112124, 1e-6);  // rho D^5 (K_Q0 n^2 + (K_Qmax-K_Q0)/J_max (V_a/D) n)
  // Another point: n = 1000 rpm at 1.5 m/s: 0.394148 * (0.4566 * 277.778 - 0.417370 * 10.11429 * 16.6667).
  a.PropellerForces(1000.0 / 60.0, 0.944 * 1.5, &x, &k);
  EXPECT_NEAR(x, 22.26016, 1e-5);
  EXPECT_NEAR(k, 0.528759, 1e-6);
  // Reverse: n = -800 rpm, no advance term: -0.394148 * 0.4566 * 177.778.
  a.PropellerForces(-800.0 / 60.0, 0.944 * 1.5, &x, &k);
  EXPECT_NEAR(x, -31.99432, 1e-5);
  EXPECT_NEAR(k, -0.686694, 1e-6);
  // The inverse returns the forward-branch speed.
  EXPECT_NEAR(a.InvertThrust(45.7777314693, 0.944 * 2.5), 1525.0 / 60.0, 1e-9);
  EXPECT_NEAR(a.InvertThrust(-31.9943199744, 1.416), -800.0 / 60.0, 1e-9);
  // In the generalized force: (1 - t) X_p on surge, K_p / 10 on roll.
  const Vector6 tau = ForceAt(a, 1525.0 / 60.0, {0.0, 0.0}, Forward(2.5));
  EXPECT_NEAR(tau[0], 41.19996, 1e-5);
  EXPECT_NEAR(tau[3], 0.1112124, 1e-7);
  EXPECT_EQ(tau[1], 0.0);
  EXPECT_EQ(tau[4], 0.0);
}

TEST(FinsPropeller, FinsMatchTheCheckNumbers) {
  const FinsPropellerActuation a(Example("remus100_fins_cross"));
  // 15 deg at 2.5 m/s: |M| = 0.8 * 3206.25 * 0.0133 * 0.7 * 0.261799 = 6.252 N m (stern plane),
  // |N| = 0.8 * 3206.25 * 0.0133 * 0.5 * 0.261799 = 4.466 N m (rudder).
  Vector6 tau = ForceAt(a, 0.0, {15 * kDeg, 15 * kDeg}, Forward(2.5));
  EXPECT_NEAR(std::abs(tau[4]), 6.251809, 1e-6);
  EXPECT_NEAR(std::abs(tau[5]), 4.465578, 1e-6);
  EXPECT_LT(tau[2], 0.0);  // PVS sign: Z_s = -1/2 rho U^2 A CL delta_s
  EXPECT_NEAR(tau[1], -0.5 * 1026 * 6.25 * 0.0133 * 0.5 * 15 * kDeg, 1e-9);
  // Another point, by hand: 1.5 m/s, stern plane +10 deg, rudder -5 deg: q = 1154.25 Pa;
  // Z_s = -q 0.0133 0.7 0.174533 = -1.875543 N, M = 0.8 Z_s = -1.500434 N m;
  // Y_r = -q 0.0133 0.5 (-0.087266) = 0.669837 N, N = -0.8 Y_r = -0.535869 N m;
  // drag X = -q 0.0133 (0.7 * 0.174533^2 + 0.5 * 0.087266^2) = -0.327344 - 0.058454 N.
  tau = ForceAt(a, 0.0, {-5 * kDeg, 10 * kDeg}, Forward(1.5));
  EXPECT_NEAR(tau[2], -1.875543, 1e-6);
  EXPECT_NEAR(tau[4], -1.500434, 1e-6);
  EXPECT_NEAR(tau[1], 0.669837, 1e-6);
  EXPECT_NEAR(tau[5], -0.535869, 1e-6);
  EXPECT_NEAR(tau[0], -0.327344 - 0.058454, 1e-6);
  EXPECT_EQ(tau[3], 0.0);
}

// ---- equivalence with PVS's tau (written out from its equations, independently of the code) ----

Vector6 PvsTau(double n, double delta_r, double delta_s, const Vector6& nu_r) {
  const double rho = 1026.0, D = 0.14, A = 2 * 0.00665, x_r = -0.8, x_s = -0.8;
  const double u = nu_r[0], v = nu_r[1], w = nu_r[2];
  const double U = std::sqrt(u * u + v * v + w * w), Va = 0.944 * U;
  double X_prop, K_prop;
  if (n > 0) {
    X_prop = rho * std::pow(D, 4) * (0.4566 * std::abs(n) * n + (0.1798 - 0.4566) / 0.6632 * (Va / D) * std::abs(n));
    K_prop = rho * std::pow(D, 5) * (0.0700 * std::abs(n) * n + (0.0312 - 0.0700) / 0.6632 * (Va / D) * std::abs(n));
  } else {
    X_prop = rho * std::pow(D, 4) * 0.4566 * std::abs(n) * n;
    K_prop = rho * std::pow(D, 5) * 0.0700 * std::abs(n) * n;
  }
  const double U_rh2 = u * u + v * v, U_rv2 = u * u + w * w;
  const double Y_r = -0.5 * rho * U_rh2 * A * 0.5 * delta_r;
  const double Z_s = -0.5 * rho * U_rv2 * A * 0.7 * delta_s;
  const double X_r = -0.5 * rho * U_rh2 * A * 0.5 * delta_r * delta_r;
  const double X_s = -0.5 * rho * U_rv2 * A * 0.7 * delta_s * delta_s;
  Vector6 tau;
  tau << (1 - 0.1) * X_prop + X_r + X_s, Y_r, Z_s, K_prop / 10.0, -x_s * Z_s, x_r * Y_r;
  return tau;
}

TEST(FinsPropeller, CrossLayoutReproducesPvsTauExactly) {
  const FinsPropellerActuation body(Example("remus100_fins_cross"));  // force_directions: body
  FinsPropellerSpec flow_spec = Example("remus100_fins_cross");
  flow_spec.force_directions = FinsPropellerSpec::ForceDirections::kFlow;
  const FinsPropellerActuation flow(flow_spec);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const double n = 25.4 * U(rng);
    const double dr = 15 * kDeg * U(rng), ds = 15 * kDeg * U(rng);
    Vector6 nu;
    nu << 2.5 * (1.0 + U(rng)), 0.4 * U(rng), 0.4 * U(rng), 0.3 * U(rng), 0.3 * U(rng), 0.3 * U(rng);
    const Vector6 ref = PvsTau(n, dr, ds, nu);
    const Vector6 got = ForceAt(body, n, {dr, ds}, nu);
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(got[j], ref[j], 1e-12 * (1.0 + std::abs(ref[j]))) << k << " " << j;
    // Flow-aligned forces agree with PVS whenever the flow is straight ahead.
    Vector6 straight = Vector6::Zero();
    straight[0] = nu[0];
    const Vector6 ref_s = PvsTau(n, dr, ds, straight);
    const Vector6 got_s = ForceAt(flow, n, {dr, ds}, straight);
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(got_s[j], ref_s[j], 1e-12 * (1.0 + std::abs(ref_s[j]))) << k << " " << j;
  }
}

TEST(FinsPropeller, LocalInflowDampsAndStalls) {
  const FinsPropellerActuation a(Example("remus100_fins_cross_local_inflow"));
  // Yaw rate r > 0 at zero deflection: the tail moves to -y, the rudder sees a flow angle and
  // pushes the tail back: a yaw moment against r (damping), from the fins alone.
  Vector6 nu = Forward(2.0);
  nu[5] = 0.2;
  Vector6 tau = ForceAt(a, 0.0, {0.0, 0.0}, nu);
  EXPECT_LT(tau[5], 0.0);
  // Pitch rate q > 0: the tail moves down (+z) ... and the stern plane opposes it.
  nu = Forward(2.0);
  nu[4] = 0.2;
  tau = ForceAt(a, 0.0, {0.0, 0.0}, nu);
  EXPECT_LT(tau[4], 0.0);
  // Stall at 20 deg: a 15 deg deflection plus a 10 deg flow angle gives the lift of 20 deg.
  // Rudder at (-0.8, 0, 0), r = 0.1: local sway speed -0.08 at u = 2 (flow angle atan(0.04)).
  FinsPropellerSpec s = Example("remus100_fins_cross_local_inflow");
  const FinsPropellerActuation st(s);
  nu = Forward(2.0);
  nu[1] = 2.0 * std::tan(10 * kDeg);  // a sway that gives the rudder a 10 deg flow angle
  std::vector<double> ch;
  ForceAt(st, 0.0, {15 * kDeg, 0.0}, nu, &ch);
  const double q = 0.5 * 1026 * (4.0 + nu[1] * nu[1]);
  const double lift = ch[Channel(st, "rudder.lift")];
  EXPECT_NEAR(std::abs(lift), q * 0.0133 * 0.5 * 20 * kDeg, 1e-9);
  const double drag = ch[Channel(st, "rudder.drag")];
  EXPECT_NEAR(drag, q * 0.0133 * 0.5 * std::pow(25 * kDeg, 2), 1e-9);  // drag keeps growing
}

// ---- allocation ----

void ExpectRoundTrip(const FinsPropellerActuation& a, const Vector6& tau, const Vector6& nu) {
  FinsPropellerActuation::Allocation al;
  a.Allocate(tau, nu, &al);
  EXPECT_FALSE(al.saturated) << tau.transpose();
  std::vector<double> delta(al.delta.begin(), al.delta.begin() + a.num_fins());
  const Vector6 applied = ForceAt(a, al.n, delta, nu);
  for (int j = 0; j < 6; ++j) {
    if (a.commanded().has(j)) {
      EXPECT_NEAR(applied[j], tau[j], 1e-10 * (1.0 + std::abs(tau[j]))) << kDofNames[j];
    }
    EXPECT_NEAR(al.expected[j], applied[j], 1e-12 * (1.0 + std::abs(applied[j]))) << kDofNames[j];
  }
}

TEST(FinsPropeller, AllocationRoundTripInsideTheLimits) {
  const FinsPropellerActuation cross(Example("remus100_fins_cross"));
  Vector6 tau;
  tau << 20.0, 3.0, -2.0, 0.5, 2.0, -1.5;  // sway, heave, roll are not commanded (ignored)
  ExpectRoundTrip(cross, tau, Forward(2.5));
  ExpectRoundTrip(cross, tau, Forward(1.8));
  tau << -30.0, 0, 0, 0, -4.0, 3.0;
  ExpectRoundTrip(cross, tau, Forward(2.2));
  const FinsPropellerActuation x(Example("remus100_fins_x"));
  tau << 15.0, 0.0, 0.0, 0.2, 1.5, -1.0;  // the X layout commands roll too
  ExpectRoundTrip(x, tau, Forward(2.5));
  ExpectRoundTrip(x, tau, Forward(2.0));
  const FinsPropellerActuation local(Example("remus100_fins_cross_local_inflow"));
  tau << 10.0, 0.0, 0.0, 0.0, 1.0, 1.0;
  ExpectRoundTrip(local, tau, Forward(2.5));
}

TEST(FinsPropeller, SettledActuatorsApplyTheCommandThroughTheSimulatorInterface) {
  const FinsPropellerActuation a(Example("remus100_fins_cross"));
  auto st = a.CreateState();
  Vector6 tau;
  tau << 25.0, 0, 0, 0, 3.0, 2.0;
  const Vector6 nu = Forward(2.3);
  a.SetCommand(0.0, tau, nu, st.get());
  EXPECT_FALSE(st->saturated);
  std::vector<double> x(a.num_states(), 0.0), xd(a.num_states());
  a.InitialStates(x.data());
  Vector6 applied;
  std::vector<double> ch(a.channel_names().size());
  for (int s = 0; s < 40000; ++s) {  // explicit Euler, 1 ms, 40 s (40 T_n)
    a.Evaluate(x.data(), *st, nu, xd.data(), &applied, ch.data());
    for (int i = 0; i < a.num_states(); ++i) x[i] += 1e-3 * xd[i];
  }
  a.Evaluate(x.data(), *st, nu, xd.data(), &applied, ch.data());
  EXPECT_NEAR(applied[0], 25.0, 1e-9);
  EXPECT_NEAR(applied[4], 3.0, 1e-9);
  EXPECT_NEAR(applied[5], 2.0, 1e-9);
  // Residuals: zero on the commanded DOFs, the by-products on sway and heave (0 commanded).
  EXPECT_NEAR(ch[Channel(a, "residual_pitch")], 0.0, 1e-9);
  EXPECT_NEAR(ch[Channel(a, "residual_sway")], -applied[1], 1e-9);
  EXPECT_NEAR(ch[Channel(a, "residual_heave")], -applied[2], 1e-9);
  EXPECT_NEAR(ch[Channel(a, "residual_roll")], -applied[3], 1e-9);
  EXPECT_GT(ch[Channel(a, "propeller.rpm")], 0.0);
}

TEST(FinsPropeller, SaturationClipsAtTheLimitsAndReportsTheResidual) {
  const FinsPropellerActuation a(Example("remus100_fins_cross"));
  auto st = a.CreateState();
  Vector6 tau;
  tau << 60.0, 0, 0, 0, 10.0, -8.0;  // beyond 41.2 N, 6.252 N m, 4.466 N m at 2.5 m/s
  a.SetCommand(0.0, tau, Forward(2.5), st.get());
  EXPECT_TRUE(st->saturated);
  FinsPropellerActuation::Allocation al;
  a.Allocate(tau, Forward(2.5), &al);
  EXPECT_DOUBLE_EQ(al.n, 1525.0 / 60.0);
  EXPECT_DOUBLE_EQ(std::abs(al.delta[0]), 15 * kDeg);
  EXPECT_DOUBLE_EQ(std::abs(al.delta[1]), 15 * kDeg);
  // Residual = command - what the clipped actuators make: pitch 10 - 6.252, yaw -8 + 4.466,
  // surge 60 - (41.200 - fin drag 2.045 - 1.461).
  std::vector<double> x(a.num_states(), 0.0), xd(a.num_states());
  std::vector<double> ch(a.channel_names().size());
  Vector6 applied;
  a.Evaluate(x.data(), *st, Forward(2.5), xd.data(), &applied, ch.data());
  EXPECT_NEAR(ch[Channel(a, "residual_pitch")], 10.0 - 6.251809, 1e-6);
  EXPECT_NEAR(ch[Channel(a, "residual_yaw")], -8.0 + 4.465578, 1e-6);
  const double drag = 0.5 * 1026 * 6.25 * 0.0133 * (0.7 + 0.5) * std::pow(15 * kDeg, 2);
  EXPECT_NEAR(ch[Channel(a, "residual_surge")], 60.0 - (41.199958 - drag), 1e-5);
  // The design-speed limits are the pure-DOF ranges.
  EXPECT_NEAR(a.tau_max()[0], 41.199958, 1e-5);
  EXPECT_NEAR(a.tau_max()[4], 6.251809, 1e-6);
  EXPECT_NEAR(-a.tau_min()[4], 6.251809, 1e-6);
  EXPECT_NEAR(a.tau_max()[5], 4.465578, 1e-6);
  EXPECT_NEAR(a.tau_min()[0], 0.9 * -1026 * std::pow(0.14, 4) * 0.4566 * std::pow(1525.0 / 60.0, 2), 1e-6);
  EXPECT_EQ(a.tau_max()[1], 0.0);  // sway, heave, roll: by-products only
  EXPECT_EQ(a.tau_max()[3], 0.0);
}

TEST(FinsPropeller, ZeroSpeedAllocatesAtTheFloorAndTheFinsMakeNothing) {
  const FinsPropellerActuation a(Example("remus100_fins_cross"));
  auto st = a.CreateState();
  Vector6 tau;
  tau << 10.0, 0, 0, 0, 1.0, 1.0;
  a.SetCommand(0.0, tau, Vector6::Zero(), st.get());
  EXPECT_TRUE(st->saturated);  // the fins cannot make a moment at rest
  FinsPropellerActuation::Allocation al;
  a.Allocate(tau, Vector6::Zero(), &al);
  // At the 0.5 m/s floor 1 N m of pitch needs 1 / (0.8 * 128.25 * 0.0133 * 0.7) = 1.047 rad: at the limit.
  EXPECT_DOUBLE_EQ(std::abs(al.delta[1]), 15 * kDeg);
  // The propeller is inverted at the true (zero) speed: bollard thrust 10 / 0.9 N.
  EXPECT_NEAR(al.n, std::sqrt(10.0 / 0.9 / (1026 * std::pow(0.14, 4) * 0.4566)), 1e-12);
  std::vector<double> delta(al.delta.begin(), al.delta.begin() + 2);
  std::vector<double> ch;
  const Vector6 applied = ForceAt(a, al.n, delta, Vector6::Zero(), &ch);
  EXPECT_NEAR(applied[0], 10.0, 1e-12);
  for (int j = 1; j < 6; ++j) {
    if (j != 3) {
      EXPECT_EQ(applied[j], 0.0) << kDofNames[j];
    }
  }
  for (double c : ch) EXPECT_TRUE(std::isfinite(c));
  a.Evaluate(std::vector<double>(a.num_states(), 0.0).data(), *st, Vector6::Zero(),
             std::vector<double>(a.num_states()).data(), &tau, ch.data());
  EXPECT_NEAR(ch[Channel(a, "residual_pitch")], 1.0, 1e-12);
  EXPECT_NEAR(ch[Channel(a, "residual_yaw")], 1.0, 1e-12);
}

// ---- spec errors ----

std::string BuildError(const FinsPropellerSpec& s) {
  try {
    FinsPropellerActuation a(s);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(FinsPropeller, BadSpecsNameTheKey) {
  FinsPropellerSpec s = Example("remus100_fins_cross");
  s.fins[1].area = -0.01;
  EXPECT_EQ(BuildError(s).rfind("fins[1].area: area must be a finite number > 0", 0), 0u) << BuildError(s);
  s = Example("remus100_fins_cross");
  s.propeller.diameter = 0.0;
  EXPECT_EQ(BuildError(s).rfind("propeller.diameter: diameter must be a finite number > 0", 0), 0u);
  s = Example("remus100_fins_cross");
  s.fins[0].max_angle = 15.0;  // degrees written as radians
  EXPECT_NE(BuildError(s).find("fins[0].max_angle: max_angle must be in (0, pi/2) rad"), std::string::npos);
  s = Example("remus100_fins_cross");
  s.fins[1].name = "rudder";
  EXPECT_NE(BuildError(s).find("fins[1].name: the name 'rudder' is used twice"), std::string::npos);
  s = Example("remus100_fins_cross");
  s.propeller.wake_fraction = 1.0;
  EXPECT_NE(BuildError(s).find("propeller.wake_fraction: wake_fraction must be in [0, 1)"), std::string::npos);
  s = Example("remus100_fins_cross");
  s.fins[0].stall_angle = 0.0;
  EXPECT_NE(BuildError(s).find("fins[0].stall_angle"), std::string::npos);
  s = Example("remus100_fins_cross");
  s.fins.clear();
  EXPECT_NE(BuildError(s).find("fins: at least one fin is required"), std::string::npos);
  s = Example("remus100_fins_cross");
  s.design_speed = 0.0;
  EXPECT_NE(BuildError(s).find("design_speed: design_speed must be a finite number > 0"), std::string::npos);
}

// ---- the shipped layout files, through the scenario layer ----

const char* kOpenLoop = R"(
name: fins_open_loop
vehicle: remus100
actuation_file: remus100_fins_cross
reference: {trajectory: {type: constant, position: [0, 0, 0]}}
controllers:
  - name: full_ahead
    type: open_loop
    terms: [{dof: surge, value: 100.0}]
simulation: {dt: 0.01, control_period: 0.02, duration: 40}
)";

TEST(FinsPropellerScenario, UnknownAndBadKeysInTheFileAreRejectedWithTheKeyPath) {
  const std::string base = kOpenLoop;
  const std::string unknown = uvtrack::testing::ScenarioLoadError(base + "actuation_overrides: {propeller: {diametr: 0.14}}\n");
  EXPECT_NE(unknown.find("diametr"), std::string::npos) << unknown;
  const std::string zero = uvtrack::testing::ScenarioLoadError(base + "actuation_overrides: {propeller: {diameter: 0}}\n");
  EXPECT_NE(zero.find("propeller.diameter"), std::string::npos) << zero;
  EXPECT_NE(zero.find("diameter must be a finite number > 0"), std::string::npos) << zero;
  const std::string layout = uvtrack::testing::ScenarioLoadError(base + "actuation_overrides: {layout: plus}\n");
  EXPECT_NE(layout.find("unknown fin layout 'plus'; use cross or x"), std::string::npos) << layout;
}

TEST(FinsPropellerScenario, LayoutFilesBuildTheRegistryExamples) {
  for (const std::string name : {"remus100_fins_cross", "remus100_fins_x"}) {
    SCOPED_TRACE(name);
    std::string text = kOpenLoop;
    text.replace(text.find("remus100_fins_cross"), std::string("remus100_fins_cross").size(), name);
    const scenario::RunSetup r = scenario::Scenario::FromText(text, "test.yaml", ".", {}).Build(0);
    const auto* a = dynamic_cast<const FinsPropellerActuation*>(&r.simulator->plant().actuation());
    ASSERT_NE(a, nullptr);
    const FinsPropellerActuation ex(Example(name));
    EXPECT_EQ(a->channel_names(), ex.channel_names());
    EXPECT_LT((a->constraints().B - ex.constraints().B).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((a->constraints().u_max - ex.constraints().u_max).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((a->tau_max() - ex.tau_max()).cwiseAbs().maxCoeff(), 1e-9);
    // The resolved scenario writes the actuation inline (every key through Serialize) and reads back.
    const scenario::Scenario sc = scenario::Scenario::FromText(text, "test.yaml", ".", {});
    const std::string resolved = sc.ResolvedYaml();
    EXPECT_NE(resolved.find("\nactuation:\n  type: fins_propeller"), std::string::npos) << resolved;
    EXPECT_EQ(scenario::Scenario::FromText(resolved, "resolved.yaml", ".", {}).ResolvedYaml(), resolved);
  }
}

double Last(const sim::Log& log, const std::string& col) {
  const int i = log.index(col);
  EXPECT_GE(i, 0) << col;
  return i >= 0 ? log.column(i).back() : 0.0;
}

TEST(FinsPropellerScenario, FullAheadReachesAbout2p5MetresPerSecondAt1525Rpm) {
  const scenario::RunSetup r = scenario::Scenario::FromText(kOpenLoop, "test.yaml", ".", {}).Build(0);
  const sim::RunResult run = r.simulator->Run(r.initial_state, r.seed);
  ASSERT_EQ(run.status, sim::RunStatus::kReachedEnd) << run.reason;
  // Hull drag of vehicles/remus100.yaml: 1.59341 u + 6.10891 u^2 = 0.9 X_p(1525 rpm, u) at u = 2.483 m/s.
  EXPECT_NEAR(Last(run.log, "u"), 2.5, 0.05);
  EXPECT_NEAR(Last(run.log, "act.propeller.rpm"), 1525.0, 1e-6);
  const double u = Last(run.log, "u");
  EXPECT_NEAR(Last(run.log, "act.propeller.thrust"), 1.59341 * u + 6.10891 * u * u, 0.05);  // steady: thrust = drag
  EXPECT_EQ(Last(run.log, "saturated"), 1.0);  // 100 N asked, 1525 rpm is the limit
}

TEST(FinsPropellerScenario, TorpedoAutopilotFollowsTheHelixWithFins) {
  scenario::Scenario s = scenario::Scenario::Load(std::filesystem::path(UVTRACK_SOURCE_DIR) / "scenarios" /
                                                      "remus100_helix_autopilot.yaml",
                                                  {"actuation_file=remus100_fins_cross", "simulation.duration=60", "metrics.t_from=10"});
  const scenario::RunSetup r = s.Build(0);
  const sim::RunResult run = r.simulator->Run(r.initial_state, r.seed);
  ASSERT_EQ(run.status, sim::RunStatus::kReachedEnd) << run.reason;
  EXPECT_TRUE(run.log.has("act.rudder.angle_deg"));
  EXPECT_NEAR(Last(run.log, "u"), 1.5, 0.3);  // the autopilot's cruise on the 1.5 m/s helix
  EXPECT_LT(std::abs(Last(run.log, "act.rudder.angle_deg")), 15.0 + 1e-9);
}

TEST(FinsPropellerScenario, TorpedoAutopilotFollowsTheHelixWithTheXLayoutAlsoWithAFinLost) {
  // The X layout (its geometry is assumed, vehicles/actuation/remus100_fins_x.yaml) in closed
  // loop, healthy and with one of its four fins failed at 20 s (docs/faults.md): the other three
  // still make pitch and yaw moments, the allocation is not told.
  for (const bool fault : {false, true}) {
    SCOPED_TRACE(fault ? "fin_upper_port failed" : "healthy");
    std::vector<std::string> sets = {"actuation_file=remus100_fins_x", "simulation.duration=60", "metrics.t_from=10"};
    if (fault) sets.push_back("faults=[{type: failed, actuator: fin_upper_port, at: 20}]");
    scenario::Scenario s = scenario::Scenario::Load(
        std::filesystem::path(UVTRACK_SOURCE_DIR) / "scenarios" / "remus100_helix_autopilot.yaml", sets);
    const scenario::RunSetup r = s.Build(0);
    const sim::RunResult run = r.simulator->Run(r.initial_state, r.seed);
    ASSERT_EQ(run.status, sim::RunStatus::kReachedEnd) << run.reason;
    EXPECT_NEAR(Last(run.log, "u"), 1.5, 0.3);
    for (const char* f : {"fin_lower_stbd", "fin_lower_port", "fin_upper_port", "fin_upper_stbd"}) {
      EXPECT_LT(std::abs(Last(run.log, "act." + std::string(f) + ".angle_deg")), 15.0 + 1e-9) << f;
    }
    const double lost_lift = Last(run.log, "act.fin_upper_port.lift");
    if (fault) {
      EXPECT_EQ(lost_lift, 0.0);
      EXPECT_NE(Last(run.log, "act.fin_lower_stbd.lift"), 0.0);
    } else {
      EXPECT_NE(lost_lift, 0.0);
    }
    EXPECT_LT(Last(run.log, "err.pos"), 8.0);  // measured 4.7 m healthy, 5.2 m without the fin
  }
}

}  // namespace
}  // namespace uvtrack::actuation
