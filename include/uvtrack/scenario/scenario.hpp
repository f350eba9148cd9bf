// Scenarios: load a scenario file (strict), validate it, and build identical runs for each of its
// controllers. The YAML layer is private; this header is YAML free.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "uvtrack/actuation/actuation.hpp"
#include "uvtrack/actuation/registry.hpp"
#include "uvtrack/common/serialize.hpp"
#include "uvtrack/control/registry.hpp"
#include "uvtrack/environment/environment.hpp"
#include "uvtrack/environment/registry.hpp"
#include "uvtrack/model/perturbation.hpp"
#include "uvtrack/model/vehicle_params.hpp"
#include "uvtrack/reference/reference.hpp"
#include "uvtrack/reference/registry.hpp"
#include "uvtrack/sim/simulator.hpp"

namespace uvtrack::scenario {

/// Directories searched for `vehicles/NAME.yaml` and `scenarios/...`: $UVTRACK_DATA_DIR (if set),
/// the source tree the library was built from, the install data dir.
std::vector<std::filesystem::path> DataSearchPath();

struct ProvenanceRow {
  std::string key;
  std::string source;
};

/// A vehicle file, parsed and validated.
struct VehicleInfo {
  std::string name;
  std::string file;
  std::string description;
  model::VehicleParams params;
  std::map<std::string, std::string> sources;
  std::vector<ProvenanceRow> provenance;
  std::vector<std::string> missing_provenance;  ///< numeric keys without a provenance entry
  std::shared_ptr<const actuation::Actuation> default_actuation;  ///< null when the file has none
  std::string resolved_yaml;  ///< the vehicle as resolved (all fields)
};

/// Loads a shipped vehicle by name or a vehicle file by path. Throws uvtrack::Error (file:line: key: message).
VehicleInfo LoadVehicle(const std::string& name_or_path);
/// Same, from a vehicle file's text (file_label is used in messages and as VehicleInfo::file). A
/// non-empty expected_name must equal the `name` key (LoadVehicle passes the file name's stem).
VehicleInfo LoadVehicleFromText(const std::string& yaml_text, const std::string& file_label,
                                const std::string& expected_name = "");
/// Names of the shipped vehicles (files in <data>/vehicles).
std::vector<std::string> ListVehicles();

/// The component kinds with a registry (controllers, trajectories, ...), for `uvtrack list <kind>`.
std::span<const std::string_view> ComponentKinds();
/// Every registered type of `kind` (one of ComponentKinds()): its tag and a one-line summary
/// (with the aliases it is also accepted as), in registry order. Throws uvtrack::Error otherwise.
std::vector<std::pair<std::string, std::string>> ListComponentTypes(std::string_view kind);

/// What a run needs; all members immutable and shareable between threads.
struct RunSetup {
  std::string controller_name;
  std::string controller_type;  ///< the registered tag (control/registry.hpp)
  std::shared_ptr<const sim::Simulator> simulator;
  sim::InitialState initial_state;
  std::uint64_t seed = 1;  ///< the run seed: plant perturbation (unless fixed), current, sensor noise
  model::PerturbationFactors perturbation_factors;  ///< the plant's realised factors (empty: unperturbed)
};

struct MetricWindow {
  std::optional<double> t_from, t_to;
  double settling_band = 0.1;  ///< m, band for the position settling time
  template <class A>
  void Serialize(A* a) {
    a->Visit("t_from", &t_from);
    a->Visit("t_to", &t_to);
    a->Visit("settling_band", &settling_band);
  }
};

/// A controllers[] entry as a typed value.
struct ControllerEntry {
  std::string name;
  control::ControllerSpec spec;
  /// The controller's own nominal model when it is not the scenario's vehicle (the scenario's
  /// nominal_vehicle / nominal_overrides, resolved); none = ScenarioSpec::vehicle.
  std::optional<model::VehicleParams> nominal;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name, kRequired);
    a->VisitInlineVariant(&spec);
  }
};

class YamlReader;  // the scenario file's archives (private, src/scenario/archive.hpp)
class YamlWriter;

/// An `environment.disturbances[]` entry: a registered disturbance type stored inline (its `type`
/// key selects the alternative, environment/registry.hpp). In a scenario file an entry without
/// `type:` is read as environment::DefaultDisturbance, and that type is written back without the
/// key, so the scenarios written before the registry read and resolve unchanged.
struct DisturbanceEntry {
  environment::DisturbanceSpec spec = environment::DefaultDisturbance{};
  template <class A>
  void Serialize(A* a) {
    if constexpr (std::is_same_v<A, YamlReader> || std::is_same_v<A, YamlWriter>) {
      SerializeYaml(a);
    } else {
      a->VisitInlineVariant(&spec);
    }
  }
  void SerializeYaml(YamlReader* a);  // src/scenario/environment_factory.cpp
  void SerializeYaml(YamlWriter* a);
};

