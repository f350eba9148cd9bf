// The optional hull terms (model::HullTerms, damping.hull of the vehicle format) and the vehicle
// remus100_full, checked against Fossen's reference model written out here independently from
// its published equations (Python Vehicle Simulator remus100.py and lib/gnc.py, commit
// c717e073d7a8: m2c, forceLiftDrag/coeffLiftDrag, crossFlowDrag, gvect), and against closed forms
// derived by hand (docs/vehicles/remus100.md section 6).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "uvtrack/common/error.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/model/dynamics.hpp"
#include "uvtrack/model/perturbation.hpp"
#include "uvtrack/model/vehicle_model.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack {
namespace {

constexpr double kPi = 3.14159265358979323846;

Matrix3 S(const Vector3& a) {
  Matrix3 m;
  m << 0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0;
  return m;
}

// ---- Fossen's remus100 (PVS) from its inputs, as its dynamics() evaluates nu_dot (no current,
// no control force). Written from the equations, not from uvtrack's code.
struct PvsRemus {
  double rho = 1026, g = 9.81, L = 1.6, diam = 0.19;
  double a = 0.8, b = 0.095;
  double m = 0, W = 0;
  Matrix6 MRB, MA, M;
  double S_area = 0.7 * 1.6 * 0.19;
  double CD_0 = 0;
  Vector3 r_bg{0, 0, 0.02};
  Vector6 Dlin;

  PvsRemus() {
    m = 4.0 / 3.0 * kPi * rho * a * b * b;
    const double Ix = 0.4 * m * b * b, Iy = 0.2 * m * (a * a + b * b);
    Matrix6 MRB_CG = Matrix6::Zero();
    MRB_CG.diagonal() << m, m, m, Ix, Iy, Iy;
    Matrix6 H = Matrix6::Identity();  // Hmtrx(r): [I, S(r)^T; 0, I]
    H.topRightCorner<3, 3>() = S(r_bg).transpose();
    MRB = H.transpose() * MRB_CG * H;
    W = m * g;
    const double e = std::sqrt(1 - (b / a) * (b / a));
    const double lg = std::log((1 + e) / (1 - e));
    const double alpha0 = 2 * (1 - e * e) / std::pow(e, 3) * (0.5 * lg - e);
    const double beta0 = 1 / (e * e) - (1 - e * e) / (2 * std::pow(e, 3)) * lg;
    const double k1 = alpha0 / (2 - alpha0), k2 = beta0 / (2 - beta0);
    const double kp = std::pow(e, 4) * (beta0 - alpha0) / ((2 - e * e) * (2 * e * e - (2 - e * e) * (beta0 - alpha0)));
    MA = Matrix6::Zero();
    MA.diagonal() << m * k1, m * k2, m * k2, 0.3 * Ix, kp * Iy, kp * Iy;
    M = MRB + MA;
    CD_0 = 0.42 * kPi * b * b / S_area;
    const double w_roll = std::sqrt(W * r_bg[2] / M(3, 3)), w_pitch = std::sqrt(W * r_bg[2] / M(4, 4));
    Dlin << M(0, 0) / 20, M(1, 1) / 20, M(2, 2) / 20, M(3, 3) * 2 * 0.3 * w_roll, M(4, 4) * 2 * 0.8 * w_pitch,
        M(5, 5) / 1;
  }

  static Matrix6 m2c(const Matrix6& Mm, const Vector6& nu) {
    const Matrix6 Ms = 0.5 * (Mm + Mm.transpose());
    const Vector3 d1 = Ms.topLeftCorner<3, 3>() * nu.head<3>() + Ms.topRightCorner<3, 3>() * nu.tail<3>();
    const Vector3 d2 = Ms.bottomLeftCorner<3, 3>() * nu.head<3>() + Ms.bottomRightCorner<3, 3>() * nu.tail<3>();
    Matrix6 C = Matrix6::Zero();
    C.topRightCorner<3, 3>() = -S(d1);
    C.bottomLeftCorner<3, 3>() = -S(d1);
    C.bottomRightCorner<3, 3>() = -S(d2);
    return C;
  }

  Vector6 LiftDrag(double alpha, double U_r) const {
    const double e = 0.7, AR = diam * diam / S_area;
    const double CL_alpha = kPi * AR / (1 + std::sqrt(1 + (AR / 2) * (AR / 2)));
    const double CL = CL_alpha * alpha;
    const double CD = CD_0 + CL * CL / (kPi * e * AR);
    const double F_drag = 0.5 * rho * U_r * U_r * S_area * CD, F_lift = 0.5 * rho * U_r * U_r * S_area * CL;
    Vector6 t = Vector6::Zero();
    t[0] = std::cos(alpha) * (-F_drag) - std::sin(alpha) * (-F_lift);
    t[2] = std::sin(alpha) * (-F_drag) + std::cos(alpha) * (-F_lift);
    return t;
  }

