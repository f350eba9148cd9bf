// Computed-torque (feedback-linearizing) tracking controller in the body frame with its own
// nominal model (docs/controllers/computed_torque.md):
//
//   a   = a_d^B + Kd e_v + Kp e                          commanded body acceleration
//   tau = M_hat a + C_hat_RB(nu) nu + C_hat_A(nu) nu + D_hat(nu) nu + g_hat(eta)
//       = M_hat a + VehicleModel::BiasForce(R_NB, nu, nu)   (nominal model; no current estimate)
//
// with e, e_v, a_d^B the body-frame pose error, velocity error and desired acceleration of
// TrackingErrorB (pid.hpp). With an exact model and full actuation the plant obeys nu_dot = a, so
// the velocity error satisfies d/dt e_v = -Kd e_v - Kp e exactly; see the doc for the resulting
// pose-error dynamics and their stability.
//
// With a disturbance observer (estimation/registry.hpp) the law subtracts its estimate:
//   tau = M_hat a + BiasForce - d_hat
// on the actuated DOFs (disturbance-observer-based compensation; docs/observers.md §4).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uvtrack/common/serialize.hpp"
#include "uvtrack/control/controller.hpp"
#include "uvtrack/estimation/registry.hpp"
#include "uvtrack/model/vehicle_model.hpp"

namespace uvtrack::control {

struct ComputedTorqueParams {
  static constexpr std::string_view kType = "computed_torque";
  /// Stiffness of the commanded error dynamics (omega_n^2 per DOF), 1/s^2. Required: > 0 on every
  /// actuated DOF.
  Vector6 kp = Vector6::Zero();
  /// Damping of the commanded error dynamics (2 zeta omega_n per DOF), 1/s. Required: > 0 on every
  /// actuated DOF.
  Vector6 kd = Vector6::Zero();
  /// Optional disturbance observer on the controller's nominal model and period; its estimate
  /// is subtracted from tau on the actuated DOFs.
  std::optional<estimation::ObserverSpec> disturbance_observer;

  template <class A>
  void Serialize(A* a) {
    a->Visit("kp", &kp, kRequired);
    a->Visit("kd", &kd, kRequired);
    a->Visit("disturbance_observer", &disturbance_observer);
  }
};

class ComputedTorqueController final : public Controller {
 public:
  /// `nominal` is the controller's own model of the vehicle (possibly perturbed w.r.t. the plant).
  /// Throws uvtrack::Error on non-positive or non-finite gains, an invalid nominal vehicle or context,
  /// or an invalid observer (key "disturbance_observer.<field>").
  ComputedTorqueController(ComputedTorqueParams p, ControlContext ctx, model::VehicleParams nominal);

  std::string_view type() const override { return ComputedTorqueParams::kType; }
  /// e.<dof> (6, body-frame pose error, m / rad), ev.<dof> (6, body-frame velocity error, m/s, rad/s);
  /// with an observer also dhat.<dof> (6, its estimate, N / N m).
  const std::vector<std::string>& telemetry_names() const override { return names_; }
  std::unique_ptr<ControllerState> CreateState() const override;
  void Compute(const ControlInput& in, ControllerState* state, ControlOutput* out) const override;

  const ComputedTorqueParams& params() const { return p_; }
  const model::VehicleModel& nominal_model() const { return model_; }

 private:
  ComputedTorqueParams p_;
  ControlContext ctx_;
  model::VehicleModel model_;
  std::shared_ptr<const estimation::DisturbanceObserver> observer_;  ///< null without disturbance_observer
  std::vector<std::string> names_;
};

}  // namespace uvtrack::control
