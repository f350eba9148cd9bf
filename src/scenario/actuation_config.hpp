// Actuation configs (tagged variant, docs/vehicle_format.md "Actuation schema").
#pragma once

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "scenario/archive.hpp"

namespace uvtrack::scenario {

struct GeneralizedForceConfig {
  using IsConfigStruct = void;
  static constexpr const char* kType = "generalized_force";
  std::vector<std::string> dofs = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
  std::map<std::string, Range> limits;
  std::map<std::string, double> rate_limits;
  template <class A>
  void Serialize(A* a) {
    a->Visit("dofs", &dofs);
    a->Visit("limits", &limits);
    a->Visit("rate_limits", &rate_limits);
  }
};

struct ThrusterConfig {
  using IsConfigStruct = void;
  std::string name;
  Vector3 position = Vector3::Zero();
  Vector3 direction = Vector3::UnitX();
  double min = 0.0;
  double max = 0.0;
  std::optional<double> thrust_coefficient;  ///< k of this thruster, N s^2/rad^2 (propeller_speed)
  std::optional<double> reversal_threshold;  ///< N; overrides the actuation-wide value
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name, kRequired);
    a->Visit("position", &position, kRequired);
    a->Visit("direction", &direction, kRequired);
    a->Visit("min", &min, kRequired);
    a->Visit("max", &max, kRequired);
    a->Visit("thrust_coefficient", &thrust_coefficient);
    a->Visit("reversal_threshold", &reversal_threshold);
  }
};

struct ThrustersConfig {
  using IsConfigStruct = void;
  static constexpr const char* kType = "thrusters";
  std::vector<ThrusterConfig> thrusters;
  std::vector<double> weights;
  std::string saturation = "clip";
  std::string dynamics = "none";
  double time_constant = 0.0;
  double deadband = 0.0;
  double thrust_coefficient = 0.0;  ///< default k, N s^2/rad^2 (propeller_speed)
  double reversal_threshold = 0.0;  ///< N; 0 = no reversal stiction
  template <class A>
  void Serialize(A* a) {
    a->Visit("thrusters", &thrusters, kRequired);
    a->Visit("weights", &weights);
    a->Visit("saturation", &saturation);
    a->Visit("dynamics", &dynamics);
    a->Visit("time_constant", &time_constant);
    a->Visit("deadband", &deadband);
    a->Visit("thrust_coefficient", &thrust_coefficient);
    a->Visit("reversal_threshold", &reversal_threshold);
  }
};

using ActuationConfig = std::variant<GeneralizedForceConfig, ThrustersConfig>;

}  // namespace uvtrack::scenario
