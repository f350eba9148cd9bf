// Fin-and-propeller actuation of a torpedo-shaped AUV (REMUS 100): one stern propeller and a set
// of individually modelled control fins, with first-order actuator dynamics, a speed-dependent
// allocation and the generalized force they apply (docs/actuation.md §3.13).
//
// Physics reference (the model is written from these equations, not from any code):
//   T. I. Fossen, Python Vehicle Simulator (PVS), src/python_vehicle_simulator/vehicles/remus100.py,
//   commit c717e073d7a8 (2025-05-13): fin lift/drag, the propeller curve and its REMUS 100 values;
//   B. Allen, W. S. Vorus, T. Prestero (2000), "Propulsion system performance enhancements on REMUS
//   AUVs", OCEANS 2000, doi:10.1109/OCEANS.2000.882209 (2.5 m/s at 1525 rpm).
//
// Propeller (n in rev/s, V_a = (1 - w) U_r the advance speed, U_r = |linear nu_r|):
//   n > 0:  X_p = rho D^4 (K_T0 |n| n + (K_Tmax - K_T0)/J_max (V_a/D) |n|)
//           K_p = rho D^5 (K_Q0 |n| n + (K_Qmax - K_Q0)/J_max (V_a/D) |n|)
//   n <= 0: X_p = rho D^4 K_T0 |n| n,  K_p = rho D^5 K_Q0 |n| n
//   generalized force: (1 - t) X_p along body x through `position`, and roll_torque_factor * K_p
//   on roll (PVS: K_p / 10).
// Fin i (position r_i, unit span axis s_i, deflection delta_i about s_i, right-hand rule):
//   v_i = linear nu_r (+ omega x r_i with inflow: local), v_p = v_i - (v_i . s_i) s_i,
//   U_i^2 = |v_p|^2, e_i = v_p / |v_p| (force_directions: flow) or the zero-deflection chord
//   direction c_i = unit(x - (x . s_i) s_i) (force_directions: body, PVS's body-fixed forces);
//   alpha_i = delta_i (+ the local flow angle atan2((e_i x c_i) . s_i, e_i . c_i) with inflow: local);
//   lift  L_i = 1/2 rho U_i^2 A_i CL_delta,i sat(alpha_i, stall_angle_i)   along  s_i x e_i,
//   drag  D_i = 1/2 rho U_i^2 A_i k_D,i alpha_i^2  (>= 0)                   along -e_i,
//   generalized force [F; r_i x F].
// With the PVS geometry (a rudder "fin" of area 2 S_fin at (x_r, 0, 0) with span axis -z, a
// stern-plane fin at (x_s, 0, 0) with span axis +y), inflow none and force_directions body, this
// is exactly PVS's tau = [(1-t) X_p + X_r + X_s, Y_r, Z_s, K_p/10, -x_s Z_s, x_r Y_r].
//
// SetCommand() allocates at the sensed velocity (actuation.hpp): fins by the least-norm solution
// of the layout's lift-moment map, the propeller by inverting its curve for the surge force plus
// the fins' drag; below allocation_floor_speed the fins are allocated as if the vehicle moved at
// that speed. SetCommand() and Evaluate() never allocate (fixed-capacity arrays, kMaxFins).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "uvtrack/actuation/actuation.hpp"
#include "uvtrack/common/serialize.hpp"

namespace uvtrack::actuation {

/// Upper bound on the number of fins.
inline constexpr int kMaxFins = 8;

/// The propeller of a fins_propeller actuation (key `propeller`).
struct PropellerSpec {
  double diameter = 0.0;          ///< D_p, m (> 0)
  double K_T0 = 0.0;              ///< thrust coefficient at J = 0 (> 0)
  double K_Q0 = 0.0;              ///< torque coefficient at J = 0 (>= 0)
  double K_Tmax = 0.0;            ///< thrust coefficient at J = J_max
  double K_Qmax = 0.0;            ///< torque coefficient at J = J_max
  double J_max = 0.0;             ///< advance ratio of the linear K_T(J), K_Q(J) fit (> 0)
  double wake_fraction = 0.0;     ///< w, V_a = (1 - w) U_r, in [0, 1)
  double thrust_deduction = 0.0;  ///< t, surge force (1 - t) X_p, in [0, 1)
  double n_max_rpm = 0.0;         ///< largest |n|, rpm (> 0)
  double time_constant = 0.0;     ///< T_n of the first-order speed lag, s (> 0)
  std::optional<double> rate_limit_rpm_per_s;  ///< largest |n_dot|, rpm/s (> 0); unset: none
  double roll_torque_factor = 1.0;  ///< roll force = factor * K_p (PVS: 0.1); finite
  Vector3 position = Vector3::Zero();  ///< point of thrust on the shaft line (body frame, m)

