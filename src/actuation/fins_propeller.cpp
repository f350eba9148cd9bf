// Fin-and-propeller actuation (include/uvtrack/actuation/fins_propeller.hpp, docs/actuation.md
// §3.13). Model equations after T. I. Fossen, Python Vehicle Simulator,
// src/python_vehicle_simulator/vehicles/remus100.py, commit c717e073d7a8 (2025-05-13), written
// anew here; REMUS 100 calibration point from B. Allen, W. S. Vorus, T. Prestero (2000), OCEANS
// 2000, doi:10.1109/OCEANS.2000.882209.
#include "uvtrack/actuation/fins_propeller.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"

namespace uvtrack::actuation {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
// A row of the design-speed B is "non-zero" (the DOF is actuated) above this fraction of its
// largest entry (removes floating-point residue, as the thruster actuation does).
constexpr double kRowTolerance = 1e-12;
// The allocation's fixed-point iteration (fin drag moments, propeller torque on roll) stops when
// successive iterates agree to this relative accuracy, or after kMaxIterations.
constexpr double kIterationTolerance = 1e-15;
constexpr int kMaxIterations = 60;

struct FinsPropellerState final : ActuationState {
  FinsPropellerActuation::Allocation held;
  Vector6 residual = Vector6::Zero();
};

std::string Num(double v) { return FormatNumber(v, 6); }

void RequirePositive(double v, const std::string& key, const std::string& what) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    throw Error::ForKey(key, key.substr(key.rfind('.') + 1) + " must be a finite number > 0 (" + what + "; got " +
                                 Num(v) + ")");
  }
}

void RequireFinite(double v, const std::string& key, const std::string& what) {
  if (!std::isfinite(v)) throw Error::ForKey(key, "must be a finite number (" + what + ")");
}

void RequireFraction(double v, const std::string& key, const std::string& what) {
  if (!std::isfinite(v) || !(v >= 0.0) || !(v < 1.0)) {
    throw Error::ForKey(key, key.substr(key.rfind('.') + 1) + " must be in [0, 1) (" + what + "; got " + Num(v) + ")");
  }
}

double Clamp(double v, double lim) { return std::clamp(v, -lim, lim); }

}  // namespace

// The flow at fin i for the velocity v at the fin (FinFlow). Called for every fin in every Force()
// (each RK4 stage), hence inline; the local flow angle (an atan2) only with inflow local.
inline FinsPropellerActuation::FinFlow FinsPropellerActuation::Flow(int i, const Vector3& v) const {
  FinFlow f;
  const Vector3& s = axis_[i];
  const Vector3 vp = v - v.dot(s) * s;
  const double u2 = vp.squaredNorm();
  f.q = 0.5 * s_.density * u2;
  f.e = (!body_dirs_ && u2 > 0.0) ? Vector3(vp / std::sqrt(u2)) : chord_[i];
  if (local_ && u2 > 0.0) {
    // Angle from the in-plane flow to the zero-deflection chord, about s (unnormalized operands:
    // exactly zero for flow along the chord).
    f.alpha0 = std::atan2(vp.cross(chord_[i]).dot(s), vp.dot(chord_[i]));
  }
  return f;
}

