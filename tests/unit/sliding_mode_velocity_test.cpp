// The sliding-mode velocity loop of Hong et al. 2024 eqs. (34)-(38)
// (control/sliding_mode_velocity.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "test_utilities/alloc_counter.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/control/sliding_mode_velocity.hpp"
#include "uvtrack/estimation/nonlinear_disturbance_observer.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::control {
namespace {

/// remus100_prestero with roll locked (the paper's Assumption 2 plant has no roll DOF).
model::VehicleParams Remus() {
  model::VehicleParams p = scenario::LoadVehicle("remus100_prestero").params;
  p.locked.set(3);
  return p;
}

ControlContext FiveDofContext() {
  ControlContext ctx;
  ctx.period = 0.01;
  ctx.actuated = DofMask{0b110111u};  // u, v, w, q, r
  return ctx;
}

double Sig(double x, double r) { return std::copysign(std::pow(std::abs(x), r), x); }

MeasuredState StateAt(const Vector6& nu, const Vector3& rpy) {
  MeasuredState x;
  x.rpy = rpy;
  x.q_NB = math::QuaternionFromEuler(rpy);
  x.R_NB = x.q_NB.toRotationMatrix();
  x.nu = nu;
  x.p_N = Vector3(3.0, -1.0, 5.0);
  return x;
}

Vector6 Step(const SlidingModeVelocityLoop& loop, const MeasuredState& x, const VirtualControl& vc,
             ControllerState* st, std::vector<double>* tel) {
  reference::ReferenceSample ref;
  ControlInput in;
  in.t = 0.0;
  in.x = &x;
  in.ref = &ref;
  Vector6 tau;
  loop.Compute(in, vc, st, &tau, *tel);
  return tau;
}

TEST(SlidingModeVelocity, NominalAccelerationIsTheLawOnTheControlledDofs) {
  // With the loop's own model as the plant, nu_dot = nu_d_dot - eps on the controlled DOFs (eqs.
  // 36, 38), also with the coupled mass matrix of the Prestero REMUS, and the free DOFs unforced.
  const model::VehicleParams v = Remus();
  const SlidingModeVelocityParams p;
  const SlidingModeVelocityLoop loop(p, FiveDofContext(), v);
  const model::VehicleModel& m = loop.nominal_model();
  for (const unsigned commanded : {0b111111u, 0b010101u}) {  // all, then the diving stage's u, w, q
    auto st = loop.CreateState();
    std::vector<double> tel(loop.telemetry_names().size());
    const MeasuredState x = StateAt((Vector6() << 1.2, 0.1, -0.05, 0.0, 0.02, -0.03).finished(),
                                    Vector3(0.0, 0.1, 0.4));
    VirtualControl vc;
    vc.nu_d << 1.5, 0.0, 0.1, 0.0, -0.01, 0.02;
    vc.nu_d_dot << 0.05, 0.01, -0.02, 0.0, 0.003, 0.001;
    vc.commanded = DofMask{commanded};
    const Vector6 tau = Step(loop, x, vc, st.get(), &tel);
    const Vector6 nu_dot = m.Acceleration(x.R_NB, x.nu, Vector6::Zero(), Vector6::Zero(), tau);
    for (int i = 0; i < 6; ++i) {
      const bool controlled = FiveDofContext().actuated.has(i) && ((commanded >> i) & 1u) && i != 3;
      if (!controlled) {
        EXPECT_EQ(tau[i], 0.0) << i;
        continue;
      }
      const double e = x.nu[i] - vc.nu_d[i];
      const double s = e;  // the integral is zero at the first sample
      const double eps = p.c[i] * e + p.c[i] * Sig(e, p.r[i]) + p.k1[i] * s + p.k2[i] * Sig(s, p.r[i]);
      EXPECT_NEAR(nu_dot[i], vc.nu_d_dot[i] - eps, 1e-10) << "dof " << i << " commanded " << commanded;
      EXPECT_DOUBLE_EQ(tel[i], e);
      EXPECT_DOUBLE_EQ(tel[6 + i], s);
    }
  }
}

TEST(SlidingModeVelocity, ReducesAVelocityErrorInFiniteTimeOnTheNominalPlant) {
  // The nominal plant integrated with the loop at 100 Hz (zero-order hold, RK4 substeps): the
  // surface reaches zero within the reaching-time bound of s_dot = -k1 s - k2 sig(s)^r,
  //   T_r <= ln((k1 |s0|^(1-r) + k2) / k2) / (k1 (1 - r)),
  // and the error then decays on the surface e_dot = -C (e + sig(e)^r) in finite time too.
  const model::VehicleParams v = Remus();
  SlidingModeVelocityParams p;
  const SlidingModeVelocityLoop loop(p, FiveDofContext(), v);
  const model::VehicleModel& m = loop.nominal_model();
  auto st = loop.CreateState();
  std::vector<double> tel(loop.telemetry_names().size());
  VirtualControl vc;
  vc.nu_d << 1.5, 0.0, 0.0, 0.0, 0.0, 0.0;
  Vector6 nu = Vector6::Zero();
  nu[0] = 1.0;  // e_u(0) = -0.5
  nu[2] = 0.2;  // e_w(0) = 0.2
  const Vector3 rpy = Vector3::Zero();
  const double s0 = 0.5, r = p.r[0], k1 = p.k1[0], k2 = p.k2[0];
  const double t_reach = std::log((k1 * std::pow(s0, 1.0 - r) + k2) / k2) / (k1 * (1.0 - r));
  // On s = 0 from |e| <= 0.5 (C = 0.3 on u): the same bound with k1 = k2 = C.
  const double c = p.c[0];
  const double t_slide = std::log((c * std::pow(s0, 1.0 - r) + c) / c) / (c * (1.0 - r));
  double t = 0.0, t_below = -1.0, max_after = 0.0;
  const double h = 0.01;
  const int steps = static_cast<int>(std::ceil((t_reach + t_slide + 10.0) / h));
  for (int k = 0; k < steps; ++k) {
    const MeasuredState x = StateAt(nu, rpy);
    const Vector6 tau = Step(loop, x, vc, st.get(), &tel);
    const double err = (nu - vc.nu_d).cwiseAbs().maxCoeff();
    if (t_below < 0.0 && err < 1e-3) t_below = t;
    if (t_below >= 0.0) max_after = std::max(max_after, err);
    // RK4 over the period with tau held (attitude held: the test is about the velocity loop).
    const int sub = 10;
    const double dt = h / sub;
    for (int j = 0; j < sub; ++j) {
      const auto f = [&](const Vector6& n) {
        return m.Acceleration(x.R_NB, n, Vector6::Zero(), Vector6::Zero(), tau);
      };
      const Vector6 a1 = f(nu), a2 = f(nu + 0.5 * dt * a1), a3 = f(nu + 0.5 * dt * a2), a4 = f(nu + dt * a3);
      nu += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    }
    t += h;
  }
  ASSERT_GE(t_below, 0.0) << "the velocity error never fell below 1e-3";
  EXPECT_LE(t_below, t_reach + t_slide) << "reach " << t_reach << " s, slide " << t_slide << " s";
  // After convergence the sampled law holds the error near zero (no divergence, bounded chatter).
  EXPECT_LT(max_after, 5e-3);
}

TEST(SlidingModeVelocity, AnObserverReducesTheErrorOfAVaryingDisturbance) {
  // The integral in (35) rejects a constant unknown force by itself (the mean error goes to zero
  // without an observer); a slowly varying one leaves an error that the nonlinear disturbance
  // observer's estimate in (36) removes for the most part.
  const model::VehicleParams v = Remus();
  SlidingModeVelocityParams with_observer;
  estimation::NonlinearDisturbanceObserverParams ndob;
  ndob.gain = Vector6::Constant(5.0);
  with_observer.disturbance_observer = ndob;
  const Vector6 d0 = (Vector6() << 3.0, -2.0, 4.0, 0.0, 1.0, -0.5).finished();
  const auto errors = [&](const SlidingModeVelocityParams& p, double omega) {
    const SlidingModeVelocityLoop loop(p, FiveDofContext(), v);
    const model::VehicleModel& m = loop.nominal_model();
    auto st = loop.CreateState();
    std::vector<double> tel(loop.telemetry_names().size());
    VirtualControl vc;
    vc.nu_d << 1.5, 0.0, 0.0, 0.0, 0.0, 0.0;
    Vector6 nu = vc.nu_d;
    // Over the last 20 s: the mean error, and the amplitude of its component at omega (the sampled
    // law's chatter is at much higher frequencies).
    Vector6 mean = Vector6::Zero(), re = Vector6::Zero(), im = Vector6::Zero();
    const int n = 6000, last = 2000;
    for (int k = 0; k < n; ++k) {
      const double t = 0.01 * k;
      const MeasuredState x = StateAt(nu, Vector3::Zero());
      const Vector6 tau = Step(loop, x, vc, st.get(), &tel);
      const Vector6 d = omega == 0.0 ? d0 : Vector6(d0 * std::sin(omega * t));
      for (int j = 0; j < 10; ++j) nu += 0.001 * m.Acceleration(x.R_NB, nu, Vector6::Zero(), Vector6::Zero(), tau + d);
      if (k >= n - last) {
        mean += (nu - vc.nu_d) / last;
        re += 2.0 * std::cos(omega * t) * (nu - vc.nu_d) / last;
        im += 2.0 * std::sin(omega * t) * (nu - vc.nu_d) / last;
      }
    }
    return std::pair<double, double>(mean.cwiseAbs().maxCoeff(), (re.cwiseAbs2() + im.cwiseAbs2()).cwiseSqrt().maxCoeff());
  };
  EXPECT_LT(errors(SlidingModeVelocityParams{}, 0.0).first, 1e-6);  // constant: the integral suffices
  // 20 s = 10 / pi periods of omega = 0.5 rad/s is not whole: use omega = pi / 5 (two periods).
  const double omega = std::numbers::pi / 5.0;
  const double without = errors(SlidingModeVelocityParams{}, omega).second;
  const double with = errors(with_observer, omega).second;
  EXPECT_GT(without, 5e-4) << with;
  EXPECT_LT(with, 0.2 * without) << with << " vs " << without;
}

TEST(SlidingModeVelocity, ComputeDoesNotAllocate) {
  SlidingModeVelocityParams p;
  estimation::NonlinearDisturbanceObserverParams ndob;
  ndob.gain = Vector6::Constant(2.0);
  p.disturbance_observer = ndob;
  const SlidingModeVelocityLoop loop(p, FiveDofContext(), Remus());
  auto st = loop.CreateState();
  std::vector<double> tel(loop.telemetry_names().size());
  const MeasuredState x = StateAt((Vector6() << 1.0, 0.1, 0.1, 0.0, 0.01, 0.02).finished(), Vector3(0, 0.1, 0.2));
  VirtualControl vc;
  vc.commanded = DofMask{0b010101u};
  reference::ReferenceSample ref;
  ControlInput in;
  in.x = &x;
  in.ref = &ref;
  Vector6 tau;
  loop.Compute(in, vc, st.get(), &tau, tel);
  testing::AllocationGuard guard;
  for (int k = 0; k < 10; ++k) {
    in.t = 0.01 * k;
    vc.commanded = k < 5 ? DofMask{0b010101u} : DofMask::All();
    loop.Compute(in, vc, st.get(), &tau, tel);
  }
  EXPECT_EQ(guard.count(), 0u);
}

TEST(SlidingModeVelocity, InvalidGainsNameTheirKey) {
  const auto message = [](const SlidingModeVelocityParams& p) {
    try {
      const SlidingModeVelocityLoop loop(p, FiveDofContext(), Remus());
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SlidingModeVelocityParams p;
  p.r[4] = 1.0;
  EXPECT_NE(message(p).find("r.pitch"), std::string::npos) << message(p);
  p = {};
  p.k1[0] = 0.0;
  EXPECT_NE(message(p).find("k1.surge"), std::string::npos) << message(p);
  p = {};
  p.c[2] = -0.1;
  EXPECT_NE(message(p).find("c.heave"), std::string::npos) << message(p);
  p = {};
  estimation::NonlinearDisturbanceObserverParams bad;
  bad.gain = Vector6::Constant(-1.0);
  p.disturbance_observer = bad;
  EXPECT_NE(message(p).find("disturbance_observer.gain"), std::string::npos) << message(p);
}

}  // namespace
}  // namespace uvtrack::control
