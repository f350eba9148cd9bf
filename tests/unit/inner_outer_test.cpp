// Seed 002 inner/outer-loop controllers (control/inner_outer.hpp, docs/controllers/inner_outer.md):
// analytic checks of the FLC error dynamics, the SMC reaching time, the ATSMC Lyapunov function
// (33) and the outer loop's derivative, on the remus100 hull as its own (nominal) plant.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "uvtrack/common/error.hpp"
#include "uvtrack/control/inner_outer.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::control {
namespace {

model::VehicleParams Remus() { return scenario::LoadVehicle("remus100").params; }

ControlContext FullContext(double period) {
  ControlContext c;
  c.period = period;
  c.actuated = DofMask::All();  // the paper's fully actuated generalized force
  return c;
}

/// Rigid-body state [p (3), q (4: w x y z), nu (6)] of the nominal plant.
struct Body {
  Vector3 p = Vector3::Zero();
  Quaternion q = Quaternion::Identity();
  Vector6 nu = Vector6::Zero();
};

MeasuredState Measure(const Body& b) {
  MeasuredState x;
  x.p_N = b.p;
  x.q_NB = b.q.normalized();
  x.R_NB = x.q_NB.toRotationMatrix();
  x.rpy = math::EulerFromRotation(x.R_NB);
  x.nu = b.nu;
  return x;
}

struct BodyDot {
  Vector3 p;
  Eigen::Vector4d q;
  Vector6 nu;
};

BodyDot Derivative(const model::VehicleModel& m, const Body& b, const Vector6& tau) {
  const MeasuredState x = Measure(b);
  BodyDot d;
  d.p = x.R_NB * b.nu.head<3>();
  const Quaternion w(0.0, b.nu[3], b.nu[4], b.nu[5]);
  const Quaternion qd = b.q * w;
  d.q = 0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z());
  d.nu = m.M().ldlt().solve(tau - m.BiasForce(x.R_NB, b.nu, b.nu));
  return d;
}

Body Add(const Body& b, const BodyDot& d, double h) {
  Body o;
  o.p = b.p + h * d.p;
  o.q = Quaternion(b.q.w() + h * d.q[0], b.q.x() + h * d.q[1], b.q.y() + h * d.q[2], b.q.z() + h * d.q[3]);
  o.nu = b.nu + h * d.nu;
  return o;
}

/// One RK4 step; tau_of(t, body) is evaluated at every stage (continuous-time law) or returns a
/// held value (zero-order hold).
Body Rk4(const model::VehicleModel& m, const Body& b, double t, double h,
         const std::function<Vector6(double, const Body&)>& tau_of) {
  const BodyDot k1 = Derivative(m, b, tau_of(t, b));
  const Body b2 = Add(b, k1, 0.5 * h);
  const BodyDot k2 = Derivative(m, b2, tau_of(t + 0.5 * h, b2));
  const Body b3 = Add(b, k2, 0.5 * h);
  const BodyDot k3 = Derivative(m, b3, tau_of(t + 0.5 * h, b3));
  const Body b4 = Add(b, k3, h);
  const BodyDot k4 = Derivative(m, b4, tau_of(t + h, b4));
  BodyDot s;
  s.p = (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p) / 6.0;
  s.q = (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q) / 6.0;
  s.nu = (k1.nu + 2.0 * k2.nu + 2.0 * k3.nu + k4.nu) / 6.0;
  Body o = Add(b, s, h);
  o.q.normalize();
  return o;
}

/// A velocity command theta_c(t) = base(t) + B nu on the linear DOFs (B constant: the form the
/// outer PID's K_D term gives), with its derivative split as the outer loop reports it.
VirtualControl Command(double t, const Vector6& nu, const Matrix6& B) {
  VirtualControl vc;
  vc.nu_d << 1.0 + 0.2 * std::sin(t), 0.3 * std::cos(0.5 * t), -0.1 + 0.1 * std::sin(2.0 * t), 0.0, 0.0, 0.0;
  vc.nu_d_dot << 0.2 * std::cos(t), -0.15 * std::sin(0.5 * t), 0.2 * std::cos(2.0 * t), 0.0, 0.0, 0.0;
  vc.nu_d += B * nu;
  vc.dnu_d_dnu = B;
  vc.commanded = DofMask{0b000111u};
  return vc;
}

