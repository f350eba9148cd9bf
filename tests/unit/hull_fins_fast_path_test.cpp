// The precomputed and closed-form evaluations of the hull terms (model::HullConstants: the
// cross-flow strip sum from the strip points' moments) and of the fin-and-propeller actuation
// (cached columns, the allocation's precomputed least-norm map, its one-pass fixed point) against
// straightforward evaluations of the same equations written out here: the strip sum point by point
// (HullTerms, docs/vehicle_format.md), the fin forces from the header's equations and the
// allocation as a fixed-point iteration that factorizes G G^T at every call.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <variant>
#include <vector>

#include "uvtrack/actuation/fins_propeller.hpp"
#include "uvtrack/actuation/registry.hpp"
#include "uvtrack/model/dynamics.hpp"
#include "uvtrack/model/vehicle_model.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack {
namespace {

// ---- hull: the cross-flow strip sum point by point, and its exact derivatives ----

struct StripSum {
  double Y = 0.0, N = 0.0;        // right-hand-side force and moment
  double dY_dv = 0.0, dY_dr = 0.0, dN_dv = 0.0, dN_dr = 0.0;
};

StripSum CrossFlowByStrips(const model::HullTerms& h, double v, double r) {
  const double c = 0.5 * h.cf_gain * h.cf_density * h.cf_draft * h.cf_cd2d;
  const double dx = h.cf_length / h.cf_intervals;
  StripSum s;
  for (int i = 0; i <= h.cf_intervals; ++i) {
    const double x = -0.5 * h.cf_length + i * dx;
    const double u = v + x * r;
    s.Y -= c * std::abs(u) * u * dx;
    s.N -= c * x * std::abs(u) * u * dx;
    s.dY_dv -= 2.0 * c * std::abs(u) * dx;
    s.dY_dr -= 2.0 * c * std::abs(u) * x * dx;
    s.dN_dv -= 2.0 * c * x * std::abs(u) * dx;
    s.dN_dr -= 2.0 * c * x * std::abs(u) * x * dx;
  }
  return s;
}

model::HullTerms CrossFlowOnly(int intervals) {
  model::HullTerms h = scenario::LoadVehicle("remus100_full").params.hull;
  h.fade_dofs = DofMask::None();
  h.lift_drag = false;
  h.cf_intervals = intervals;
  return h;
}

TEST(HullFastPath, CrossFlowClosedFormEqualsTheStripSum) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  // 1001 intervals: beyond the closed form's range, summed point by point by the library too.
  for (int n : {1, 2, 3, 7, 20, 21, 100, 999, 1000, 1001}) {
    SCOPED_TRACE(n);
    const model::HullTerms h = CrossFlowOnly(n);
    const double dx = h.cf_length / n;
    std::vector<std::pair<double, double>> vr = {{0.0, 0.0}, {0.3, 0.0}, {-0.3, 0.0}, {0.0, 0.4}, {0.0, -0.4},
                                                 {1e-300, 1.0}, {1.0, 1e-300}};
    // The sign change on a strip point, at the ends and just beside them.
    for (int i : {0, 1, n / 2, n - 1, n}) {
      const double x = -0.5 * h.cf_length + i * dx;
      for (double r : {0.5, -0.7}) {
        vr.push_back({-x * r, r});
        vr.push_back({-x * r * (1 + 1e-12), r});
        vr.push_back({-x * r + 1e-9, r});
      }
    }
    for (int k = 0; k < 300; ++k) vr.push_back({U(rng), 1.5 * U(rng)});
    for (const auto& [v, r] : vr) {
      Vector6 nu;
      nu << 1.0 + U(rng), v, 0.2 * U(rng), 0.1 * U(rng), 0.1 * U(rng), r;
      const StripSum ref = CrossFlowByStrips(h, v, r);
      const Vector6 f = model::HullForce(h, Matrix6::Zero(), nu);  // left-hand side: -Y, -N
      const double scale_Y = 1.0 + std::abs(ref.Y) + 100.0 * (v * v + r * r);
      EXPECT_NEAR(f[1], -ref.Y, 1e-12 * scale_Y) << v << " " << r;
      EXPECT_NEAR(f[5], -ref.N, 1e-12 * scale_Y) << v << " " << r;
      EXPECT_EQ(f[0], 0.0);
      EXPECT_EQ(f[2], 0.0);
      const Matrix6 J = model::HullForceJacobian(h, Matrix6::Zero(), nu);
      const double scale_J = 1.0 + 200.0 * (std::abs(v) + std::abs(r));
      EXPECT_NEAR(J(1, 1), -ref.dY_dv, 1e-12 * scale_J) << v << " " << r;
      EXPECT_NEAR(J(1, 5), -ref.dY_dr, 1e-12 * scale_J) << v << " " << r;
      EXPECT_NEAR(J(5, 1), -ref.dN_dv, 1e-12 * scale_J) << v << " " << r;
      EXPECT_NEAR(J(5, 5), -ref.dN_dr, 1e-12 * scale_J) << v << " " << r;
    }
  }
}