FinsPropellerActuation::FinsPropellerActuation(FinsPropellerSpec spec) : s_(std::move(spec)) {
  body_dirs_ = s_.force_directions == FinsPropellerSpec::ForceDirections::kBody;
  local_ = s_.inflow == FinsPropellerSpec::Inflow::kLocal;
  // ---- validation: every key as a file spells it, relative to the actuation ----
  RequirePositive(s_.density, "density", "rho of the water, kg/m^3");
  PropellerSpec& p = s_.propeller;
  RequirePositive(p.diameter, "propeller.diameter", "D_p, m");
  RequirePositive(p.K_T0, "propeller.K_T0", "thrust coefficient at J = 0");
  RequirePositive(p.K_Q0, "propeller.K_Q0", "torque coefficient at J = 0");
  RequireFinite(p.K_Tmax, "propeller.K_Tmax", "thrust coefficient at J = J_max");
  RequireFinite(p.K_Qmax, "propeller.K_Qmax", "torque coefficient at J = J_max");
  RequirePositive(p.J_max, "propeller.J_max", "advance ratio of the K_T(J), K_Q(J) line");
  RequireFraction(p.wake_fraction, "propeller.wake_fraction", "w, V_a = (1 - w) U");
  RequireFraction(p.thrust_deduction, "propeller.thrust_deduction", "t, surge force (1 - t) X_p");
  RequirePositive(p.n_max_rpm, "propeller.n_max_rpm", "largest propeller speed, rpm");
  RequirePositive(p.time_constant, "propeller.time_constant", "T_n of the propeller-speed lag, s");
  if (p.rate_limit_rpm_per_s) {
    RequirePositive(*p.rate_limit_rpm_per_s, "propeller.rate_limit_rpm_per_s",
                    "largest propeller acceleration, rpm/s; remove it for none");
  }
  RequireFinite(p.roll_torque_factor, "propeller.roll_torque_factor", "roll force = factor * K_p");
  if (!p.position.allFinite()) throw Error::ForKey("propeller.position", "must be finite (m, body frame)");
  RequirePositive(s_.design_speed, "design_speed", "forward speed of the exported constraint set, m/s");
  RequirePositive(s_.allocation_floor_speed, "allocation_floor_speed",
                  "the fins are allocated at max(u, floor) m/s");
  if (s_.allocation_floor_speed > s_.design_speed) {
    throw Error::ForKey("allocation_floor_speed", "allocation_floor_speed " + Num(s_.allocation_floor_speed) +
                                                      " m/s is above design_speed " + Num(s_.design_speed) +
                                                      " m/s; the floor is a low-speed rule");
  }
  const int k = num_fins();
  if (k == 0) throw Error::ForKey("fins", "at least one fin is required; add an entry under 'fins'");
  if (k > kMaxFins) {
    throw Error::ForKey("fins", std::to_string(k) + " fins given, at most " + std::to_string(kMaxFins) +
                                    " are supported");
  }
  std::set<std::string> seen;
  for (int i = 0; i < k; ++i) {
    FinSpec& f = s_.fins[static_cast<std::size_t>(i)];
    const std::string key = "fins[" + std::to_string(i) + "]";
    if (f.name.empty()) throw Error::ForKey(key + ".name", "give the fin a non-empty name (it names its log columns)");
    if (f.name.find_first_of(" \t\r\n,") != std::string::npos) {
      throw Error::ForKey(key + ".name", "the name '" + f.name + "' must not contain spaces or commas");
    }
    if (f.name == "propeller" || f.name.rfind("residual_", 0) == 0) {
      throw Error::ForKey(key + ".name", "the name '" + f.name + "' is reserved (propeller, residual_*)");
    }
    if (!seen.insert(f.name).second) {
      throw Error::ForKey(key + ".name", "the name '" + f.name + "' is used twice; fin names must be unique");
    }
    if (!f.position.allFinite()) throw Error::ForKey(key + ".position", "must be finite (m, body frame)");
    const double len = f.span_axis.allFinite() ? f.span_axis.norm() : 0.0;
    if (!(len > 1e-9)) {
      throw Error::ForKey(key + ".span_axis", "span_axis must be a finite non-zero vector (the axis the fin rotates "
                                              "about, body frame), e.g. [0, 1, 0] for a stern plane");
    }
    f.span_axis /= len;
    const Vector3 chord = Vector3::UnitX() - f.span_axis.x() * f.span_axis;
    if (!(chord.norm() > 1e-3)) {
      throw Error::ForKey(key + ".span_axis", "span_axis must not be along the body x axis (a fin rotating about x "
                                              "makes no lift in forward flow)");
    }
    axis_[i] = f.span_axis;
    chord_[i] = chord.normalized();
    RequirePositive(f.area, key + ".area", "fin planform area, m^2");
    RequirePositive(f.lift_slope, key + ".lift_slope", "CL_delta, per rad");
    if (f.drag_factor && (!std::isfinite(*f.drag_factor) || *f.drag_factor < 0.0)) {
      throw Error::ForKey(key + ".drag_factor", "drag_factor must be a finite number >= 0 (k_D of C_D = k_D alpha^2; "
                                                "got " + Num(*f.drag_factor) + "); remove it for k_D = lift_slope");
    }
    kd_[i] = f.drag_factor.value_or(f.lift_slope);
    if (f.stall_angle) RequirePositive(*f.stall_angle, key + ".stall_angle", "rad; remove it for no stall");
    stall_[i] = f.stall_angle.value_or(kInf);
    if (!std::isfinite(f.max_angle) || !(f.max_angle > 0.0) || !(f.max_angle < 0.5 * kPi)) {
      throw Error::ForKey(key + ".max_angle", "max_angle must be in (0, pi/2) rad (got " + Num(f.max_angle) +
                                                  "); angles are radians: 15 deg = 0.261799");
    }
    lim_[i] = f.max_angle;
    RequirePositive(f.time_constant, key + ".time_constant", "servo lag, s");
    if (f.rate_limit) RequirePositive(*f.rate_limit, key + ".rate_limit", "rad/s; remove it for none");
    rate_[i] = f.rate_limit.value_or(kInf);
  }
  n_max_ = p.n_max_rpm / 60.0;
  n_rate_ = p.rate_limit_rpm_per_s ? *p.rate_limit_rpm_per_s / 60.0 : kInf;
  // The propeller curve's constant factors (PropellerCurve, InvertCurve).
  c4_ = s_.density * p.diameter * p.diameter * p.diameter * p.diameter;  // rho D^4
  c5_ = c4_ * p.diameter;                                                // rho D^5
  kt_slope_ = (p.K_Tmax - p.K_T0) / p.J_max;
  kq_slope_ = (p.K_Qmax - p.K_Q0) / p.J_max;
  vd_per_speed_ = (1.0 - p.wake_fraction) / p.diameter;  // V_a / D per m/s of U_r
  inv_two_kt0_ = 1.0 / (2.0 * p.K_T0);
  four_kt0_per_c4_ = 4.0 * p.K_T0 / c4_;
  inv_one_minus_t_ = 1.0 / (1.0 - p.thrust_deduction);
  roll_input_ = p.roll_torque_factor != 0.0;
  prop_col_.head<3>() = Vector3::UnitX();
  prop_col_.tail<3>() = p.position.cross(Vector3::UnitX());

  commanded_.set(0);
  commanded_.set(4);
  commanded_.set(5);
  if (s_.layout == FinsPropellerSpec::Layout::kX) {
    commanded_.set(3);
    num_moment_rows_ = 3;
  }

  // ---- the fins must command the layout's moment DOFs independently ----
  {
    Eigen::MatrixXd G(num_moment_rows_, k);
    for (int i = 0; i < k; ++i) {
      Column cl, cd;
      FinColumns(i, chord_[i], &cl, &cd);
      for (int r = 0; r < num_moment_rows_; ++r) G(r, i) = cl[moment_rows_[r]] * s_.fins[i].area * s_.fins[i].lift_slope;
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(G);
    const Eigen::VectorXd sv = svd.singularValues();
    int rank = 0;
    for (int j = 0; j < sv.size(); ++j) rank += sv[j] > 1e-9 * std::max(sv[0], 1e-300) ? 1 : 0;
    if (rank < num_moment_rows_) {
      std::string dofs;
      for (int r = 0; r < num_moment_rows_; ++r) dofs += std::string(r ? ", " : "") + std::string(kDofNames[moment_rows_[r]]);
      throw Error::ForKey("fins", "the fins' lift moments cannot command " + dofs + " independently (rank " +
                                      std::to_string(rank) + " < " + std::to_string(num_moment_rows_) + ") for layout " +
                                      std::string(EnumName(s_.layout)) +
                                      "; add or move fins (layout x needs at least three fins off the x axis)");
    }
  }

  // ---- velocity-independent constants of Force() and Allocate() ----
  for (int i = 0; i < k; ++i) {
    const FinSpec& f = s_.fins[static_cast<std::size_t>(i)];
    FinColumns(i, chord_[i], &cl_chord_[i], &cd_chord_[i]);
    lim_lift_[i] = std::min(lim_[i], stall_[i]);
    // Straight-ahead flow (u, 0, 0): v_p = u (x - (x . s) s), q = 1/2 rho u^2 c with
    // c = |x - (x . s) s|^2; lift per rad and drag per rad^2 per unit 1/2 rho u^2:
    const double c = (Vector3::UnitX() - axis_[i].x() * axis_[i]).squaredNorm();
    lift_unit_[i] = c * f.area * f.lift_slope;
    drag_unit_[i] = c * f.area * kd_[i];
    lift_per_q_[i] = f.area * f.lift_slope;
    drag_per_q_[i] = f.area * kd_[i];
  }
  {
    // Allocate() finds the fin angles for straight-ahead flow (u, 0, 0), u = max(u_sensed, floor)
    // > 0. There v_p,i = u (x - (x . s_i) s_i), so q_i = q_u c_i with q_u = 1/2 rho u^2,
    // c_i = |x - (x . s_i) s_i|^2, and the lift direction is the chord in either force_directions
    // mode: the lift-moment map is G = q_u G_1, G_1(r, i) = c_i A_i CL_delta,i (lift column at the
    // chord)[row r], and its least-norm inverse G^T (G G^T)^-1 = G_1^+ / q_u, G_1^+ = G_1^T (G_1 G_1^T)^-1
    // (full row rank: checked above; rows beyond the layout's moment rows padded with the identity).
    Eigen::Matrix<double, 3, kMaxFins> G1 = Eigen::Matrix<double, 3, kMaxFins>::Zero();
    for (int i = 0; i < k; ++i) {
      for (int r = 0; r < num_moment_rows_; ++r) G1(r, i) = lift_unit_[i] * cl_chord_[i][moment_rows_[r]];
    }
    Eigen::Matrix3d A = G1 * G1.transpose();
    for (int r = num_moment_rows_; r < 3; ++r) A(r, r) = 1.0;
    alloc_pinv_ = G1.transpose() * A.ldlt().solve(Eigen::Matrix3d::Identity());
  }
  // Allocate() predicts the fin drag along the chord columns (straight-ahead flow). When neither
  // they nor the propeller (its thrust line and roll torque) act on the commanded moment DOFs, the
  // fin angles depend neither on the propeller speed nor on their own drag, and the fixed point is
  // reached in one pass (a second pass would repeat it exactly).
  one_pass_ = true;
  for (int r = 0; r < num_moment_rows_; ++r) {
    const int row = moment_rows_[r];
    if (prop_col_[row] != 0.0 || (row == 3 && roll_input_)) one_pass_ = false;
    for (int i = 0; i < k; ++i) {
      if (cd_chord_[i][row] != 0.0) one_pass_ = false;
    }
  }

  // ---- the design-speed constraint set ----
  const int m = 1 + (roll_input_ ? 1 : 0) + 2 * k;
  constraints_.B.setZero(6, m);
  constraints_.u_min.resize(m);
  constraints_.u_max.resize(m);
  constraints_.du_max = Eigen::VectorXd::Constant(m, kInf);
  Vector6 nu_d = Vector6::Zero();
  nu_d[0] = s_.design_speed;
  const double v_a = (1.0 - p.wake_fraction) * nu_d.head<3>().norm();
  {
    // Extremes over |n| <= n_max: the ends, n = 0 and the stationary point of the n > 0 branch.
    double x_lo = 0.0, x_hi = 0.0, q_lo = 0.0, q_hi = 0.0;
    const double vd = v_a / p.diameter;
    const double n_star_t = -(p.K_Tmax - p.K_T0) / p.J_max * vd / (2.0 * p.K_T0);
    const double n_star_q = -(p.K_Qmax - p.K_Q0) / p.J_max * vd / (2.0 * p.K_Q0);
    for (double n : {-n_max_, n_max_, n_star_t, n_star_q}) {
      if (!(std::abs(n) <= n_max_)) continue;
      double x = 0.0, q = 0.0;
      PropellerForces(n, v_a, &x, &q);
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
      q_lo = std::min(q_lo, q);
      q_hi = std::max(q_hi, q);
    }
    int c = 0;
    constraints_.B.col(c) = prop_col_;
    constraints_.u_min[c] = (1.0 - p.thrust_deduction) * x_lo;
    constraints_.u_max[c] = (1.0 - p.thrust_deduction) * x_hi;
    names_.push_back("propeller.thrust");
    ++c;
    if (roll_input_) {
      constraints_.B(3, c) = 1.0;
      const double a = p.roll_torque_factor * q_lo, b = p.roll_torque_factor * q_hi;
      constraints_.u_min[c] = std::min(a, b);
      constraints_.u_max[c] = std::max(a, b);
      names_.push_back("propeller.roll_torque");
      ++c;
    }
    for (int i = 0; i < k; ++i) {
      const FinSpec& f = s_.fins[i];
      const FinFlow fl = Flow(i, nu_d.head<3>());
      Column cl, cd;
      FinColumns(i, fl.e, &cl, &cd);
      const double lift_max = fl.q * f.area * f.lift_slope * std::min(lim_[i], stall_[i]);
      const double drag_max = fl.q * f.area * kd_[i] * lim_[i] * lim_[i];
      constraints_.B.col(c + i) = cl;
      constraints_.u_min[c + i] = -lift_max;
      constraints_.u_max[c + i] = lift_max;
      constraints_.B.col(c + k + i) = cd;
      constraints_.u_min[c + k + i] = 0.0;
      constraints_.u_max[c + k + i] = drag_max;
      if (!(drag_max > 0.0)) {
        throw Error::ForKey("fins[" + std::to_string(i) + "].drag_factor",
                            "drag_factor 0 gives a drag input without range; use drag_factor > 0");
      }
    }
    for (int i = 0; i < k; ++i) names_.push_back(f_name(i) + ".lift");
    for (int i = 0; i < k; ++i) names_.push_back(f_name(i) + ".drag");
  }
  const double row_tol = kRowTolerance * std::max(1.0, constraints_.B.cwiseAbs().maxCoeff());
  for (int j = 0; j < 6; ++j) {
    if (constraints_.B.row(j).cwiseAbs().maxCoeff() > row_tol) {
      actuated_.set(j);
    } else {
      constraints_.B.row(j).setZero();
    }
  }
  for (int j = 0; j < 6; ++j) {
    if (commanded_.has(j) && !actuated_.has(j)) {
      throw Error::ForKey("fins", "the layout commands " + std::string(kDofNames[j]) +
                                      " but no fin or the propeller acts on it at the design speed");
    }
  }
  all_actuated_ = actuated_ == DofMask::All();
  first_rpm_channel_ = m;
  names_.push_back("propeller.rpm");
  for (int i = 0; i < k; ++i) names_.push_back(f_name(i) + ".angle_deg");
  for (int j = 0; j < 6; ++j) names_.push_back("residual_" + std::string(kDofNames[j]));
  actuator_names_.push_back("propeller");
  for (int i = 0; i < k; ++i) actuator_names_.push_back(f_name(i));

  // ---- pure-DOF ranges at the design speed: bisection on the allocation's saturation ----
  for (int j = 0; j < 6; ++j) {
    if (!commanded_.has(j)) continue;
    for (int sign : {1, -1}) {
      double hi = 0.0;  // the support of B * box along sign e_j bounds what can be produced
      for (int c = 0; c < m; ++c) {
        const double b = sign * constraints_.B(j, c);
        hi += std::max(b * constraints_.u_max[c], b * constraints_.u_min[c]);
      }
      hi = 1.01 * hi + 1e-9;
      double lo = 0.0;
      Allocation a;
      Vector6 tau = Vector6::Zero();
      tau[j] = sign * hi;
      Allocate(tau, nu_d, &a);
      if (a.saturated) {
        for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
          const double mid = 0.5 * (lo + hi);
          tau[j] = sign * mid;
          Allocate(tau, nu_d, &a);
          (a.saturated ? hi : lo) = mid;
        }
      } else {
        lo = hi;
      }
      (sign > 0 ? tau_max_[j] : tau_min_[j]) = sign * lo;
    }
  }
}

