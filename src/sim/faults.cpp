#include "uvtrack/sim/faults.hpp"

#include <algorithm>
#include <cmath>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"

namespace uvtrack::sim {

namespace {

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "(none)" : out;
}

bool IsActuatorFault(FaultSpec::Type t) {
  return t == FaultSpec::Type::kStuck || t == FaultSpec::Type::kEffectiveness || t == FaultSpec::Type::kFailed;
}

}  // namespace

std::string Fault::Describe() const {
  switch (type) {
    case FaultSpec::Type::kStuck:
      return target_name + " stuck" + (value ? " at " + FormatNumber(*value, 6) : std::string(" where it is"));
    case FaultSpec::Type::kEffectiveness:
      return target_name + " effectiveness " + FormatNumber(factor, 6);
    case FaultSpec::Type::kFailed:
      return target_name + " failed";
    case FaultSpec::Type::kSensorDropout:
      return target_name + " sensor dropout";
    case FaultSpec::Type::kSensorBias:
      return target_name + " sensor bias (" + FormatNumber(bias[0], 6) + ", " + FormatNumber(bias[1], 6) + ", " +
             FormatNumber(bias[2], 6) + ")";
  }
  return target_name;
}

FaultSchedule::FaultSchedule(const std::vector<FaultSpec>& specs, const actuation::Actuation& act, double duration) {
  const auto& actuators = act.actuator_names();
  num_actuators_ = static_cast<int>(actuators.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const FaultSpec& s = specs[i];
    const std::string key = "faults[" + std::to_string(i) + "]";
    auto fail = [&](const std::string& k, const std::string& msg) { throw Error::ForKey(key + "." + k, msg); };
    const std::string type_name(EnumName(s.type));
    Fault f;
    f.type = s.type;
    f.actuator_fault = IsActuatorFault(s.type);

    // ---- target ----
    if (f.actuator_fault) {
      if (s.sensor) fail("sensor", "a '" + type_name + "' fault targets an actuator: use 'actuator', not 'sensor'");
      if (!s.actuator) {
        fail("actuator", "a '" + type_name + "' fault needs 'actuator', one of this actuation's actuators: " +
                             Join(actuators));
      }
      const auto it = std::find(actuators.begin(), actuators.end(), *s.actuator);
      if (it == actuators.end()) {
        fail("actuator", "unknown actuator '" + *s.actuator + "'; this " + std::string(act.type()) +
                             " actuation has: " + Join(actuators));
      }
      if (std::find(it + 1, actuators.end(), *s.actuator) != actuators.end()) {
        fail("actuator", "the name '" + *s.actuator + "' is given to two actuators; rename one in the actuation");
      }
      f.target = static_cast<int>(it - actuators.begin());
      f.target_name = *s.actuator;
    } else {
      if (s.actuator) fail("actuator", "a '" + type_name + "' fault targets a sensor group: use 'sensor', not 'actuator'");
      std::string groups;
      for (auto g : kSensorGroupNames) groups += (groups.empty() ? "" : ", ") + std::string(g);
      if (!s.sensor) fail("sensor", "a '" + type_name + "' fault needs 'sensor', one of: " + groups);
      const auto it = std::find(kSensorGroupNames.begin(), kSensorGroupNames.end(), *s.sensor);
      if (it == kSensorGroupNames.end()) fail("sensor", "unknown sensor group '" + *s.sensor + "'; use one of: " + groups);
      f.target = static_cast<int>(it - kSensorGroupNames.begin());
      f.target_name = *s.sensor;
    }

    // ---- times ----
    if (!std::isfinite(s.at) || s.at < 0.0 || s.at >= duration) {
      fail("at", "the onset must be inside the run: 0 <= at < simulation.duration = " + FormatNumber(duration, 6) +
                     " s (got " + FormatNumber(s.at, 6) + ")");
    }
    f.at = s.at;
    if (s.until) {
      if (!std::isfinite(*s.until) || *s.until <= s.at || *s.until > duration) {
        fail("until", "the end must be after the onset and inside the run: at = " + FormatNumber(s.at, 6) +
                          " < until <= simulation.duration = " + FormatNumber(duration, 6) + " s (got " +
                          FormatNumber(*s.until, 6) + "); leave 'until' out for a fault that lasts to the end");
      }
      f.until = *s.until;
    }

    // ---- the type's own keys; the others are refused ----
    auto refuse = [&](bool given, const char* k) {
      if (given) fail(k, "a '" + type_name + "' fault does not use '" + std::string(k) + "'; remove it");
    };
    refuse(s.value.has_value() && s.type != FaultSpec::Type::kStuck, "value");
    refuse(s.factor.has_value() && s.type != FaultSpec::Type::kEffectiveness, "factor");
    refuse(s.bias.has_value() && s.type != FaultSpec::Type::kSensorBias, "bias");
    switch (s.type) {
      case FaultSpec::Type::kStuck: {
        if (s.value && !std::isfinite(*s.value)) fail("value", "must be a finite number");
        const std::string why = act.StuckRefusal(f.target, s.value);
        if (!why.empty()) fail(s.value ? "value" : "actuator", why);
        f.value = s.value;
        break;
      }
      case FaultSpec::Type::kEffectiveness:
        if (!s.factor) fail("factor", "an 'effectiveness' fault needs 'factor', the fraction of the force that remains (0 <= factor < 1)");
        if (!std::isfinite(*s.factor) || *s.factor < 0.0 || *s.factor >= 1.0) {
          fail("factor", "must be in [0, 1): the fraction of the force that remains (got " + FormatNumber(*s.factor, 6) +
                             "; 0 is the same as type 'failed')");
        }
        f.factor = *s.factor;
        break;
      case FaultSpec::Type::kFailed:
        f.factor = 0.0;
        break;
      case FaultSpec::Type::kSensorDropout:
        break;
      case FaultSpec::Type::kSensorBias:
        if (!s.bias) fail("bias", "a 'sensor_bias' fault needs 'bias', three values added to the reading");
        if (!s.bias->allFinite()) fail("bias", "must be three finite numbers");
        f.bias = *s.bias;
        break;
    }
    (f.actuator_fault ? has_actuator_ : has_sensor_) = true;
    max_events_ += std::isfinite(f.until) ? 2 : 1;
    faults_.push_back(std::move(f));
  }
}

}  // namespace uvtrack::sim
