// The scenario's environment: the current and the disturbances, each built by its registry
// (environment/registry.hpp); library errors are located at environment.* keys (factories.hpp).
// Also the scenario file's reading and writing of a disturbance entry (DisturbanceEntry).
#include "scenario/factories.hpp"
#include "scenario/scenario_config.hpp"
#include "uvtrack/environment/registry.hpp"

namespace uvtrack::scenario {

void DisturbanceEntry::SerializeYaml(YamlReader* a) {
  // A disturbance names its DOF `dof`; a misspelt one gets the scenario format's DOF message
  // (the one of locked_dofs and actuation.dofs) rather than the generic enum message.
  const YAML::Node dof = a->node()["dof"];
  if (dof.IsDefined() && dof.IsScalar() && DofFromName(dof.Scalar()) < 0) {
    a->Fail(dof, std::string(a->path()).append(".dof"),
            std::string("unknown DOF '").append(dof.Scalar()).append("'; use surge, sway, heave, roll, pitch or yaw"));
  }
  if (a->node()["type"].IsDefined()) {
    a->VisitInlineVariant(&spec);
    return;
  }
  environment::DefaultDisturbance d;
  d.Serialize(a);
  spec = std::move(d);
}

void DisturbanceEntry::SerializeYaml(YamlWriter* a) {
  if (auto* d = std::get_if<environment::DefaultDisturbance>(&spec)) {
    d->Serialize(a);
    return;
  }
  a->VisitInlineVariant(&spec);
}

std::shared_ptr<const environment::Environment> BuildEnvironment(const EnvironmentSpec& c, const SourceMap& map) {
  environment::DisturbanceList disturbances;
  for (std::size_t i = 0; i < c.disturbances.size(); ++i) {
    const std::string path = "environment.disturbances[" + std::to_string(i) + "]";
    disturbances.push_back(BuildLocated(map, path, [&] { return environment::BuildDisturbance(c.disturbances[i].spec); }));
  }
  auto current = BuildLocated(map, "environment.current", [&] { return environment::BuildCurrent(c.current); });
  return std::make_shared<environment::Environment>(std::move(current), std::move(disturbances));
}

}  // namespace uvtrack::scenario
