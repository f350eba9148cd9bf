// Seed 003 controller: virtual-velocity loop eq. (10), NTSMC loop eqs. (15)-(29), factory.
// docs/controllers/ntsmc_backstepping.md.
#include "uvtrack/control/ntsmc_backstepping.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "test_utilities/alloc_counter.hpp"
#include "uvtrack/actuation/generalized_force.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/environment/environment.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/model/vehicle_model.hpp"
#include "uvtrack/reference/reference.hpp"
#include "uvtrack/reference/trajectories.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/sim/simulator.hpp"

namespace uvtrack {
namespace {

using control::ControlContext;
using control::ControlInput;
using control::MeasuredState;
using control::BacksteppingVelocityParams;
using control::BacksteppingVelocityLoop;

MeasuredState MakeState(const Vector3& p, double theta, double psi, const Vector6& nu) {
  MeasuredState x;
  x.p_N = p;
  x.rpy = Vector3(0.0, theta, psi);
  x.q_NB = math::QuaternionFromEuler(x.rpy);
  x.R_NB = x.q_NB.toRotationMatrix();
  x.nu = nu;
  return x;
}

/// The outer loop's nu_d and nu_d_dot (VirtualControl).
void Outer(const BacksteppingVelocityLoop& loop, const ControlInput& in, control::ControllerState* st, Vector6* nu_d,
           Vector6* nu_d_dot, std::span<double> tel, control::VirtualControl* all = nullptr) {
  control::VirtualControl vc;
  loop.Compute(in, st, &vc, tel);
  *nu_d = vc.nu_d;
  *nu_d_dot = vc.nu_d_dot;
  if (all) *all = vc;
}

ControlContext Seed3Context() {
  ControlContext ctx;
  ctx.period = 0.01;
  ctx.actuated = DofMask{0x31u};  // surge, pitch, yaw
  return ctx;
}

TEST(NtsmcBackstepping, VirtualVelocityMatchesHandComputation) {
  // psi = pi/2, theta = 0: J_p = R_z(90 deg), so J_p^T (a, b, c) = (b, -a, c).
  // Eq. (10) with alpha = 0.5, beta = 2: sat_i = 0.5 tanh(4 e_i).
  const BacksteppingVelocityLoop loop(BacksteppingVelocityParams{});
  reference::ReferenceSample ref;
  ref.eta.head<3>() = Vector3(10.0, 20.0, 5.0);
  ref.eta_dot.head<3>() = Vector3(1.0, 0.5, 0.1);
  const MeasuredState x = MakeState(Vector3(10.1, 19.8, 5.0), 0.0, std::numbers::pi / 2, Vector6::Zero());
  const ControlInput in{0.0, &x, &ref, {}};
  Vector6 nu_d, nu_d_dot;
  std::vector<double> tel(loop.telemetry_names().size());
  auto st = loop.CreateState();
  Outer(loop, in, st.get(), &nu_d, &nu_d_dot, tel);
  const double cx = 1.0 - 0.5 * std::tanh(4.0 * 0.1);     // 0.80998...
  const double cy = 0.5 - 0.5 * std::tanh(4.0 * -0.2);    // 0.83202...
  const double cz = 0.1;
  EXPECT_NEAR(nu_d[0], cy, 1e-12);
  EXPECT_NEAR(nu_d[1], -cx, 1e-12);
  EXPECT_NEAR(nu_d[2], cz, 1e-12);
  EXPECT_EQ(nu_d.tail<3>(), Vector3::Zero());
  EXPECT_NEAR(tel[0], 0.1, 1e-12);   // x_e = x - x_d (eq. 5)
  EXPECT_NEAR(tel[1], -0.2, 1e-12);
  EXPECT_EQ(tel[3], 0.0);
  // Level and heading north: the body velocity is the NED velocity.
  const MeasuredState x0 = MakeState(ref.eta.head<3>(), 0.0, 0.0, Vector6::Zero());
  const ControlInput in0{0.0, &x0, &ref, {}};
  Outer(loop, in0, st.get(), &nu_d, &nu_d_dot, tel);
  EXPECT_NEAR((nu_d.head<3>() - ref.eta_dot.head<3>()).norm(), 0.0, 1e-14);
}

TEST(NtsmcBackstepping, PitchGuardKeepsOutputFinite) {
  BacksteppingVelocityParams kp;
  kp.theta_max = 1.4;
  const BacksteppingVelocityLoop loop(kp);
  reference::ReferenceSample ref;
  ref.eta_dot.head<3>() = Vector3(1.0, 0.2, -0.3);
  Vector6 nu;
  nu << 1.0, 0.1, 0.0, 0.0, 0.2, 0.3;
  std::vector<double> tel(loop.telemetry_names().size());
  auto st = loop.CreateState();
  Vector6 nu_d_ref, nu_d_dot_ref;
  {
    const MeasuredState x = MakeState(Vector3(1, 2, 3), 1.4, 0.3, nu);
    const ControlInput in{0.0, &x, &ref, {}};
    Outer(loop, in, st.get(), &nu_d_ref, &nu_d_dot_ref, tel);
    EXPECT_EQ(tel[3], 0.0);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double theta : {std::numbers::pi / 2, -std::numbers::pi / 2, 2.0, nan}) {
    MeasuredState x = MakeState(Vector3(1, 2, 3), 0.0, 0.3, nu);
    x.rpy[1] = theta;
    const ControlInput in{0.0, &x, &ref, {}};
    Vector6 nu_d, nu_d_dot;
    Outer(loop, in, st.get(), &nu_d, &nu_d_dot, tel);
    EXPECT_TRUE(nu_d.allFinite() && nu_d_dot.allFinite()) << theta;
    EXPECT_EQ(tel[3], 1.0) << theta;
    if (theta == std::numbers::pi / 2 || theta == 2.0) {  // clamped to +theta_max
      EXPECT_NEAR((nu_d - nu_d_ref).norm(), 0.0, 1e-12) << theta;
      EXPECT_NEAR((nu_d_dot - nu_d_dot_ref).norm(), 0.0, 1e-12) << theta;
    }
  }
  EXPECT_THROW(BacksteppingVelocityLoop(BacksteppingVelocityParams{.theta_max = std::numbers::pi / 2}), Error);
  EXPECT_THROW(BacksteppingVelocityLoop(BacksteppingVelocityParams{.alpha = Vector3(0.5, 0.0, 0.5)}), Error);
}

TEST(NtsmcBackstepping, VirtualVelocityDerivativeMatchesFiniteDifference) {
  // A smooth vehicle motion obeying the 5-DOF kinematics (1): theta(t), psi(t), p(t) given;
  // (u, v, w) = J_p^T p_dot, q = theta_dot, r = psi_dot cos(theta). Errors of a few metres keep
  // the tanh terms in their curved range.
  const BacksteppingVelocityLoop loop(BacksteppingVelocityParams{});
  auto motion = [](double t, MeasuredState* x, reference::ReferenceSample* ref) {
    const double theta = 0.3 * std::sin(0.7 * t), theta_dot = 0.21 * std::cos(0.7 * t);
    const double psi = 0.5 * t + 0.2, psi_dot = 0.5;
    const Vector3 p(std::sin(t) + 0.3, 0.5 * t * t, std::cos(2 * t));
    const Vector3 p_dot(std::cos(t), t, -2 * std::sin(2 * t));
    MeasuredState s = MakeState(p, theta, psi, Vector6::Zero());
    Vector6 nu = Vector6::Zero();
    nu.head<3>() = s.R_NB.transpose() * p_dot;
    nu[4] = theta_dot;
    nu[5] = psi_dot * std::cos(theta);
    s.nu = nu;
    *x = s;
    *ref = reference::ReferenceSample{};
    ref->eta.head<3>() = Vector3(2 * t, std::sin(t), 0.1 * t * t);
    ref->eta_dot.head<3>() = Vector3(2, std::cos(t), 0.2 * t);
    ref->eta_ddot.head<3>() = Vector3(0, -std::sin(t), 0.2);
  };
  std::vector<double> tel(loop.telemetry_names().size());
  auto st = loop.CreateState();
  for (double t : {0.3, 1.1, 2.5}) {
    MeasuredState x;
    reference::ReferenceSample ref;
    Vector6 nu_d, nu_d_dot, nu_p, nu_m, dummy;
    motion(t, &x, &ref);
    Outer(loop, {t, &x, &ref, {}}, st.get(), &nu_d, &nu_d_dot, tel);
    const double h = 1e-5;
    motion(t + h, &x, &ref);
    Outer(loop, {t + h, &x, &ref, {}}, st.get(), &nu_p, &dummy, tel);
    motion(t - h, &x, &ref);
    Outer(loop, {t - h, &x, &ref, {}}, st.get(), &nu_m, &dummy, tel);
    const Vector6 fd = (nu_p - nu_m) / (2 * h);
    // Central difference: truncation ~h^2 |nu_d'''| ~ 1e-10, rounding ~eps |nu_d| / h ~ 1e-11.
    EXPECT_LT((fd - nu_d_dot).norm(), 1e-7) << "t = " << t << " fd " << fd.transpose() << " exact "
                                            << nu_d_dot.transpose();
    EXPECT_GT(nu_d_dot.head<3>().norm(), 0.1);  // the check is not vacuous
  }
}

TEST(NtsmcBackstepping, VirtualVelocitySecondDerivativeMatchesFiniteDifference) {
  // The outer loop's second derivative, split by the body acceleration (controller.hpp
  // VirtualControl): nu_d_ddot = d(nu_d_dot)/d(nu) nu_dot + rest, compared with a central
  // difference of nu_d_dot along the smooth motion of the test above (nu_dot by a central
  // difference of nu; the reference's p_dddot given). Truncation ~h^2 |d4 nu_d/dt4| ~ 1e-9, rounding
  // ~eps |nu_d_dot| / h ~ 1e-11; bound 1e-6.
  const BacksteppingVelocityLoop loop(BacksteppingVelocityParams{});
  auto motion = [](double t, MeasuredState* x, reference::ReferenceSample* ref) {
    const double theta = 0.3 * std::sin(0.7 * t), theta_dot = 0.21 * std::cos(0.7 * t);
    const double psi = 0.5 * t + 0.2, psi_dot = 0.5;
    const Vector3 p(std::sin(t) + 0.3, 0.5 * t * t, std::cos(2 * t));
    const Vector3 p_dot(std::cos(t), t, -2 * std::sin(2 * t));
    MeasuredState s = MakeState(p, theta, psi, Vector6::Zero());
    Vector6 nu = Vector6::Zero();
    nu.head<3>() = s.R_NB.transpose() * p_dot;
    nu[4] = theta_dot;
    nu[5] = psi_dot * std::cos(theta);
    s.nu = nu;
    *x = s;
    *ref = reference::ReferenceSample{};
    ref->eta.head<3>() = Vector3(2 * t, std::sin(t), 0.1 * t * t);
    ref->eta_dot.head<3>() = Vector3(2, std::cos(t), 0.2 * t);
    ref->eta_ddot.head<3>() = Vector3(0, -std::sin(t), 0.2);
    ref->p_dddot = Vector3(0, -std::cos(t), 0);
  };
  std::vector<double> tel(loop.telemetry_names().size());
  auto st = loop.CreateState();
  for (double t : {0.3, 1.1, 2.5}) {
    MeasuredState x, xp, xm;
    reference::ReferenceSample ref, rp, rm;
    control::VirtualControl vc, vp, vm;
    const double h = 1e-5;
    motion(t, &x, &ref);
    motion(t + h, &xp, &rp);
    motion(t - h, &xm, &rm);
    loop.Compute({t, &x, &ref, {}}, st.get(), &vc, tel);
    loop.Compute({t + h, &xp, &rp, {}}, st.get(), &vp, tel);
    loop.Compute({t - h, &xm, &rm, {}}, st.get(), &vm, tel);
    const Vector6 fd = (vp.nu_d_dot - vm.nu_d_dot) / (2 * h);
    const Vector6 nu_dot = (xp.nu - xm.nu) / (2 * h);
    const Vector6 exact = vc.dnu_d_dot_dnu * nu_dot + vc.nu_d_ddot_rest;
    EXPECT_LT((fd - exact).norm(), 1e-6) << "t = " << t << " fd " << fd.transpose() << " exact " << exact.transpose();
    // Not vacuous: both parts matter, and the (q, r) columns are the kinematic couplings.
    EXPECT_GT((vc.dnu_d_dot_dnu * nu_dot).norm(), 0.05);
    EXPECT_GT(vc.nu_d_ddot_rest.norm(), 0.05);
    EXPECT_EQ(vc.dnu_d_dot_dnu.bottomRows<3>().cwiseAbs().maxCoeff(), 0.0);
  }
}

model::VehicleParams Seed3Vehicle() { return scenario::LoadVehicle("seed3_auv").params; }

TEST(NtsmcBackstepping, ComputeDoesNotAllocateAndIsDeterministic) {
  const auto ctl = control::MakeNtsmcBackstepping({}, Seed3Context(), Seed3Vehicle());
  const auto& names = ctl->telemetry_names();
  ASSERT_EQ(names.size(), 4u + 6u + 12u);
  reference::ReferenceSample ref;
  ref.eta.head<3>() = Vector3(0.0, 100.0, 0.0);
  ref.eta_dot.head<3>() = Vector3(1.0, 0.0, 0.1);
  Vector6 nu;
  nu << 0.5, 0.05, -0.02, 0.0, 0.01, -0.02;
  const MeasuredState x = MakeState(Vector3(0.0, 95.0, 10.0), 0.05, 0.1, nu);
  auto s1 = ctl->CreateState();
  auto s2 = ctl->CreateState();
  std::vector<double> tel1(names.size()), tel2(names.size());
  control::ControlOutput o1{Vector6::Zero(), tel1}, o2{Vector6::Zero(), tel2};
  std::vector<Vector6> taus;
  taus.reserve(50);
  {
    testing::AllocationGuard guard;
    for (int k = 0; k < 50; ++k) {
      ctl->Compute({0.01 * k, &x, &ref, {}}, s1.get(), &o1);
    }
    EXPECT_EQ(guard.count(), 0u);
  }
  for (int k = 0; k < 50; ++k) {
    ctl->Compute({0.01 * k, &x, &ref, {}}, s2.get(), &o2);
  }
  EXPECT_EQ(o1.tau, o2.tau);
  EXPECT_EQ(tel1, tel2);
  EXPECT_TRUE(o1.tau.allFinite());
  EXPECT_EQ(o1.tau[1], 0.0);
  EXPECT_EQ(o1.tau[2], 0.0);
  EXPECT_EQ(o1.tau[3], 0.0);
  // A fresh state reproduces the first step of the first run.
  auto s3 = ctl->CreateState();
  auto s4 = ctl->CreateState();
  ctl->Compute({0.0, &x, &ref, {}}, s3.get(), &o1);
  ctl->Compute({0.0, &x, &ref, {}}, s4.get(), &o2);
  EXPECT_EQ(o1.tau, o2.tau);
  EXPECT_THROW(control::AdaptiveNtsmcLoop({}, ControlContext{}, model::VehicleParams{}), Error);
  ControlContext no_yaw = Seed3Context();
  no_yaw.actuated = DofMask{0x11u};  // surge, pitch
  EXPECT_THROW(control::AdaptiveNtsmcLoop({}, no_yaw, Seed3Vehicle()), Error);
}

/// Seed 003 case 1 (eq. 34): x_d = 100 sin(0.01 t), y_d = 100 cos(0.01 t), z_d = 0.1 t, from
/// (0, 95, 10) m at rest, on the nominal seed3_auv without disturbance.
sim::RunResult RunSeed3Helix(double duration, const control::NtsmcBacksteppingParams& gains,
                             const model::VehicleParams* plant_params = nullptr,
                             std::shared_ptr<const environment::Environment> env = nullptr) {
  const model::VehicleParams vehicle = Seed3Vehicle();  // the controller's nominal model
  actuation::GeneralizedForceParams act;
  act.actuated = Seed3Context().actuated;
  if (!env) env = std::make_shared<environment::Environment>();
  auto plant = std::make_shared<sim::Plant>(
      std::make_shared<model::VehicleModel>(plant_params ? *plant_params : vehicle),
      std::make_shared<actuation::GeneralizedForceActuation>(act), env);
  reference::HelixParams hp;
  hp.radius = 100.0;
  hp.omega = -0.01;               // x = 100 cos(pi/2 - 0.01 t) = 100 sin(0.01 t)
  hp.phase = std::numbers::pi / 2;  // y = 100 sin(pi/2 - 0.01 t) = 100 cos(0.01 t)
  hp.vertical_rate = 0.1;
  auto ref = std::make_shared<reference::ReferenceGenerator>(std::make_shared<reference::Helix>(hp),
                                                             reference::AttitudeMode::kFromVelocity);
  sim::SimulationConfig cfg;
  cfg.dt = 0.01;
  cfg.control_period = 0.01;
  cfg.duration = duration;
  const sim::Simulator simulator(plant, ref, control::MakeNtsmcBackstepping(gains, Seed3Context(), vehicle), cfg);
  sim::InitialState x0;
  x0.p_N = Vector3(0.0, 95.0, 10.0);
  return simulator.Run(x0, 1);
}

double MaxAbsAfter(const sim::Log& log, const std::string& col, double t0) {
  const auto& t = log.column("t");
  const auto& c = log.column(col);
  double m = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= t0) m = std::max(m, std::abs(c[k]));
  }
  return m;
}

