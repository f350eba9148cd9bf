// Sliding-mode velocity loop, Hong et al. 2024 eqs. (34)-(38) (sliding_mode_velocity.hpp,
// docs/controllers/sliding_mode_velocity.md).
#include "uvtrack/control/sliding_mode_velocity.hpp"

#include <Eigen/Cholesky>

#include "uvtrack/common/error.hpp"
#include "uvtrack/control/blocks/switching.hpp"
#include "uvtrack/control/blocks/validation.hpp"

namespace uvtrack::control {

namespace {

constexpr std::string_view kWho = "sliding_mode_velocity loop";

struct SlidingModeVelocityState final : ControllerState {
  Vector6 integral = Vector6::Zero();  ///< int_0^t (e + sig(e)^r) dt per DOF (without C)
  std::unique_ptr<estimation::ObserverState> observer;
};

// Fixed-capacity (at most 6 x 6) dynamic-size blocks: sub-matrices of M without heap allocation.
using SubMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using SubVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

}  // namespace

SlidingModeVelocityLoop::SlidingModeVelocityLoop(SlidingModeVelocityParams p, ControlContext ctx,
                                                 model::VehicleParams nominal)
    : p_(std::move(p)), ctx_(std::move(ctx)), model_(std::move(nominal)) {
  ValidateControlContext(ctx_, kWho);
  blocks::RequireNonNegative(p_.c, kWho, "c");
  blocks::RequirePositive(p_.k1, kWho, "k1");
  blocks::RequireNonNegative(p_.k2, kWho, "k2");
  for (int i = 0; i < 6; ++i) {
    blocks::RequireOpenInterval(p_.r[i], 0.0, 1.0, kWho, "r." + std::string(kDofNames[i]),
                                "the exponent r of eqs. (35) and (38) is in (0, 1)");
  }
  observer_ = estimation::BuildControllerObserver(p_.disturbance_observer, {ctx_.period, model_.params()});
  for (const char* prefix : {"ev.", "s."}) {
    for (int i = 0; i < 6; ++i) names_.push_back(prefix + std::string(kDofNames[i]));
  }
  if (observer_) {
    for (int i = 0; i < 6; ++i) names_.push_back("dhat." + std::string(kDofNames[i]));
  }
}

std::unique_ptr<ControllerState> SlidingModeVelocityLoop::CreateState() const {
  auto s = std::make_unique<SlidingModeVelocityState>();
  if (observer_) s->observer = observer_->CreateState();
  return s;
}

void SlidingModeVelocityLoop::Compute(const ControlInput& in, const VirtualControl& vc, ControllerState* state,
                                      Vector6* tau, std::span<double> telemetry) const {
  auto& st = static_cast<SlidingModeVelocityState&>(*state);
  const MeasuredState& x = *in.x;
  const DofMask locked = model_.params().locked;
  const unsigned controlled_bits = ctx_.actuated.bits & vc.commanded.bits & ~locked.bits & 0x3Fu;
  const DofMask controlled{controlled_bits};
  const DofMask free_dofs{~controlled_bits & ~locked.bits & 0x3Fu};

  const Vector6 d_hat = observer_ ? observer_->Estimate(in.t, x, st.observer.get()) : Vector6::Zero();
  const Vector6 e = x.nu - vc.nu_d;  // eq. (34)
  Vector6 s = Vector6::Zero(), a_cmd = Vector6::Zero(), e_out = Vector6::Zero();
  for (int i = 0; i < 6; ++i) {
    if (!controlled.has(i)) {
      st.integral[i] = 0.0;  // re-enters the controlled set with s = e
      continue;
    }
    const double sig_e = blocks::SignedPower(e[i], p_.r[i]);
    s[i] = e[i] + p_.c[i] * st.integral[i];                                          // (35)
    const double eps = p_.c[i] * e[i] + p_.c[i] * sig_e + p_.k1[i] * s[i] +
                       p_.k2[i] * blocks::SignedPower(s[i], p_.r[i]);                // (38)
    a_cmd[i] = vc.nu_d_dot[i] - eps;                                                  // (36)
    e_out[i] = e[i];
    // The integral of (35) up to t_k is used at sample k, then advanced (forward Euler).
    st.integral[i] += ctx_.period * (e[i] + sig_e);
  }

  // tau_C = M_CC a_C + M_CF a_F + n_C - d_hat_C with the free DOFs unforced:
  // M_FC a_C + M_FF a_F + n_F = d_hat_F (their nominal acceleration under tau_F = 0).
  const Vector6 n = model_.BiasForce(x.R_NB, x.nu, x.nu);  // the loop's model knows no current
  const Matrix6& M = model_.M();
  int ic[6], jf[6];
  int nc = 0, nf = 0;
  for (int i = 0; i < 6; ++i) {
    if (controlled.has(i)) ic[nc++] = i;
    if (free_dofs.has(i)) jf[nf++] = i;
  }
  SubVector a_f = SubVector::Zero(nf);
  if (nf > 0 && nc > 0) {
    SubMatrix M_ff(nf, nf);
    SubVector rhs(nf);
    for (int a = 0; a < nf; ++a) {
      rhs[a] = d_hat[jf[a]] - n[jf[a]];
      for (int b = 0; b < nc; ++b) rhs[a] -= M(jf[a], ic[b]) * a_cmd[ic[b]];
      for (int b = 0; b < nf; ++b) M_ff(a, b) = M(jf[a], jf[b]);
    }
    const Eigen::LDLT<SubMatrix> ldlt(M_ff);
    a_f = ldlt.solve(rhs);
  }
  Vector6 out = Vector6::Zero();
  for (int a = 0; a < nc; ++a) {
    const int i = ic[a];
    double t = n[i] - d_hat[i];
    for (int b = 0; b < nc; ++b) t += M(i, ic[b]) * a_cmd[ic[b]];
    for (int b = 0; b < nf; ++b) t += M(i, jf[b]) * a_f[b];
    out[i] = t;
  }
  *tau = out;
  if (observer_) {
    // The observer is told the force the actuation can deliver of this command (the known limits).
    observer_->Advance(in.t, x, out.cwiseMax(ctx_.tau_min).cwiseMin(ctx_.tau_max), st.observer.get());
  }
  for (int i = 0; i < 6; ++i) {
    telemetry[i] = e_out[i];
    telemetry[6 + i] = s[i];
    if (observer_) telemetry[12 + i] = d_hat[i];
  }
}

}  // namespace uvtrack::control
