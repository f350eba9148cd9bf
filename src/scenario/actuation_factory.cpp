#include <limits>

#include "scenario/factories.hpp"
#include "scenario/vehicle_config.hpp"
#include "uvtrack/actuation/generalized_force.hpp"
#include "uvtrack/actuation/thrusters.hpp"

namespace uvtrack::scenario {

namespace {

std::shared_ptr<const actuation::Actuation> BuildGf(const GeneralizedForceConfig& c, double control_period,
                                                    const SourceMap& map, const std::string& path) {
  actuation::GeneralizedForceParams p;
  p.actuated = ParseDofListForActuation(c.dofs, map, path + ".dofs");
  p.control_period = control_period;
  for (const auto& [dof, r] : c.limits) {
    const int d = DofFromName(dof);
    if (d < 0) map.Fail(path + ".limits." + dof, "unknown DOF '" + dof + "'; use surge, sway, heave, roll, pitch or yaw");
    if (!p.actuated.has(d)) map.Fail(path + ".limits." + dof, "a limit on '" + dof + "', which is not in dofs");
    p.tau_min[d] = r.min;
    p.tau_max[d] = r.max;
  }
  for (const auto& [dof, r] : c.rate_limits) {
    const int d = DofFromName(dof);
    if (d < 0) map.Fail(path + ".rate_limits." + dof, "unknown DOF '" + dof + "'");
    if (!p.actuated.has(d)) map.Fail(path + ".rate_limits." + dof, "a rate limit on '" + dof + "', which is not in dofs");
    if (!(r > 0.0)) map.Fail(path + ".rate_limits." + dof, "a rate limit must be > 0 (remove it for none)");
    p.rate_limit[d] = r;
  }
  try {
    return std::make_shared<actuation::GeneralizedForceActuation>(p);
  } catch (const Error& e) {
    map.Fail(path, e.what());
  }
}

std::shared_ptr<const actuation::Actuation> BuildThrusters(const ThrustersConfig& c, const SourceMap& map,
                                                           const std::string& path) {
  actuation::ThrusterParams p;
  if (c.thrusters.empty()) map.Fail(path + ".thrusters", "at least one thruster is required");
  if (!c.weights.empty() && c.weights.size() != c.thrusters.size()) {
    map.Fail(path + ".weights", "expected one weight per thruster (" + std::to_string(c.thrusters.size()) + "), got " +
                                    std::to_string(c.weights.size()));
  }
  for (std::size_t i = 0; i < c.thrusters.size(); ++i) {
    const auto& t = c.thrusters[i];
    actuation::ThrusterSpec s;
    s.name = t.name;
    s.position = t.position;
    s.direction = t.direction;
    s.f_min = t.min;
    s.f_max = t.max;
    if (!c.weights.empty()) s.weight = c.weights[i];
    const std::string tp = path + ".thrusters[" + std::to_string(i) + "]";
    if (!(t.min < t.max)) map.Fail(tp, "inverted thrust limits: min must be < max");
    if (t.direction.norm() == 0.0) map.Fail(tp + ".direction", "direction must be a non-zero vector");
    if (t.thrust_coefficient && !(*t.thrust_coefficient > 0.0)) {
      map.Fail(tp + ".thrust_coefficient", "the thrust coefficient k (f = k w|w|) must be > 0 N s^2/rad^2");
    }
    if (t.reversal_threshold && !(*t.reversal_threshold >= 0.0)) {
      map.Fail(tp + ".reversal_threshold", "the reversal threshold must be >= 0 N (0 = no reversal stiction)");
    }
    p.thrusters.push_back(s);
  }
  if (c.saturation == "clip") {
    p.saturation = actuation::ThrusterParams::Saturation::kClip;
  } else if (c.saturation == "scale") {
    p.saturation = actuation::ThrusterParams::Saturation::kScale;
  } else if (c.saturation == "redistribute") {
    p.saturation = actuation::ThrusterParams::Saturation::kRedistribute;
  } else {
    map.Fail(path + ".saturation", "unknown saturation '" + c.saturation + "'; use clip, scale or redistribute");
  }
  if (c.dynamics == "none") {
    p.dynamics = actuation::ThrusterParams::Dynamics::kNone;
  } else if (c.dynamics == "first_order") {
    p.dynamics = actuation::ThrusterParams::Dynamics::kFirstOrder;
    if (!(c.time_constant > 0.0)) map.Fail(path + ".time_constant", "first_order dynamics need time_constant > 0 s");
  } else if (c.dynamics == "propeller_speed") {
    p.dynamics = actuation::ThrusterParams::Dynamics::kPropellerSpeed;
    if (!(c.time_constant > 0.0)) {
      map.Fail(path + ".time_constant", "propeller_speed dynamics need time_constant > 0 s (the propeller-speed lag)");
    }
    if (!(c.thrust_coefficient > 0.0)) {
      for (std::size_t i = 0; i < c.thrusters.size(); ++i) {
        if (!c.thrusters[i].thrust_coefficient) {
          map.Fail(path + ".thrust_coefficient", "propeller_speed dynamics need thrust_coefficient > 0 N s^2/rad^2 "
                   "(f = k w|w|), here or on every thruster (thrusters[" + std::to_string(i) + "] has none)");
        }
      }
    }
  } else {
    map.Fail(path + ".dynamics", "unknown dynamics '" + c.dynamics + "'; use none, first_order or propeller_speed");
  }
  p.time_constant = c.time_constant;
  p.deadband = c.deadband;
  p.thrust_coefficient = c.thrust_coefficient;
  p.reversal_threshold = c.reversal_threshold;
  // Per-thruster values: when any thruster has its own, every thruster gets an entry (own or default).
  bool any_k = false, any_rev = false;
  for (const auto& t : c.thrusters) {
    any_k = any_k || t.thrust_coefficient.has_value();
    any_rev = any_rev || t.reversal_threshold.has_value();
  }
  for (const auto& t : c.thrusters) {
    if (any_k) p.thrust_coefficients.push_back(t.thrust_coefficient.value_or(c.thrust_coefficient));
    if (any_rev) p.reversal_thresholds.push_back(t.reversal_threshold.value_or(c.reversal_threshold));
  }
  if (c.deadband < 0.0) map.Fail(path + ".deadband", "deadband must be >= 0 N");
  if (!(c.thrust_coefficient >= 0.0)) map.Fail(path + ".thrust_coefficient", "thrust_coefficient must be >= 0 N s^2/rad^2");
  if (!(c.reversal_threshold >= 0.0)) {
    map.Fail(path + ".reversal_threshold", "the reversal threshold must be >= 0 N (0 = no reversal stiction)");
  }
  try {
    return std::make_shared<actuation::ThrusterActuation>(p);
  } catch (const Error& e) {
    map.Fail(path, e.what());
  }
}

}  // namespace

DofMask ParseDofListForActuation(const std::vector<std::string>& names, const SourceMap& map, const std::string& path) {
  if (names.empty()) map.Fail(path, "at least one actuated DOF is required");
  return ParseDofList(names, map, path);
}

std::shared_ptr<const actuation::Actuation> BuildActuation(const ActuationConfig& c, double control_period,
                                                           const SourceMap& map, const std::string& path) {
  if (const auto* gf = std::get_if<GeneralizedForceConfig>(&c)) return BuildGf(*gf, control_period, map, path);
  return BuildThrusters(std::get<ThrustersConfig>(c), map, path);
}

}  // namespace uvtrack::scenario