double At(const sim::Log& log, const std::string& col, double t0) {
  const auto& t = log.column("t");
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= t0 - 1e-9) return log.column(col)[k];
  }
  return std::numeric_limits<double>::quiet_NaN();
}

TEST(NtsmcBackstepping, ClosedLoopHelixErrorDecreases) {
  // Paper case 1 (eq. 34, initial error (0, -5, 10) m, |e(0)| = 11.18 m) on the nominal vehicle,
  // no current, Sec. 4 gains. The outer loop closes the 10 m depth error at no more than
  // alpha_z = 0.5 m/s (>= 20 s), then decays with rate beta = 2 1/s; the paper reports
  // convergence "around 35 s" with disturbance. Measured here: 1.39 m at 20 s, 2.6 mm at 30 s,
  // 1.8 mm at 40 s, 1.1 mm at 60 s (the rest is the steady lag of the tanh-smoothed sliding loop).
  // Thresholds: |e(20 s)| < |e(0)| / 4; max |e| over [40, 60] s < 2 cm (10x the measured value,
  // still 500x below the initial error); sway and heave stay bounded as Lemma 1 states: they track
  // v_d, w_d, components of |p_d_dot - sat| <= 1.005 + |alpha| = 1.87 m/s; asserted |v|, |w| <
  // 1 m/s (measured peaks 0.38 and 0.40 m/s in the first seconds, 0.02 m/s in steady state);
  // S1 starts at 0 (global surface) and stays near 0 (measured 2.4e-3, asserted 0.05).
  control::NtsmcBacksteppingParams gains;
  const auto r = RunSeed3Helix(60.0, gains);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd) << r.reason;
  const double e0 = At(r.log, "err.pos", 0.0);
  EXPECT_NEAR(e0, std::hypot(5.0, 10.0), 1e-9);
  EXPECT_LT(At(r.log, "err.pos", 20.0), e0 / 4.0);
  EXPECT_LT(MaxAbsAfter(r.log, "err.pos", 40.0), 0.02);
  EXPECT_LT(MaxAbsAfter(r.log, "v", 0.0), 1.0);
  EXPECT_LT(MaxAbsAfter(r.log, "w", 0.0), 1.0);
  EXPECT_EQ(At(r.log, "tel.inner.S1", 0.0), 0.0);
  EXPECT_LT(MaxAbsAfter(r.log, "tel.inner.S1", 0.0), 0.05);
  EXPECT_EQ(MaxAbsAfter(r.log, "tel.outer.theta_guard", 0.0), 0.0);
  std::cout << "[seed3] e(20) " << At(r.log, "err.pos", 20.0) << " e(30) " << At(r.log, "err.pos", 30.0)
            << " max e[40,60] " << MaxAbsAfter(r.log, "err.pos", 40.0) << " max|v| " << MaxAbsAfter(r.log, "v", 0.0)
            << " max|w| " << MaxAbsAfter(r.log, "w", 0.0) << " max|S1| " << MaxAbsAfter(r.log, "tel.inner.S1", 0.0)
            << " max|tau_u| " << MaxAbsAfter(r.log, "tau.X", 0.0) << " max|tau_q| " << MaxAbsAfter(r.log, "tau.M", 0.0)
            << " max|tau_r| " << MaxAbsAfter(r.log, "tau.N", 0.0) << "\n";
}

