// Actuation layer base: turns the controller's commanded generalized force into the force applied
// to the plant (architecture.md §3: controllers output generalized force; allocation, saturation
// and actuator dynamics live here).
//
// The simulator calls SetCommand() at each controller sample (zero-order hold) and Evaluate()
// inside every RK4 stage. Actuator dynamics are continuous states integrated with the plant.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "uvtrack/common/types.hpp"

namespace uvtrack::actuation {

/// The set of generalized forces an actuation can apply, in the allocation form a QP or MPC uses
/// directly (docs/actuation.md §6):
///
///   tau = B u,   u_min <= u <= u_max,   |u(t_k) - u(t_k-1)| <= du_max   (controller samples k)
///
/// u is the vector of the actuation's first num_inputs() channels (channel_names(), applied
/// values): the force of each actuated DOF for generalized force (B = the unit columns e_j of the
/// actuated DOFs), the thrust of each thruster for thrusters (B = T, the configuration matrix).
/// Every tau the actuation applies is B u for a u inside these bounds (for an actuation whose
/// forces depend on the speed through the water, fins_propeller, at its declared design speed:
/// docs/actuation.md §3.13.5). Rows of B on unactuated
/// DOFs are exactly zero. A missing bound is +-infinity (also for the 1e300 "unlimited" default
/// of GeneralizedForceParams). Built once with the actuation; reading it does not allocate.
struct ActuationConstraints {
  Eigen::Matrix<double, 6, Eigen::Dynamic> B;  ///< 6 x num_inputs()
  Eigen::VectorXd u_min;                       ///< per input, N or N m (-inf: none)
  Eigen::VectorXd u_max;                       ///< per input, N or N m (+inf: none)
  Eigen::VectorXd du_max;                      ///< largest change per controller sample (+inf: none)
  int num_inputs() const { return static_cast<int>(B.cols()); }
};

/// The fault an actuator is under at present (scheduled faults, docs/faults.md).
struct ActuatorFault {
  double effectiveness = 1.0;  ///< fraction of the actuator's force that remains (0: failed)
  bool stuck = false;          ///< its position state does not move (fins, propeller)
};

/// Per-run discrete state of an actuation model (held commands, rate-limiter memory, ...).
struct ActuationState {
  virtual ~ActuationState() = default;
  /// True when the last SetCommand() had to saturate (any channel at a limit).
  bool saturated = false;
  /// Per actuator (Actuation::actuator_names()), the faults in force; empty when the run
  /// schedules no actuator fault (then Evaluate() skips every fault branch). Sized by the
  /// simulator when the run starts and changed by it only between plant steps, so all four RK4
  /// stages of a step see the same faults. SetCommand() does not read it: the allocation is not
  /// told about faults.
  std::vector<ActuatorFault> faults;
};

class Actuation {
 public:
  virtual ~Actuation() = default;

  virtual std::string_view type() const = 0;
  /// DOFs on which a controller may command force.
  virtual DofMask actuated() const = 0;
  /// Generalized-force limits a controller may read (per DOF, others at zero); +-inf if none.
  virtual Vector6 tau_min() const = 0;
  virtual Vector6 tau_max() const = 0;
  /// The exact linear description of the applicable generalized forces (see ActuationConstraints).
  /// Unlike tau_min()/tau_max() it is not conservative: its boundary is reached (fins_propeller:
  /// every input bound is reached, but its box relaxes the thrust-torque and lift-drag couplings).
  virtual const ActuationConstraints& constraints() const = 0;

  /// Actuator channels (generalized-force DOFs, or thrusters), logged as "act.<name>".
  virtual const std::vector<std::string>& channel_names() const = 0;
  /// Number of continuous actuator states integrated with the plant.
  virtual int num_states() const = 0;

  virtual std::unique_ptr<ActuationState> CreateState() const = 0;
  /// Initial values of the continuous states (size num_states()).
  virtual void InitialStates(double* x_act) const = 0;

  /// Called at each controller sample: commanded generalized force -> held channel commands.
  /// `nu` is the body velocity (u v w p q r) the vehicle's computer knows at that sample: the
  /// simulator passes the sensed velocity the controller was given (MeasuredState::nu; with
  /// sensors, the held sensor reading), not the true state and not the velocity relative to the
  /// water (a vehicle rarely measures the current). A speed-dependent allocation (fins,
  /// docs/actuation.md §3.13) uses it to choose the actuator commands; actuations whose
  /// allocation does not depend on the speed (generalized force, thrusters) ignore it.
  /// Must not allocate.
  virtual void SetCommand(double t, const Vector6& tau_cmd, const Vector6& nu, ActuationState* state) const = 0;

  /// The physical actuators a scheduled fault can target (docs/faults.md §2): generalized force:
  /// its actuated DOFs (X, Y, Z, K, M, N); thrusters: each thruster's name; fins_propeller:
  /// `propeller` then each fin's name. Fixed for the actuation's lifetime.
  virtual const std::vector<std::string>& actuator_names() const = 0;
  /// Empty when actuator i (of actuator_names()) can be stuck, at its present position or at
  /// `value`; otherwise what is wrong, for the message (no position state; value out of range).
  virtual std::string StuckRefusal(int i, std::optional<double> value) const {
    (void)i;
    (void)value;
    return "a " + std::string(type()) + " actuation's actuators have no position that could stick; use "
           "'effectiveness' or 'failed'";
  }
  /// Puts actuator i's position state at `value` (fins: rad, propeller: rpm), for a stuck fault
  /// with a value; the simulator calls it at the onset. Only when StuckRefusal(i, value) is empty.
  virtual void SetActuatorPosition(int i, double value, double* x_act) const {
    (void)i;
    (void)value;
    (void)x_act;
  }

  /// Continuous part: derivatives of the actuator states, the applied generalized force and, when
  /// `channel_out` is not null, the applied value of each channel. Applies state.faults when it is
  /// not empty (docs/faults.md §2). Must not allocate.
  virtual void Evaluate(const double* x_act, const ActuationState& state, const Vector6& nu_r,
                        double* x_act_dot, Vector6* tau_applied, double* channel_out) const = 0;
};

}  // namespace uvtrack::actuation
