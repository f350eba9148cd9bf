#include "uvtrack/model/dynamics.hpp"

#include <cmath>
#include <cstdint>

#include "uvtrack/math/dual.hpp"
#include "uvtrack/math/rotations.hpp"

namespace uvtrack::model {

using math::Skew;

Matrix6 RigidBodyMassMatrix(double mass, const Matrix3& inertia_CO, const Vector3& r_g) {
  Matrix6 M = Matrix6::Zero();
  M.topLeftCorner<3, 3>() = mass * Matrix3::Identity();
  M.topRightCorner<3, 3>() = -mass * Skew(r_g);
  M.bottomLeftCorner<3, 3>() = mass * Skew(r_g);
  M.bottomRightCorner<3, 3>() = inertia_CO;
  return M;
}

Matrix6 RigidBodyMassMatrix(const VehicleParams& p) {
  if (!p.M_RB_override.isZero(0.0)) return p.M_RB_override;
  return RigidBodyMassMatrix(p.mass, p.inertia, p.r_g);
}

Vector6 CoriolisForce(const Matrix6& M, const Vector6& nu) {
  const Vector3 n1 = nu.head<3>();
  const Vector3 n2 = nu.tail<3>();
  const Vector3 a = M.topLeftCorner<3, 3>() * n1 + M.topRightCorner<3, 3>() * n2;
  const Vector3 b = M.bottomLeftCorner<3, 3>() * n1 + M.bottomRightCorner<3, 3>() * n2;
  Vector6 f;
  // C nu = [-S(a) n2; -S(a) n1 - S(b) n2] = [n2 x a; n1 x a + n2 x b]
  f.head<3>() = n2.cross(a);
  f.tail<3>() = n1.cross(a) + n2.cross(b);
  return f;
}

Matrix6 CoriolisMatrix(const Matrix6& M, const Vector6& nu) {
  const Vector3 n1 = nu.head<3>();
  const Vector3 n2 = nu.tail<3>();
  const Vector3 a = M.topLeftCorner<3, 3>() * n1 + M.topRightCorner<3, 3>() * n2;
  const Vector3 b = M.bottomLeftCorner<3, 3>() * n1 + M.bottomRightCorner<3, 3>() * n2;
  Matrix6 C = Matrix6::Zero();
  C.topRightCorner<3, 3>() = -Skew(a);
  C.bottomLeftCorner<3, 3>() = -Skew(a);
  C.bottomRightCorner<3, 3>() = -Skew(b);
  return C;
}

namespace {

// Fossen remus100.m: C_A(5,1), C_A(1,5), C_A(5,3), C_A(3,5), C_A(6,1), C_A(1,6),
// C_A(6,2), C_A(2,6) = 0 (1-based). The pairs are skew, so nu' C nu = 0 still holds.
void ZeroMunkEntries(Matrix6* C) {
  Matrix6& c = *C;
  c(4, 0) = c(0, 4) = 0.0;
  c(4, 2) = c(2, 4) = 0.0;
  c(5, 0) = c(0, 5) = 0.0;
  c(5, 1) = c(1, 5) = 0.0;
}

// sign(x) with sign(0) = 0: the derivative of |x| used at (and away from) its kink.
double Sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

// The value of a double or of a dual number (branches and the cross-flow split use values only).
double Value(double x) { return x; }
template <int N>
double Value(const math::Dual<N>& x) {
  return x.v;
}

// Sum over i = 0 .. k-1 of (2 i - n)^p for p = 0..3, exactly (integers; |result| < 2^53 for
// n <= 1000, k <= n + 1). With Faulhaber's F_q = sum i^q: F_0 = k, F_1 = k(k-1)/2,
// F_2 = k(k-1)(2k-1)/6, F_3 = F_1^2, and (2i - n)^p expanded binomially.
void CentredPowerSums(std::int64_t n, std::int64_t k, std::int64_t G[4]) {
  const std::int64_t F0 = k, F1 = k * (k - 1) / 2, F2 = k * (k - 1) * (2 * k - 1) / 6, F3 = F1 * F1;
  G[0] = F0;
  G[1] = 2 * F1 - n * F0;
  G[2] = 4 * F2 - 4 * n * F1 + n * n * F0;
  G[3] = 8 * F3 - 12 * n * F2 + 6 * n * n * F1 - n * n * n * F0;
}

// The optional hull terms (HullTerms, through their constants HullConstants) as a left-hand-side
// force, accumulated into f. Written once for a scalar T: double for the force, math::Dual<6>
// seeded with nu_r for its exact Jacobian. Where a term has no derivative (U_r at rest, alpha at
// u_r = w_r = 0) the inner function is held constant (zero derivative), the convention of
// sign(0) = 0 used for |x| elsewhere.
template <class T>
void AddHullForce(const HullConstants& h, const T* x, T* f) {
  using std::abs;
  using std::atan;
  using std::atan2;
  using std::exp;
  using std::sqrt;
  const T U2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
  if (h.fade) {
    const T U = U2 > T(0.0) ? sqrt(U2) : T(0.0);
    const T lost = 1.0 - exp(-h.fade_rate * U);  // D_ii (1 - exp(-k U)) is taken off D_ii
    for (int j = 0; j < h.num_faded; ++j) {
      const int i = h.faded[j];
      f[i] = f[i] - h.fade_D[i] * lost * x[i];
    }
  }
  if (h.lift_drag) {
    // alpha = atan2(w_r, u_r), computed as atan(w_r / u_r) where u_r >= |w_r| (the same angle to
    // rounding, and the same derivative, at half the cost of atan2); cos(alpha) = u_r / |(u_r, w_r)|,
    // sin(alpha) = w_r / |(u_r, w_r)| (no trigonometric calls for the rotation to body axes).
    // At u_r = w_r = 0: alpha = 0.
    const T uw2 = x[0] * x[0] + x[2] * x[2];
    T alpha(0.0), ca(1.0), sa(0.0);
    if (uw2 > T(0.0)) {
      alpha = x[0] >= abs(x[2]) ? atan(x[2] / x[0]) : atan2(x[2], x[0]);
      const T inv = 1.0 / sqrt(uw2);
      ca = x[0] * inv;
      sa = x[2] * inv;
    }
    const T CL = h.cl_alpha * alpha;
    const T CD = h.ld_cd0 + CL * CL * h.cd_induced;  // CD_0 + CL^2 / (pi e AR)
    const T qS = h.ld_qS * U2;                       // 1/2 rho S U_r^2 (times the gain)
    const T F_D = qS * CD;
    const T F_L = qS * CL;
    f[0] = f[0] - (-ca * F_D + sa * F_L);  // right-hand-side X moved to the left
    f[2] = f[2] - (-sa * F_D - ca * F_L);  // right-hand-side Z moved to the left
  }
  if (h.cross_flow && !h.cf_closed_form) {
    // The strip sum of HullTerms point by point (its definition; intervals outside the range
    // CheckVehicleParams accepts, where the integer moments below are not exact).
    T Y(0.0), N(0.0);
    for (int i = 0; i <= h.cf_intervals; ++i) {
      const double xi = -0.5 * h.cf_length + i * h.cf_dx;
      const T s = x[1] + xi * x[5];
      const T drag = h.cf_c * h.cf_dx * abs(s) * s;
      Y = Y - drag;
      N = N - xi * drag;
    }
    f[1] = f[1] - Y;
    f[5] = f[5] - N;
  } else if (h.cross_flow) {
    // The same strip sum in closed form. With s_i = v_r + x_i r and x_i = (2 i - n) dx / 2:
    //   sum |s_i| s_i dx = (sum over the points with s_i > 0 of s_i^2 dx) - (over s_i < 0),
    // and over any set of points sum s^2 dx = v^2 m_0 + 2 v r m_1 + r^2 m_2 and
    // sum x s^2 dx = v^2 m_1 + 2 v r m_2 + r^2 m_3 with the moments m_p = sum x_i^p dx. s_i is
    // linear in x_i, so its sign changes once, at x* = -v_r / r: the first k points (x_i < x*)
    // have the sign -sign(r), the others sign(r); for r = 0 all have sign(v_r) (k = 0). Hence
    //   sum |s| s dx = sigma (Q(all points) - 2 Q(first k)),  sigma = sign(r), or sign(v_r) at r = 0,
    // Q linear in the moments, whose combination "all - 2 first k" is an exact integer times
    // dx (dx/2)^p. A point with s_i = 0 adds nothing to either side, so it does not matter on
    // which side a point at x* (to rounding) is counted. The Jacobian follows exactly: d/dv_r of
    // the polynomial is 2 sum |s_i| dx, d/dr is 2 sum |s_i| x_i dx (sigma, k are held constant).
    const T& v = x[1];
    const T& r = x[5];
    const double vv = Value(v), rv = Value(r);
    const std::int64_t n = h.cf_intervals;
    std::int64_t k = 0;
    double sigma = Sign(vv);
    if (rv != 0.0) {
      sigma = rv > 0.0 ? 1.0 : -1.0;
      // x_i < x*  <=>  i < t = n/2 - v_r / (r dx):  k = ceil(t) clamped to [0, n + 1].
      const double t = 0.5 * h.cf_intervals - vv / (rv * h.cf_dx);
      if (t > static_cast<double>(n)) {
        k = n + 1;
      } else if (t > 0.0) {  // (false for NaN: k = 0, and the NaN reaches the force through r)
        k = static_cast<std::int64_t>(t);                 // ceil(t) for 0 < t <= n, without a call
        if (static_cast<double>(k) < t) ++k;
      }
    }
    std::int64_t G[4];
    CentredPowerSums(n, k, G);
    double m[4];
    for (int p = 0; p < 4; ++p) m[p] = h.cf_weight[p] * static_cast<double>(h.cf_total[p] - 2 * G[p]);
    const T v2 = v * v, vr2 = 2.0 * (v * r), r2 = r * r;
    const double cs = h.cf_c * sigma;
    f[1] = f[1] + cs * (v2 * m[0] + vr2 * m[1] + r2 * m[2]);  // -Y, Y = -c sum |s| s dx
    f[5] = f[5] + cs * (v2 * m[1] + vr2 * m[2] + r2 * m[3]);  // -N, N = -c sum x |s| s dx
  }
}

}  // namespace

HullConstants::HullConstants(const HullTerms& h, const Matrix6& D_lin) {
  constexpr double kPi = 3.14159265358979323846;
  fade = h.fade_dofs.bits != 0u;
  if (fade) {
    fade_rate = h.fade_rate;
    for (int i = 0; i < 6; ++i) {
      fade_D[i] = D_lin(i, i);
      if (h.fade_dofs.has(i)) faded[num_faded++] = i;
    }
  }
  lift_drag = h.lift_drag;
  if (lift_drag) {
    const double AR = h.ld_span * h.ld_span / h.ld_area;
    cl_alpha = kPi * AR / (1.0 + std::sqrt(1.0 + 0.25 * AR * AR));
    cd_induced = 1.0 / (kPi * h.ld_oswald * AR);
    ld_cd0 = h.ld_cd0;
    ld_qS = 0.5 * h.ld_gain * h.ld_density * h.ld_area;
  }
  cross_flow = h.cross_flow;
  if (cross_flow) {
    cf_intervals = h.cf_intervals;
    cf_length = h.cf_length;
    cf_c = 0.5 * h.cf_gain * h.cf_density * h.cf_draft * h.cf_cd2d;
    cf_dx = h.cf_length / h.cf_intervals;
    cf_closed_form = h.cf_intervals >= 1 && h.cf_intervals <= kMaxClosedFormIntervals;
  }
  if (cf_closed_form) {
    std::int64_t G[4];
    CentredPowerSums(cf_intervals, cf_intervals + 1, G);
    for (int p = 0; p < 4; ++p) {
      cf_total[p] = G[p];
      cf_weight[p] = cf_dx * std::pow(0.5 * cf_dx, p);  // sum x_i^p dx = dx (dx/2)^p sum (2 i - n)^p
    }
  }
}

Vector6 HullForce(const HullConstants& h, const Vector6& nu_r) {
  double f[6] = {0, 0, 0, 0, 0, 0};
  AddHullForce(h, nu_r.data(), f);
  return Vector6(f[0], f[1], f[2], f[3], f[4], f[5]);
}

Vector6 HullForce(const HullTerms& h, const Matrix6& D_lin, const Vector6& nu_r) {
  return HullForce(HullConstants(h, D_lin), nu_r);
}

Matrix6 HullForceJacobian(const HullConstants& h, const Vector6& nu_r) {
  using D6 = math::Dual<6>;
  D6 x[6], f[6];
  for (int i = 0; i < 6; ++i) {
    x[i] = D6::Variable(nu_r[i], i);
    f[i] = D6(0.0);
  }
  AddHullForce(h, x, f);
  Matrix6 J;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) J(i, j) = f[i].d[static_cast<std::size_t>(j)];
  return J;
}