TEST(NtsmcBackstepping, ClosedLoopHelixWithPaperDisturbanceAndPerturbedPlant) {
  // Sec. 4: the plant's masses, damping and z_h W perturbed (+10 % here, one corner of the
  // paper's +-10 %), and the paper's disturbance f1 = 20 + 10 sin(0.02 t) N,
  // f5 = 5 sin(0.01 t) N m, f6 = 5 sin(0.05 t) + 5 cos(0.02 t) N m. The controller keeps the
  // nominal model. Measured: |e| = 1.97 m at 20 s, 12.0 mm at 30 s, max 13.5 mm over [40, 100] s;
  // f1_hat = 0.081 N at 100 s. Thresholds: |e(20 s)| < |e(0)| / 4; max |e| over [40, 100] s <
  // 5 cm (the paper's Fig. 6(a) shows errors converging "around 35 s"; the remaining error is
  // the tanh boundary layer against the unmatched part of f: 20-30 N against m1 eps1 = 258 N);
  // f1_hat moves towards the positive f1 (sign check of eq. 29; the paper's xi1 = 0.1 makes the
  // estimate slow: lambda1 b1 / (m1 xi1) = 0.023 N/s per unit S1).
  model::VehicleParams plant = Seed3Vehicle();
  plant.M_RB_override *= 1.1;
  plant.D_lin *= 1.1;
  plant.D_quad *= 1.1;
  plant.r_g *= 1.1;
  using environment::DisturbanceTerm;
  std::vector<DisturbanceTerm> f;
  f.push_back({Dof::kSurge, 20.0, {10.0, 0.02, 0.0}});
  f.push_back({Dof::kPitch, 0.0, {5.0, 0.01, 0.0}});
  f.push_back({Dof::kYaw, 0.0, {5.0, 0.05, 0.0}});
  f.push_back({Dof::kYaw, 0.0, {5.0, 0.02, std::numbers::pi / 2}});
  auto env = std::make_shared<environment::Environment>(std::make_shared<environment::NoCurrent>(),
                                                        environment::TermDisturbances(f));
  const auto r = RunSeed3Helix(100.0, {}, &plant, env);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd) << r.reason;
  std::cout << "[seed3] perturbed: e(20) " << At(r.log, "err.pos", 20.0) << " e(30) " << At(r.log, "err.pos", 30.0)
            << " e(40) " << At(r.log, "err.pos", 40.0) << " max e[40,100] " << MaxAbsAfter(r.log, "err.pos", 40.0)
            << " max e[60,100] " << MaxAbsAfter(r.log, "err.pos", 60.0) << " f1_hat(100) "
            << At(r.log, "tel.inner.f1_hat", 100.0) << " max|S1| " << MaxAbsAfter(r.log, "tel.inner.S1", 0.0) << "\n";
  EXPECT_LT(At(r.log, "err.pos", 20.0), std::hypot(5.0, 10.0) / 4.0);
  EXPECT_LT(MaxAbsAfter(r.log, "err.pos", 40.0), 0.05);
  EXPECT_GT(At(r.log, "tel.inner.f1_hat", 100.0), 0.0);
}