std::string FinsPropellerActuation::f_name(int i) const { return s_.fins[static_cast<std::size_t>(i)].name; }

std::string FinsPropellerActuation::StuckRefusal(int i, std::optional<double> value) const {
  if (!value) return "";
  if (i == 0) {
    const double lim = s_.propeller.n_max_rpm;
    if (std::abs(*value) > lim) {
      return "the propeller cannot stick at " + FormatNumber(*value, 6) + " rpm: its speed is limited to +-" +
             FormatNumber(lim, 6) + " rpm (propeller.n_max_rpm)";
    }
    return "";
  }
  const FinSpec& f = s_.fins[static_cast<std::size_t>(i - 1)];
  if (std::abs(*value) > f.max_angle) {
    return "fin '" + f.name + "' cannot stick at " + FormatNumber(*value, 6) + " rad: its angle is limited to +-" +
           FormatNumber(f.max_angle, 6) + " rad (max_angle; the value is in radians)";
  }
  return "";
}

void FinsPropellerActuation::SetActuatorPosition(int i, double value, double* x_act) const {
  // State 0 is the propeller speed in rev/s, states 1.. the fin angles in rad.
  x_act[i] = i == 0 ? value / 60.0 : value;
}

void FinsPropellerActuation::PropellerForces(double n, double v_a, double* thrust, double* torque) const {
  PropellerCurve(n, v_a / s_.propeller.diameter, thrust, torque);
}

