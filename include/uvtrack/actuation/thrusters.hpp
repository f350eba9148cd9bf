// Thruster actuation: fixed thrusters, thrust allocation, saturation, deadband and first-order
// thruster dynamics (Fossen 2021, ch. 11 "Control allocation"; the configuration matrix of §11.2).
//
//   tau = T f,   column i of T (6 x n) is t_i = [e_i; r_i x e_i]
//
// with r_i the thruster position in the body frame (m, from the body origin) and e_i its unit
// thrust direction. The controller commands generalized force tau on the actuated DOFs; the
// allocation is the weighted least-norm solution (Fossen 2021, §11.2)
//
//   f = W^-1 T_a^T (T_a W^-1 T_a^T)^-1 tau_a,      W = diag(w_1 .. w_n) > 0,
//
// computed once at construction (T_a = the rows of T on the actuated DOFs). Then the thrust vector
// is saturated (clip / scale / redistribute), the deadband is applied, and the result is held
// until the next controller sample. With first-order dynamics each thruster follows its held
// command with time constant T_f; the thrusts are then continuous states integrated by the
// simulator's RK4 together with the rigid body. See docs/actuation.md for the full description.
//
// Propeller-speed dynamics and thrust-reversal stiction (seed paper 000, §III-A and Fig. 3): each
// thruster can carry a propeller angular velocity state omega_i with the steady-state thrust law
// f_i = k_i omega_i |omega_i| (the paper's f_th = k_th w_th |w_th|, its ref. [26]) and a first-order
// lag of omega_i towards the speed that produces the held command; and a discrete per-thruster
// "reversal gate" that keeps the output at zero after the command changes sign until
// |command| >= reversal_threshold (the paper observes 5 N). See docs/actuation.md §3.5-3.6.
//
// Physical thruster models (issue 13; docs/actuation.md §3.12): `one_state`, the shaft model of
// Yoerger, Cooke & Slotine (1990), J w_dot = tau - K_q w|w| - friction with f = k w|w|, and
// `two_state`, propeller speed plus axial fluid velocity with sinusoidal lift/drag of the blade
// section (Healey et al. 1995; Bachmayer, Whitcomb & Grosenbaugh 2000). Both are driven by a motor
// torque command: the frictionless steady-state torque of the allocated thrust. Shaft Coulomb and
// static (breakaway) friction are part of their right-hand side.
//
// SetCommand() and Evaluate() never allocate: every run-time vector has a fixed maximum size of
// kMaxThrusters (the conformance suite proves it with a counting allocator).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "uvtrack/actuation/actuation.hpp"
#include "uvtrack/common/serialize.hpp"

namespace uvtrack::actuation {

/// Upper bound on the number of thrusters (the run-time vectors are fixed-capacity Eigen types).
inline constexpr int kMaxThrusters = 16;

/// One fixed thruster. Serialize() gives the keys of a `thrusters:` entry (docs/vehicle_format.md).
struct ThrusterSpec {
  std::string name;                    ///< channel name, logged as "act.<name>"; unique, non-empty
  Vector3 position = Vector3::Zero();  ///< r_i: point of thrust in the body frame, m
  Vector3 direction = Vector3::UnitX(); ///< e_i: thrust direction in the body frame; normalized by
                                        ///< the constructor (its length is ignored, zero is an error)
  double f_min = 0.0;                  ///< most negative (reverse) thrust, N; must be <= 0 (key `min`)
  double f_max = 0.0;                  ///< largest forward thrust, N; must be > f_min and >= 0 (key `max`)
  /// Own k_i of f = k w|w| (N s^2/rad^2, > 0); unset: ThrusterParams::thrust_coefficient. Only
  /// read by propeller_speed and one_state dynamics.
  std::optional<double> thrust_coefficient;
  /// Own reversal threshold F_i (N, >= 0); unset: ThrusterParams::reversal_threshold.
  std::optional<double> reversal_threshold;

  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name, kRequired);
    a->Visit("position", &position, kRequired);
    a->Visit("direction", &direction, kRequired);
    a->Visit("min", &f_min, kRequired);
    a->Visit("max", &f_max, kRequired);
    a->Visit("thrust_coefficient", &thrust_coefficient);
    a->Visit("reversal_threshold", &reversal_threshold);
  }
};

/// A thruster actuation, field for field as a scenario or vehicle file gives it (`type: thrusters`).
struct ThrusterParams {
  static constexpr std::string_view kType = "thrusters";