  template <class A>
  void Serialize(A* a) {
    a->Visit("diameter", &diameter, kRequired);
    a->Visit("K_T0", &K_T0, kRequired);
    a->Visit("K_Q0", &K_Q0, kRequired);
    a->Visit("K_Tmax", &K_Tmax, kRequired);
    a->Visit("K_Qmax", &K_Qmax, kRequired);
    a->Visit("J_max", &J_max, kRequired);
    a->Visit("wake_fraction", &wake_fraction, kRequired);
    a->Visit("thrust_deduction", &thrust_deduction, kRequired);
    a->Visit("n_max_rpm", &n_max_rpm, kRequired);
    a->Visit("time_constant", &time_constant, kRequired);
    a->Visit("rate_limit_rpm_per_s", &rate_limit_rpm_per_s);
    a->Visit("roll_torque_factor", &roll_torque_factor);
    a->Visit("position", &position);
  }
};

/// One control fin (an entry of `fins`). Angles in radians.
struct FinSpec {
  std::string name;                        ///< channel prefix, unique, no spaces or commas
  Vector3 position = Vector3::Zero();      ///< r_f: centre of pressure, body frame, m
  Vector3 span_axis = Vector3::UnitZ();    ///< s_f: the axis the fin rotates about (normalized; not along x)
  double area = 0.0;                       ///< A_f, m^2 (> 0)
  double lift_slope = 0.0;                 ///< CL_delta, per rad (> 0)
  /// k_D of the drag coefficient C_D = k_D alpha^2 (>= 0); unset: = lift_slope (PVS's form).
  std::optional<double> drag_factor;
  /// |alpha| beyond which the lift stops growing (the effective angle is clamped for the lift,
  /// not for the drag), rad (> 0); unset: no stall (PVS).
  std::optional<double> stall_angle;
  double max_angle = 0.0;                  ///< |delta| limit, rad (in (0, pi/2))
  double time_constant = 0.0;              ///< servo lag T_delta, s (> 0)
  std::optional<double> rate_limit;        ///< largest |delta_dot|, rad/s (> 0); unset: none

  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name, kRequired);
    a->Visit("position", &position, kRequired);
    a->Visit("span_axis", &span_axis, kRequired);
    a->Visit("area", &area, kRequired);
    a->Visit("lift_slope", &lift_slope, kRequired);
    a->Visit("drag_factor", &drag_factor);
    a->Visit("stall_angle", &stall_angle);
    a->Visit("max_angle", &max_angle, kRequired);
    a->Visit("time_constant", &time_constant, kRequired);
    a->Visit("rate_limit", &rate_limit);
  }
};

/// A fin-and-propeller actuation as a vehicle, scenario or actuation file gives it
/// (`type: fins_propeller`, docs/actuation.md §3.13).
struct FinsPropellerSpec {
  static constexpr std::string_view kType = "fins_propeller";

  /// Which DOFs the allocation commands: cross = surge, pitch, yaw (rudders + stern planes);
  /// x = surge, roll, pitch, yaw (four independent fins at 45 deg).
  enum class Layout { kCross, kX };
  /// Flow seen by a fin: none = the CO's linear relative velocity, effective angle = deflection
  /// (PVS); local = the fin's own velocity nu_r + omega x r_f and its flow angle (fins damp).
  enum class Inflow { kNone, kLocal };
  /// Directions of lift and drag: flow = perpendicular to / along the in-plane flow; body = as
  /// at straight-ahead flow (fixed in the body, PVS's form).
  enum class ForceDirections { kFlow, kBody };

  double density = 0.0;  ///< rho, kg/m^3 (> 0)
  PropellerSpec propeller;
  std::vector<FinSpec> fins;  ///< 1 .. kMaxFins
  Layout layout = Layout::kCross;
  Inflow inflow = Inflow::kNone;
  ForceDirections force_directions = ForceDirections::kFlow;
  /// Forward speed of the exported constraint set and of tau_min / tau_max, m/s (> 0).
  double design_speed = 0.0;
  /// Fins are allocated at max(u, this) m/s (> 0, <= design_speed): the zero-speed rule.
  double allocation_floor_speed = 0.0;

  template <class A>
  void Serialize(A* a) {
    a->Visit("density", &density, kRequired);
    a->Visit("propeller", &propeller, kRequired);
    a->Visit("fins", &fins, kRequired);
    a->Visit("layout", &layout, kRequired);
    a->Visit("inflow", &inflow);
    a->Visit("force_directions", &force_directions);
    a->Visit("design_speed", &design_speed, kRequired);
    a->Visit("allocation_floor_speed", &allocation_floor_speed, kRequired);
  }
};

