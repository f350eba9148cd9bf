// Thruster actuation (Fossen 2021, ch. 11). See include/uvtrack/actuation/thrusters.hpp and
// docs/actuation.md.
#include "uvtrack/actuation/thrusters.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/math/rotations.hpp"

namespace uvtrack::actuation {

namespace {

// A row of T is "non-zero" (the DOF is actuated) when its largest entry exceeds this fraction of
// max(1, largest entry of T): it removes floating-point residue such as cos(pi/2) ~ 6e-17 while
// keeping any physically meaningful lever arm (1e-9 m).
constexpr double kRowTolerance = 1e-9;
// T_a is rank deficient when sigma_min <= kRankTolerance * sigma_max.
constexpr double kRankTolerance = 1e-9;

struct ThrusterState final : ActuationState {
  ThrusterActuation::ThrustVector f_cmd;    // held thrust command (allocation + saturation + deadband), N
  ThrusterActuation::ThrustVector f_gated;  // f_cmd after the reversal gate: what the thruster follows, N
  int direction[kMaxThrusters] = {};        // reversal-gate state per thruster: -1, 0 (stopped), +1
};

std::string DofList(DofMask m) {
  std::string s;
  for (int j = 0; j < 6; ++j) {
    if (!m.has(j)) continue;
    if (!s.empty()) s += ", ";
    s += std::string(kTauNames[j]) + " (" + std::string(kDofNames[j]) + ")";
  }
  return s;
}

// A physical parameter of one_state / two_state dynamics: present, finite and > 0 (or >= 0 when
// `zero_ok`). There is no default; the message says what the parameter is and its unit.
double PhysicalParameter(const std::optional<double>& v, const char* key, ThrusterParams::Dynamics d,
                         const char* what, bool zero_ok = false) {
  const std::string rule = zero_ok ? " >= 0 " : " > 0 ";
  if (!v) {
    throw Error::ForKey(key, std::string(ToString(d)) + " dynamics need " + key + rule + "(" + what +
                                 "); give the identified value of the thruster (no default is assumed)");
  }
  if (!std::isfinite(*v) || (zero_ok ? !(*v >= 0.0) : !(*v > 0.0))) {
    throw Error::ForKey(key, std::string(key) + " must be a finite number" + rule + "(" + what + "; got " +
                                 FormatNumber(*v, 4) + ")");
  }
  return *v;
}

// An optional friction parameter: unset = 0, else finite and >= 0.
double FrictionParameter(const std::optional<double>& v, const char* key, const char* what) {
  if (!v) return 0.0;
  if (!std::isfinite(*v) || !(*v >= 0.0)) {
    throw Error::ForKey(key, std::string(key) + " must be a finite number >= 0 (" + what + "; got " +
                                 FormatNumber(*v, 4) + "); remove it for a frictionless shaft");
  }
  return *v;
}

}  // namespace

std::string_view ToString(ThrusterParams::Saturation s) { return EnumName(s); }
std::string_view ToString(ThrusterParams::Dynamics d) { return EnumName(d); }

ThrusterActuation::ThrusterActuation(ThrusterParams p) : p_(std::move(p)) {
  // Every check names its field relative to the params (Error::ForKey), as a scenario spells it,
  // so the scenario layer can point at the line; the message names the thruster and what to change.
  const int n = static_cast<int>(p_.thrusters.size());
  if (n == 0) throw Error::ForKey("thrusters", "at least one thruster is required; add an entry under 'thrusters'");
  if (n > kMaxThrusters) {
    throw Error::ForKey("thrusters", std::to_string(n) + " thrusters given, at most " + std::to_string(kMaxThrusters) +
                                         " are supported; remove thrusters or use generalized_force actuation");
  }
  const bool own_w = !p_.weights.empty();
  if (own_w && static_cast<int>(p_.weights.size()) != n) {
    throw Error::ForKey("weights", "expected one weight per thruster (" + std::to_string(n) + "), got " +
                                       std::to_string(p_.weights.size()));
  }

  // ---- per-thruster validation ----
  std::set<std::string> seen;
  for (int i = 0; i < n; ++i) {
    ThrusterSpec& s = p_.thrusters[i];
    const std::string key = "thrusters[" + std::to_string(i) + "]";
    const std::string who = s.name.empty() ? std::string("this thruster") : "thruster '" + s.name + "'";
    if (s.name.empty()) {
      throw Error::ForKey(key + ".name", "give the thruster a non-empty name (it names the log column act.<name>)");
    }
    if (s.name.find_first_of(" \t\r\n,") != std::string::npos) {
      throw Error::ForKey(key + ".name", "the name '" + s.name +
                                             "' must not contain spaces or commas (it names the log column act.<name>)");
    }
    if (!seen.insert(s.name).second) {
      throw Error::ForKey(key + ".name", "the name '" + s.name + "' is used twice; thruster names must be unique");
    }
    if (!std::isfinite(s.f_min) || !std::isfinite(s.f_max)) {
      throw Error::ForKey(key, who + ": thrust limits min and max must be finite numbers (N)");
    }
    if (!(s.f_min < s.f_max)) {
      throw Error::ForKey(key, "inverted thrust limits: min must be < max (" + who + " has min = " +
                                   FormatNumber(s.f_min, 4) + " N, max = " + FormatNumber(s.f_max, 4) + " N)");
    }
    if (s.f_min > 0.0 || s.f_max < 0.0) {
      throw Error::ForKey(key, who + ": the thrust range [" + FormatNumber(s.f_min, 4) + ", " +
                                   FormatNumber(s.f_max, 4) +
                                   "] N must contain zero (a thruster can be switched off); use min <= 0 <= max");
    }
    if (!s.position.allFinite()) throw Error::ForKey(key + ".position", "position must be finite (m, body frame)");
    if (!s.direction.allFinite()) throw Error::ForKey(key + ".direction", "direction must be finite");
    const double len = s.direction.norm();
    if (!(len > 1e-9)) {
      throw Error::ForKey(key + ".direction", "direction must be a non-zero vector (it is zero for " + who +
                                                  "); give the thrust direction in the body frame, e.g. [1, 0, 0]");
    }
    s.direction /= len;
    const double w = own_w ? p_.weights[i] : 1.0;
    if (!(w > 0.0) || !std::isfinite(w)) {
      throw Error::ForKey("weights[" + std::to_string(i) + "]", "the allocation weight of " + who +
                                                                   " must be a positive finite number (got " +
                                                                   FormatNumber(w, 4) + ")");
    }
    if (s.thrust_coefficient && (!(*s.thrust_coefficient > 0.0) || !std::isfinite(*s.thrust_coefficient))) {
      throw Error::ForKey(key + ".thrust_coefficient",
                          "the thrust coefficient k (f = k w|w|) must be > 0 N s^2/rad^2 (got " +
                              FormatNumber(*s.thrust_coefficient, 4) + "); remove it to use the actuation-wide value");
    }
    if (s.reversal_threshold && (!(*s.reversal_threshold >= 0.0) || !std::isfinite(*s.reversal_threshold))) {
      throw Error::ForKey(key + ".reversal_threshold",
                          "the reversal threshold must be >= 0 N (0 = no reversal stiction; got " +
                              FormatNumber(*s.reversal_threshold, 4) + ")");
    }
  }
  if (!(p_.deadband >= 0.0) || !std::isfinite(p_.deadband)) {
    throw Error::ForKey("deadband", "deadband must be >= 0 N (got " + FormatNumber(p_.deadband, 4) + ")");
  }
  for (int i = 0; i < n; ++i) {
    const ThrusterSpec& s = p_.thrusters[i];
    const double reach = std::max(s.f_max, -s.f_min);
    if (p_.deadband >= reach) {
      throw Error::ForKey("deadband", "deadband " + FormatNumber(p_.deadband, 4) +
                                          " N is not smaller than the largest thrust " + FormatNumber(reach, 4) +
                                          " N of thruster '" + s.name +
                                          "', so it could never produce thrust; reduce the deadband");
    }
  }
  const bool propeller = p_.dynamics == ThrusterParams::Dynamics::kPropellerSpeed;
  const bool one_state = p_.dynamics == ThrusterParams::Dynamics::kOneState;
  const bool two_state = p_.dynamics == ThrusterParams::Dynamics::kTwoState;
  const bool lagged = p_.dynamics == ThrusterParams::Dynamics::kFirstOrder || propeller;
  if (lagged && (!(p_.time_constant > 0.0) || !std::isfinite(p_.time_constant))) {
    std::string message(ToString(p_.dynamics));
    message.append(" dynamics need time_constant > 0 s (got ")
        .append(FormatNumber(p_.time_constant, 4))
        .append(propeller ? "; the propeller-speed lag" : "; the thrust lag")
        .append("); set it, or use dynamics: none");
    throw Error::ForKey("time_constant", message);
  }
  if (!std::isfinite(p_.thrust_coefficient) || p_.thrust_coefficient < 0.0) {
    throw Error::ForKey("thrust_coefficient", "thrust_coefficient must be a finite number >= 0 N s^2/rad^2 (got " +
                                                  FormatNumber(p_.thrust_coefficient, 4) + ")");
  }
  if (!(p_.reversal_threshold >= 0.0) || !std::isfinite(p_.reversal_threshold)) {
    throw Error::ForKey("reversal_threshold", "the reversal threshold must be >= 0 N (0 = no reversal stiction; got " +
                                                  FormatNumber(p_.reversal_threshold, 4) + ")");
  }
  k_.resize(n);
  f_rev_.resize(n);
  for (int i = 0; i < n; ++i) {
    const ThrusterSpec& s = p_.thrusters[i];
    const std::string key = "thrusters[" + std::to_string(i) + "]";
    k_[i] = s.thrust_coefficient.value_or(p_.thrust_coefficient);
    if ((propeller || one_state) && !(k_[i] > 0.0)) {
      throw Error::ForKey("thrust_coefficient", std::string(ToString(p_.dynamics)) +
                                                    " dynamics need thrust_coefficient > 0 N s^2/rad^2 "
                                                    "(f = k w|w|), here or on every thruster (" + key + " '" + s.name +
                                                    "' has none)");
    }
    f_rev_[i] = s.reversal_threshold.value_or(p_.reversal_threshold);
    const double reach = std::max(s.f_max, -s.f_min);
    if (f_rev_[i] > reach) {
      throw Error::ForKey(s.reversal_threshold ? key + ".reversal_threshold" : std::string("reversal_threshold"),
                          "reversal threshold " + FormatNumber(f_rev_[i], 4) + " N exceeds the largest thrust " +
                              FormatNumber(reach, 4) + " N of thruster '" + s.name +
                              "', so it could never start; reduce the threshold");
    }
    if (f_rev_[i] > 0.0) reversal_gate_ = true;
  }
  command_channels_ = propeller || one_state || two_state || reversal_gate_;
  if (one_state || two_state) ResolvePhysicalModel();

  // ---- configuration matrix, column i = [e_i; r_i x e_i] (Fossen 2021, §11.2) ----
  T_.resize(6, n);
  f_min_.resize(n);
  f_max_.resize(n);
  inv_w_.resize(n);
  for (int i = 0; i < n; ++i) {
    const ThrusterSpec& s = p_.thrusters[i];
    T_.col(i).head<3>() = s.direction;
    T_.col(i).tail<3>() = s.position.cross(s.direction);
    f_min_[i] = s.f_min;
    f_max_[i] = s.f_max;
    inv_w_[i] = 1.0 / (p_.weights.empty() ? 1.0 : p_.weights[i]);
    names_.push_back(s.name);
    thruster_names_.push_back(s.name);
  }
  if (command_channels_) {
    for (int i = 0; i < n; ++i) names_.push_back(p_.thrusters[i].name + ".cmd");
  }

  // ---- actuated DOFs: the non-zero rows of T ----
  const double row_tol = kRowTolerance * std::max(1.0, T_.cwiseAbs().maxCoeff());
  for (int j = 0; j < 6; ++j) {
    if (T_.row(j).cwiseAbs().maxCoeff() > row_tol) {
      actuated_.set(j);
    } else {
      T_.row(j).setZero();  // exactly zero: unactuated DOFs receive exactly zero force
    }
  }
  const int m = actuated_.count();

  // ---- rank of T restricted to the actuated rows ----
  Eigen::MatrixXd Ta(m, n);
  for (int j = 0, k = 0; j < 6; ++j) {
    if (actuated_.has(j)) Ta.row(k++) = T_.row(j);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ta, Eigen::ComputeFullU);
  const Eigen::VectorXd sv = svd.singularValues();  // min(m, n) values, descending
  int rank = 0;
  for (int k = 0; k < sv.size(); ++k) rank += (sv[k] > kRankTolerance * sv[0]) ? 1 : 0;
  if (rank < m) {
    // The last left singular vector spans (part of) the force combinations T cannot produce.
    const Eigen::VectorXd u = svd.matrixU().col(m - 1);
    std::string combo;
    for (int j = 0, k = 0; j < 6; ++j) {
      if (!actuated_.has(j)) continue;
      const double c = u[k++];
      if (std::abs(c) < 1e-3) continue;
      if (combo.empty()) {
        combo = FormatNumber(c, 4);
      } else {
        combo += c < 0 ? " - " : " + ";
        combo += FormatNumber(std::abs(c), 4);
      }
      combo += ' ';
      combo += kTauNames[j];
    }
    throw Error::ForKey("thrusters", "the thrusters reach the DOFs " + DofList(actuated_) + " (non-zero rows of T), but T "
                "restricted to these rows has rank " + std::to_string(rank) + " < " + std::to_string(m) +
                ", so they cannot be commanded independently (e.g. the force combination " + combo +
                " cannot be produced). Add or re-orient thrusters, or move them so that every reached DOF gets an "
                "independent lever arm");
  }

  // ---- weighted pseudo-inverse P = W^-1 T^T (T W^-1 T^T)^-1, embedded in 6 x 6 ----
  // A = T D T^T + I on the unactuated diagonal (those rows/columns of T D T^T are zero), so A is
  // SPD and P's unactuated columns come out as D T^T e_j = 0.
  Matrix6 A = T_ * inv_w_.asDiagonal() * T_.transpose();
  for (int j = 0; j < 6; ++j) {
    if (!actuated_.has(j)) A(j, j) = 1.0;
  }
  const Matrix6 A_inv = A.ldlt().solve(Matrix6::Identity());
  P_ = inv_w_.asDiagonal() * T_.transpose() * A_inv;
  Eigen::SelfAdjointEigenSolver<Matrix6> es(A, Eigen::EigenvaluesOnly);
  eig_tol_ = 1e-9 * es.eigenvalues().cwiseAbs().maxCoeff();

  // ---- pure-DOF limits along the allocation direction d_j = P e_j ----
  for (int j = 0; j < 6; ++j) {
    if (!actuated_.has(j)) continue;
    const auto d = P_.col(j);
    const double dtol = 1e-12 * d.cwiseAbs().maxCoeff();
    double s_pos = std::numeric_limits<double>::infinity();  // max s: s d in box
    double s_neg = std::numeric_limits<double>::infinity();  // max s: -s d in box
    for (int i = 0; i < n; ++i) {
      if (d[i] > dtol) {
        s_pos = std::min(s_pos, f_max_[i] / d[i]);
        s_neg = std::min(s_neg, -f_min_[i] / d[i]);
      } else if (d[i] < -dtol) {
        s_pos = std::min(s_pos, f_min_[i] / d[i]);
        s_neg = std::min(s_neg, -f_max_[i] / d[i]);
      }
    }
    tau_max_[j] = s_pos;
    tau_min_[j] = -s_neg;
  }

  // ---- the attainable set in allocation form: tau = T f, f in the thrust box ----
  constraints_.B = T_;
  constraints_.u_min = f_min_;
  constraints_.u_max = f_max_;
  constraints_.du_max = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
}

void ThrusterActuation::ResolvePhysicalModel() {
  const ThrusterParams::Dynamics d = p_.dynamics;
  J_ = PhysicalParameter(p_.rotor_inertia, "rotor_inertia", d, "J of the motor, shaft and propeller, kg m^2");
  Kv_ = FrictionParameter(p_.viscous_friction, "viscous_friction", "K_v of the shaft, N m s/rad");
  tau_c_ = FrictionParameter(p_.coulomb_friction, "coulomb_friction", "tau_c of the shaft, N m");
  tau_s_ = p_.static_friction ? FrictionParameter(p_.static_friction, "static_friction",
                                                  "tau_s, the breakaway torque of the shaft at rest, N m")
                              : tau_c_;
  if (tau_s_ < tau_c_) {
    throw Error::ForKey("static_friction", "static_friction " + FormatNumber(tau_s_, 4) +
                                               " N m is below coulomb_friction " + FormatNumber(tau_c_, 4) +
                                               " N m; the breakaway torque must be >= the sliding friction "
                                               "(remove static_friction to use coulomb_friction)");
  }
  if (d == ThrusterParams::Dynamics::kOneState) {
    Kq_ = PhysicalParameter(p_.torque_coefficient, "torque_coefficient", d,
                            "K_q of the propeller torque K_q w|w|, N m s^2/rad^2");
    return;
  }
  // ---- two_state ----
  const double rho = PhysicalParameter(p_.fluid_density, "fluid_density", d, "rho of the water, kg/m^3");
  const double area = PhysicalParameter(p_.blade_area, "blade_area", d, "A, the lift/drag reference area, m^2");
  half_rho_A_ = 0.5 * rho * area;
  r_ = PhysicalParameter(p_.section_radius, "section_radius", d, "r, radius of the blade section, m");
  pitch_ = PhysicalParameter(p_.blade_pitch, "blade_pitch", d, "theta, the blade pitch angle, rad");
  if (!(pitch_ < 0.5 * math::kPi)) {
    throw Error::ForKey("blade_pitch", "blade_pitch must be in (0, pi/2) rad (got " + FormatNumber(pitch_, 4) +
                                           "); give the pitch angle of the blade section in radians");
  }
  cl_ = PhysicalParameter(p_.lift_coefficient, "lift_coefficient", d, "C_L,max of C_L = C_L,max sin(2 alpha)");
  cd_ = PhysicalParameter(p_.drag_coefficient, "drag_coefficient", d,
                          "C_D,max of C_D = C_D,max (1 - cos(2 alpha))", /*zero_ok=*/true);
  m_f_ = PhysicalParameter(p_.fluid_mass, "fluid_mass", d, "m_f, mass of the axial fluid control volume, kg");
  d_f_ = PhysicalParameter(p_.fluid_drag, "fluid_drag", d, "d_f of the axial-flow damping d_f u_a|u_a|, kg/m");

  // Steady state at omega = 1 rad/s: the u_a > 0 with d_f u_a^2 = T(1, u_a). g(0) = T(1, 0) =
  // (rho A / 2) r^2 C_L sin(2 theta) > 0; expand the bracket until g < 0, then bisect.
  const auto g = [this](double u) {
    double t = 0.0, q = 0.0;
    LiftDragThrustTorque(1.0, u, &t, &q);
    return t - d_f_ * u * std::abs(u);
  };
  double lo = 0.0, hi = r_;
  int expansions = 0;
  while (!(g(hi) < 0.0)) {
    lo = hi;
    hi *= 2.0;
    if (++expansions > 200 || !std::isfinite(hi)) {
      throw Error::ForKey("fluid_drag", "two_state dynamics: no steady axial flow d_f u_a^2 = T exists for these "
                                        "parameters; check fluid_drag and the lift/drag parameters");
    }
  }
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0.0 ? lo : hi) = mid;
  }
  ss_.a_u = 0.5 * (lo + hi);
  LiftDragThrustTorque(1.0, ss_.a_u, &ss_.c_t, &ss_.c_q);
  if (!(ss_.c_t > 0.0) || !(ss_.c_q > 0.0)) {
    throw Error::ForKey("lift_coefficient", "two_state dynamics: the steady state of these parameters has thrust " +
                                                FormatNumber(ss_.c_t, 4) + " N and torque " + FormatNumber(ss_.c_q, 4) +
                                                " N m at 1 rad/s; both must be > 0 (check blade_pitch and the "
                                                "lift/drag coefficients)");
  }
}