Matrix6 HullForceJacobian(const HullTerms& h, const Matrix6& D_lin, const Vector6& nu_r) {
  return HullForceJacobian(HullConstants(h, D_lin), nu_r);
}

Vector6 AddedMassCoriolisForce(const VehicleParams& p, const Vector6& nu_r) {
  switch (p.added_mass_coriolis) {
    case AddedMassCoriolis::kNone:
      return Vector6::Zero();
    case AddedMassCoriolis::kFull:
      return CoriolisForce(p.M_A, nu_r);
    case AddedMassCoriolis::kNoMunk: {
      Matrix6 C = CoriolisMatrix(p.M_A, nu_r);
      ZeroMunkEntries(&C);
      return C * nu_r;
    }
  }
  return Vector6::Zero();
}

namespace {

// DampingForce without the hull terms.
Vector6 DampingForceWithoutHull(const VehicleParams& p, const Vector6& nu_r) {
  Vector6 f = p.D_lin * nu_r;
  f += p.D_quad.cwiseProduct(nu_r.cwiseAbs().cwiseProduct(nu_r));
  if (p.has_coupled_quadratic) {
    for (int i = 0; i < 6; ++i) {
      const double a = std::abs(nu_r[i]);
      if (a != 0.0) f.noalias() += a * (p.D_coupled[i] * nu_r);
    }
  }
  for (const HydroTerm& t : p.hydro_terms) {
    double v = t.coeff;
    for (int k = 0; k < t.n_factors; ++k) {
      const double x = nu_r[t.index[k]];
      v *= t.absolute[k] ? std::abs(x) : x;
    }
    f[t.dof] -= v;  // right-hand-side force moved to the left-hand side
  }
  return f;
}

}  // namespace