  Vector6 CrossFlow(const Vector6& nu_r) const {
    const double Cd_2D = 1.2108 + (0.5 - 0.4933) / (0.5585 - 0.4933) * (1.0836 - 1.2108);  // Hoerner(B = T)
    const double dx = L / 20;
    double Yh = 0, Nh = 0, xL = -L / 2;
    for (int i = 0; i <= 20; ++i) {
      const double Ucf = std::abs(nu_r[1] + xL * nu_r[5]) * (nu_r[1] + xL * nu_r[5]);
      Yh -= 0.5 * rho * diam * Cd_2D * Ucf * dx;
      Nh -= 0.5 * rho * diam * Cd_2D * xL * Ucf * dx;
      xL += dx;
    }
    Vector6 t = Vector6::Zero();
    t[1] = Yh;
    t[5] = Nh;
    return t;
  }

  Vector6 gvect(double phi, double theta) const {
    const double sth = std::sin(theta), cth = std::cos(theta), sphi = std::sin(phi);
    Vector6 gv;  // W = B, r_bb = 0
    gv << 0, 0, 0, r_bg[2] * W * cth * sphi, r_bg[2] * W * sth, 0;
    return gv;
  }

  Vector6 NuDot(double phi, double theta, const Vector6& nu) const {
    const double alpha = std::atan2(nu[2], nu[0]);
    const double U_r = nu.head<3>().norm();
    Matrix6 CA = m2c(MA, nu);
    CA(4, 0) = CA(0, 4) = CA(4, 2) = CA(2, 4) = 0;
    CA(5, 0) = CA(0, 5) = CA(5, 1) = CA(1, 5) = 0;
    const Matrix6 C = m2c(MRB, nu) + CA;
    Matrix6 D = Matrix6::Zero();
    D.diagonal() = Dlin;
    D(0, 0) *= std::exp(-3 * U_r);
    D(1, 1) *= std::exp(-3 * U_r);
    const Vector6 tau_sum = LiftDrag(alpha, U_r) + CrossFlow(nu) - (C + D) * nu - gvect(phi, theta);
    return M.inverse() * tau_sum;
  }
};

TEST(Remus100Full, AccelerationEqualsFossensReferenceModel) {
  const model::VehicleModel v(scenario::LoadVehicle("remus100_full").params);
  const PvsRemus pvs;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    Vector6 nu;
    nu << 2.5 * (0.2 + 0.8 * std::abs(U(rng))), 0.4 * U(rng), 0.4 * U(rng), 0.5 * U(rng), 0.3 * U(rng), 0.4 * U(rng);
    if (k % 10 == 0) nu[0] = -nu[0];  // also astern (alpha near pi)
    const double phi = 0.3 * U(rng), theta = 0.3 * U(rng), psi = kPi * U(rng);
    const Matrix3 R = math::RotationFromEuler(phi, theta, psi);
    const Vector6 ours = v.Acceleration(R, nu, Vector6::Zero(), Vector6::Zero(), Vector6::Zero());
    const Vector6 ref = pvs.NuDot(phi, theta, nu);
    // The vehicle file holds the derived inputs to six significant digits.
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(ours[i], ref[i], 2e-5 * (1.0 + ref.cwiseAbs().maxCoeff())) << "DOF " << i << " at sample " << k;
    }
  }
}

model::VehicleParams HullOnly() {
  model::VehicleParams p = scenario::LoadVehicle("remus100_full").params;
  return p;
}