void ThrusterActuation::LiftDragThrustTorque(double omega, double u_a, double* thrust, double* torque) const {
  // Blade section at radius r: tangential speed r omega, axial speed u_a; relative-flow angle beta
  // (atan2: all four quadrants), effective angle of attack alpha = theta - beta.
  const double vt = r_ * omega;
  const double v2 = u_a * u_a + vt * vt;
  if (v2 == 0.0) {
    *thrust = 0.0;
    *torque = 0.0;
    return;
  }
  const double beta = std::atan2(u_a, vt);
  const double alpha = pitch_ - beta;
  const double lift = half_rho_A_ * v2 * cl_ * std::sin(2.0 * alpha);
  const double drag = half_rho_A_ * v2 * cd_ * (1.0 - std::cos(2.0 * alpha));
  const double cb = std::cos(beta), sb = std::sin(beta);
  *thrust = lift * cb - drag * sb;
  *torque = r_ * (lift * sb + drag * cb);
}

double ThrusterActuation::ShaftAcceleration(double w, double tau_net) const {
  // Stiction as a well-defined right-hand side: a shaft exactly at rest stays at rest (w_dot = 0)
  // while |tau_net| <= tau_s; above it, it breaks away in the direction of tau_net against the
  // Coulomb torque. A turning shaft feels tau_c sign(w) + K_v w.
  if (w == 0.0) {
    if (std::abs(tau_net) <= tau_s_) return 0.0;
    return (tau_net - std::copysign(tau_c_, tau_net)) / J_;
  }
  return (tau_net - std::copysign(tau_c_, w) - Kv_ * w) / J_;
}

