// Scenarios: a file is read into a typed ScenarioSpec (ReadSpec), a spec is validated and built
// into shareable components (Scenario::FromSpec), and a built scenario gives the runs of any seed
// (Scenario::Realize). docs/design.md "Scenarios: spec, realize, vary".
#include "uvtrack/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <type_traits>
#include <variant>

#include "scenario/archive.hpp"
#include "scenario/factories.hpp"
#include "scenario/scenario_config.hpp"
#include "scenario/vehicle_config.hpp"
#include "scenario/vehicle_loading.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/common/text_file.hpp"
#include "uvtrack/model/vehicle_model.hpp"

namespace uvtrack::scenario {

namespace fs = std::filesystem;

/// What a spec read from a file keeps of it: the parsed config (written back, with the spec's
/// typed parts, as the resolved scenario), the source maps for located messages, and the vehicle
/// as written.
struct SpecSource {
  ScenarioConfig config;
  SourceMap map;
  /// The actuation file's map when the actuation came from `actuation_file` (its messages point
  /// into that file).
  std::optional<SourceMap> actuation_map;
  VehicleConfig vehicle_config;
};

struct Scenario::Impl {
  ScenarioSpec spec;
  SourceMap no_source_map;  ///< used for messages when the spec has no source
  // The spec's components as built (immutable, shared by every run).
  std::shared_ptr<const actuation::Actuation> actuation;
  std::shared_ptr<const environment::Environment> environment;
  std::shared_ptr<const reference::ReferenceGenerator> reference;
  std::vector<std::shared_ptr<const control::Controller>> controllers;
  // The realisation of the scenario's own seed (Build, plant_params, the resolved YAML header).
  model::VehicleParams plant;
  model::PerturbationFactors perturbation_factors;
  std::shared_ptr<const sim::Plant> plant_system;
  /// Accepted but suspicious input ("file:line:col: key: what"), for the CLI to print.
  std::vector<std::string> warnings;