TEST(HullTerms, CrossFlowEqualsTheHandDerivedClosedForm) {
  // For |v| >= 0.8 |r| every strip has the sign of v, and sum (v + x r)^2 dx = 1.68 v^2 +
  // 0.39424 r^2 (sum x dx = 0, sum x^2 dx = 0.08^3 * 770 = 0.39424), sum x (v + x r)^2 dx =
  // 0.78848 v r (docs/vehicles/remus100.md section 4 item 3, section 6).
  model::HullTerms h = HullOnly().hull;
  h.fade_dofs = DofMask::None();
  h.lift_drag = false;
  const double c = 0.5 * 1026 * 0.19 * 1.19773;
  for (const auto& vr : {std::pair{0.5, 0.3}, std::pair{-0.4, 0.2}, std::pair{0.3, -0.375}}) {
    const double v = vr.first, r = vr.second;
    Vector6 nu = Vector6::Zero();
    nu[0] = 1.5;
    nu[1] = v;
    nu[5] = r;
    const Vector6 f = model::HullForce(h, Matrix6::Zero(), nu);  // left-hand side: minus the force
    const double sg = v > 0 ? 1.0 : -1.0;
    EXPECT_NEAR(f[1], c * sg * (1.68 * v * v + 0.39424 * r * r), 1e-9);
    EXPECT_NEAR(f[5], c * sg * 0.78848 * v * r, 1e-9);
    EXPECT_EQ(f[0], 0.0);
    EXPECT_EQ(f[2], 0.0);
  }
  // Pure sway and pure yaw give the constant-coefficient remus100's D_quad entries.
  Vector6 sway = Vector6::Zero();
  sway[1] = 0.5;
  EXPECT_NEAR(model::HullForce(h, Matrix6::Zero(), sway)[1], 196.128 * 0.25, 2e-3);
  Vector6 yaw = Vector6::Zero();
  yaw[5] = 0.4;
  EXPECT_NEAR(model::HullForce(h, Matrix6::Zero(), yaw)[5], 28.9298 * 0.16, 1e-3);
}

TEST(HullTerms, LiftDragAtSmallAngleMatchesTheLinearizedHeaveTerm) {
  model::HullTerms h = HullOnly().hull;
  h.fade_dofs = DofMask::None();
  h.cross_flow = false;
  // u = 2, w = 0.02: alpha = 0.01 rad. The constant-coefficient remus100 uses the small-angle
  // forms X = -6.10891 |u| u, Z = -35.1468 |u| w; the full form differs by O(alpha^2).
  Vector6 nu = Vector6::Zero();
  nu[0] = 2.0;
  nu[2] = 0.02;
  const Vector6 f = model::HullForce(h, Matrix6::Zero(), nu);
  EXPECT_NEAR(f[0], 6.10891 * 4.0, 6.10891 * 4.0 * 2e-3);
  EXPECT_NEAR(f[2], 35.1468 * 2.0 * 0.02, 35.1468 * 0.04 * 2e-3);
  // Lift does no work: the power of the lift/drag force is minus the drag's, F_D |(u, w)| U_r ...
  // and never positive.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (int k = 0; k < 500; ++k) {
    Vector6 n;
    for (int i = 0; i < 6; ++i) n[i] = U(rng);
    EXPECT_GE(n.dot(model::HullForce(HullOnly().hull, HullOnly().D_lin, n)), -1e-12);
  }
}

TEST(HullTerms, FadeTakesTheLinearDampingAwayAtSpeed) {
  model::HullTerms h;
  h.fade_dofs.set(0);
  h.fade_dofs.set(1);
  h.fade_rate = 3.0;
  Matrix6 D = Matrix6::Zero();
  D.diagonal() << 1.59341, 3.02335, 3.02335, 0.588519, 10.7873, 7.45398;
  Vector6 nu = Vector6::Zero();
  nu << 2.5, 0.1, 0.0, 0.0, 0.0, 0.2;
  const double U = std::sqrt(2.5 * 2.5 + 0.01);
  const Vector6 lost = model::HullForce(h, D, nu);
  EXPECT_NEAR(D(0, 0) * nu[0] + lost[0], D(0, 0) * std::exp(-3 * U) * nu[0], 1e-12);
  EXPECT_NEAR(D(1, 1) * nu[1] + lost[1], D(1, 1) * std::exp(-3 * U) * nu[1], 1e-12);
  EXPECT_EQ(lost[5], 0.0);  // yaw not listed
  // At rest nothing is taken off.
  EXPECT_EQ(model::HullForce(h, D, Vector6::Zero()).norm(), 0.0);
}

TEST(HullTerms, JacobianMatchesCentralDifferencesAndIsFiniteAtTheSingularPoints) {
  const model::VehicleParams p = HullOnly();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (int k = 0; k < 100; ++k) {
    Vector6 nu;
    for (int i = 0; i < 6; ++i) nu[i] = U(rng);
    const Matrix6 J = model::HullForceJacobian(p.hull, p.D_lin, nu);
    for (int j = 0; j < 6; ++j) {
      const double hstep = 1e-6;
      Vector6 a = nu, b = nu;
      a[j] += hstep;
      b[j] -= hstep;
      const Vector6 fd = (model::HullForce(p.hull, p.D_lin, a) - model::HullForce(p.hull, p.D_lin, b)) / (2 * hstep);
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(J(i, j), fd[i], 1e-5 * (1.0 + std::abs(fd[i]))) << i << "," << j;
    }
  }
  // At rest and on the alpha singularity (u = w = 0) the Jacobian is finite.
  Vector6 sway = Vector6::Zero();
  sway[1] = 0.3;
  EXPECT_TRUE(model::HullForceJacobian(p.hull, p.D_lin, Vector6::Zero()).allFinite());
  EXPECT_TRUE(model::HullForceJacobian(p.hull, p.D_lin, sway).allFinite());
}