double ThrusterActuation::TorqueCommand(int i, double f) const {
  switch (p_.dynamics) {
    case ThrusterParams::Dynamics::kOneState:
      return Kq_ / k_[i] * f;
    case ThrusterParams::Dynamics::kTwoState:
      return ss_.c_q / ss_.c_t * f;
    default:
      return 0.0;
  }
}

int ThrusterActuation::num_states() const {
  switch (p_.dynamics) {
    case ThrusterParams::Dynamics::kNone:
      return 0;
    case ThrusterParams::Dynamics::kTwoState:
      return 2 * num_thrusters();
    default:
      return num_thrusters();
  }
}

std::unique_ptr<ActuationState> ThrusterActuation::CreateState() const {
  auto s = std::make_unique<ThrusterState>();
  s->f_cmd = ThrustVector::Zero(num_thrusters());
  s->f_gated = ThrustVector::Zero(num_thrusters());
  return s;
}

void ThrusterActuation::InitialStates(double* x_act) const {
  std::fill(x_act, x_act + num_states(), 0.0);
}

bool ThrusterActuation::Allocate(const Vector6& tau_cmd, ThrustVector* f) const {
  const int n = num_thrusters();
  f->resize(n);  // no-op in size terms: fixed capacity, never heap
  // Only the actuated components count; a non-finite command holds zero thrust (flagged).
  Vector6 tau_a = Vector6::Zero();
  for (int j = 0; j < 6; ++j) {
    if (!actuated_.has(j)) continue;
    if (!std::isfinite(tau_cmd[j])) {
      f->setZero();
      return true;
    }
    tau_a[j] = tau_cmd[j];
  }
  // Unconstrained weighted least-norm allocation.
  for (int i = 0; i < n; ++i) (*f)[i] = P_.row(i).dot(tau_a);

  bool saturated = false;
  switch (p_.saturation) {
    case ThrusterParams::Saturation::kClip:
      for (int i = 0; i < n; ++i) {
        const double c = std::clamp((*f)[i], f_min_[i], f_max_[i]);
        if (c != (*f)[i]) saturated = true;
        (*f)[i] = c;
      }
      break;
    case ThrusterParams::Saturation::kScale: {
      // Largest s in [0, 1] with s f inside the box (the box contains 0, so s exists).
      double s = 1.0;
      for (int i = 0; i < n; ++i) {
        if ((*f)[i] > f_max_[i]) s = std::min(s, f_max_[i] / (*f)[i]);
        if ((*f)[i] < f_min_[i]) s = std::min(s, f_min_[i] / (*f)[i]);
      }
      if (s < 1.0) {
        saturated = true;
        for (int i = 0; i < n; ++i) (*f)[i] = std::clamp(s * (*f)[i], f_min_[i], f_max_[i]);  // clamp: rounding
      }
      break;
    }
    case ThrusterParams::Saturation::kRedistribute:
      for (int i = 0; i < n; ++i) {
        if ((*f)[i] > f_max_[i] || (*f)[i] < f_min_[i]) saturated = true;
      }
      if (saturated) Redistribute(tau_a, f);
      break;
  }

  // Deadband after saturation: keeps the result inside the box (which contains zero).
  if (p_.deadband > 0.0) {
    for (int i = 0; i < n; ++i) {
      if (std::abs((*f)[i]) < p_.deadband) (*f)[i] = 0.0;
    }
  }
  return saturated;
}