TEST(HullFastPath, NonFiniteVelocitiesGiveNonFiniteForces) {
  const model::HullTerms h = CrossFlowOnly(20);
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    Vector6 a = Vector6::Zero(), b = Vector6::Zero();
    a[1] = bad;
    b[5] = bad;
    EXPECT_FALSE(model::HullForce(h, Matrix6::Zero(), a).allFinite());
    EXPECT_FALSE(model::HullForce(h, Matrix6::Zero(), b).allFinite());
  }
}

TEST(HullFastPath, TheModelsCachedConstantsGiveTheFreeFunctionsForce) {
  for (const char* name : {"remus100_full", "remus100_fins", "remus100"}) {
    SCOPED_TRACE(name);
    const model::VehicleParams p = scenario::LoadVehicle(name).params;
    const model::VehicleModel m(p);
    const model::HullConstants hc(p.hull, p.D_lin);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> U(-2.0, 2.0);
    for (int k = 0; k < 50; ++k) {
      Vector6 nu;
      for (int i = 0; i < 6; ++i) nu[i] = U(rng);
      EXPECT_EQ(model::DampingForce(p, hc, nu), model::DampingForce(p, nu));
      EXPECT_EQ(model::DampingForceJacobian(p, hc, nu), model::DampingForceJacobian(p, nu));
      const Matrix3 R = Matrix3::Identity();
      const Vector6 nu_c = (Vector6() << 0.1, -0.05, 0.0, 0.0, 0.0, 0.0).finished();
      // The model's bias force is the sum of the free functions.
      const Vector6 bias = model::CoriolisForce(m.M_RB(), nu) + model::AddedMassCoriolisForce(p, nu - nu_c) +
                           model::DampingForce(p, nu - nu_c) + model::RestoringForce(p, R);
      EXPECT_EQ(m.BiasForce(R, nu, nu - nu_c), bias);
    }
  }
}

// ---- fins and propeller: the forces from the header's equations ----

using actuation::FinSpec;
using actuation::FinsPropellerActuation;
using actuation::FinsPropellerSpec;