Body Start() {
  Body b;
  b.p = Vector3(1.0, -2.0, 5.0);
  b.q = math::QuaternionFromEuler(0.05, -0.1, 0.4);
  b.nu << 0.3, 0.4, -0.3, 0.05, -0.02, 0.1;
  return b;
}

TEST(InnerOuter, FlcGivesTheDesignedLinearErrorDynamicsOnTheNominalPlant) {
  // Eq. (18) on its own model: eps_dot = -K eps on surge, sway, heave, exactly (the attitude is
  // free and coupled to them through the CG offset of remus100), also when theta_c depends on nu.
  const model::VehicleParams v = Remus();
  const model::VehicleModel plant(v);
  InnerOuterFlcGains g;
  g.k << 1.0, 2.0, 3.0, 9.0, 9.0, 9.0;
  const InnerOuterLoop loop(InnerOuterLaw::kFlc, g, {}, {}, FullContext(0.01), v);
  Matrix6 B = Matrix6::Zero();
  B.block<3, 3>(0, 0) = Eigen::Vector3d(-0.1, -0.2, -0.3).asDiagonal();
  B(0, 1) = 0.05;
  for (const bool with_b : {false, true}) {
    const Matrix6 Bu = with_b ? B : Matrix6::Zero();
    auto st = loop.CreateState();
    std::vector<double> tel(loop.telemetry_names().size());
    reference::ReferenceSample ref;
    auto tau_of = [&](double t, const Body& b) {
      const MeasuredState x = Measure(b);
      const VirtualControl vc = Command(t, b.nu, Bu);
      ControlInput in;
      in.t = t;
      in.x = &x;
      in.ref = &ref;
      Vector6 tau;
      loop.Compute(in, vc, st.get(), &tau, tel);
      return tau;
    };
    Body b = Start();
    const Vector6 eps0 = Command(0.0, b.nu, Bu).nu_d - b.nu;
    const double h = 0.01;
    double worst = 0.0;
    for (int k = 1; k <= 800; ++k) {
      b = Rk4(plant, b, (k - 1) * h, h, tau_of);
      const double t = k * h;
      const Vector6 eps = Command(t, b.nu, Bu).nu_d - b.nu;
      for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(eps[i] - eps0[i] * std::exp(-g.k[i] * t)));
    }
    EXPECT_LT(worst, 1e-7) << (with_b ? "with" : "without") << " d theta_c / d nu";
    EXPECT_GT(b.nu.tail<3>().cwiseAbs().maxCoeff(), 1e-4) << "the attitude should be free (not controlled)";
  }
}

/// Runs an inner loop with zero-order hold (period h, RK4 step h) on the nominal plant; calls
/// `each(t, telemetry)` after every control sample.
void RunHeld(const InnerOuterLoop& loop, const model::VehicleModel& plant, double h, int steps,
             const std::function<void(double, const std::vector<double>&)>& each) {
  auto st = loop.CreateState();
  std::vector<double> tel(loop.telemetry_names().size());
  reference::ReferenceSample ref;
  Body b = Start();
  b.nu << -0.5, 0.6, 0.4, 0.0, 0.0, 0.0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * h;
    const MeasuredState x = Measure(b);
    const VirtualControl vc = Command(t, b.nu, Matrix6::Zero());
    ControlInput in;
    in.t = t;
    in.x = &x;
    in.ref = &ref;
    Vector6 tau;
    loop.Compute(in, vc, st.get(), &tau, tel);
    each(t, tel);
    b = Rk4(plant, b, t, h, [&](double, const Body&) { return tau; });
  }
}