TEST(NtsmcBackstepping, LiteralDynamicGainsDivergeOnSeed3Auv) {
  // kinematic_coupling = false uses only the gains m1 u / m3, -m1 u / m2 that eqs. (26), (27)
  // print. With the exact nu_d_dot, the true gain of q in w_e_dot is m1 u / m3 - dw_d/dtheta,
  // about (0.81 u - u_d), whose sign is opposite to the assumed one near u = 0 (and for every
  // u < 1.23 u_d): the loop is unstable. Measured: diverges at t = 0.34 s. Asserted: not reaching
  // 60 s (the default reaches it, test above).
  control::NtsmcBacksteppingParams g;
  g.ntsmc.kinematic_coupling = false;
  const auto r = RunSeed3Helix(60.0, g);
  EXPECT_NE(r.status, sim::RunStatus::kReachedEnd);  // stopped by the speed/rate bounds or non-finite
  EXPECT_LT(r.t_end, 5.0);
}

TEST(NtsmcBackstepping, SignSwitchingAlsoConvergesButChatters) {
  // use_sign = true replaces tanh by sgn (eq. 18). Position still converges (measured 4 mm at
  // 30 s), but the commands switch every sample: the total variation of tau_q over [40, 60] s is
  // orders of magnitude larger than with tanh (measured 7.0e5 vs 6.1e-3 N m). Threshold: >= 100x.
  control::NtsmcBacksteppingParams smooth, sign;
  sign.ntsmc.use_sign = true;
  const auto rs = RunSeed3Helix(60.0, smooth);
  const auto rg = RunSeed3Helix(60.0, sign);
  ASSERT_EQ(rg.status, sim::RunStatus::kReachedEnd) << rg.reason;
  EXPECT_LT(MaxAbsAfter(rg.log, "err.pos", 40.0), 0.05);
  auto variation = [](const sim::Log& log) {
    const auto& t = log.column("t");
    const auto& c = log.column("tau.M");
    double tv = 0.0;
    for (std::size_t k = 1; k < t.size(); ++k) {
      if (t[k] >= 40.0) tv += std::abs(c[k] - c[k - 1]);
    }
    return tv;
  };
  const double tv_smooth = variation(rs.log), tv_sign = variation(rg.log);
  std::cout << "[seed3] TV(tau_q) [40,60] s: tanh " << tv_smooth << " sign " << tv_sign << "\n";
  EXPECT_GT(tv_sign, 100.0 * tv_smooth);
}