  const SourceMap& map() const { return spec.source ? spec.source->map : no_source_map; }
  const SourceMap& actuation_map() const {
    return spec.source && spec.source->actuation_map ? *spec.source->actuation_map : map();
  }
};

namespace {

// ---------------------------------------------------------------- reading a file into a spec

/// The strict read of the scenario mapping (with --set overrides applied first).
std::shared_ptr<SpecSource> ReadConfig(YAML::Node root, const std::string& label,
                                       const std::vector<std::string>& set_overrides, FileAttribution* files) {
  auto src = std::make_shared<SpecSource>();
  if (!root.IsMap()) {
    throw Error::Located(label + ": a scenario must be a YAML mapping (see docs/scenario_format.md)");
  }
  for (const auto& s : set_overrides) {
    const std::string path = ApplySetOverride(&root, s);
    files->prefix_file[path] = {"--set " + s, ""};
    src->map.NoteSetOverride(path, s);
  }
  YamlReader reader(root, "", files, &src->map);
  src->map.Record("", {label, 1, 1, ""});
  src->config.Serialize(&reader);
  reader.Finish();
  return src;
}

/// Vehicle paths are resolved against the scenario's folder; they are stored absolute so the
/// resolved scenario written next to the results runs again from anywhere.
void MakeVehiclePathsAbsolute(ScenarioConfig* cfg, const fs::path& base_dir) {
  auto absolute_if_path = [&](std::string* v) {
    if (!LooksLikePath(*v) || !fs::path(*v).is_relative()) return;
    // A path that cannot be resolved (e.g. a name too long for the file system) is kept as
    // written, joined to base_dir: ResolveVehicleFile then refuses it at its key's line.
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(base_dir / *v, ec);
    *v = ec ? (base_dir / *v).lexically_normal().string() : canonical.string();
  };
  if (cfg->vehicle.IsScalar()) {
    std::string v = cfg->vehicle.Scalar();
    absolute_if_path(&v);
    if (v != cfg->vehicle.Scalar()) cfg->vehicle = YAML::Node(v);
  }
  for (auto& entry : cfg->controllers) {
    if (entry.nominal_vehicle) absolute_if_path(&*entry.nominal_vehicle);
  }
}

/// Fills the defaults that depend on other fields (control_period = dt, log_period =
/// control_period) and checks the simulation section and the metric window.
void ResolveAndValidateSimulation(sim::SimulationConfig* s, const MetricWindow& mw, const SourceMap& map) {
  if (!(s->dt > 0.0) || !std::isfinite(s->dt)) map.Fail("simulation.dt", "the plant step dt must be > 0 s (e.g. 0.01)");
  if (!std::isfinite(s->duration)) map.Fail("simulation.duration", "duration must be a finite number of seconds");
  if (!(s->duration > 0.0)) map.Fail("simulation.duration", "duration must be > 0 s");
  if (s->duration < s->dt) {
    map.Fail("simulation.duration", "the run is shorter than one plant step dt = " + FormatNumber(s->dt, 6) +
                                        " s; make the duration at least dt");
  }
  if (s->duration / s->dt > 5e8) map.Fail("simulation.duration", "more than 5e8 steps; increase dt or shorten the run");
  if (s->control_period == 0.0) s->control_period = s->dt;
  if (s->log_period == 0.0) s->log_period = s->control_period;
  auto multiple = [&](double v, const char* key) {
    const std::string path = std::string("simulation.") + key;
    if (!std::isfinite(v) || v > s->duration) {
      map.Fail(path, "must not exceed the run's duration = " + FormatNumber(s->duration, 6) + " s");
    }
    const double r = v / s->dt;
    if (!(v > 0.0) || std::abs(r - std::round(r)) > 1e-6 * std::max(1.0, r) || std::round(r) < 1) {
      map.Fail(path, "must be a positive integer multiple of dt = " + FormatNumber(s->dt, 6) + " s");
    }
  };
  multiple(s->control_period, "control_period");
  multiple(s->log_period, "log_period");
  if (!(s->max_distance > 0.0)) map.Fail("simulation.max_distance", "must be > 0 m");
  if (!(s->max_speed > 0.0)) map.Fail("simulation.max_speed", "must be > 0 m/s");
  if (!(s->max_angular_rate > 0.0)) map.Fail("simulation.max_angular_rate", "must be > 0 rad/s");
  if (mw.t_from && !(*mw.t_from >= 0.0 && *mw.t_from < s->duration)) {
    map.Fail("metrics.t_from", "the metric window must start inside the run: 0 <= t_from < duration (" +
                                   std::to_string(s->duration) + " s)");
  }
  if (mw.t_to && !(*mw.t_to > mw.t_from.value_or(0.0))) {
    map.Fail("metrics.t_to", "t_to must be later than t_from (or 0 when t_from is absent)");
  }
  if (mw.t_to) {
    // The window must hold at least one logged sample (at k * log_period).
    const double from = mw.t_from.value_or(0.0);
    const double first = std::ceil(from / s->log_period - 1e-9) * s->log_period;
    if (first > std::min(*mw.t_to, s->duration) + 1e-9 * s->log_period) {
      map.Fail("metrics.t_to", "the metric window [" + FormatNumber(from, 6) + ", " + FormatNumber(*mw.t_to, 6) +
                                   "] s holds no logged sample (the log has one every log_period = " +
                                   FormatNumber(s->log_period, 6) + " s); widen the window");
    }
  }
  if (!(mw.settling_band > 0.0) || !std::isfinite(mw.settling_band)) {
    map.Fail("metrics.settling_band", "the settling band must be > 0 m (e.g. 0.1)");
  }
}

/// The scenario's vehicle mapping (a name, a path or inline) with vehicle_overrides merged.
VehicleSource ScenarioVehicle(const ScenarioConfig& cfg, const std::string& label, const FileAttribution& files,
                              const fs::path& base_dir, const SourceMap& map) {
  VehicleSource v;
  v.files = files;
  v.root = "vehicle";
  if (cfg.vehicle.IsScalar()) {
    fs::path vf;
    try {
      vf = ResolveVehicleFile(cfg.vehicle.Scalar(), base_dir);
    } catch (const Error& e) {
      map.Fail("vehicle", e.what());
    }
    v.node = LoadYamlFile(vf.string());
    v.root = "";
    v.expected_name = LooksLikePath(cfg.vehicle.Scalar()) ? "" : cfg.vehicle.Scalar();
    v.files = FileAttribution{vf.string(), "", {}};
  } else if (cfg.vehicle.IsMap()) {
    v.node = cfg.vehicle;  // shared with the parsed tree: keeps its line numbers
  } else {
    map.Fail("vehicle", "expected a vehicle name, a path to a vehicle file, or an inline vehicle mapping");
  }
  if (cfg.vehicle_overrides.IsDefined() && !cfg.vehicle_overrides.IsNull()) {
    if (!cfg.vehicle_overrides.IsMap()) map.Fail("vehicle_overrides", "expected a mapping of vehicle keys");
    MergeVehicleOverrides(&v, cfg.vehicle_overrides, label, "vehicle_overrides.");
  }
  return v;
}

/// The effective actuation spec: `actuation_file` (+ actuation_overrides), inline `actuation`, the
/// vehicle's default, or a generalized force on all DOFs. An actuation file's source map is kept
/// in *actuation_map so that its errors point into that file when the spec is built.
actuation::ActuationSpec ReadActuation(const ScenarioConfig& cfg, const ParsedVehicle& pv, const std::string& label,
                                       const fs::path& base_dir, const SourceMap& map,
                                       std::optional<SourceMap>* actuation_map) {
  const bool has_overrides = cfg.actuation_overrides.IsDefined() && !cfg.actuation_overrides.IsNull();
  if (cfg.actuation && cfg.actuation_file) {
    map.Fail("actuation_file", "give either 'actuation' (inline) or 'actuation_file', not both");
  }
  if (has_overrides && !cfg.actuation_file) {
    map.Fail("actuation_overrides",
             "actuation_overrides modify an 'actuation_file'; without one, edit 'actuation' directly");
  }
  if (cfg.actuation_file) {
    fs::path af;
    try {
      af = ResolveActuationFile(*cfg.actuation_file, base_dir);
    } catch (const Error& e) {
      map.Fail("actuation_file", e.what());
    }
    YAML::Node anode = LoadYamlFile(af.string());
    FileAttribution afiles{af.string(), "", {}};
    if (has_overrides) {
      if (!cfg.actuation_overrides.IsMap()) map.Fail("actuation_overrides", "expected a mapping of actuation keys");
      if (!anode.IsMap() || !anode["actuation"].IsMap()) {
        map.Fail("actuation_file", af.string() + " has no 'actuation' mapping to override");
      }
      YAML::Node target = anode["actuation"];
      std::vector<std::string> paths;
      DeepMerge(&target, cfg.actuation_overrides, "", &paths);
      for (const auto& p : paths) afiles.prefix_file["actuation." + p] = {label, "actuation_overrides."};
    }
    SourceMap& amap = actuation_map->emplace();
    amap.Record("", {af.string(), 1, 1, ""});
    YamlReader areader(YAML::Node(), "", &afiles, &amap);
    if (!anode.IsMap()) {
      areader.Fail(anode, "", "an actuation file must be a mapping (name, description, provenance, actuation)");
    }
    ActuationFileConfig afc;
    areader.Read(anode, "", &afc);
    for (const auto& [key, src] : afc.provenance) {
      if (src.empty()) amap.Fail("provenance." + key, "empty source");
    }
    return afc.actuation;
  }
  if (cfg.actuation) return *cfg.actuation;
  if (pv.config.actuation) return *pv.config.actuation;
  return actuation::GeneralizedForceSpec{};
}

/// A controller's nominal model when it names another vehicle or overrides (nullopt: the
/// scenario's vehicle as described).
std::optional<model::VehicleParams> EntryNominal(const ControllerEntryConfig& e, const std::string& path,
                                                 const VehicleSource& scenario_vehicle, DofMask scenario_locks,
                                                 const std::string& label, const fs::path& base_dir,
                                                 double control_period, const SourceMap& map) {
  if (!control::TypeInfoOf(e.spec).uses_nominal) return std::nullopt;
  const bool has_overrides = e.nominal_overrides.IsDefined() && !e.nominal_overrides.IsNull();
  if (!e.nominal_vehicle && !has_overrides) return std::nullopt;
  VehicleSource v;
  if (!e.nominal_vehicle || e.nominal_vehicle->empty()) {
    v = scenario_vehicle;
    v.node = YAML::Clone(scenario_vehicle.node);
    v.expected_name.clear();
  } else {
    fs::path vf;
    try {
      vf = ResolveVehicleFile(*e.nominal_vehicle, base_dir);
    } catch (const Error& err) {
      map.Fail(path + ".nominal_vehicle", err.what());
    }
    v.node = LoadYamlFile(vf.string());
    v.files = FileAttribution{vf.string(), "", {}};
    v.root = "";
  }
  if (has_overrides) {
    if (!e.nominal_overrides.IsMap()) map.Fail(path + ".nominal_overrides", "expected a mapping of vehicle keys");
    MergeVehicleOverrides(&v, e.nominal_overrides, label, path + ".nominal_overrides.");
  }
  ParsedVehicle npv = ParseVehicleSource(v, control_period);
  npv.params.locked.bits |= scenario_locks.bits;
  return npv.params;
}

void CheckControllerNames(const std::vector<ControllerEntry>& controllers, const SourceMap& map) {
  if (controllers.empty()) map.Fail("controllers", "at least one controller is required");
  std::vector<std::string> names;
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    const std::string& name = controllers[i].name;
    const std::string kp = "controllers[" + std::to_string(i) + "]";
    const bool plain = !name.empty() && name.size() <= 64 &&
                       name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") ==
                           std::string::npos;
    if (!plain) {
      map.Fail(kp + ".name", "controller name '" + name +
                                 "' must be 1-64 letters, digits, '_' or '-' (it names the run's output folder)");
    }
    if (name == "plots" || name == "plotdata") {
      map.Fail(kp + ".name", "controller name '" + name + "' is reserved for the comparison's plot folder");
    }
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      map.Fail(kp + ".name", "controller name '" + name + "' is used twice");
    }
    names.push_back(name);
  }
}