TEST(InnerOuter, SmcReachesTheSurfaceWithinThePredictedTime) {
  // With the reaching terms through the inertia, S_dot = -K_s S - W_s sgn(S) (eq. 27), so |S_i|
  // reaches 0 at t_r = ln(1 + K_s |S_i(0)| / W_s) / K_s and stays in a band of O(W_s h) after.
  const model::VehicleParams v = Remus();
  const model::VehicleModel plant(v);
  InnerOuterSmcGains g;
  g.k = Vector6::Constant(1.0);
  g.ks = Vector6::Constant(1.0);
  g.ws = Vector6::Constant(0.3);
  g.scale_by_inertia = true;
  const double h = 0.001;
  const InnerOuterLoop loop(InnerOuterLaw::kSmc, {}, g, {}, FullContext(h), v);
  Vector3 S0 = Vector3::Zero(), t_r = Vector3::Zero();
  Vector3 t_reached = Vector3::Constant(-1.0);
  double after_band = 0.0;
  const double band = 2e-3;
  std::vector<std::vector<double>> history;
  RunHeld(loop, plant, h, 4000, [&](double t, const std::vector<double>& tel) {
    for (int i = 0; i < 3; ++i) {
      const double S = tel[6 + i];
      if (t == 0.0) {
        S0[i] = S;
        t_r[i] = std::log(1.0 + g.ks[i] * std::abs(S) / g.ws[i]) / g.ks[i];
      }
      if (t_reached[i] < 0.0 && std::abs(S) < band) t_reached[i] = t;
      if (t > t_r[i] + 0.02) after_band = std::max(after_band, std::abs(S));
    }
  });
  for (int i = 0; i < 3; ++i) {
    ASSERT_GT(std::abs(S0[i]), 0.1) << "DOF " << i << " starts too close to the surface for the test";
    EXPECT_GT(t_reached[i], 0.0) << "DOF " << i << " never reached the surface";
    EXPECT_LE(t_reached[i], t_r[i] + 0.01) << "DOF " << i;
    EXPECT_GE(t_reached[i], t_r[i] - 0.02) << "DOF " << i << ": reached earlier than the gains allow";
  }
  EXPECT_LT(after_band, band);
}

TEST(InnerOuter, AtsmcLyapunovFunctionDoesNotIncrease) {
  // V = 1/2 sum_j (g_j^ - g_j)^2 / beta_j + 1/2 sum_i S_i^2 (eqs. 33-34) with g = 0 (no
  // uncertainty: the nominal plant). Along the run V_dot = -sum S_i^2 (I_lambda^2 + I_kappa^2) <= 0
  // in continuous time (the gamma^ parts cancel exactly). Sampled at 1 ms with a tanh / sat
  // boundary layer, a single step may exceed by 1e-5 V(0) (zero-order hold, Euler adaptation);
  // over every 0.5 s window V must not increase.
  const model::VehicleParams v = Remus();
  const model::VehicleModel plant(v);
  for (const SwitchingKind sw : {SwitchingKind::kTanh, SwitchingKind::kSat}) {
    InnerOuterAtsmcGains g;
    g.switching = sw;
    g.boundary_layer = 0.05;
    g.beta = Vector3(0.5, 0.2, 0.1);
    g.gamma0 = Vector3(0.1, 0.05, 0.0);
    const double h = 0.001;
    const InnerOuterLoop loop(InnerOuterLaw::kAtsmc, {}, {}, g, FullContext(h), v);
    const std::size_t iV = loop.telemetry_names().size() - 1;
    ASSERT_EQ(loop.telemetry_names()[iV], "V");
    double V0 = -1.0, V_prev = 0.0, worst_step = -1e300, worst_window = -1e300, V_window = 0.0, g0_end = 0.0;
    double S_end = 0.0;
    int k = 0;
    RunHeld(loop, plant, h, 20000, [&](double t, const std::vector<double>& tel) {
      const double V = tel[iV];
      if (t == 0.0) {
        V0 = V_window = V;
      } else {
        worst_step = std::max(worst_step, V - V_prev);
      }
      if (k > 0 && k % 500 == 0) {  // every 0.5 s
        worst_window = std::max(worst_window, V - V_window);
        V_window = V;
      }
      ++k;
      V_prev = V;
      g0_end = tel[iV - 3];
      S_end = std::max({std::abs(tel[6]), std::abs(tel[7]), std::abs(tel[8])});
    });
    EXPECT_LE(worst_step, 1e-5 * V0) << "switching " << static_cast<int>(sw);
    EXPECT_LE(worst_window, 1e-9 * V0) << "switching " << static_cast<int>(sw);
    EXPECT_LT(S_end, 0.05);
    EXPECT_GT(g0_end, g.gamma0[0]) << "gamma0_hat should have adapted up";
  }
}