/// The scenario's `environment:` section as a typed value: the current and the disturbances.
struct EnvironmentSpec {
  environment::CurrentSpec current = environment::NoCurrentParams{};
  std::vector<DisturbanceEntry> disturbances;
  template <class A>
  void Serialize(A* a) {
    a->Visit("current", &current);
    a->Visit("disturbances", &disturbances);
  }
};

/// Private: the file a spec was read from (its locations for messages, the parts written back into
/// resolved_scenario.yaml). Null for a spec built in code.
struct SpecSource;

/// A scenario as a typed, YAML-free value (docs/design.md "Scenarios: spec, realize, vary").
///
/// Every part is a plain value — the typed specs of the registries, not built objects — to edit in
/// C++, to vary through a VectorArchive, and to hand to Scenario::FromSpec, which validates and
/// builds them with the same located messages as a file. Serialize visits them under their key
/// paths in the scenario format (`environment.current.velocity[0]`, `actuation.time_constant`,
/// `reference.trajectory.radius`, `controllers[0].kp[2]`, ...); the vehicle is a VehicleParams
/// value, set directly.
struct ScenarioSpec {
  std::string name;
  std::string description;
  model::VehicleParams vehicle;  ///< the vehicle as described (controllers' default nominal model)
  std::optional<model::PerturbationSpec> perturbation;
  /// The effective actuation: the scenario's `actuation` or `actuation_file`, else the vehicle's
  /// own, else a generalized force on every DOF.
  actuation::ActuationSpec actuation = actuation::GeneralizedForceSpec{};
  EnvironmentSpec environment;
  reference::ReferenceSpec reference;
  std::vector<ControllerEntry> controllers;
  sim::SimulationConfig simulation;  ///< includes the sensor models and the faults (key `faults`)
  sim::InitialState initial_state;
  std::uint64_t seed = 1;
  MetricWindow metrics;
  std::shared_ptr<const SpecSource> source;

  template <class A>
  void Serialize(A* a) {
    a->Visit("controllers", &controllers);
    a->Visit("simulation", &simulation);
    a->Visit("faults", &simulation.faults);
    a->Visit("initial_state", &initial_state);
    a->Visit("seed", &seed);
    a->Visit("perturbation", &perturbation);
    a->Visit("metrics", &metrics);
    a->Visit("environment", &environment);
    a->Visit("actuation", &actuation);
    a->Visit("reference", &reference);
  }
};

class Scenario {
 public:
  /// Loads, applies `--set` overrides (dotted.key=value) and validates everything, including every
  /// controller, before returning. Throws uvtrack::Error with file:line, key path and what to change.
  static Scenario Load(const std::filesystem::path& file, const std::vector<std::string>& set_overrides = {});
  /// Same, from text (file_label is used in messages; relative vehicle paths resolve against base_dir).
  static Scenario FromText(const std::string& yaml_text, const std::string& file_label,
                           const std::filesystem::path& base_dir, const std::vector<std::string>& set_overrides = {});
  /// Validates a (possibly edited) spec and builds its components. Messages point at the spec's
  /// source file when it has one. Throws uvtrack::Error.
  static Scenario FromSpec(ScenarioSpec spec);

  /// The typed value this scenario was built from.
  const ScenarioSpec& spec() const;

  const std::string& name() const;
  const std::string& description() const;
  std::size_t num_controllers() const;
  const std::string& controller_name(std::size_t i) const;
  /// Builds the run of controller i with the scenario's own seed (= Realize(i, spec().seed)).
  RunSetup Build(std::size_t i) const;
  /// The run of controller i realised for `run_seed`: the plant perturbation (unless its seed is
  /// fixed), the stochastic current and the sensor noise are drawn from it; controllers,
  /// reference and actuation are shared. No parsing; the same seed gives the same plant.
  RunSetup Realize(std::size_t i, std::uint64_t run_seed) const;
  /// The fully resolved scenario (vehicle inlined, defaults filled, perturbation realised) as YAML.
  std::string ResolvedYaml() const;
  /// Human-readable list of the effects that are on (current, disturbances, perturbation, locks).
  std::vector<std::string> EffectSummary() const;
  /// Input that is valid but probably not what was meant (e.g. an angle above 2 pi rad), as
  /// "file:line:col: key: what"; the CLI prints them as warnings. Empty for most scenarios.
  const std::vector<std::string>& warnings() const;
  /// The plant of the scenario's own seed (model, actuation and environment as built).
  const model::VehicleParams& plant_params() const;
  const sim::Plant& plant() const;
  const reference::ReferenceGenerator& reference() const;
  const model::VehicleParams& nominal_params() const;
  MetricWindow metric_window() const;

  struct Impl;

 private:
  explicit Scenario(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

/// The runs of every controller of `spec` realised for `run_seed` (Scenario::FromSpec(spec).Realize).
std::vector<RunSetup> Realize(const ScenarioSpec& spec, std::uint64_t run_seed);

}  // namespace uvtrack::scenario