Vector6 DampingForce(const VehicleParams& p, const Vector6& nu_r) {
  Vector6 f = DampingForceWithoutHull(p, nu_r);
  if (p.hull.any()) f += HullForce(p.hull, p.D_lin, nu_r);
  return f;
}

Vector6 DampingForce(const VehicleParams& p, const HullConstants& hull, const Vector6& nu_r) {
  Vector6 f = DampingForceWithoutHull(p, nu_r);
  if (hull.any()) f += HullForce(hull, nu_r);
  return f;
}

Vector6 RestoringForce(const VehicleParams& p, const Matrix3& R_NB) {
  const Vector3 down_B = R_NB.transpose().col(2);  // R^T e3: NED z axis expressed in B
  const Vector3 f_g = p.weight * down_B;
  const Vector3 f_b = -p.buoyancy * down_B;
  Vector6 g;
  g.head<3>() = -(f_g + f_b);
  g.tail<3>() = -(p.r_g.cross(f_g) + p.r_b.cross(f_b));
  return g;
}

Matrix6 CoriolisForceJacobian(const Matrix6& M, const Vector6& nu) {
  const Vector3 n1 = nu.head<3>();
  const Vector3 n2 = nu.tail<3>();
  const Matrix3 S1 = Skew(n1), S2 = Skew(n2);
  Matrix6 J = CoriolisMatrix(M, nu);
  // + [S(n2) 0; S(n1) S(n2)] M: the derivative through a = M11 n1 + M12 n2, b = M21 n1 + M22 n2.
  J.topRows<3>().noalias() += S2 * M.topRows<3>();
  J.bottomRows<3>().noalias() += S1 * M.topRows<3>();
  J.bottomRows<3>().noalias() += S2 * M.bottomRows<3>();
  return J;
}