// with_flow_angle = false: the local flow angle left out (the allocation's straight-ahead model).
Vector6 ReferenceForce(const FinsPropellerActuation& a, double n, const std::vector<double>& delta,
                       const Vector6& nu_r, bool with_flow_angle = true) {
  const FinsPropellerSpec& s = a.spec();
  const auto& p = s.propeller;
  const Vector3 v = nu_r.head<3>(), w = nu_r.tail<3>();
  const double V_a = (1.0 - p.wake_fraction) * v.norm();
  const double D = p.diameter;
  double X_p, K_p;
  if (n > 0) {
    X_p = s.density * std::pow(D, 4) * (p.K_T0 * n * n + (p.K_Tmax - p.K_T0) / p.J_max * (V_a / D) * n);
    K_p = s.density * std::pow(D, 5) * (p.K_Q0 * n * n + (p.K_Qmax - p.K_Q0) / p.J_max * (V_a / D) * n);
  } else {
    X_p = s.density * std::pow(D, 4) * p.K_T0 * std::abs(n) * n;
    K_p = s.density * std::pow(D, 5) * p.K_Q0 * std::abs(n) * n;
  }
  Vector6 tau = Vector6::Zero();
  tau[0] = (1.0 - p.thrust_deduction) * X_p;
  tau.tail<3>() = p.position.cross(Vector3::UnitX()) * tau[0];
  tau[3] += p.roll_torque_factor * K_p;
  for (std::size_t i = 0; i < s.fins.size(); ++i) {
    const FinSpec& f = s.fins[i];
    const Vector3 ax = f.span_axis.normalized();
    const Vector3 vi = s.inflow == FinsPropellerSpec::Inflow::kLocal ? Vector3(v + w.cross(f.position)) : v;
    const Vector3 vp = vi - vi.dot(ax) * ax;
    const Vector3 chord = (Vector3::UnitX() - ax.x() * ax).normalized();
    const bool flow = s.force_directions == FinsPropellerSpec::ForceDirections::kFlow;
    const Vector3 e = flow && vp.squaredNorm() > 0 ? Vector3(vp.normalized()) : chord;
    double alpha = delta[i];
    if (with_flow_angle && s.inflow == FinsPropellerSpec::Inflow::kLocal && vp.squaredNorm() > 0) {
      alpha += std::atan2(vp.cross(chord).dot(ax), vp.dot(chord));
    }
    const double q = 0.5 * s.density * vp.squaredNorm();
    const double stall = f.stall_angle.value_or(std::numeric_limits<double>::infinity());
    const double L = q * f.area * f.lift_slope * std::clamp(alpha, -stall, stall);
    const double Dr = q * f.area * f.drag_factor.value_or(f.lift_slope) * alpha * alpha;
    const Vector3 F = L * ax.cross(e) - Dr * e;
    tau.head<3>() += F;
    tau.tail<3>() += f.position.cross(F);
  }
  for (int j = 0; j < 6; ++j) {
    if (!a.actuated().has(j)) tau[j] = 0.0;
  }
  return tau;
}

std::vector<FinsPropellerSpec> Specs() {
  std::vector<FinsPropellerSpec> out;
  for (const actuation::ActuationExample& e : actuation::ActuationExamples()) {
    if (std::holds_alternative<FinsPropellerSpec>(e.spec)) out.push_back(std::get<FinsPropellerSpec>(e.spec));
  }
  // The other force-direction mode of each (body <-> flow), and one fin off the x axis in the
  // cross layout (its drag makes a moment: the allocation must iterate).
  const std::size_t n = out.size();
  for (std::size_t i = 0; i < n; ++i) {
    FinsPropellerSpec s = out[i];
    s.force_directions = s.force_directions == FinsPropellerSpec::ForceDirections::kBody
                             ? FinsPropellerSpec::ForceDirections::kFlow
                             : FinsPropellerSpec::ForceDirections::kBody;
    out.push_back(s);
  }
  FinsPropellerSpec off = out[0];
  off.fins[1].position = Vector3(-0.8, 0.0, 0.1);
  off.propeller.position = Vector3(-0.7, 0.0, 0.02);
  out.push_back(off);
  return out;
}