TEST(NtsmcBackstepping, ACoupledVehicleGetsTheExactOverrideThatRunsIt) {
  // remus100_prestero couples surge-pitch (m z_g) and sway-yaw / heave-pitch (Y_rdot, Z_qdot): the
  // 5-DOF model of eq. (2) cannot take it as is. The error prints the nominal_overrides that give the
  // controller the same diagonal; pasted into the scenario, it loads and runs.
  const auto text = [](const std::string& overrides) {
    return "name: coupled\nvehicle: remus100_prestero\nlocked_dofs: [roll]\n"
           "actuation: {type: generalized_force, dofs: [surge, pitch, yaw]}\n"
           "reference: {attitude: from_velocity, trajectory: {type: straight_line, start: [0, 0, 0], velocity: [1.5, 0, 0]}}\n"
           "controllers:\n  - name: n\n    type: ntsmc_backstepping\n" + overrides +
           "simulation: {dt: 0.01, duration: 2}\n";
  };
  std::string message;
  try {
    const scenario::Scenario s = scenario::Scenario::FromText(text(""), "coupled.yaml", ".");
    (void)s.Build(0);
  } catch (const Error& e) {
    message = e.what();
  }
  ASSERT_NE(message.find("nominal_overrides: {"), std::string::npos) << message;
  EXPECT_NE(message.find("couples"), std::string::npos) << message;
  const std::size_t a = message.find("nominal_overrides: {") + std::string("nominal_overrides: ").size();
  const std::size_t b = message.find("} (the off-diagonal", a);
  ASSERT_NE(b, std::string::npos) << message;
  const std::string overrides = "    nominal_overrides: " + message.substr(a, b + 1 - a) + "\n";
  const scenario::Scenario s = scenario::Scenario::FromText(text(overrides), "coupled.yaml", ".");
  const scenario::RunSetup r = s.Build(0);
  const sim::RunResult run = r.simulator->Run(r.initial_state, r.seed);
  EXPECT_EQ(run.status, sim::RunStatus::kReachedEnd) << run.reason;
  // m1 = m - X_udot = 30.48 + 0.93 kg and m6 = I_zz - N_rdot = 3.45 + 4.88 kg m^2 appear in the override.
  EXPECT_NE(overrides.find("30.48"), std::string::npos) << overrides;
  EXPECT_NE(overrides.find("4.88"), std::string::npos) << overrides;
}

}  // namespace
}  // namespace uvtrack