ScenarioSpec ReadSpec(YAML::Node root, const std::string& label, const fs::path& base_dir,
                      const std::vector<std::string>& set_overrides) {
  FileAttribution files{label, "", {}};
  std::shared_ptr<SpecSource> src = ReadConfig(root, label, set_overrides, &files);
  ScenarioConfig& cfg = src->config;
  const SourceMap& map = src->map;
  MakeVehiclePathsAbsolute(&cfg, base_dir);
  ResolveAndValidateSimulation(&cfg.simulation, cfg.metrics, map);
  const double control_period = cfg.simulation.control_period;

  ScenarioSpec spec;
  spec.name = cfg.name;
  spec.description = cfg.description;

  const VehicleSource vsrc = ScenarioVehicle(cfg, label, files, base_dir, map);
  const ParsedVehicle pv = ParseVehicleSource(vsrc, control_period);
  src->vehicle_config = pv.config;
  spec.vehicle = pv.params;
  if (!cfg.locked_dofs.empty()) {
    const DofMask extra = ParseDofList(cfg.locked_dofs, map, "locked_dofs");
    spec.vehicle.locked.bits |= extra.bits;
    for (const auto& issue : model::CheckVehicleParams(spec.vehicle)) map.Fail("locked_dofs", issue.message);
  }
  spec.perturbation = cfg.perturbation;
  spec.actuation = ReadActuation(cfg, pv, label, base_dir, map, &src->actuation_map);

  spec.simulation = cfg.simulation;
  try {
    spec.simulation.sensors = cfg.sensors.ToParams();
    const sensors::SensorSuite check(spec.simulation.sensors);
    (void)check;
  } catch (const Error& e) {
    map.Fail("sensors", e.what());
  }
  spec.simulation.faults = cfg.faults;
  spec.environment = cfg.environment;
  spec.reference = cfg.reference;
  spec.initial_state = cfg.initial_state;
  spec.seed = cfg.seed;
  spec.metrics = cfg.metrics;

  for (std::size_t i = 0; i < cfg.controllers.size(); ++i) {
    const ControllerEntryConfig& e = cfg.controllers[i];
    ControllerEntry entry;
    entry.name = e.name;
    entry.spec = e.spec;
    entry.nominal = EntryNominal(e, "controllers[" + std::to_string(i) + "]", vsrc, spec.vehicle.locked, label,
                                 base_dir, control_period, map);
    spec.controllers.push_back(std::move(entry));
  }
  spec.source = std::move(src);
  return spec;
}