  /// How an infeasible thrust vector is brought back into the box [f_min, f_max]^n.
  enum class Saturation {
    kClip,          ///< clip each thruster to its limits (tau direction is not kept)
    kScale,         ///< scale the whole vector by one factor s in [0, 1] (keeps tau's direction)
    kRedistribute,  ///< redistributed pseudo-inverse: fix saturated thrusters at their limit and
                    ///< re-allocate the remaining tau over the free ones (at most n rounds)
  };
  enum class Dynamics {
    kNone,        ///< applied thrust = held command
    kFirstOrder,  ///< f_dot_i = (f_cmd_i - f_i) / time_constant; n continuous states
    /// Propeller speed omega_i (rad/s) per thruster, n continuous states:
    ///   omega_dot_i = (omega_c,i - omega_i) / time_constant,
    ///   omega_c,i = sign(f_e,i) sqrt(|f_e,i| / k_i),   f_i = k_i omega_i |omega_i|
    /// (f_e the held command after the reversal gate). Steady state: f_i = f_e,i.
    kPropellerSpeed,
    /// One-state shaft model (Yoerger, Cooke & Slotine 1990), n states omega_i (rad/s):
    ///   J omega_dot = tau_cmd - K_q omega|omega| - K_v omega - friction,   f = k_i omega|omega|,
    ///   tau_cmd = (K_q / k_i) f_e  (the frictionless steady-state torque of thrust f_e),
    /// Coulomb friction tau_c sign(omega) and a breakaway (static) torque tau_s: a shaft at rest
    /// stays at rest while |tau_cmd| <= tau_s. docs/actuation.md §3.12.1.
    kOneState,
    /// Two-state propeller/axial-fluid model (Healey et al. 1995; Bachmayer, Whitcomb &
    /// Grosenbaugh 2000, axial-flow form with sinusoidal lift/drag), 2n states: omega_i (rad/s) in
    /// [0, n), the axial fluid velocity u_a,i (m/s) in [n, 2n). Thrust and torque from the lift and
    /// drag of a blade section at the effective angle of attack; docs/actuation.md §3.12.2.
    kTwoState,
  };

  std::vector<ThrusterSpec> thrusters;  ///< 1 .. kMaxThrusters
  /// Allocation weights w_i > 0, one per thruster in the order of `thrusters`; empty: all 1. A
  /// larger weight makes the thruster more "expensive", so it is used less.
  std::vector<double> weights;
  Saturation saturation = Saturation::kClip;
  Dynamics dynamics = Dynamics::kNone;
  double time_constant = 0.0;  ///< s; required (> 0) for kFirstOrder and kPropellerSpeed, else ignored
  double deadband = 0.0;       ///< N; |f_cmd_i| < deadband -> 0 (applied after saturation)
  /// Default k for thrusters without their own, N s^2/rad^2; required (> 0, here or per
  /// thruster) for kPropellerSpeed and kOneState.
  double thrust_coefficient = 0.0;
  /// Default reversal threshold, N (>= 0; 0 = no reversal stiction). With a threshold F_r > 0 a
  /// thruster whose command changes sign (or that starts from rest) produces zero until
  /// |command| >= F_r; the gate is a discrete state updated in SetCommand (any dynamics).
  double reversal_threshold = 0.0;

  // ---- physical thruster models (one_state, two_state; docs/actuation.md §3.12) ----
  // Written only when given (std::optional), so existing files resolve byte for byte as before.
  // No default is assumed for a physical parameter: what a model needs must be given.
  std::optional<double> rotor_inertia;       ///< J, kg m^2 (> 0): motor + shaft + propeller
  std::optional<double> torque_coefficient;  ///< K_q of Q = K_q w|w|, N m s^2/rad^2 (> 0; one_state)
  std::optional<double> viscous_friction;    ///< K_v, N m s/rad (>= 0; unset = 0)
  std::optional<double> coulomb_friction;    ///< tau_c, N m (>= 0; unset = 0)
  std::optional<double> static_friction;     ///< tau_s breakaway torque, N m (>= tau_c; unset = tau_c)
  std::optional<double> fluid_density;       ///< rho, kg/m^3 (> 0; two_state)
  std::optional<double> blade_area;          ///< A, lift/drag reference area, m^2 (> 0; two_state)
  std::optional<double> section_radius;      ///< r, radius of the blade section, m (> 0; two_state)
  std::optional<double> blade_pitch;         ///< theta, blade pitch angle, rad (in (0, pi/2); two_state)
  std::optional<double> lift_coefficient;    ///< C_L,max of C_L = C_L,max sin(2 alpha) (> 0; two_state)
  std::optional<double> drag_coefficient;    ///< C_D,max of C_D = C_D,max (1 - cos(2 alpha)) (>= 0; two_state)
  std::optional<double> fluid_mass;          ///< m_f, mass of the fluid control volume, kg (> 0; two_state)
  std::optional<double> fluid_drag;          ///< d_f, quadratic axial-flow damping, kg/m (> 0; two_state)