TEST(FinsFastPath, ForceEqualsTheHeadersEquations) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (const FinsPropellerSpec& s : Specs()) {
    const FinsPropellerActuation a(s);
    SCOPED_TRACE(std::string(EnumName(s.force_directions)) + " " + std::string(EnumName(s.inflow)) + " " +
                 std::to_string(a.num_fins()));
    for (int k = 0; k < 200; ++k) {
      Vector6 nu;
      nu << 2.5 * (1.0 + U(rng)), 0.4 * U(rng), 0.4 * U(rng), 0.3 * U(rng), 0.3 * U(rng), 0.3 * U(rng);
      if (k % 10 == 0) nu.tail<5>().setZero();
      if (k % 25 == 0) nu.setZero();
      const double n = 25.4 * U(rng);
      std::vector<double> delta(static_cast<std::size_t>(a.num_fins()));
      for (double& d : delta) d = 0.26 * U(rng);
      std::vector<double> inputs(static_cast<std::size_t>(a.num_inputs()));
      const Vector6 got = a.Force(n, delta.data(), nu, inputs.data());
      const Vector6 ref = ReferenceForce(a, n, delta, nu);
      for (int j = 0; j < 6; ++j) EXPECT_NEAR(got[j], ref[j], 1e-12 * (1.0 + ref.cwiseAbs().maxCoeff())) << k << " " << j;
      // The inputs reproduce the force through the design-speed B where the flow is straight ahead there.
      if (k % 10 == 0 && nu[0] > 0.0 && s.inflow == FinsPropellerSpec::Inflow::kNone) {
        Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(inputs.data(), a.num_inputs());
        const Vector6 Bu = a.constraints().B * u;
        for (int j = 0; j < 6; ++j) EXPECT_NEAR(Bu[j], got[j], 1e-10 * (1.0 + got.cwiseAbs().maxCoeff())) << k << " " << j;
      }
    }
  }
}

// ---- the allocation as a plain fixed-point iteration with G G^T factorized at every call ----

struct RefAllocation {
  double n = 0.0;
  std::vector<double> delta;
  bool saturated = false;
};