constexpr std::array<NamedValue<FinsPropellerSpec::Layout>, 2> NameTable(FinsPropellerSpec::Layout) {
  return {{{FinsPropellerSpec::Layout::kCross, "cross"}, {FinsPropellerSpec::Layout::kX, "x"}}};
}
constexpr std::string_view EnumNoun(FinsPropellerSpec::Layout) { return "fin layout"; }
constexpr std::array<NamedValue<FinsPropellerSpec::Inflow>, 2> NameTable(FinsPropellerSpec::Inflow) {
  return {{{FinsPropellerSpec::Inflow::kNone, "none"}, {FinsPropellerSpec::Inflow::kLocal, "local"}}};
}
constexpr std::string_view EnumNoun(FinsPropellerSpec::Inflow) { return "fin inflow"; }
constexpr std::array<NamedValue<FinsPropellerSpec::ForceDirections>, 2> NameTable(FinsPropellerSpec::ForceDirections) {
  return {{{FinsPropellerSpec::ForceDirections::kFlow, "flow"}, {FinsPropellerSpec::ForceDirections::kBody, "body"}}};
}
constexpr std::string_view EnumNoun(FinsPropellerSpec::ForceDirections) { return "fin force directions"; }

class FinsPropellerActuation final : public Actuation {
 public:
  using Column = Vector6;

  /// Validates the spec. Throws uvtrack::Error::ForKey naming the field relative to the spec
  /// (`density`, `propeller.diameter`, `fins[1].area`, `fins[0].span_axis`, `design_speed`, ...)
  /// on a missing, non-finite or out-of-range value, an empty or too long fin list, a duplicate or
  /// malformed fin name, a span axis along x or zero, or fins whose lift moments cannot command
  /// the layout's moment DOFs independently (`fins`).
  explicit FinsPropellerActuation(FinsPropellerSpec spec);

  std::string_view type() const override { return FinsPropellerSpec::kType; }
  /// The DOFs with a non-zero row of the design-speed B (the fins' by-products sway and heave,
  /// and roll through the propeller torque, included). Force on other DOFs is zero at any flow.
  DofMask actuated() const override { return actuated_; }
  /// The DOFs the allocation commands (layout cross: surge, pitch, yaw; x: + roll).
  DofMask commanded() const { return commanded_; }
  /// At the design speed: per commanded DOF j the largest |tau_j| the allocation produces along
  /// e_j alone without saturating (found by bisection on Allocate()); zero on the other DOFs.
  Vector6 tau_min() const override { return tau_min_; }
  Vector6 tau_max() const override { return tau_max_; }
  /// The design-speed set (straight-ahead flow at design_speed): u = [propeller thrust (1-t) X_p,
  /// propeller roll torque (when roll_torque_factor != 0), each fin's lift, each fin's drag],
  /// B = their unit generalized forces at that flow, u_min/u_max = their ranges there (the thrust
  /// and torque extremes over |n| <= n_max, lift +-q A CL min(max_angle, stall), drag
  /// [0, q A k_D max_angle^2]), du_max = inf. Every force Evaluate applies at that flow is B u
  /// with u in the box; the box relaxes the couplings thrust-torque (one n) and lift-drag (one
  /// delta), so it is a convex outer set whose every input bound is attained, not the exact set.
  const ActuationConstraints& constraints() const override { return constraints_; }
  /// The inputs (propeller.thrust N, [propeller.roll_torque N m], <fin>.lift N, <fin>.drag N),
  /// then propeller.rpm (rpm), <fin>.angle_deg (deg), residual_<dof> for the six DOFs (N or N m:
  /// the command minus what the allocation expects its held commands to produce once settled, at
  /// the sensed velocity of the last SetCommand).
  const std::vector<std::string>& channel_names() const override { return names_; }
  /// `propeller`, then each fin's name (docs/faults.md §2).
  const std::vector<std::string>& actuator_names() const override { return actuator_names_; }
  /// Every actuator can be stuck (a position state each); a value must be inside the limits
  /// (propeller: |rpm| <= n_max_rpm; fin: |rad| <= max_angle).
  std::string StuckRefusal(int i, std::optional<double> value) const override;
  /// Propeller: value in rpm; fin: in rad.
  void SetActuatorPosition(int i, double value, double* x_act) const override;
  /// 1 + number of fins: propeller speed n (rev/s), then each fin angle (rad).
  int num_states() const override { return 1 + num_fins(); }
  std::unique_ptr<ActuationState> CreateState() const override;
  void InitialStates(double* x_act) const override;
  /// Allocates at the sensed velocity `nu` (docs/actuation.md §3.13.4). Allocation-free.
  void SetCommand(double t, const Vector6& tau_cmd, const Vector6& nu, ActuationState* state) const override;
  /// First-order lags with rate and amplitude limits, the propeller and fin forces at nu_r.
  /// Allocation-free.
  void Evaluate(const double* x_act, const ActuationState& state, const Vector6& nu_r, double* x_act_dot,
                Vector6* tau_applied, double* channel_out) const override;