double FinsPropellerActuation::InvertThrust(double thrust, double v_a) const {
  return InvertCurve(thrust, v_a / s_.propeller.diameter);
}

// X_p and K_p at n (rev/s) for the advance ratio numerator vd = V_a / D (the header's curve).
inline void FinsPropellerActuation::PropellerCurve(double n, double vd, double* thrust, double* torque) const {
  const PropellerSpec& p = s_.propeller;
  const double an = std::abs(n);
  if (n > 0.0) {
    *thrust = c4_ * (p.K_T0 * an * n + kt_slope_ * vd * an);
    *torque = c5_ * (p.K_Q0 * an * n + kq_slope_ * vd * an);
  } else {
    *thrust = c4_ * p.K_T0 * an * n;
    *torque = c5_ * p.K_Q0 * an * n;
  }
}

// The n whose X_p at vd = V_a / D is `thrust` (InvertThrust).
inline double FinsPropellerActuation::InvertCurve(double thrust, double vd) const {
  if (thrust > 0.0) {
    // c4 (a n^2 + b n) = X, n > 0: the larger root (above the windmilling range when b < 0).
    const double b = kt_slope_ * vd;  // a = K_T0
    return (-b + std::sqrt(b * b + four_kt0_per_c4_ * thrust)) * inv_two_kt0_;
  }
  return -std::sqrt(-thrust / (c4_ * s_.propeller.K_T0));
}

