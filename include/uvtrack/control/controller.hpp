// The controller interface (architecture.md §3).
//
// A Controller is immutable after construction. Everything that changes during a run lives in a
// ControllerState it creates; a reset is a new state. Compute() must not allocate (a test proves
// it for every shipped controller). Controllers output generalized force on the actuated DOFs;
// saturation and allocation belong to the actuation layer, whose limits a controller may read
// through ControlContext.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "uvtrack/actuation/actuation.hpp"
#include "uvtrack/common/types.hpp"
#include "uvtrack/reference/reference.hpp"

namespace uvtrack::control {

/// What a controller measures of the vehicle (possibly through sensor models).
struct MeasuredState {
  Vector3 p_N = Vector3::Zero();               ///< NED position, m
  Quaternion q_NB = Quaternion::Identity();    ///< attitude
  Matrix3 R_NB = Matrix3::Identity();
  Vector3 rpy = Vector3::Zero();               ///< Euler zyx (phi, theta, psi), rad
  Vector6 nu = Vector6::Zero();                ///< body velocity (u v w p q r)
  Vector6 eta() const {
    Vector6 e;
    e << p_N, rpy;
    return e;
  }
};

/// Facts about the loop a controller is built into (fixed for its lifetime).
struct ControlContext {
  double period = 0.01;                  ///< controller sample period, s
  DofMask actuated = DofMask::All();     ///< DOFs the actuation can command
  Vector6 tau_min = Vector6::Constant(-1e300);
  Vector6 tau_max = Vector6::Constant(1e300);
  /// The actuation's exact feasible set tau = B u, u_min <= u <= u_max, |du| <= du_max
  /// (actuation::ActuationConstraints; shares ownership of the actuation). Set by the scenario
  /// layer and Simulator::context(); null when a controller is built without an actuation (the
  /// box above is then all it knows). For optimizing controllers (MPC, allocation-aware laws).
  std::shared_ptr<const actuation::ActuationConstraints> constraints;
};

/// Checks the facts every controller relies on: a positive finite period, at least one actuated
/// DOF, every DOF of `required` actuated, and ordered, non-NaN limits. Throws uvtrack::Error
/// prefixed with `who` (controller constructors call it; it is not for the control step).
void ValidateControlContext(const ControlContext& ctx, std::string_view who, DofMask required = DofMask::None());

struct ControllerState {
  virtual ~ControllerState() = default;
};

/// How far ahead a controller wants to see the reference: `samples` samples spaced `spacing`
/// seconds (a model-predictive controller's horizon N_p and sample time T). None by default.
struct PreviewRequest {
  int samples = 0;
  double spacing = 0.0;  ///< s, > 0 when samples > 0
};

struct ControlInput {
  double t = 0.0;
  const MeasuredState* x = nullptr;
  const reference::ReferenceSample* ref = nullptr;
  /// The reference at t + k * spacing, k = 1..samples (Controller::preview()); empty when none
  /// was requested. Filled by the simulator into memory it owns (no allocation per sample). For a
  /// staged reference the preview uses the stage that is active at t (a stage switch is decided
  /// by the vehicle's position, which the preview cannot know).
  std::span<const reference::ReferenceSample> preview;
};

/// The outcome of one control step, recorded in the log (column `control_status`, for
/// controllers whose reports_status() is true). Outcomes are values, never exceptions.
enum class ControlStatus : int {
  kOk = 0,          ///< the law was evaluated as designed
  kInaccurate = 1,  ///< e.g. an optimizer stopped at its iteration or time limit with a usable iterate
  kInfeasible = 2,  ///< the problem had no solution; the output is the controller's safe fallback
  kFallback = 3,    ///< a fallback law was used for another reason (documented by the controller)
};

struct ControlOutput {
  Vector6 tau = Vector6::Zero();   ///< commanded generalized force (zero on unactuated DOFs)
  std::span<double> telemetry;     ///< sized telemetry_names().size(), filled by Compute
  ControlStatus status = ControlStatus::kOk;  ///< reset to kOk by the simulator before each Compute
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// The config tag (e.g. "pid").
  virtual std::string_view type() const = 0;
  /// Names of the telemetry scalars, in output order.
  virtual const std::vector<std::string>& telemetry_names() const = 0;
  virtual std::unique_ptr<ControllerState> CreateState() const = 0;
  virtual void Compute(const ControlInput& in, ControllerState* state, ControlOutput* out) const = 0;
  /// The reference preview this controller needs (ControlInput::preview).
  virtual PreviewRequest preview() const { return {}; }
  /// True when Compute can report a status other than kOk; the log then has `control_status`.
  virtual bool reports_status() const { return false; }
};

// ---- two-loop composition ----

/// What an outer (kinematic) loop hands to the inner (dynamic) loop: the virtual control nu_d,
/// its exact time derivative along the measured motion, and its second derivative split by the
/// body acceleration, which only the inner loop's model can predict:
///
///   nu_d_ddot = dnu_d_dot_dnu * nu_dot + nu_d_ddot_rest
///
/// (nu_d_dot is a function of the pose, the body velocity nu and the reference; nu_dot enters its
/// derivative only through nu). An inner loop that needs nu_d_ddot (a relative-degree-two
/// channel, seed 003) uses these instead of re-deriving the outer law or differentiating
/// numerically. An outer loop that does not provide the second derivative leaves both fields zero.
struct VirtualControl {
  Vector6 nu_d = Vector6::Zero();            ///< desired body velocity
  Vector6 nu_d_dot = Vector6::Zero();        ///< d(nu_d)/dt along the measured motion
  Matrix6 dnu_d_dot_dnu = Matrix6::Zero();   ///< d(nu_d_dot)/d(nu): the coefficient of nu_dot in nu_d_ddot
  Vector6 nu_d_ddot_rest = Vector6::Zero();  ///< nu_d_ddot with nu_dot = 0
  /// d(nu_d)/d(nu), for an outer loop whose nu_d depends on the measured body velocity itself (a
  /// derivative term on the pose error, seed 002 eq. 16). Its nu_d_dot then excludes the term
  /// dnu_d_dnu * nu_dot, which an inner loop adds with the acceleration it commands (the inner
  /// loops of seed 002 solve for it exactly). Zero for outer loops whose nu_d depends on the
  /// pose and the reference only (then nu_d_dot is the whole derivative).
  Matrix6 dnu_d_dnu = Matrix6::Zero();
  /// The outer loop's outcome (an optimizing guidance law: MPC). A cascade reports it as its own.
  ControlStatus status = ControlStatus::kOk;
  /// The DOFs whose nu_d the outer loop commands (a state-transform MPC commands u, w, q while
  /// diving); an inner loop leaves the others uncontrolled. Default: all.
  DofMask commanded = DofMask::All();
};

/// Outer (kinematic) loop: pose error -> desired body velocity and its derivatives.
class KinematicLoop {
 public:
  virtual ~KinematicLoop() = default;
  virtual std::string_view type() const = 0;
  virtual const std::vector<std::string>& telemetry_names() const = 0;
  virtual std::unique_ptr<ControllerState> CreateState() const = 0;
  virtual void Compute(const ControlInput& in, ControllerState* state, VirtualControl* out,
                       std::span<double> telemetry) const = 0;
  /// The reference preview the outer loop needs (a cascade requests it for its loops).
  virtual PreviewRequest preview() const { return {}; }
  /// True when Compute can set VirtualControl::status to something other than kOk.
  virtual bool reports_status() const { return false; }
};

/// Inner (dynamic) loop: velocity tracking -> generalized force.
class DynamicLoop {
 public:
  virtual ~DynamicLoop() = default;
  virtual std::string_view type() const = 0;
  virtual const std::vector<std::string>& telemetry_names() const = 0;
  virtual std::unique_ptr<ControllerState> CreateState() const = 0;
  virtual void Compute(const ControlInput& in, const VirtualControl& virtual_control, ControllerState* state,
                       Vector6* tau, std::span<double> telemetry) const = 0;
};

/// Outer kinematic loop followed by an inner dynamic loop. Telemetry: the outer loop's names
/// prefixed "outer.", then nu_d (6), then the inner loop's names prefixed "inner.". The outer
/// loop's preview request and status are the cascade's (both loops see the same preview).
class CascadeController final : public Controller {
 public:
  CascadeController(std::shared_ptr<const KinematicLoop> outer, std::shared_ptr<const DynamicLoop> inner);
  std::string_view type() const override { return "cascade"; }
  const std::vector<std::string>& telemetry_names() const override { return names_; }
  std::unique_ptr<ControllerState> CreateState() const override;
  void Compute(const ControlInput& in, ControllerState* state, ControlOutput* out) const override;
  PreviewRequest preview() const override { return outer_->preview(); }
  bool reports_status() const override { return outer_->reports_status(); }

 private:
  std::shared_ptr<const KinematicLoop> outer_;
  std::shared_ptr<const DynamicLoop> inner_;
  std::vector<std::string> names_;
};

}  // namespace uvtrack::control
