#include "uvtrack/actuation/generalized_force.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "uvtrack/common/error.hpp"

namespace uvtrack::actuation {

namespace {
struct GfState final : ActuationState {
  Vector6 held = Vector6::Zero();  // starts at zero: a rate limit also applies to the first command
};
}  // namespace

namespace {

constexpr std::string_view kDofHint = "use surge, sway, heave, roll, pitch or yaw";

int DofIndex(std::string_view name) {
  for (int i = 0; i < 6; ++i) {
    if (name == kDofNames[i]) return i;
  }
  return -1;
}

std::string Quoted(std::string_view s) {
  std::string q = "'";
  q.append(s).append("'");
  return q;
}

}  // namespace

GeneralizedForceParams GeneralizedForceSpec::ToParams() const {
  GeneralizedForceParams p;
  if (dofs.empty()) throw Error::ForKey("dofs", "at least one actuated DOF is required");
  p.actuated = DofMask::None();
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    const std::string key = "dofs[" + std::to_string(i) + "]";
    const int d = DofIndex(dofs[i]);
    if (d < 0) throw Error::ForKey(key, "unknown DOF " + Quoted(dofs[i]) + "; " + std::string(kDofHint));
    if (p.actuated.has(d)) throw Error::ForKey(key, "DOF " + Quoted(dofs[i]) + " listed twice");
    p.actuated.set(d);
  }
  for (const auto& [dof, r] : limits) {
    const std::string key = "limits." + dof;
    const int d = DofIndex(dof);
    if (d < 0) throw Error::ForKey(key, "unknown DOF " + Quoted(dof) + "; " + std::string(kDofHint));
    if (!p.actuated.has(d)) throw Error::ForKey(key, "a limit on " + Quoted(dof) + ", which is not in dofs");
    if (!(r.min <= r.max)) throw Error::ForKey(key, "inverted limits: min > max; write [min, max] with min <= max");
    p.tau_min[d] = r.min;
    p.tau_max[d] = r.max;
  }
  for (const auto& [dof, r] : rate_limits) {
    const std::string key = "rate_limits." + dof;
    const int d = DofIndex(dof);
    if (d < 0) throw Error::ForKey(key, "unknown DOF " + Quoted(dof));
    if (!p.actuated.has(d)) throw Error::ForKey(key, "a rate limit on " + Quoted(dof) + ", which is not in dofs");
    if (!(r > 0.0)) throw Error::ForKey(key, "a rate limit must be > 0 (remove it for none)");
    p.rate_limit[d] = r;
  }
  return p;
}

GeneralizedForceActuation::GeneralizedForceActuation(GeneralizedForceParams p, double control_period)
    : p_(p), control_period_(control_period) {
  for (int i = 0; i < 6; ++i) {
    const std::string dof(kDofNames[i]);
    if (!(p_.tau_min[i] <= p_.tau_max[i])) {
      throw Error::ForKey("limits." + dof, "generalized-force limits of " + dof + " are inverted (min > max)");
    }
    if (p_.rate_limit[i] < 0.0) throw Error::ForKey("rate_limits." + dof, "rate limit of " + dof + " must be >= 0");
    if (p_.rate_limit[i] > 0.0 && !(control_period_ > 0.0)) {
      throw Error::ForKey("rate_limits." + dof, "a rate limit needs the controller period (control_period > 0)");
    }
  }
  for (int i = 0; i < 6; ++i) {
    if (p_.actuated.has(i)) {
      names_.push_back(std::string(kTauNames[i]));
      tau_min_[i] = p_.tau_min[i];
      tau_max_[i] = p_.tau_max[i];
    }
  }
  // tau = B u with u the held force of each actuated DOF (the channels, in DOF order).
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kUnlimited = 1e300;  // GeneralizedForceParams' default: no limit
  const int m = p_.actuated.count();
  ActuationConstraints& c = constraints_;
  c.B = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, m);
  c.u_min.resize(m);
  c.u_max.resize(m);
  c.du_max.resize(m);
  for (int j = 0, k = 0; j < 6; ++j) {
    if (!p_.actuated.has(j)) continue;
    c.B(j, k) = 1.0;
    c.u_min[k] = p_.tau_min[j] <= -kUnlimited ? -kInf : p_.tau_min[j];
    c.u_max[k] = p_.tau_max[j] >= kUnlimited ? kInf : p_.tau_max[j];
    c.du_max[k] = p_.rate_limit[j] > 0.0 ? p_.rate_limit[j] * control_period_ : kInf;  // SetCommand's dmax
    ++k;
  }
}

std::unique_ptr<ActuationState> GeneralizedForceActuation::CreateState() const { return std::make_unique<GfState>(); }

void GeneralizedForceActuation::SetCommand(double, const Vector6& tau_cmd, const Vector6&, ActuationState* state) const {
  auto* s = static_cast<GfState*>(state);
  bool sat = false;
  for (int i = 0; i < 6; ++i) {
    if (!p_.actuated.has(i)) {
      s->held[i] = 0.0;
      continue;
    }
    double v = tau_cmd[i];
    if (v > p_.tau_max[i]) {
      v = p_.tau_max[i];
      sat = true;
    } else if (v < p_.tau_min[i]) {
      v = p_.tau_min[i];
      sat = true;
    }
    if (p_.rate_limit[i] > 0.0) {
      const double dmax = p_.rate_limit[i] * control_period_;
      const double dv = std::clamp(v - s->held[i], -dmax, dmax);
      if (dv != v - s->held[i]) sat = true;
      v = s->held[i] + dv;
    }
    s->held[i] = v;
  }
  s->saturated = sat;
}

void GeneralizedForceActuation::Evaluate(const double*, const ActuationState& state, const Vector6&, double*,
                                         Vector6* tau_applied, double* channel_out) const {
  const auto& s = static_cast<const GfState&>(state);
  *tau_applied = s.held;
  if (!s.faults.empty()) {
    // A fault keeps the fraction `effectiveness` of the DOF's force (actuators = actuated DOFs).
    int k = 0;
    for (int i = 0; i < 6; ++i) {
      if (p_.actuated.has(i)) (*tau_applied)[i] *= s.faults[static_cast<std::size_t>(k++)].effectiveness;
    }
  }
  if (channel_out) {
    int k = 0;
    for (int i = 0; i < 6; ++i) {
      if (p_.actuated.has(i)) channel_out[k++] = (*tau_applied)[i];
    }
  }
}

}  // namespace uvtrack::actuation