Matrix6 AddedMassCoriolisForceJacobian(const VehicleParams& p, const Vector6& nu_r) {
  switch (p.added_mass_coriolis) {
    case AddedMassCoriolis::kNone:
      return Matrix6::Zero();
    case AddedMassCoriolis::kFull:
      return CoriolisForceJacobian(p.M_A, nu_r);
    case AddedMassCoriolis::kNoMunk: {
      // C~(x) nu = C(x) nu - Z(x) nu, Z(x) = the Munk entries of C(x). They all lie in the -S(a)
      // blocks, a = M11 x1 + M12 x2, so each is +-a_i = +-m_i' x with m_i' row i of M:
      //   (1,5) a_z  (1,6) -a_y  (2,6) a_x  (3,5) -a_x  (5,1) -a_z  (5,3) a_x  (6,1) a_y  (6,2) -a_x
      // (1-based). d(Z(x) x)/dx = Z(x) + [sum over the row's entries (r, c) of x_c (+-m_i')].
      const Vector6& x = nu_r;
      Matrix6 Z = CoriolisMatrix(p.M_A, x);
      Matrix6 kept = Z;
      ZeroMunkEntries(&kept);
      Z -= kept;
      Matrix6 J = CoriolisForceJacobian(p.M_A, x) - Z;
      const auto m_x = p.M_A.row(0), m_y = p.M_A.row(1), m_z = p.M_A.row(2);
      J.row(0) -= x[4] * m_z - x[5] * m_y;
      J.row(1) -= x[5] * m_x;
      J.row(2) += x[4] * m_x;
      J.row(4) -= x[2] * m_x - x[0] * m_z;
      J.row(5) -= x[0] * m_y - x[1] * m_x;
      return J;
    }
  }
  return Matrix6::Zero();
}

