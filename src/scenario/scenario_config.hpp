// The scenario file config (docs/scenario_format.md). One field list per struct for reading and
// writing (archive.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scenario/archive.hpp"
#include "scenario/controller_config.hpp"
#include "uvtrack/actuation/registry.hpp"
#include "uvtrack/environment/registry.hpp"
#include "uvtrack/model/perturbation.hpp"
#include "uvtrack/reference/registry.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/sensors/sensors.hpp"
#include "uvtrack/sim/simulator.hpp"

namespace uvtrack::scenario {

// ---- sensors (docs/simulation.md §4); defaults = seed paper 000 §III-A ----

struct AttitudeSensorConfig {
  using IsConfigStruct = void;
  sensors::AttitudeSensorParams p;
  template <class A>
  void Serialize(A* a) {
    a->Visit("rate", &p.rate);
    a->Visit("sigma_roll", &p.sigma_roll);
    a->Visit("sigma_pitch", &p.sigma_pitch);
    a->Visit("sigma_heading", &p.sigma_heading);
    a->Visit("latency", &p.latency);
  }
};

struct AngularRateSensorConfig {
  using IsConfigStruct = void;
  sensors::AngularRateSensorParams p;
  template <class A>
  void Serialize(A* a) {
    a->Visit("rate", &p.rate);
    a->Visit("sigma", &p.sigma);
    a->Visit("latency", &p.latency);
  }
};

struct LinearVelocitySensorConfig {
  using IsConfigStruct = void;
  sensors::LinearVelocitySensorParams p;
  template <class A>
  void Serialize(A* a) {
    a->Visit("rate", &p.rate);
    a->Visit("relative_sigma", &p.relative_sigma);
    a->Visit("bias", &p.bias);
    a->Visit("latency", &p.latency);
  }
};

struct PositionSensorConfig {
  using IsConfigStruct = void;
  sensors::PositionSensorParams p;
  template <class A>
  void Serialize(A* a) {
    a->Visit("rate", &p.rate);
    a->Visit("sigma_horizontal", &p.sigma_horizontal);
    a->Visit("sigma_depth", &p.sigma_depth);
    a->Visit("latency", &p.latency);
  }
};

struct SensorsConfig {
  using IsConfigStruct = void;
  bool enabled = false;
  AttitudeSensorConfig attitude;
  AngularRateSensorConfig angular_rate;
  LinearVelocitySensorConfig linear_velocity;
  PositionSensorConfig position;
  template <class A>
  void Serialize(A* a) {
    a->Visit("enabled", &enabled);
    a->Visit("attitude", &attitude);
    a->Visit("angular_rate", &angular_rate);
    a->Visit("linear_velocity", &linear_velocity);
    a->Visit("position", &position);
  }
  sensors::SensorParams ToParams() const {
    sensors::SensorParams s;
    s.enabled = enabled;
    s.attitude = attitude.p;
    s.angular_rate = angular_rate.p;
    s.linear_velocity = linear_velocity.p;
    s.position = position.p;
    return s;
  }
};

/// An actuation file (`actuation_file:` of a scenario): a named actuation layout with its own
/// provenance, e.g. vehicles/actuation/jhu_rov_thrusters.yaml.
struct ActuationFileConfig {
  using IsConfigStruct = void;
  std::string name;
  std::string description;
  std::string vehicle;  ///< the vehicle the layout was written for (informational)
  std::map<std::string, std::string> provenance;
  actuation::ActuationSpec actuation;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name, kRequired);
    a->Visit("description", &description, kRequired);
    a->Visit("vehicle", &vehicle);
    a->Visit("provenance", &provenance, kRequired);
    a->Visit("actuation", &actuation, kRequired);
  }
};

struct ScenarioConfig {
  using IsConfigStruct = void;
  std::string name;
  std::string description;
  YAML::Node vehicle;            ///< a vehicle name, a path to a vehicle file, or an inline vehicle mapping
  YAML::Node vehicle_overrides;  ///< partial vehicle mapping deep-merged before parsing
  std::vector<std::string> locked_dofs;
  std::optional<model::PerturbationSpec> perturbation;
  EnvironmentSpec environment;
  std::optional<actuation::ActuationSpec> actuation;
  std::optional<std::string> actuation_file;  ///< a name in <data>/vehicles/actuation/ or a path
  YAML::Node actuation_overrides;             ///< partial actuation mapping merged into the file's
  SensorsConfig sensors;
  std::vector<sim::FaultSpec> faults;  ///< scheduled faults (docs/faults.md)
  reference::ReferenceSpec reference;  ///< the library's own spec (reference/registry.hpp)
  std::vector<ControllerEntryConfig> controllers;
  /// control_period and log_period 0 = not given: they default to dt and control_period.
  sim::SimulationConfig simulation{.control_period = 0.0, .log_period = 0.0};
  sim::InitialState initial_state;
  std::uint64_t seed = 1;
  MetricWindow metrics;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name, kRequired);
    a->Visit("description", &description);
    a->Visit("vehicle", &vehicle, kRequired);
    a->Visit("vehicle_overrides", &vehicle_overrides);
    a->Visit("locked_dofs", &locked_dofs);
    a->Visit("perturbation", &perturbation);
    a->Visit("environment", &environment);
    a->Visit("actuation", &actuation);
    a->Visit("actuation_file", &actuation_file);
    a->Visit("actuation_overrides", &actuation_overrides);
    a->Visit("sensors", &sensors);
    a->Visit("faults", &faults);
    a->Visit("reference", &reference, kRequired);
    a->Visit("controllers", &controllers, kRequired);
    a->Visit("simulation", &simulation, kRequired);
    a->Visit("initial_state", &initial_state);
    a->Visit("seed", &seed);
    a->Visit("metrics", &metrics);
  }
};

}  // namespace uvtrack::scenario