TEST(HullTerms, PerturbationScalesTheLiftDragAndCrossFlowForces) {
  const model::VehicleParams p = HullOnly();
  model::PerturbationSpec spec;
  spec.fraction = 0.2;
  spec.parameters = {"damping.hull"};
  model::PerturbationFactors factors;
  const model::VehicleParams q = model::PerturbVehicle(p, spec, 5, &factors);
  ASSERT_EQ(factors.size(), 2u);
  EXPECT_EQ(factors[0].first, "damping.hull.lift_drag");
  EXPECT_EQ(factors[1].first, "damping.hull.cross_flow");
  Vector6 nu = Vector6::Zero();
  nu[0] = 2.0;
  nu[1] = 0.3;
  model::HullTerms only_ld = p.hull, only_cf = p.hull;
  only_ld.fade_dofs = only_cf.fade_dofs = DofMask::None();
  only_ld.cross_flow = false;
  only_cf.lift_drag = false;
  model::HullTerms q_ld = q.hull, q_cf = q.hull;
  q_ld.fade_dofs = q_cf.fade_dofs = DofMask::None();
  q_ld.cross_flow = false;
  q_cf.lift_drag = false;
  EXPECT_NEAR(model::HullForce(q_ld, p.D_lin, nu)[0], factors[0].second * model::HullForce(only_ld, p.D_lin, nu)[0], 1e-9);
  EXPECT_NEAR(model::HullForce(q_cf, p.D_lin, nu)[1], factors[1].second * model::HullForce(only_cf, p.D_lin, nu)[1], 1e-9);
}

TEST(HullTerms, TheLibraryRefusesUnusableHullTermsBuiltInCode) {
  model::VehicleParams p = HullOnly();
  p.hull.cf_intervals = 0;  // would divide by zero in the strip sum
  p.hull.ld_area = -0.2;
  const auto issues = model::CheckVehicleParams(p);
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].key, "damping.hull.lift_drag.area");
  EXPECT_EQ(issues[1].key, "damping.hull.cross_flow.intervals");
  EXPECT_THROW(model::VehicleModel{p}, Error);
}

TEST(HullTerms, BadValuesAreRefusedAtTheirKey) {
  const std::string base = R"(name: hull_bad
description: "x"
sources: {S: "s"}
rigid_body: {mass: 10, inertia: [1, 1, 1]}
restoring: {weight: 98.1, buoyancy: 98.1}
added_mass: [1, 1, 1, 0.1, 0.1, 0.1]
damping:
  linear: [1, 1, 1, 1, 1, 1]
  hull:
)";
  const std::string prov = "provenance: {rigid_body.mass: s, rigid_body.inertia: s, restoring: s, added_mass: s, damping: s}\n";
  struct Case {
    std::string hull;
    std::string key;
  };
  for (const Case& c : {Case{"    cross_flow: {density: 1026, length: 1.6, draft: 0.19, cd_2d: 1.2, intervals: 0}\n",
                             "damping.hull.cross_flow.intervals"},
                        Case{"    lift_drag: {density: 1026, span: -1, area: 0.2, cd0: 0.05, oswald: 0.7}\n",
                             "damping.hull.lift_drag.span"},
                        Case{"    linear_fade: {dofs: [surge, swim], rate: 3}\n", "damping.hull.linear_fade.dofs[1]"},
                        Case{"    linear_fade: {dofs: [surge], rate: -1}\n", "damping.hull.linear_fade.rate"},
                        Case{"    cross_flow: {density: 1026, length: 1.6, draft: 0.19, cd_2d: 1.2}\n",
                             "damping.hull.cross_flow.intervals"},
                        Case{"    lift_drag: {density: 1026, span: 0.2, area: 0.2, cd0: 0.05, oswald: 0.7, cl: 1}\n",
                             "damping.hull.lift_drag.cl"}}) {
    try {
      scenario::LoadVehicleFromText(base + c.hull + prov, "hull_bad.yaml", "hull_bad");
      ADD_FAILURE() << "accepted: " << c.hull;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace uvtrack