namespace {

// DampingForceJacobian without the hull terms.
Matrix6 DampingForceJacobianWithoutHull(const VehicleParams& p, const Vector6& nu_r) {
  Matrix6 J = p.D_lin;
  // d(D_i |x| x)/dx = 2 D_i |x| (smooth, also at 0).
  J.diagonal() += 2.0 * p.D_quad.cwiseProduct(nu_r.cwiseAbs());
  if (p.has_coupled_quadratic) {
    for (int i = 0; i < 6; ++i) {
      const double a = std::abs(nu_r[i]);
      if (a == 0.0) continue;  // |0| D_i + sign(0) (D_i nu) e_i' = 0
      J += a * p.D_coupled[i];
      J.col(i).noalias() += Sign(nu_r[i]) * (p.D_coupled[i] * nu_r);
    }
  }
  for (const HydroTerm& t : p.hydro_terms) {
    // d/dnu_j of coeff prod_k f_k: product rule over the factors (a repeated index sums).
    for (int k = 0; k < t.n_factors; ++k) {
      const int j = t.index[k];
      double v = t.coeff * (t.absolute[k] ? Sign(nu_r[j]) : 1.0);
      for (int m = 0; m < t.n_factors; ++m) {
        if (m == k) continue;
        const double x = nu_r[t.index[m]];
        v *= t.absolute[m] ? std::abs(x) : x;
      }
      J(t.dof, j) -= v;  // right-hand-side force moved to the left-hand side
    }
  }
  return J;
}

}  // namespace

Matrix6 DampingForceJacobian(const VehicleParams& p, const Vector6& nu_r) {
  Matrix6 J = DampingForceJacobianWithoutHull(p, nu_r);
  if (p.hull.any()) J += HullForceJacobian(p.hull, p.D_lin, nu_r);
  return J;
}

Matrix6 DampingForceJacobian(const VehicleParams& p, const HullConstants& hull, const Vector6& nu_r) {
  Matrix6 J = DampingForceJacobianWithoutHull(p, nu_r);
  if (hull.any()) J += HullForceJacobian(hull, nu_r);
  return J;
}

Matrix6 HydrodynamicDerivatives(const VehicleParams& p, const Vector6& nu_r) {
  return -(AddedMassCoriolisForceJacobian(p, nu_r) + DampingForceJacobian(p, nu_r));
}

Eigen::Matrix<double, 6, 3> RestoringForceJacobian(const VehicleParams& p, const Matrix3& R_NB) {
  const Vector3 down_B = R_NB.transpose().col(2);
  const Matrix3 S_down = Skew(down_B);
  Eigen::Matrix<double, 6, 3> J;
  J.topRows<3>() = -(p.weight - p.buoyancy) * S_down;
  J.bottomRows<3>() = -Skew(p.weight * p.r_g - p.buoyancy * p.r_b) * S_down;
  return J;
}

}  // namespace uvtrack::model