  const FinsPropellerSpec& spec() const { return s_; }
  int num_fins() const { return static_cast<int>(s_.fins.size()); }
  int num_inputs() const { return constraints_.num_inputs(); }

  /// Propeller thrust X_p (N) and torque K_p (N m) at n (rev/s) and advance speed V_a (m/s).
  void PropellerForces(double n, double v_a, double* thrust, double* torque) const;
  /// The n (rev/s) whose thrust X_p at V_a is `thrust` (n >= 0 branch for thrust > 0: the root
  /// above the windmilling range; n <= 0 for thrust <= 0). Not clamped.
  double InvertThrust(double thrust, double v_a) const;
  /// The generalized force at relative velocity nu_r with propeller speed n (rev/s) and fin
  /// angles delta (rad); `inputs` (size num_inputs()) receives the input values when not null.
  /// `faults` (null: none), one per actuator (propeller, then the fins), scales their forces.
  Vector6 Force(double n, const double* delta, const Vector6& nu_r, double* inputs,
                const ActuatorFault* faults = nullptr) const;

  /// Result of the allocation (what SetCommand holds).
  struct Allocation {
    double n = 0.0;                        ///< propeller speed command, rev/s
    std::array<double, kMaxFins> delta{};  ///< fin angle commands, rad
    Vector6 expected = Vector6::Zero();    ///< force these produce once settled at the sensed velocity
    bool saturated = false;
  };
  /// The allocation SetCommand applies (a pure function of the command and the sensed velocity).
  void Allocate(const Vector6& tau_cmd, const Vector6& nu, Allocation* out) const;

 private:
  struct FinFlow {
    double q = 0.0;       // 1/2 rho U_f^2
    double alpha0 = 0.0;  // local flow angle (inflow local), rad
    Vector3 e = Vector3::UnitX();  // force reference direction
  };
  FinFlow Flow(int i, const Vector3& v) const;
  std::string f_name(int i) const;
  void FinColumns(int i, const Vector3& e, Column* lift, Column* drag) const;
  void PropellerCurve(double n, double vd, double* thrust, double* torque) const;
  double InvertCurve(double thrust, double vd) const;

  FinsPropellerSpec s_;
  std::vector<std::string> names_;
  DofMask actuated_, commanded_;
  int moment_rows_[3] = {4, 5, 3};  // the commanded moment DOFs (pitch, yaw[, roll])
  int num_moment_rows_ = 2;
  bool roll_input_ = false;
  double n_max_ = 0.0, n_rate_ = 0.0;          // rev/s, rev/s^2 (inf: none)
  std::array<double, kMaxFins> lim_{}, rate_{}, stall_{}, kd_{};
  std::array<Vector3, kMaxFins> axis_{}, chord_{};
  Column prop_col_ = Column::Zero();
  // Velocity-independent constants (constructor), for Force() and Allocate():
  bool body_dirs_ = false;                              // force_directions: body
  bool local_ = false;                                  // inflow: local
  std::array<double, kMaxFins> lift_unit_{}, drag_unit_{};  // per rad, rad^2 and 1/2 rho u^2, straight ahead
  std::array<Column, kMaxFins> cl_chord_{}, cd_chord_{};  // FinColumns at the chord direction
  std::array<double, kMaxFins> lim_lift_{};             // min(max_angle, stall_angle)
  std::array<double, kMaxFins> lift_per_q_{}, drag_per_q_{};  // A CL_delta, A k_D
  bool all_actuated_ = false;                           // actuated_ is all six DOFs
  double c4_ = 0.0, c5_ = 0.0;                          // rho D^4, rho D^5
  double kt_slope_ = 0.0, kq_slope_ = 0.0;              // (K_Tmax - K_T0) / J_max, (K_Qmax - K_Q0) / J_max
  double vd_per_speed_ = 0.0;                           // (1 - w) / D
  double inv_two_kt0_ = 0.0, four_kt0_per_c4_ = 0.0;    // 1 / (2 K_T0), 4 K_T0 / (rho D^4)
  double inv_one_minus_t_ = 0.0;                        // 1 / (1 - t)
  // G_1^+: fin angles per unit moment (pitch, yaw[, roll]) times 1/2 rho u^2 at straight-ahead flow.
  Eigen::Matrix<double, kMaxFins, 3> alloc_pinv_ = Eigen::Matrix<double, kMaxFins, 3>::Zero();
  bool one_pass_ = false;  // Allocate's fixed point in one pass (no drag or propeller moments)
  Vector6 tau_min_ = Vector6::Zero(), tau_max_ = Vector6::Zero();
  ActuationConstraints constraints_;
  int first_rpm_channel_ = 0;
  std::vector<std::string> actuator_names_;
};

}  // namespace uvtrack::actuation