void FinsPropellerActuation::FinColumns(int i, const Vector3& e, Column* lift, Column* drag) const {
  const Vector3& r = s_.fins[static_cast<std::size_t>(i)].position;
  const Vector3 l = axis_[i].cross(e);
  lift->head<3>() = l;
  lift->tail<3>() = r.cross(l);
  drag->head<3>() = -e;
  drag->tail<3>() = r.cross(Vector3(-e));
}

Vector6 FinsPropellerActuation::Force(double n, const double* delta, const Vector6& nu_r, double* inputs,
                                      const ActuatorFault* faults) const {
  const PropellerSpec& p = s_.propeller;
  const Vector3 v = nu_r.head<3>();
  const Vector3 w = nu_r.tail<3>();
  const int k = num_fins();
  const int c = roll_input_ ? 2 : 1;  // the first fin input
  // The fins first (they need not wait for the propeller's square root). tau is a local, not the
  // returned object, so that the stores to `inputs` cannot alias it and it stays in registers.
  Vector6 tau = Vector6::Zero();
  if (body_dirs_ && !local_) {
    // PVS's form (inflow none, force_directions body): every fin sees the CO's velocity and keeps
    // its columns at the chord; only the dynamic pressure varies.
    for (int i = 0; i < k; ++i) {
      const FinFlow fl = Flow(i, v);
      const double alpha = delta[i] + fl.alpha0;
      const double g = faults ? faults[1 + i].effectiveness : 1.0;
      const double lift = g * fl.q * lift_per_q_[i] * Clamp(alpha, stall_[i]);  // q A CL_delta sat(alpha)
      const double drag = g * fl.q * drag_per_q_[i] * alpha * alpha;             // q A k_D alpha^2
      tau += lift * cl_chord_[i];
      tau += drag * cd_chord_[i];
      if (inputs) {
        inputs[c + i] = lift;
        inputs[c + k + i] = drag;
      }
    }
  } else {
    for (int i = 0; i < k; ++i) {
      const Vector3 vf = local_ ? Vector3(v + w.cross(s_.fins[static_cast<std::size_t>(i)].position)) : v;
      const FinFlow fl = Flow(i, vf);
      const double alpha = delta[i] + fl.alpha0;
      const double g = faults ? faults[1 + i].effectiveness : 1.0;
      const double lift = g * fl.q * lift_per_q_[i] * Clamp(alpha, stall_[i]);
      const double drag = g * fl.q * drag_per_q_[i] * alpha * alpha;
      Column cl, cd;
      if (body_dirs_) {
        cl = cl_chord_[i];
        cd = cd_chord_[i];
      } else {
        FinColumns(i, fl.e, &cl, &cd);
      }
      tau += lift * cl;
      tau += drag * cd;
      if (inputs) {
        inputs[c + i] = lift;
        inputs[c + k + i] = drag;
      }
    }
  }
  double x_p = 0.0, k_p = 0.0;
  PropellerCurve(n, vd_per_speed_ * v.norm(), &x_p, &k_p);  // V_a / D = (1 - w) U_r / D
  // A fault's effectiveness scales the propeller's thrust and torque, a fin's lift and drag
  // (actuators: propeller, then the fins; docs/faults.md §2).
  const double g_prop = faults ? faults[0].effectiveness : 1.0;
  const double thrust = g_prop * (1.0 - p.thrust_deduction) * x_p;
  tau += thrust * prop_col_;
  if (inputs) inputs[0] = thrust;
  if (roll_input_) {
    const double roll = g_prop * p.roll_torque_factor * k_p;
    tau[3] += roll;
    if (inputs) inputs[1] = roll;
  }
  if (!all_actuated_) {
    for (int j = 0; j < 6; ++j) {
      if (!actuated_.has(j)) tau[j] = 0.0;
    }
  }
  return Vector6(tau);
}