  template <class A>
  void Serialize(A* a) {
    a->Visit("thrusters", &thrusters, kRequired);
    a->Visit("weights", &weights);
    a->Visit("saturation", &saturation);
    a->Visit("dynamics", &dynamics);
    a->Visit("time_constant", &time_constant);
    a->Visit("deadband", &deadband);
    a->Visit("thrust_coefficient", &thrust_coefficient);
    a->Visit("reversal_threshold", &reversal_threshold);
    a->Visit("rotor_inertia", &rotor_inertia);
    a->Visit("torque_coefficient", &torque_coefficient);
    a->Visit("viscous_friction", &viscous_friction);
    a->Visit("coulomb_friction", &coulomb_friction);
    a->Visit("static_friction", &static_friction);
    a->Visit("fluid_density", &fluid_density);
    a->Visit("blade_area", &blade_area);
    a->Visit("section_radius", &section_radius);
    a->Visit("blade_pitch", &blade_pitch);
    a->Visit("lift_coefficient", &lift_coefficient);
    a->Visit("drag_coefficient", &drag_coefficient);
    a->Visit("fluid_mass", &fluid_mass);
    a->Visit("fluid_drag", &fluid_drag);
  }
};

/// The configuration names of the options (common/serialize.hpp).
constexpr std::array<NamedValue<ThrusterParams::Saturation>, 3> NameTable(ThrusterParams::Saturation) {
  return {{{ThrusterParams::Saturation::kClip, "clip"},
           {ThrusterParams::Saturation::kScale, "scale"},
           {ThrusterParams::Saturation::kRedistribute, "redistribute"}}};
}
constexpr std::string_view EnumNoun(ThrusterParams::Saturation) { return "saturation"; }
constexpr std::array<NamedValue<ThrusterParams::Dynamics>, 5> NameTable(ThrusterParams::Dynamics) {
  return {{{ThrusterParams::Dynamics::kNone, "none"},
           {ThrusterParams::Dynamics::kFirstOrder, "first_order"},
           {ThrusterParams::Dynamics::kPropellerSpeed, "propeller_speed"},
           {ThrusterParams::Dynamics::kOneState, "one_state"},
           {ThrusterParams::Dynamics::kTwoState, "two_state"}}};
}
constexpr std::string_view EnumNoun(ThrusterParams::Dynamics) { return "dynamics"; }

/// The configuration spelling (EnumName of the tables above).
std::string_view ToString(ThrusterParams::Saturation s);
std::string_view ToString(ThrusterParams::Dynamics d);

class ThrusterActuation final : public Actuation {
 public:
  /// n-vector with a compile-time capacity of kMaxThrusters (no heap).
  using ThrustVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxThrusters, 1>;
  /// The configuration matrix T (6 x n).
  using ConfigurationMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxThrusters>;
  /// The allocation matrix P (n x 6): f = P tau (columns of unactuated DOFs are zero).
  using AllocationMatrix = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::ColMajor, kMaxThrusters, 6>;

  /// Validates the parameters and computes T, the actuated DOFs and the allocation matrix.
  /// Throws uvtrack::Error::ForKey (the key names the field relative to the params, as in a
  /// scenario: `thrusters`, `thrusters[2].direction`, `weights`, `time_constant`, ...; the message
  /// says what to change) on: no thrusters or more than kMaxThrusters; empty, duplicate or
  /// malformed names; a zero or non-finite direction or position; f_min >= f_max or a box that
  /// does not contain zero; a weights list that does not have one entry per thruster or a weight
  /// <= 0; deadband < 0 or so large that a thruster can never produce thrust; time_constant <= 0
  /// with first_order or propeller_speed dynamics; a thrust coefficient or reversal threshold out
  /// of range (or missing for propeller_speed / one_state); a physical parameter of one_state /
  /// two_state missing or out of range (rotor_inertia, torque_coefficient, the friction torques
  /// with static_friction >= coulomb_friction, the lift/drag and fluid parameters), or a two_state
  /// parameter set without a steady state; or a geometry whose configuration matrix,
  /// restricted to its non-zero rows, is rank deficient.
  explicit ThrusterActuation(ThrusterParams p);