// ---------------------------------------------------------------- validating and building a spec

/// The plant of `seed`: the vehicle with the perturbation drawn (its fixed seed, or `seed`).
model::VehicleParams RealizePlant(const ScenarioSpec& spec, std::uint64_t seed, model::PerturbationFactors* factors,
                                  const SourceMap& map) {
  factors->clear();
  if (!spec.perturbation) return spec.vehicle;
  return BuildLocated(map, "perturbation", [&] {
    return model::PerturbVehicle(spec.vehicle, *spec.perturbation, spec.perturbation->seed.value_or(seed), factors);
  });
}

std::shared_ptr<const Scenario::Impl> BuildImpl(ScenarioSpec spec) {
  auto impl = std::make_shared<Scenario::Impl>();
  impl->spec = std::move(spec);
  ScenarioSpec& s = impl->spec;
  const SourceMap& map = impl->map();
  ResolveAndValidateSimulation(&s.simulation, s.metrics, map);
  // A rate-limited generalized force holds its slew per controller sample: it is built for the
  // spec's control period.
  impl->actuation = BuildActuation(s.actuation, s.simulation.control_period, impl->actuation_map(), "actuation");
  try {
    const sensors::SensorSuite check(s.simulation.sensors);
    (void)check;
  } catch (const Error& e) {
    map.Fail("sensors", e.what());
  }
  impl->environment = BuildEnvironment(s.environment, map);
  CheckVehicleInCurrent(s.vehicle, s.environment, map);  // lumped added mass + current: refused
  impl->reference = BuildReference(s.reference, map, "reference");
  for (const auto& issue : model::CheckVehicleParams(s.vehicle)) map.Fail("vehicle", issue.key + ": " + issue.message);
  impl->plant = RealizePlant(s, s.seed, &impl->perturbation_factors, map);

  const DofMask locked = impl->plant.locked;
  const DofMask act = impl->actuation->actuated();
  if ((act.bits & ~locked.bits) == 0) map.Fail("actuation", "no actuated DOF is free: every actuated DOF is locked");
  if (impl->reference->horizon() < s.simulation.duration) {
    const std::string where = s.reference.trajectory ? "reference.trajectory.duration" : "reference.stages";
    map.Fail(where, "the reference is computed only up to t = " + std::to_string(impl->reference->horizon()) +
                        " s but the run lasts simulation.duration = " + std::to_string(s.simulation.duration) +
                        " s; make the trajectory's duration at least the run's (or shorten the run)");
  }
  try {
    const sim::FaultSchedule check(s.simulation.faults, *impl->actuation, s.simulation.duration);
    (void)check;
  } catch (const Error& e) {
    if (e.located()) throw;
    map.Fail(e.key().empty() ? "faults" : e.key(), e.message());
  }
  impl->plant_system = std::make_shared<sim::Plant>(std::make_shared<model::VehicleModel>(impl->plant),
                                                    impl->actuation, impl->environment);
  if (!s.initial_state.p_N.allFinite()) map.Fail("initial_state.position", "must be finite");
  if (!s.initial_state.rpy.allFinite()) map.Fail("initial_state.attitude", "must be finite");
  if (!s.initial_state.nu.allFinite()) map.Fail("initial_state.velocity", "must be finite");
  if (std::abs(s.initial_state.rpy[1]) >= 1.5707963267948966) {
    map.Fail("initial_state.attitude", "initial pitch must be inside (-pi/2, pi/2)");
  }
  // Angles are radians: a magnitude above 2 pi is legal but almost always degrees written as radians.
  const auto check_angles = [&](const Vector3& rpy, const std::string& key) {
    for (int i = 0; i < 3; ++i) {
      if (std::abs(rpy[i]) > 2.0 * 3.14159265358979323846) {
        impl->warnings.push_back(map.Format(
            key, std::string(i == 0 ? "roll" : i == 1 ? "pitch" : "yaw") + " = " + FormatNumber(rpy[i], 6) +
                     " rad is more than 2 pi (" + FormatNumber(rpy[i] * 180.0 / 3.14159265358979323846, 6) +
                     " deg); angles are in radians: was it meant in degrees?"));
      }
    }
  };
  check_angles(s.initial_state.rpy, "initial_state.attitude");
  if (s.reference.attitude == reference::AttitudeMode::kFixed) check_angles(s.reference.fixed_attitude, "reference.fixed_attitude");
  // Trajectories that define the attitude (straight_line's optional and constant's attitude).
  const auto check_trajectory = [&](const reference::TrajectorySpec& spec, const std::string& key) {
    std::visit(
        [&](const auto& p) {
          if constexpr (requires { p.attitude; }) {
            using A = std::decay_t<decltype(p.attitude)>;
            if constexpr (std::is_same_v<A, Vector3>) {
              check_angles(p.attitude, key + ".attitude");
            } else if constexpr (std::is_same_v<A, std::optional<Vector3>>) {
              if (p.attitude) check_angles(*p.attitude, key + ".attitude");
            }
          }
        },
        spec);
  };
  if (s.reference.trajectory) check_trajectory(*s.reference.trajectory, "reference.trajectory");
  for (std::size_t k = 0; k < s.reference.stages.size(); ++k) {
    check_trajectory(s.reference.stages[k].trajectory, "reference.stages[" + std::to_string(k) + "].trajectory");
  }

  CheckControllerNames(s.controllers, map);
  control::ControllerBuildContext bctx;
  bctx.control.period = s.simulation.control_period;
  bctx.control.actuated = DofMask{act.bits & ~locked.bits};
  bctx.control.tau_min = impl->actuation->tau_min();
  bctx.control.tau_max = impl->actuation->tau_max();
  bctx.control.constraints =
      std::shared_ptr<const actuation::ActuationConstraints>(impl->actuation, &impl->actuation->constraints());
  for (std::size_t i = 0; i < s.controllers.size(); ++i) {
    const ControllerEntry& e = s.controllers[i];
    const std::string kp = "controllers[" + std::to_string(i) + "]";
    bctx.nominal = e.nominal ? *e.nominal : s.vehicle;
    try {
      impl->controllers.push_back(control::BuildController(e.spec, bctx));
    } catch (const Error& err) {
      if (err.located()) throw;
      map.Fail(err.key().empty() ? kp : kp + "." + err.key(), err.message());
    }
  }
  return impl;
}

}  // namespace

