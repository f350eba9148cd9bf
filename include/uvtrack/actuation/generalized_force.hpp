// Direct generalized-force actuation: the commanded tau on the actuated DOFs is applied after
// per-DOF saturation and an optional rate limit. Unactuated DOFs receive zero.
//
// The rate limit acts on the held command: from one controller sample to the next, each DOF's
// applied force changes by at most rate_limit * control_period (a discrete slew limiter, as on a
// real vehicle's command bus). No continuous states.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "uvtrack/actuation/actuation.hpp"
#include "uvtrack/common/serialize.hpp"

namespace uvtrack::actuation {

/// What the model runs on: per-DOF vectors in DOF order.
struct GeneralizedForceParams {
  DofMask actuated = DofMask::All();
  Vector6 tau_min = Vector6::Constant(-1e300);  ///< N or N m
  Vector6 tau_max = Vector6::Constant(1e300);
  Vector6 rate_limit = Vector6::Zero();          ///< N/s or N m/s per DOF; 0 = none
};

/// A generalized-force actuation as a scenario or vehicle file gives it (`type: generalized_force`,
/// docs/vehicle_format.md): the actuated DOFs and the DOFs that have limits, by name. Only the DOFs
/// listed have limits; the others keep GeneralizedForceParams' defaults (unlimited, no rate
/// limit). ToParams() checks it and gives the per-DOF vectors; the controller period a rate limit
/// needs is not part of it (it comes from the build context, registry.hpp).
struct GeneralizedForceSpec {
  static constexpr std::string_view kType = "generalized_force";

  std::vector<std::string> dofs = {"surge", "sway", "heave", "roll", "pitch", "yaw"};  ///< actuated DOFs
  std::map<std::string, Range> limits;        ///< per actuated DOF: [min, max], N or N m
  std::map<std::string, double> rate_limits;  ///< per actuated DOF: > 0, N/s or N m/s

  template <class A>
  void Serialize(A* a) {
    a->Visit("dofs", &dofs);
    a->Visit("limits", &limits);
    a->Visit("rate_limits", &rate_limits);
  }

  /// The model parameters. Throws uvtrack::Error::ForKey naming the field (relative to the spec:
  /// `dofs`, `dofs[1]`, `limits.roll`, `rate_limits.yaw`) on an empty DOF list, an unknown or
  /// repeated DOF name, a limit or rate limit on a DOF that is not actuated, inverted limits, or a
  /// rate limit that is not > 0.
  GeneralizedForceParams ToParams() const;
};

class GeneralizedForceActuation final : public Actuation {
 public:
  /// `control_period` is the controller period h_c (s) the rate limit acts per; it is required
  /// (> 0) only when a rate limit is set. Throws uvtrack::Error::ForKey (keys as in
  /// GeneralizedForceSpec: `limits.<dof>`, `rate_limits.<dof>`) on inverted limits, a negative
  /// rate limit or a rate limit without a control period.
  explicit GeneralizedForceActuation(GeneralizedForceParams p, double control_period = 0.0);

  std::string_view type() const override { return GeneralizedForceSpec::kType; }
  DofMask actuated() const override { return p_.actuated; }
  /// Limits on the actuated DOFs (+-1e300 when unlimited); zero on unactuated DOFs.
  Vector6 tau_min() const override { return tau_min_; }
  Vector6 tau_max() const override { return tau_max_; }
  /// u = the force of each actuated DOF (the channels), B = [e_j] of the actuated DOFs, bounds
  /// tau_min/tau_max (+-inf where |limit| >= 1e300), du_max = rate_limit * control_period (+inf
  /// where there is no rate limit), i.e. exactly what SetCommand enforces.
  const ActuationConstraints& constraints() const override { return constraints_; }
  const std::vector<std::string>& channel_names() const override { return names_; }
  /// The actuated DOFs' force names (= the channels): a fault scales a DOF's force.
  const std::vector<std::string>& actuator_names() const override { return names_; }
  int num_states() const override { return 0; }
  std::unique_ptr<ActuationState> CreateState() const override;
  void InitialStates(double*) const override {}
  void SetCommand(double t, const Vector6& tau_cmd, const Vector6& nu, ActuationState* state) const override;
  void Evaluate(const double* x_act, const ActuationState& state, const Vector6& nu_r, double* x_act_dot,
                Vector6* tau_applied, double* channel_out) const override;

  const GeneralizedForceParams& params() const { return p_; }
  /// The controller period the rate limit was built for (s; 0 when none was given).
  double control_period() const { return control_period_; }

 private:
  GeneralizedForceParams p_;
  double control_period_ = 0.0;
  Vector6 tau_min_ = Vector6::Zero(), tau_max_ = Vector6::Zero();
  std::vector<std::string> names_;
  ActuationConstraints constraints_;
};

}  // namespace uvtrack::actuation