  std::string_view type() const override { return ThrusterParams::kType; }
  /// The DOFs whose row of T is non-zero (relative tolerance 1e-9 of the largest entry).
  DofMask actuated() const override { return actuated_; }
  /// Per actuated DOF j: the largest |tau_j| that the allocation can produce along e_j alone
  /// without saturating any thruster, i.e. tau_max_j = max{s >= 0 : s P e_j in the thrust box},
  /// tau_min_j = -max{s >= 0 : -s P e_j in the thrust box}. Zero on unactuated DOFs.
  /// This is the pseudo-inverse's pure-DOF range; the set T*box can reach further (using the null
  /// space of T), so these are conservative limits. Any tau inside the convex hull of the points
  /// tau_min_j e_j, tau_max_j e_j is allocated exactly (no saturation).
  Vector6 tau_min() const override { return tau_min_; }
  Vector6 tau_max() const override { return tau_max_; }
  /// u = the applied thrust of each thruster (the first num_thrusters() channels), B = T (rows of
  /// unactuated DOFs zero), u_min/u_max = the per-thruster f_min/f_max, du_max = +inf (the held
  /// command may jump; first_order / propeller_speed lags are dynamics with time_constant, not a
  /// bound). T * box is the exact attainable set: every thrust vector in the box is reachable by
  /// the actuator, though the least-norm allocation of SetCommand reaches only part of it (§3.8).
  /// The deadband and the reversal gate remove thrusts from the box (non-convex); the box is the
  /// convex hull of what remains.
  const ActuationConstraints& constraints() const override { return constraints_; }
  /// Thruster names, in the order of `params().thrusters` (applied thrust, N). When
  /// has_command_channels(), followed by "<name>.cmd" for each thruster: the held thrust command
  /// after allocation, saturation and deadband, before the reversal gate (the paper's "commanded
  /// thrust" of Fig. 3), N.
  const std::vector<std::string>& channel_names() const override { return names_; }
  /// The thrusters' names: a fault scales a thruster's thrust (failed: zero).
  const std::vector<std::string>& actuator_names() const override { return thruster_names_; }
  /// True with propeller_speed, one_state or two_state dynamics or any reversal threshold > 0.
  bool has_command_channels() const { return command_channels_; }
  /// True when any thruster has a reversal threshold > 0.
  bool has_reversal_gate() const { return reversal_gate_; }
  /// n with first_order (thrusts, N), propeller_speed or one_state (propeller speeds, rad/s)
  /// dynamics, 2n with two_state (n propeller speeds, rad/s, then n axial fluid velocities, m/s),
  /// 0 otherwise.
  int num_states() const override;
  std::unique_ptr<ActuationState> CreateState() const override;
  /// Dynamic thrusters start at rest (zero thrust, zero propeller speed).
  void InitialStates(double* x_act) const override;
  /// Allocates, saturates, applies the deadband and holds the thrust command, then updates the
  /// reversal gate (when a threshold is set). Sets `saturated` when any thruster had to be
  /// clipped, scaled or fixed at a limit. Commands on unactuated DOFs are ignored.
  /// Allocation-free.
  void SetCommand(double t, const Vector6& tau_cmd, const Vector6& nu, ActuationState* state) const override;
  /// tau_applied = T f with f the gated held command (kNone), the thrust states (kFirstOrder),
  /// k omega |omega| (kPropellerSpeed, kOneState) or the lift/drag thrust T(omega, u_a)
  /// (kTwoState), clamped to the box; x_act_dot as in Dynamics.
  /// `channel_out` receives f (N), then the held commands when has_command_channels().
  /// `nu_r` is unused (no inflow losses are modelled). Allocation-free.
  void Evaluate(const double* x_act, const ActuationState& state, const Vector6& nu_r, double* x_act_dot,
                Vector6* tau_applied, double* channel_out) const override;

