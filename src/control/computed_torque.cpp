#include "uvtrack/control/computed_torque.hpp"

#include <cmath>

#include "uvtrack/common/error.hpp"
#include "uvtrack/control/blocks/validation.hpp"
#include "uvtrack/control/pid.hpp"

namespace uvtrack::control {

namespace {

struct ComputedTorqueState final : ControllerState {
  std::unique_ptr<estimation::ObserverState> observer;
};

}  // namespace

ComputedTorqueController::ComputedTorqueController(ComputedTorqueParams p, ControlContext ctx,
                                                   model::VehicleParams nominal)
    : p_(p), ctx_(ctx), model_(std::move(nominal)) {
  const std::string who = "computed_torque controller";
  ValidateControlContext(ctx_, who);
  blocks::RequireNonNegative(p_.kp, who, "kp");
  blocks::RequireNonNegative(p_.kd, who, "kd");
  for (int i = 0; i < 6; ++i) {
    const std::string dof(kDofNames[i]);
    for (const auto& [g, key] : {std::pair<const Vector6*, const char*>{&p_.kp, "kp"}, {&p_.kd, "kd"}}) {
      if (ctx_.actuated.has(i) && (*g)[i] == 0.0) {
        blocks::FailParameter(who, std::string(key) + "." + dof,
                              "must be > 0 on the actuated DOF " + dof +
                                  " (kp = omega_n^2 in 1/s^2, kd = 2 zeta omega_n in 1/s)");
      }
    }
  }
  observer_ = estimation::BuildControllerObserver(p_.disturbance_observer, {ctx_.period, model_.params()});
  for (int i = 0; i < 6; ++i) names_.push_back("e." + std::string(kDofNames[i]));
  for (int i = 0; i < 6; ++i) names_.push_back("ev." + std::string(kDofNames[i]));
  if (observer_) {
    for (int i = 0; i < 6; ++i) names_.push_back("dhat." + std::string(kDofNames[i]));
  }
}

std::unique_ptr<ControllerState> ComputedTorqueController::CreateState() const {
  auto s = std::make_unique<ComputedTorqueState>();
  if (observer_) s->observer = observer_->CreateState();
  return s;
}

void ComputedTorqueController::Compute(const ControlInput& in, ControllerState* state, ControlOutput* out) const {
  const MeasuredState& x = *in.x;
  TrackingErrorB err;
  ComputeTrackingErrorB(x, *in.ref, &err);
  const Vector6 a = err.a_d_B + p_.kd.cwiseProduct(err.e_v) + p_.kp.cwiseProduct(err.e);
  // The controller knows no current: its model sees nu_r = nu.
  Vector6 tau = model_.BiasForce(x.R_NB, x.nu, x.nu);
  tau.noalias() += model_.M() * a;
  Vector6 d_hat = Vector6::Zero();
  auto& st = static_cast<ComputedTorqueState&>(*state);
  if (observer_) {
    d_hat = observer_->Estimate(in.t, x, st.observer.get());
    tau -= d_hat;
  }
  for (int i = 0; i < 6; ++i) {
    if (!ctx_.actuated.has(i)) tau[i] = 0.0;
  }
  out->tau = tau;
  if (observer_) {
    // The observer is told the force the actuation can deliver of this command (the known limits).
    observer_->Advance(in.t, x, tau.cwiseMax(ctx_.tau_min).cwiseMin(ctx_.tau_max), st.observer.get());
  }
  auto& tel = out->telemetry;
  for (int i = 0; i < 6; ++i) {
    tel[i] = err.e[i];
    tel[6 + i] = err.e_v[i];
  }
  if (observer_) {
    for (int i = 0; i < 6; ++i) tel[12 + i] = d_hat[i];
  }
}

}  // namespace uvtrack::control