// ---------------------------------------------------------------- Scenario

Scenario Scenario::Load(const fs::path& file, const std::vector<std::string>& set_overrides) {
  return FromText(ReadTextFile(file, "scenario file"), file.string(), file.parent_path().empty() ? fs::path(".") : file.parent_path(),
                  set_overrides);
}

Scenario Scenario::FromText(const std::string& text, const std::string& label, const fs::path& base_dir,
                            const std::vector<std::string>& set_overrides) {
  YAML::Node root = ParseYaml(text, label);
  return FromSpec(ReadSpec(root, label, base_dir, set_overrides));
}

Scenario Scenario::FromSpec(ScenarioSpec spec) { return Scenario(BuildImpl(std::move(spec))); }

const ScenarioSpec& Scenario::spec() const { return impl_->spec; }
const std::string& Scenario::name() const { return impl_->spec.name; }
const std::string& Scenario::description() const { return impl_->spec.description; }
std::size_t Scenario::num_controllers() const { return impl_->controllers.size(); }
const std::string& Scenario::controller_name(std::size_t i) const { return impl_->spec.controllers.at(i).name; }
const model::VehicleParams& Scenario::plant_params() const { return impl_->plant; }
const sim::Plant& Scenario::plant() const { return *impl_->plant_system; }
const reference::ReferenceGenerator& Scenario::reference() const { return *impl_->reference; }
const model::VehicleParams& Scenario::nominal_params() const { return impl_->spec.vehicle; }
MetricWindow Scenario::metric_window() const { return impl_->spec.metrics; }