RefAllocation ReferenceAllocate(const FinsPropellerActuation& a, const Vector6& tau, const Vector6& nu) {
  const FinsPropellerSpec& s = a.spec();
  const auto& p = s.propeller;
  const int k = a.num_fins();
  std::vector<int> rows = {4, 5};
  if (s.layout == FinsPropellerSpec::Layout::kX) rows.push_back(3);
  const int mr = static_cast<int>(rows.size());
  const double v_a = (1.0 - p.wake_fraction) * nu.head<3>().norm();
  const double u_alloc = std::max(nu[0], s.allocation_floor_speed);
  const double n_max = p.n_max_rpm / 60.0;
  // Unit lift and drag forces per fin at straight-ahead flow u: the force with one fin deflected,
  // without a local flow angle (at u < 0 it would be pi: the allocation predicts with delta alone).
  auto fin_force = [&](double u, int i, double d) {
    std::vector<double> delta(static_cast<std::size_t>(k), 0.0);
    delta[static_cast<std::size_t>(i)] = d;
    return Vector6(ReferenceForce(a, 0.0, delta, (Vector6() << u, 0, 0, 0, 0, 0).finished(), false));
  };
  Eigen::MatrixXd G(mr, k);
  std::vector<Vector6> lift(static_cast<std::size_t>(k)), drag(static_cast<std::size_t>(k));  // per rad, per rad^2
  for (int i = 0; i < k; ++i) {
    const Vector6 plus = fin_force(u_alloc, i, 1e-3), minus = fin_force(u_alloc, i, -1e-3);
    const Vector6 l = (plus - minus) / 2e-3;  // linear in delta (no stall at 1e-3 rad)
    for (int r = 0; r < mr; ++r) G(r, i) = l[rows[static_cast<std::size_t>(r)]];
    const Vector6 pt = fin_force(nu[0], i, 1e-3), mt = fin_force(nu[0], i, -1e-3);
    lift[static_cast<std::size_t>(i)] = (pt - mt) / 2e-3;
    drag[static_cast<std::size_t>(i)] = (pt + mt) / 2e-6;
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(G * G.transpose());
  RefAllocation out;
  out.delta.assign(static_cast<std::size_t>(k), 0.0);
  bool fin_clipped = false, n_clipped = false;
  for (int it = 0; it < 200; ++it) {
    // The propeller alone (fins at zero angle and no flow angle make nothing; nu is straight ahead).
    const Vector6 known = ReferenceForce(a, out.n, std::vector<double>(static_cast<std::size_t>(k), 0.0), nu, false);
    Eigen::VectorXd m(mr);
    for (int r = 0; r < mr; ++r) {
      const int row = rows[static_cast<std::size_t>(r)];
      double x = known[row];
      for (int i = 0; i < k; ++i) x += drag[static_cast<std::size_t>(i)][row] * out.delta[i] * out.delta[i];
      m[r] = tau[row] - x;
    }
    const Eigen::VectorXd d = G.transpose() * ldlt.solve(m);
    fin_clipped = false;
    double x_fins = 0.0;
    for (int i = 0; i < k; ++i) {
      const FinSpec& f = s.fins[static_cast<std::size_t>(i)];
      const double lim = std::min(f.max_angle, f.stall_angle.value_or(std::numeric_limits<double>::infinity()));
      if (std::abs(d[i]) > lim) fin_clipped = true;
      out.delta[static_cast<std::size_t>(i)] = std::clamp(d[i], -lim, lim);
      const double di = out.delta[static_cast<std::size_t>(i)];
      x_fins += lift[static_cast<std::size_t>(i)][0] * di + drag[static_cast<std::size_t>(i)][0] * di * di;
    }
    const double n_u = a.InvertThrust((tau[0] - x_fins) / (1.0 - p.thrust_deduction), v_a);
    n_clipped = std::abs(n_u) > n_max;
    out.n = std::clamp(n_u, -n_max, n_max);
  }
  out.saturated = fin_clipped || n_clipped;
  return out;
}

TEST(FinsFastPath, AllocationEqualsAPlainFixedPointIteration) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (const FinsPropellerSpec& s : Specs()) {
    const FinsPropellerActuation a(s);
    SCOPED_TRACE(std::string(EnumName(s.force_directions)) + " " + std::string(EnumName(s.inflow)) + " " +
                 std::to_string(a.num_fins()));
    for (int k = 0; k < 100; ++k) {
      Vector6 nu = Vector6::Zero();
      nu[0] = k % 20 == 0 ? 0.2 : 2.5 * (1.0 + U(rng));
      if (k % 7 == 0) nu[0] = -0.3;  // astern: flow-aligned forces turn round
      Vector6 tau;
      tau << 40.0 * U(rng), 0.0, 0.0, 0.3 * U(rng), 6.0 * U(rng), 4.0 * U(rng);
      if (k % 3 == 0) tau *= 0.2;
      FinsPropellerActuation::Allocation al;
      a.Allocate(tau, nu, &al);
      const RefAllocation ref = ReferenceAllocate(a, tau, nu);
      // The reference's unit forces are central differences of a quadratic: exact to ~1e-10.
      EXPECT_NEAR(al.n, ref.n, 1e-7 * (1.0 + std::abs(ref.n))) << k;
      for (int i = 0; i < a.num_fins(); ++i) EXPECT_NEAR(al.delta[i], ref.delta[i], 1e-8) << k << " fin " << i;
      EXPECT_EQ(al.saturated, ref.saturated || nu[0] < s.allocation_floor_speed) << k;
      std::vector<double> delta(al.delta.begin(), al.delta.begin() + a.num_fins());
      const Vector6 applied = ReferenceForce(a, al.n, delta, nu);
      for (int j = 0; j < 6; ++j) EXPECT_NEAR(al.expected[j], applied[j], 1e-12 * (1.0 + applied.cwiseAbs().maxCoeff()));
    }
  }
}

}  // namespace
}  // namespace uvtrack