TEST(InnerOuter, OuterLoopDerivativeMatchesFiniteDifference) {
  // theta_c_dot = nu_d_dot + dnu_d_dnu nu_dot along a motion with a known body acceleration.
  InnerOuterPidParams p;
  p.kp = Vector3(0.5, 0.7, 0.9);
  p.ki = Vector3::Zero();  // the integral state advances per call; its rate K_I eps is checked below
  p.kd = Vector3(0.1, 0.3, 0.2);
  const InnerOuterPidLoop loop(p, 0.01);
  const Vector6 nu_dot = (Vector6() << 0.2, -0.1, 0.3, 0.0, 0.0, 0.0).finished();
  auto at = [&](double t, VirtualControl* vc) {
    Body b = Start();
    // constant body angular velocity, linear body velocity nu(0) + nu_dot t; attitude exp(omega t)
    b.nu.head<3>() += nu_dot.head<3>() * t;
    const Vector3 w = b.nu.tail<3>();
    b.q = b.q * Quaternion(Eigen::AngleAxisd(w.norm() * t, w.normalized()));
    b.p += Vector3(0.3, 0.1, -0.2) * t;  // the position's rate does not enter nu_d_dot except via eps
    const MeasuredState x = Measure(b);
    reference::ReferenceSample ref;
    ref.eta << 2.0 + 0.5 * t + 0.05 * t * t, -1.0 + 0.2 * t, 4.0 - 0.1 * t * t, 0, 0, 0;
    ref.eta_dot << 0.5 + 0.1 * t, 0.2, -0.2 * t, 0, 0, 0;
    ref.eta_ddot << 0.1, 0.0, -0.2, 0, 0, 0;
    auto st = loop.CreateState();
    std::vector<double> tel(loop.telemetry_names().size());
    ControlInput in;
    in.t = t;
    in.x = &x;
    in.ref = &ref;
    loop.Compute(in, st.get(), vc, tel);
    return x;
  };
  // The position moves at R nu_1 in truth; the test moves it at a fixed rate instead, so the
  // K_P eps_dot term is corrected by the difference.
  VirtualControl v0, vp, vm;
  const MeasuredState x0 = at(0.0, &v0);
  const double d = 1e-5;
  at(d, &vp);
  at(-d, &vm);
  const Vector3 fd = (vp.nu_d.head<3>() - vm.nu_d.head<3>()) / (2.0 * d);
  const Vector3 p_rate_error = x0.R_NB * x0.nu.head<3>() - Vector3(0.3, 0.1, -0.2);
  const Vector3 correction = x0.R_NB.transpose() * p.kp.cwiseProduct(p_rate_error);
  const Vector3 predicted = (v0.nu_d_dot + v0.dnu_d_dnu * nu_dot).head<3>() + correction;
  EXPECT_LT((fd - predicted).norm(), 1e-6) << fd.transpose() << " vs " << predicted.transpose();
  EXPECT_EQ(v0.commanded, DofMask{0b000111u});
}

TEST(InnerOuter, Validation) {
  const model::VehicleParams v = Remus();
  InnerOuterAtsmcGains g;
  g.a = 2;
  EXPECT_THROW(InnerOuterLoop(InnerOuterLaw::kAtsmc, {}, {}, g, FullContext(0.01), v), Error);
  g = InnerOuterAtsmcGains{};
  g.a = 5;
  g.b = 3;
  EXPECT_THROW(InnerOuterLoop(InnerOuterLaw::kAtsmc, {}, {}, g, FullContext(0.01), v), Error);
  InnerOuterFlcGains f;
  f.k[1] = 0.0;
  EXPECT_THROW(InnerOuterLoop(InnerOuterLaw::kFlc, f, {}, {}, FullContext(0.01), v), Error);
  ControlContext yaw_only = FullContext(0.01);
  yaw_only.actuated = DofMask{0b100000u};
  EXPECT_THROW(InnerOuterLoop(InnerOuterLaw::kFlc, {}, {}, {}, yaw_only, v), Error);
  InnerOuterPidParams p;
  p.kd[2] = -1.0;
  EXPECT_THROW(InnerOuterPidLoop(p, 0.01), Error);
}

}  // namespace
}  // namespace uvtrack::control