RunSetup Scenario::Build(std::size_t i) const { return Realize(i, impl_->spec.seed); }

RunSetup Scenario::Realize(std::size_t i, std::uint64_t run_seed) const {
  if (i >= impl_->controllers.size()) throw Error("controller index out of range");
  const ScenarioSpec& s = impl_->spec;
  RunSetup r;
  r.controller_name = s.controllers[i].name;
  r.controller_type = std::string(control::TypeInfoOf(s.controllers[i].spec).tag);
  std::shared_ptr<const sim::Plant> plant = impl_->plant_system;
  r.perturbation_factors = impl_->perturbation_factors;
  if (s.perturbation && !s.perturbation->seed && run_seed != s.seed) {
    plant = std::make_shared<sim::Plant>(
        std::make_shared<model::VehicleModel>(RealizePlant(s, run_seed, &r.perturbation_factors, impl_->map())),
        impl_->actuation, impl_->environment);
  }
  r.simulator = std::make_shared<sim::Simulator>(plant, impl_->reference, impl_->controllers[i], s.simulation);
  r.initial_state = s.initial_state;
  r.seed = run_seed;
  return r;
}

std::vector<RunSetup> Realize(const ScenarioSpec& spec, std::uint64_t run_seed) {
  const Scenario sc = Scenario::FromSpec(spec);
  std::vector<RunSetup> runs;
  for (std::size_t i = 0; i < sc.num_controllers(); ++i) runs.push_back(sc.Realize(i, run_seed));
  return runs;
}