  /// Parameters as validated (directions normalized).
  const ThrusterParams& params() const { return p_; }
  int num_thrusters() const { return static_cast<int>(p_.thrusters.size()); }
  /// T with rows of unactuated DOFs set exactly to zero.
  const ConfigurationMatrix& configuration_matrix() const { return T_; }
  /// P = W^-1 T_a^T (T_a W^-1 T_a^T)^-1 embedded in n x 6 (zero columns on unactuated DOFs).
  const AllocationMatrix& allocation_matrix() const { return P_; }
  /// Effective allocation weight w_i, k_i (N s^2/rad^2) and reversal threshold (N) of thruster i
  /// (own value or default).
  double weight(int i) const { return p_.weights.empty() ? 1.0 : p_.weights[static_cast<std::size_t>(i)]; }
  double thrust_coefficient(int i) const { return k_[i]; }
  double reversal_threshold(int i) const { return f_rev_[i]; }

  /// The motor torque command (N m) that one_state / two_state dynamics apply for a held thrust
  /// f (N) on thruster i: the steady-state shaft torque of thrust f with all friction zero,
  /// (K_q / k_i) f for one_state and (c_Q / c_T) f for two_state (steady_state_coefficients()).
  /// 0 for the other dynamics.
  double TorqueCommand(int i, double f) const;

  /// Two-state steady state at omega = 1 rad/s (computed at construction): T_ss = c_T w|w| (N s^2/rad^2),
  /// Q_ss = c_Q w|w| (N m s^2/rad^2), u_a,ss = a_u w (m/rad). The model is homogeneous of degree 2 in
  /// (omega, u_a), so these hold at every speed. Zero unless two_state.
  struct SteadyState {
    double c_t = 0.0, c_q = 0.0, a_u = 0.0;
  };
  const SteadyState& steady_state_coefficients() const { return ss_; }

  /// Two-state blade-element thrust T (N) and torque Q (N m) at propeller speed omega (rad/s) and
  /// axial fluid velocity u_a (m/s) (docs/actuation.md §3.12.2). Requires two_state dynamics.
  void LiftDragThrustTorque(double omega, double u_a, double* thrust, double* torque) const;

  /// One step of the reversal gate (a pure function; SetCommand applies it per thruster).
  /// `direction` in {-1, 0, +1} is the engaged turning direction: 0 = stopped (stuck); +-1 =
  /// turning in that direction. Rules, with F = threshold >= 0 and c the new command:
  ///   direction 0:     becomes sign(c) when |c| >= F and c != 0, else stays 0;
  ///   direction d != 0: a command of the opposite sign (c d < 0) disengages it (0) unless
  ///                     |c| >= F, which reverses it at once (-d); otherwise it stays d.
  /// Returns the gated command: c when the new direction is non-zero, else 0.
  static double ReversalGate(double command, double threshold, int* direction);

  /// The thrust command the allocation + saturation + deadband produce for `tau_cmd` (the value
  /// SetCommand holds). Returns true when saturation was active. Allocation-free.
  bool Allocate(const Vector6& tau_cmd, ThrustVector* f) const;

 private:
  void Redistribute(const Vector6& tau_a, ThrustVector* f) const;

  ThrusterParams p_;
  std::vector<std::string> names_;
  std::vector<std::string> thruster_names_;
  DofMask actuated_;
  ConfigurationMatrix T_;
  AllocationMatrix P_;
  ThrustVector f_min_, f_max_, inv_w_, k_, f_rev_;
  bool command_channels_ = false;
  bool reversal_gate_ = false;
  Vector6 tau_min_ = Vector6::Zero(), tau_max_ = Vector6::Zero();
  ActuationConstraints constraints_;
  double eig_tol_ = 0.0;  // pseudo-inverse cut-off on eigenvalues of T D T^T (redistribution)
  // Physical models (one_state / two_state), resolved from the optionals at construction.
  double J_ = 0.0, Kq_ = 0.0, Kv_ = 0.0, tau_c_ = 0.0, tau_s_ = 0.0;
  double half_rho_A_ = 0.0, r_ = 0.0, pitch_ = 0.0, cl_ = 0.0, cd_ = 0.0, m_f_ = 0.0, d_f_ = 0.0;
  SteadyState ss_;
  // Shaft acceleration (rad/s^2) from the net hydrodynamic + drive torque tau_net (friction not
  // included) at speed w: the stiction / Coulomb / viscous rule of docs/actuation.md §3.12.1.
  double ShaftAcceleration(double w, double tau_net) const;
  // Validates the physical parameters of one_state / two_state and computes ss_ (constructor).
  void ResolvePhysicalModel();
};

}  // namespace uvtrack::actuation
