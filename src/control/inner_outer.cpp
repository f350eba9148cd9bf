// Seed 002 inner/outer-loop controllers (inner_outer.hpp, docs/controllers/inner_outer.md).
#include "uvtrack/control/inner_outer.hpp"

#include <Eigen/LU>
#include <cmath>

#include "uvtrack/common/error.hpp"
#include "uvtrack/control/blocks/adaptation.hpp"
#include "uvtrack/control/blocks/sliding_surface.hpp"
#include "uvtrack/control/blocks/switching.hpp"
#include "uvtrack/control/blocks/validation.hpp"

namespace uvtrack::control {
namespace {

constexpr const char* kWhoOuter = "inner_outer outer loop";
constexpr DofMask kLinear{0b000111u};

/// The estimates of (31) are stepped by explicit Euler after the control of the sample has used
/// them (update after use), each projected onto its box.
constexpr blocks::AdaptationTiming kTiming = blocks::AdaptationTiming::kUpdateAfterUse;

struct PidState final : ControllerState {
  Vector3 integral = Vector3::Zero();  ///< int eps_eta dt, m s
};

struct InnerState final : ControllerState {
  Vector6 int_e = Vector6::Zero();     ///< SMC: int eps dt; ATSMC: int nu~ dt
  Vector6 int_pow = Vector6::Zero();   ///< ATSMC: int sig(nu~)^(a/b) dt
  Vector6 int_sing = Vector6::Zero();  ///< ATSMC: int max(|nu~|, floor)^(a/b-1) sign(nu~) dt
  Vector6 lambda_hat = Vector6::Zero();
  Vector6 kappa_hat = Vector6::Zero();
  Vector3 gamma_hat = Vector3::Zero();
};

using SubMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using SubVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

blocks::Switching ToBlocks(SwitchingKind k) {
  switch (k) {
    case SwitchingKind::kSign: return blocks::Switching::kSign;
    case SwitchingKind::kSat: return blocks::Switching::kSat;
    case SwitchingKind::kTanh: return blocks::Switching::kTanh;
  }
  return blocks::Switching::kSign;
}

const char* LawName(InnerOuterLaw law) {
  switch (law) {
    case InnerOuterLaw::kFlc: return "io_flc inner loop";
    case InnerOuterLaw::kSmc: return "io_smc inner loop";
    case InnerOuterLaw::kAtsmc: return "io_atsmc inner loop";
  }
  return "inner_outer inner loop";
}

void RequireOdd(int v, const char* who, const char* key) {
  if (v <= 0 || v % 2 == 0) {
    blocks::FailParameter(who, key, "must be a positive odd integer (eq. 28) (got " + std::to_string(v) + ")");
  }
}

}  // namespace

// ------------------------------------------------------------------------------------------ outer
InnerOuterPidLoop::InnerOuterPidLoop(InnerOuterPidParams p, double period) : p_(p), period_(period) {
  blocks::RequireNonNegative(p_.kp, kWhoOuter, "outer.kp");
  blocks::RequireNonNegative(p_.ki, kWhoOuter, "outer.ki");
  blocks::RequireNonNegative(p_.kd, kWhoOuter, "outer.kd");
  for (int i = 0; i < 3; ++i) {
    blocks::RequirePositiveLimit(p_.integral_limit[i], kWhoOuter, "outer.integral_limit[" + std::to_string(i) + "]");
  }
  if (!(period_ > 0.0) || !std::isfinite(period_)) throw Error(std::string(kWhoOuter) + ": the period must be > 0 s");
  names_ = {"e.x", "e.y", "e.z", "ie.x", "ie.y", "ie.z"};
}

std::unique_ptr<ControllerState> InnerOuterPidLoop::CreateState() const { return std::make_unique<PidState>(); }

void InnerOuterPidLoop::Compute(const ControlInput& in, ControllerState* state, VirtualControl* out,
                                std::span<double> telemetry) const {
  auto& st = static_cast<PidState&>(*state);
  const MeasuredState& x = *in.x;
  const reference::ReferenceSample& ref = *in.ref;
  const Matrix3& R = x.R_NB;                 // J1(eta) of eq. (1)
  const Vector3 w = x.nu.tail<3>();          // body angular velocity
  const Vector3 v1 = x.nu.head<3>();
  const Vector3 pd_dot = ref.eta_dot.head<3>(), pd_ddot = ref.eta_ddot.head<3>();
  const Vector3 eps = ref.eta.head<3>() - x.p_N;  // eps_eta = eta_d - eta = -eta~ (eq. 15)
  const Vector3 p_dot = R * v1;
  const Vector3 eps_dot = pd_dot - p_dot;
  const Vector3 ff = p_.feedforward ? pd_dot : Vector3::Zero();
  const Vector3 ff_dot = p_.feedforward ? pd_ddot : Vector3::Zero();
  // Eq. (16) in NED, then theta_c = J1^-1 c = R^T c.
  const Vector3 c = ff + p_.kp.cwiseProduct(eps) + p_.ki.cwiseProduct(st.integral) + p_.kd.cwiseProduct(eps_dot);
  // dc/dt with nu_1_dot = 0: eps_ddot = pd_ddot - R (w x v1) - R nu_1_dot.
  const Vector3 c_dot0 = ff_dot + p_.kp.cwiseProduct(eps_dot) + p_.ki.cwiseProduct(eps) +
                         p_.kd.cwiseProduct(pd_ddot - R * w.cross(v1));
  *out = VirtualControl{};
  const Vector3 theta_c = R.transpose() * c;
  out->nu_d.head<3>() = theta_c;
  // d/dt (R^T c) = -w x (R^T c) + R^T c_dot.
  out->nu_d_dot.head<3>() = -w.cross(theta_c) + R.transpose() * c_dot0;
  out->dnu_d_dnu.block<3, 3>(0, 0) = -R.transpose() * p_.kd.asDiagonal() * R;
  out->commanded = kLinear;
  for (int i = 0; i < 3; ++i) {
    telemetry[i] = -eps[i];
    telemetry[3 + i] = st.integral[i];
  }
  // Forward Euler after use, clamped.
  for (int i = 0; i < 3; ++i) {
    const double z = st.integral[i] + period_ * eps[i];
    if (std::isfinite(z)) st.integral[i] = std::clamp(z, -p_.integral_limit[i], p_.integral_limit[i]);
  }
}

// ------------------------------------------------------------------------------------------ inner
InnerOuterLoop::InnerOuterLoop(InnerOuterLaw law, InnerOuterFlcGains flc, InnerOuterSmcGains smc,
                               InnerOuterAtsmcGains atsmc, ControlContext ctx, model::VehicleParams nominal)
    : law_(law), flc_(flc), smc_(smc), atsmc_(atsmc), ctx_(std::move(ctx)), model_(std::move(nominal)) {
  const char* who = LawName(law_);
  ValidateControlContext(ctx_, who);
  if ((ctx_.actuated.bits & kLinear.bits & ~model_.params().locked.bits) == 0) {
    throw Error(std::string(who) + ": needs at least one of surge, sway, heave actuated (the paper's forces in x, y, z)");
  }
  switch (law_) {
    case InnerOuterLaw::kFlc:
      blocks::RequirePositive(flc_.k, who, "k");
      break;
    case InnerOuterLaw::kSmc:
      blocks::RequirePositive(smc_.k, who, "k");
      blocks::RequireNonNegative(smc_.ks, who, "ks");
      blocks::RequireNonNegative(smc_.ws, who, "ws");
      blocks::RequirePositive(smc_.boundary_layer, who, "boundary_layer");
      break;
    case InnerOuterLaw::kAtsmc:
      RequireOdd(atsmc_.a, who, "a");
      RequireOdd(atsmc_.b, who, "b");
      if (!(atsmc_.a < atsmc_.b)) {
        blocks::FailParameter(who, "a", "must be < b (0 < a/b < 1, eq. 28) (got a = " + std::to_string(atsmc_.a) +
                                            ", b = " + std::to_string(atsmc_.b) + ")");
      }
      blocks::RequirePositive(atsmc_.gain_min, who, "gain_min");
      blocks::RequirePositive(atsmc_.gain_max, who, "gain_max");
      if (atsmc_.gain_min > atsmc_.gain_max) blocks::FailParameter(who, "gain_min", "must be <= gain_max");
      blocks::RequirePositive(atsmc_.lambda0, who, "lambda0");
      blocks::RequirePositive(atsmc_.kappa0, who, "kappa0");
      blocks::RequireNonNegative(atsmc_.rate_lambda, who, "rate_lambda");
      blocks::RequireNonNegative(atsmc_.rate_kappa, who, "rate_kappa");
      blocks::RequireNonNegative(atsmc_.gamma0, who, "gamma0");
      blocks::RequireNonNegative(atsmc_.beta, who, "beta");
      blocks::RequirePositive(atsmc_.gamma_max, who, "gamma_max");
      blocks::RequirePositive(atsmc_.boundary_layer, who, "boundary_layer");
      blocks::RequirePositive(atsmc_.singular_floor, who, "singular_floor");
      break;
  }
  auto add6 = [&](const char* prefix) {
    for (int i = 0; i < 6; ++i) names_.push_back(prefix + std::string(kDofNames[i]));
  };
  add6("eps.");
  if (law_ != InnerOuterLaw::kFlc) add6("S.");
  if (law_ == InnerOuterLaw::kAtsmc) {
    add6("lambda_hat.");
    add6("kappa_hat.");
    names_.insert(names_.end(), {"gamma0_hat", "gamma1_hat", "gamma2_hat", "V"});
  }
}

std::string_view InnerOuterLoop::type() const {
  switch (law_) {
    case InnerOuterLaw::kFlc: return "io_flc_inner";
    case InnerOuterLaw::kSmc: return "io_smc_inner";
    case InnerOuterLaw::kAtsmc: return "io_atsmc_inner";
  }
  return "inner_outer_inner";
}

std::unique_ptr<ControllerState> InnerOuterLoop::CreateState() const {
  auto s = std::make_unique<InnerState>();
  const Vector6 lo = Vector6::Constant(atsmc_.gain_min), hi = Vector6::Constant(atsmc_.gain_max);
  s->lambda_hat = atsmc_.lambda0.cwiseMax(lo).cwiseMin(hi);
  s->kappa_hat = atsmc_.kappa0.cwiseMax(lo).cwiseMin(hi);
  s->gamma_hat = atsmc_.gamma0.cwiseMin(Vector3::Constant(atsmc_.gamma_max));
  return s;
}

void InnerOuterLoop::Compute(const ControlInput& in, const VirtualControl& vc, ControllerState* state, Vector6* tau,
                             std::span<double> telemetry) const {
  auto& st = static_cast<InnerState&>(*state);
  const MeasuredState& x = *in.x;
  const double h = ctx_.period;
  const DofMask locked = model_.params().locked;
  const unsigned cbits = ctx_.actuated.bits & vc.commanded.bits & ~locked.bits & 0x3Fu;
  const DofMask controlled{cbits};
  const DofMask free_dofs{~cbits & ~locked.bits & 0x3Fu};

  // eps = theta_c - nu (eq. 17); v = the commanded eps_dot on the controlled DOFs; f = reaching
  // force added to tau (SMC without scale_by_inertia).
  const Vector6 eps = vc.nu_d - x.nu;
  Vector6 v = Vector6::Zero(), f = Vector6::Zero(), S = Vector6::Zero();
  double V = 0.0;
  Vector3 gamma_delta = Vector3::Zero();
  Vector6 lambda_delta = Vector6::Zero(), kappa_delta = Vector6::Zero();
  const double nu_norm = x.nu.allFinite() ? x.nu.norm() : 0.0;
  const Vector3 phi(1.0, nu_norm, nu_norm * nu_norm);  // regressor of the bound (13)
  const double ab = static_cast<double>(atsmc_.a) / static_cast<double>(atsmc_.b);
  double sum_s_sw = 0.0;
  for (int i = 0; i < 6; ++i) {
    if (!controlled.has(i)) {
      st.int_e[i] = st.int_pow[i] = st.int_sing[i] = 0.0;  // re-enters with S = its error
      continue;
    }
    switch (law_) {
      case InnerOuterLaw::kFlc:
        v[i] = -flc_.k[i] * eps[i];  // (18): eps_dot = -K eps
        break;
      case InnerOuterLaw::kSmc: {
        S[i] = blocks::IntegralSurface(eps[i], smc_.k[i], st.int_e[i]);  // (23)
        const double reach = smc_.ks[i] * S[i] + smc_.ws[i] * blocks::Switch(ToBlocks(smc_.switching), S[i], smc_.boundary_layer);
        v[i] = -smc_.k[i] * eps[i];  // the FLC terms of (24)
        if (smc_.scale_by_inertia) {
          v[i] -= reach;  // S_dot = -K_s S - W_s sw(S)
        } else {
          f[i] = reach;   // (24) with the sign that makes (27) hold for eps = theta_c - nu
        }
        break;
      }
      case InnerOuterLaw::kAtsmc: {
        const double e = -eps[i];  // nu~ = nu - theta_c
        S[i] = e + st.lambda_hat[i] * st.int_pow[i] + st.kappa_hat[i] * st.int_e[i];  // (29)
        const double sw = blocks::Switch(ToBlocks(atsmc_.switching), S[i], atsmc_.boundary_layer);
        const double G = st.gamma_hat.dot(phi);
        // (30): nu_dot = theta_c_dot - kappa^ nu~ - lambda^ sig(nu~)^(a/b) - G sw(S) [- singular];
        // as an eps_dot target: the negative of the nu~_dot placed.
        double e_dot = -st.kappa_hat[i] * e - st.lambda_hat[i] * blocks::SignedPower(e, ab) - G * sw;
        if (atsmc_.singular_term) e_dot -= st.lambda_hat[i] * e * ab * st.int_sing[i];
        v[i] = -e_dot;
        sum_s_sw += S[i] * sw;
        lambda_delta[i] = -h * atsmc_.rate_lambda * S[i] * st.int_pow[i];  // (31)
        kappa_delta[i] = -h * atsmc_.rate_kappa * S[i] * st.int_e[i];      // (31)
        V += 0.5 * S[i] * S[i];
        break;
      }
    }
  }
  if (law_ == InnerOuterLaw::kAtsmc) {
    for (int j = 0; j < 3; ++j) {
      gamma_delta[j] = h * atsmc_.beta[j] * phi[j] * sum_s_sw;  // (31): beta_j phi_j sum S sw(S)
      if (atsmc_.beta[j] > 0.0) V += 0.5 * st.gamma_hat[j] * st.gamma_hat[j] / atsmc_.beta[j];  // (33), gamma = 0
    }
  }

  // Accelerations a over the non-locked DOFs: controlled rows place eps_dot = v with
  // theta_c_dot = nu_d_dot + dnu_d_dnu a; free rows are unforced on the nominal model.
  const Vector6 n = model_.BiasForce(x.R_NB, x.nu, x.nu);  // C(nu) nu + D(nu) nu + g(eta), no current
  const Matrix6& M = model_.M();
  const Matrix6& B = vc.dnu_d_dnu;
  int idx[6];
  int nc = 0, na = 0;
  for (int i = 0; i < 6; ++i) {
    if (controlled.has(i)) idx[na++] = i;
  }
  nc = na;
  for (int i = 0; i < 6; ++i) {
    if (free_dofs.has(i)) idx[na++] = i;
  }
  SubMatrix A(na, na);
  SubVector rhs(na);
  for (int r = 0; r < na; ++r) {
    const int i = idx[r];
    for (int c = 0; c < na; ++c) {
      const int j = idx[c];
      A(r, c) = r < nc ? (i == j ? 1.0 : 0.0) - B(i, j) : M(i, j);
    }
    rhs[r] = r < nc ? vc.nu_d_dot[i] - v[i] : -n[i];
  }
  const Eigen::PartialPivLU<SubMatrix> lu(A);
  const SubVector a_sol = lu.solve(rhs);
  Vector6 a = Vector6::Zero();
  for (int r = 0; r < na; ++r) a[idx[r]] = a_sol[r];
  const Vector6 t_full = M * a + n + f;
  Vector6 out = Vector6::Zero();
  for (int r = 0; r < nc; ++r) {
    const int i = idx[r];
    out[i] = std::isfinite(t_full[i]) ? t_full[i] : 0.0;
  }
  *tau = out;

  std::size_t k = 0;
  for (int i = 0; i < 6; ++i) telemetry[k++] = controlled.has(i) ? eps[i] : 0.0;
  if (law_ != InnerOuterLaw::kFlc) {
    for (int i = 0; i < 6; ++i) telemetry[k++] = S[i];
  }
  if (law_ == InnerOuterLaw::kAtsmc) {
    for (int i = 0; i < 6; ++i) telemetry[k++] = st.lambda_hat[i];
    for (int i = 0; i < 6; ++i) telemetry[k++] = st.kappa_hat[i];
    for (int j = 0; j < 3; ++j) telemetry[k++] = st.gamma_hat[j];
    telemetry[k++] = std::isfinite(V) ? V : 0.0;
  }

  // Per-run state, forward Euler after use.
  for (int i = 0; i < 6; ++i) {
    if (!controlled.has(i) || !std::isfinite(eps[i])) continue;
    if (law_ == InnerOuterLaw::kSmc) st.int_e[i] += h * eps[i];
    if (law_ == InnerOuterLaw::kAtsmc) {
      const double e = -eps[i];
      st.int_e[i] += h * e;
      st.int_pow[i] += h * blocks::SignedPower(e, ab);
      st.int_sing[i] += h * std::pow(std::max(std::abs(e), atsmc_.singular_floor), ab - 1.0) * blocks::Sign(e);
    }
  }
  if (law_ == InnerOuterLaw::kAtsmc) {
    const blocks::AdaptationLaw<blocks::UniformBoxProjection> gains{kTiming, {atsmc_.gain_min, atsmc_.gain_max}};
    gains.StepAfterUse(&st.lambda_hat, lambda_delta);
    gains.StepAfterUse(&st.kappa_hat, kappa_delta);
    const blocks::AdaptationLaw<blocks::UniformBoxProjection> gammas{kTiming, {0.0, atsmc_.gamma_max}};
    gammas.StepAfterUse(&st.gamma_hat, gamma_delta);
  }
}

// ------------------------------------------------------------------------------------------ builders
namespace {
std::shared_ptr<CascadeController> Make(const InnerOuterPidParams& outer, InnerOuterLaw law, InnerOuterFlcGains flc,
                                        InnerOuterSmcGains smc, InnerOuterAtsmcGains atsmc, const ControlContext& ctx,
                                        const model::VehicleParams& nominal) {
  return std::make_shared<CascadeController>(std::make_shared<InnerOuterPidLoop>(outer, ctx.period),
                                             std::make_shared<InnerOuterLoop>(law, flc, smc, atsmc, ctx, nominal));
}
}  // namespace

std::shared_ptr<CascadeController> MakeInnerOuter(const InnerOuterFlcParams& p, const ControlContext& ctx,
                                                  const model::VehicleParams& nominal) {
  return Make(p.outer, InnerOuterLaw::kFlc, p.inner, {}, {}, ctx, nominal);
}
std::shared_ptr<CascadeController> MakeInnerOuter(const InnerOuterSmcParams& p, const ControlContext& ctx,
                                                  const model::VehicleParams& nominal) {
  return Make(p.outer, InnerOuterLaw::kSmc, {}, p.inner, {}, ctx, nominal);
}
std::shared_ptr<CascadeController> MakeInnerOuter(const InnerOuterAtsmcParams& p, const ControlContext& ctx,
                                                  const model::VehicleParams& nominal) {
  return Make(p.outer, InnerOuterLaw::kAtsmc, {}, {}, p.inner, ctx, nominal);
}

}  // namespace uvtrack::control