std::string Scenario::ResolvedYaml() const {
  const ScenarioSpec& s = impl_->spec;
  if (!s.source) {
    throw Error("scenario '" + s.name +
                "' was built from a spec without a source file; it cannot be written as YAML (its vehicle is a "
                "VehicleParams value, not a vehicle file)");
  }
  ScenarioConfig cfg = s.source->config;
  cfg.name = s.name;
  cfg.description = s.description;
  // The typed parts come from the spec (which may have been edited since it was read).
  // A controller added in code has no nominal_vehicle/nominal_overrides to write (its nominal
  // model, if set, is a VehicleParams value).
  cfg.controllers.resize(s.controllers.size());
  for (std::size_t i = 0; i < s.controllers.size(); ++i) {
    cfg.controllers[i].name = s.controllers[i].name;
    cfg.controllers[i].spec = s.controllers[i].spec;
  }
  cfg.simulation = s.simulation;
  cfg.faults = s.simulation.faults;
  cfg.initial_state = s.initial_state;
  cfg.seed = s.seed;
  cfg.perturbation = s.perturbation;
  cfg.metrics = s.metrics;
  cfg.environment = s.environment;
  cfg.reference = s.reference;
  cfg.actuation = s.actuation;
  cfg.actuation_file.reset();  // the effective actuation is written inline
  cfg.actuation_overrides = YAML::Node();
  VehicleConfig v = s.source->vehicle_config;
  v.actuation.reset();  // the effective actuation is written at top level
  if (!cfg.locked_dofs.empty()) {
    for (const auto& d : cfg.locked_dofs) {
      if (std::find(v.locked_dofs.begin(), v.locked_dofs.end(), d) == v.locked_dofs.end()) v.locked_dofs.push_back(d);
    }
    cfg.locked_dofs.clear();
  }
  cfg.vehicle = YamlWriter::ToNode(v);
  cfg.vehicle_overrides = YAML::Node();
  YAML::Node root = YamlWriter::ToNode(cfg);
  root.remove("vehicle_overrides");
  root.remove("actuation_overrides");
  if (root["locked_dofs"] && root["locked_dofs"].size() == 0) root.remove("locked_dofs");
  std::string header =
      "# Fully resolved scenario written by uvtrack: vehicle inlined (nominal, as described), every\n"
      "# default filled in. It can be run again as it is.\n";
  if (!impl_->perturbation_factors.empty()) {
    header += "# The plant was the nominal vehicle with these realised perturbation factors\n"
              "# (drawn from perturbation.seed, or the scenario seed):\n";
    for (const auto& [k, x] : impl_->perturbation_factors) {
      std::ostringstream os;
      os.precision(10);
      os << "#   " << k << ": " << x << "\n";
      header += os.str();
    }
  }
  return header + EmitYaml(root);
}