void FinsPropellerActuation::Allocate(const Vector6& tau_cmd, const Vector6& nu, Allocation* out) const {
  *out = Allocation{};
  for (int j = 0; j < 6; ++j) {
    if (commanded_.has(j) && !std::isfinite(tau_cmd[j])) {
      out->saturated = true;  // a non-finite command holds everything at zero (flagged)
      return;
    }
  }
  if (!nu.allFinite()) {
    out->saturated = true;
    return;
  }
  const PropellerSpec& p = s_.propeller;
  const int k = num_fins();
  const int mr = num_moment_rows_;
  // The fins' angles are found for straight-ahead flow at max(u, floor) (the zero-speed rule);
  // their drag and surge force, which the propeller compensates, are predicted at straight-ahead
  // flow at the sensed u (the same flow at u >= floor); the propeller at the sensed speed.
  const double vd = vd_per_speed_ * nu.head<3>().norm();  // V_a / D
  const double u_alloc = std::max(nu[0], s_.allocation_floor_speed), u_true = nu[0];

  // Per fin: lift per rad g_i and drag per rad^2 h_i at the predicted straight-ahead flow, along
  // the columns at the chord (flow-aligned forces at u < 0 point the other way: the sign is folded
  // into g_i and h_i). The angles for moments m are delta = G_1^+ m / q_u, the least-norm solution
  // of G delta = m at the inversion flow (G = q_u G_1, q_u = 1/2 rho u_alloc^2; see the constructor).
  const double inv_q_u = 1.0 / (0.5 * s_.density * u_alloc * u_alloc);
  const double q_t = (!body_dirs_ && u_true < 0.0 ? -0.5 : 0.5) * s_.density * u_true * u_true;
  const Column* cl = cl_chord_.data();
  const Column* cd = cd_chord_.data();
  std::array<double, kMaxFins> g, h;
  for (int i = 0; i < k; ++i) {
    g[i] = q_t * lift_unit_[i];
    h[i] = q_t * drag_unit_[i];
  }

  double n = 0.0;
  std::array<double, kMaxFins> delta{};
  bool fin_clipped = false, n_clipped = false;
  for (int it = 0; it < kMaxIterations; ++it) {
    // The moments the fins' lift must make: the command minus the propeller's and the fin drag's.
    double x_p = 0.0, k_p = 0.0;
    PropellerCurve(n, vd, &x_p, &k_p);
    const double thrust = (1.0 - p.thrust_deduction) * x_p;
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (int r = 0; r < mr; ++r) {
      const int row = moment_rows_[r];
      double known = 0.0;  // one_pass_: they make no moment there
      if (!one_pass_) {
        known = thrust * prop_col_[row];
        if (row == 3 && roll_input_) known += p.roll_torque_factor * k_p;
        for (int i = 0; i < k; ++i) known += h[i] * delta[i] * delta[i] * cd[i][row];
      }
      m[r] = tau_cmd[row] - known;
    }
    std::array<double, kMaxFins> next{};
    double change = 0.0, size = 0.0;
    fin_clipped = false;
    for (int i = 0; i < k; ++i) {
      const double d = alloc_pinv_.row(i).dot(m) * inv_q_u;
      if (std::abs(d) > lim_lift_[i]) fin_clipped = true;
      next[i] = Clamp(d, lim_lift_[i]);
      change = std::max(change, std::abs(next[i] - delta[i]));
      size = std::max(size, std::abs(next[i]));
    }
    // Surge: the propeller makes the command minus the fins' surge force (their drag).
    double x_fins = 0.0;
    for (int i = 0; i < k; ++i) x_fins += g[i] * next[i] * cl[i][0] + h[i] * next[i] * next[i] * cd[i][0];
    const double x_req = (tau_cmd[0] - x_fins) * inv_one_minus_t_;  // X_p = surge / (1 - t)
    const double n_u = InvertCurve(x_req, vd);
    n_clipped = std::abs(n_u) > n_max_;
    const double n_next = Clamp(n_u, n_max_);
    change = std::max(change, std::abs(n_next - n) / std::max(1.0, n_max_));
    size = std::max(size, 1.0);
    n = n_next;
    delta = next;
    if (one_pass_ || (change <= kIterationTolerance * size && it > 0)) break;
  }
  out->n = n;
  out->delta = delta;
  out->saturated = fin_clipped || n_clipped;
  out->expected = Force(n, delta.data(), nu, nullptr);
  if (nu[0] < s_.allocation_floor_speed) {
    // Below the floor the fins cannot be trusted to make what they were allocated for.
    for (int r = 0; r < mr; ++r) {
      if (tau_cmd[moment_rows_[r]] != 0.0) out->saturated = true;
    }
  }
}