// Redistributed pseudo-inverse (Bodson 2002, JGCD 25(4); Johansen & Fossen 2013, Automatica 49(5)):
// thrusters outside the box are fixed at the violated limit and the remaining generalized force
// tau_a - T_fixed f_fixed is allocated over the free thrusters with the same weights,
//   f_free = D_F T^T A_F^+ r,   A_F = T D_F T^T,
// A_F^+ the eigenvalue pseudo-inverse (exact least-squares when the free set is rank deficient).
// Each round fixes at least one thruster, so at most n rounds; a final clip keeps the box.
void ThrusterActuation::Redistribute(const Vector6& tau_a, ThrustVector* f) const {
  const int n = num_thrusters();
  bool is_free[kMaxThrusters];
  for (int i = 0; i < n; ++i) is_free[i] = true;
  for (int round = 0; round < n; ++round) {
    bool fixed_any = false;
    for (int i = 0; i < n; ++i) {
      if (!is_free[i]) continue;
      if ((*f)[i] > f_max_[i]) {
        (*f)[i] = f_max_[i];
        is_free[i] = false;
        fixed_any = true;
      } else if ((*f)[i] < f_min_[i]) {
        (*f)[i] = f_min_[i];
        is_free[i] = false;
        fixed_any = true;
      }
    }
    if (!fixed_any) return;

    Vector6 r = tau_a;
    Matrix6 A = Matrix6::Zero();
    int n_free = 0;
    for (int i = 0; i < n; ++i) {
      const Vector6 t_i = T_.col(i);
      if (!is_free[i]) {
        r -= t_i * (*f)[i];
      } else {
        A.noalias() += (inv_w_[i] * t_i) * t_i.transpose();
        ++n_free;
      }
    }
    if (n_free == 0) break;
    for (int j = 0; j < 6; ++j) {
      if (!actuated_.has(j)) {
        A(j, j) = 1.0;
        r[j] = 0.0;
      }
    }
    const Eigen::SelfAdjointEigenSolver<Matrix6> es(A);
    Vector6 lambda = Vector6::Zero();
    for (int k = 0; k < 6; ++k) {
      const double mu = es.eigenvalues()[k];
      if (mu > eig_tol_) lambda += (es.eigenvectors().col(k).dot(r) / mu) * es.eigenvectors().col(k);
    }
    for (int i = 0; i < n; ++i) {
      if (is_free[i]) (*f)[i] = inv_w_[i] * T_.col(i).dot(lambda);
    }
  }
  for (int i = 0; i < n; ++i) (*f)[i] = std::clamp((*f)[i], f_min_[i], f_max_[i]);
}