const std::vector<std::string>& Scenario::warnings() const { return impl_->warnings; }

std::vector<std::string> Scenario::EffectSummary() const {
  std::vector<std::string> out;
  const ScenarioSpec& s = impl_->spec;
  out.push_back("vehicle: " + (s.source ? s.source->vehicle_config.name : s.vehicle.name));
  std::string locks;
  for (int i = 0; i < 6; ++i) {
    if (impl_->plant.locked.has(i)) locks += (locks.empty() ? "" : ", ") + std::string(kDofNames[i]);
  }
  out.push_back("locked DOFs: " + (locks.empty() ? std::string("none") : locks));
  const bool from_file = s.source && s.source->config.actuation_file;
  out.push_back("actuation: " + std::string(impl_->actuation->type()) +
                (from_file ? " (from actuation_file " + *s.source->config.actuation_file + ")" : std::string()));
  if (s.simulation.sensors.enabled) {
    const auto& sp = s.simulation.sensors;
    std::ostringstream os;
    auto group = [&os](const char* name, double rate, double latency) {
      os << name << " " << rate << " Hz";
      if (latency > 0.0) os << " (latency " << latency << " s)";
    };
    os << "sensors: on (";
    group("attitude", sp.attitude.rate, sp.attitude.latency);
    os << ", ";
    group("angular rate", sp.angular_rate.rate, sp.angular_rate.latency);
    os << ", ";
    group("linear velocity", sp.linear_velocity.rate, sp.linear_velocity.latency);
    os << ", ";
    group("position", sp.position.rate, sp.position.latency);
    os << "; seeded noise)";
    out.push_back(os.str());
  } else {
    out.push_back("sensors: off (controller sees the true state)");
  }
  if (s.simulation.faults.empty()) {
    out.push_back("faults: none");
  } else {
    const sim::FaultSchedule schedule(s.simulation.faults, *impl_->actuation, s.simulation.duration);
    std::string fs;
    for (const auto& f : schedule.faults()) {
      fs += (fs.empty() ? "" : "; ") + f.Describe() + " from t = " + FormatNumber(f.at, 6) + " s" +
            (std::isfinite(f.until) ? " to " + FormatNumber(f.until, 6) + " s" : std::string());
    }
    out.push_back("faults: " + fs);
  }
  out.push_back("current: " + std::string(impl_->environment->current().type()));
  std::string ds;
  for (const auto& d : impl_->environment->disturbances()) ds += (ds.empty() ? "" : ", ") + std::string(d->type());
  out.push_back("disturbances: " + (ds.empty() ? std::string("none") : ds));
  if (s.perturbation && !s.perturbation->parameters.empty()) {
    std::string ps;
    for (const auto& p : s.perturbation->parameters) ps += (ps.empty() ? "" : ", ") + p;
    std::ostringstream os;
    os << "plant perturbation: +-" << s.perturbation->fraction * 100.0 << " % on " << ps;
    out.push_back(os.str());
  } else {
    out.push_back("plant perturbation: none");
  }
  return out;
}

}  // namespace uvtrack::scenario