std::unique_ptr<ActuationState> FinsPropellerActuation::CreateState() const {
  return std::make_unique<FinsPropellerState>();
}

void FinsPropellerActuation::InitialStates(double* x_act) const { std::fill(x_act, x_act + num_states(), 0.0); }

void FinsPropellerActuation::SetCommand(double, const Vector6& tau_cmd, const Vector6& nu,
                                        ActuationState* state) const {
  auto* s = static_cast<FinsPropellerState*>(state);
  Allocate(tau_cmd, nu, &s->held);
  s->saturated = s->held.saturated;
  if (tau_cmd.allFinite() && nu.allFinite()) {
    s->residual = tau_cmd - s->held.expected;
  } else {
    s->residual.setZero();
  }
}

void FinsPropellerActuation::Evaluate(const double* x_act, const ActuationState& state, const Vector6& nu_r,
                                      double* x_act_dot, Vector6* tau_applied, double* channel_out) const {
  const auto& s = static_cast<const FinsPropellerState&>(state);
  const int k = num_fins();
  // First-order lags towards the held commands, with rate limits; the applied values are the
  // states clamped to the amplitude limits (the lag keeps them inside; the clamp guards a step).
  x_act_dot[0] = Clamp((s.held.n - x_act[0]) / s_.propeller.time_constant, n_rate_);
  const double n = Clamp(x_act[0], n_max_);
  std::array<double, kMaxFins> delta{};
  for (int i = 0; i < k; ++i) {
    x_act_dot[1 + i] = Clamp((s.held.delta[i] - x_act[1 + i]) / s_.fins[static_cast<std::size_t>(i)].time_constant,
                             rate_[i]);
    delta[i] = Clamp(x_act[1 + i], lim_[i]);
  }
  if (!s.faults.empty()) {
    // A stuck actuator's position state does not move (actuators: propeller, then the fins).
    for (int i = 0; i <= k; ++i) {
      if (s.faults[static_cast<std::size_t>(i)].stuck) x_act_dot[i] = 0.0;
    }
  }
  *tau_applied = Force(n, delta.data(), nu_r, channel_out, s.faults.empty() ? nullptr : s.faults.data());
  if (channel_out) {
    double* ch = channel_out + first_rpm_channel_;
    ch[0] = 60.0 * n;
    for (int i = 0; i < k; ++i) ch[1 + i] = kRadToDeg * delta[i];
    for (int j = 0; j < 6; ++j) ch[1 + k + j] = s.residual[j];
  }
}

}  // namespace uvtrack::actuation