double ThrusterActuation::ReversalGate(double command, double threshold, int* direction) {
  const int c_sign = command > 0.0 ? 1 : (command < 0.0 ? -1 : 0);
  const bool reaches = std::abs(command) >= threshold;
  if (*direction == 0) {
    if (c_sign != 0 && reaches) *direction = c_sign;
  } else if (c_sign == -*direction) {
    *direction = reaches ? c_sign : 0;  // a reversal: stuck at zero until |command| >= threshold
  }
  return *direction != 0 ? command : 0.0;
}

void ThrusterActuation::SetCommand(double, const Vector6& tau_cmd, const Vector6&, ActuationState* state) const {
  auto* s = static_cast<ThrusterState*>(state);
  s->saturated = Allocate(tau_cmd, &s->f_cmd);
  const int n = num_thrusters();
  s->f_gated.resize(n);  // fixed capacity: never heap
  if (!reversal_gate_) {
    s->f_gated = s->f_cmd;
    return;
  }
  for (int i = 0; i < n; ++i) s->f_gated[i] = ReversalGate(s->f_cmd[i], f_rev_[i], &s->direction[i]);
}

void ThrusterActuation::Evaluate(const double* x_act, const ActuationState& state, const Vector6&, double* x_act_dot,
                                 Vector6* tau_applied, double* channel_out) const {
  const auto& s = static_cast<const ThrusterState&>(state);
  const int n = num_thrusters();
  Vector6 tau = Vector6::Zero();
  for (int i = 0; i < n; ++i) {
    const double f_target = s.f_gated[i];
    double f = f_target;
    switch (p_.dynamics) {
      case ThrusterParams::Dynamics::kNone:
        break;
      case ThrusterParams::Dynamics::kFirstOrder:
        // f_dot = (f_cmd - f) / T_f. The applied thrust is the state, clamped to the box (RK4 of a
        // stable first-order lag keeps it inside anyway; the clamp guards a too-large step).
        x_act_dot[i] = (f_target - x_act[i]) / p_.time_constant;
        f = std::clamp(x_act[i], f_min_[i], f_max_[i]);
        break;
      case ThrusterParams::Dynamics::kPropellerSpeed: {
        // omega_c = sign(f_e) sqrt(|f_e| / k): the speed whose steady thrust k w|w| is f_e
        // (seed 000 §III-A, f_th = k_th w_th |w_th|); omega_dot = (omega_c - omega) / T.
        const double w = x_act[i];
        const double w_c = std::copysign(std::sqrt(std::abs(f_target) / k_[i]), f_target);
        x_act_dot[i] = (w_c - w) / p_.time_constant;
        f = std::clamp(k_[i] * w * std::abs(w), f_min_[i], f_max_[i]);
        break;
      }
      case ThrusterParams::Dynamics::kOneState: {
        // J w_dot = tau_cmd - K_q w|w| - friction (Yoerger et al. 1990), f = k w|w|.
        const double w = x_act[i];
        const double q = Kq_ * w * std::abs(w);
        x_act_dot[i] = ShaftAcceleration(w, TorqueCommand(i, f_target) - q);
        f = std::clamp(k_[i] * w * std::abs(w), f_min_[i], f_max_[i]);
        break;
      }
      case ThrusterParams::Dynamics::kTwoState: {
        // J w_dot = tau_cmd - Q(w, u_a) - friction, m_f u_a_dot = T(w, u_a) - d_f u_a|u_a|.
        const double w = x_act[i];
        const double u = x_act[n + i];
        double thrust = 0.0, torque = 0.0;
        LiftDragThrustTorque(w, u, &thrust, &torque);
        x_act_dot[i] = ShaftAcceleration(w, TorqueCommand(i, f_target) - torque);
        x_act_dot[n + i] = (thrust - d_f_ * u * std::abs(u)) / m_f_;
        f = std::clamp(thrust, f_min_[i], f_max_[i]);
        break;
      }
    }
    // A fault keeps the fraction `effectiveness` of the thrust; the thruster's own state (speed,
    // inflow) goes on as commanded.
    if (!s.faults.empty()) f *= s.faults[static_cast<std::size_t>(i)].effectiveness;
    tau += T_.col(i) * f;
    if (channel_out) {
      channel_out[i] = f;
      if (command_channels_) channel_out[n + i] = s.f_cmd[i];
    }
  }
  *tau_applied = tau;
}

}  // namespace uvtrack::actuation
