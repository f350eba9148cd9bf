// Builders from configs to library objects (private). Each validates and reports errors through
// the SourceMap (file:line: key: message).
#pragma once

#include <memory>

#include "scenario/archive.hpp"
#include "uvtrack/actuation/registry.hpp"
#include "uvtrack/environment/environment.hpp"
#include "uvtrack/model/vehicle_params.hpp"
#include "uvtrack/reference/registry.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::scenario {

/// Runs `build` (a library call that validates its input) and locates its uvtrack::Error: one
/// about a field (Error::key(), relative to the object) at `path`.<key>, one about the whole
/// object at `path`; an error that is already located passes unchanged.
template <class F>
auto BuildLocated(const SourceMap& map, const std::string& path, const F& build) -> decltype(build()) {
  try {
    return build();
  } catch (const Error& e) {
    if (e.located()) throw;
    map.Fail(e.key().empty() ? path : std::string(path).append(".").append(e.key()), e.message());
  }
}

/// actuation::BuildActuation with the controller period; a failed check is reported at
/// `path`.<the error's key> (e.g. actuation.thrusters[0].direction).
std::shared_ptr<const actuation::Actuation> BuildActuation(const actuation::ActuationSpec& spec, double control_period,
                                                           const SourceMap& map, const std::string& path);

/// reference::BuildReference with the scenario's vehicle lookup (a shipped name or an absolute
/// path); a library error is reported at path + "." + its key.
std::shared_ptr<const reference::ReferenceGenerator> BuildReference(const reference::ReferenceSpec& spec,
                                                                    const SourceMap& map, const std::string& path);

/// Currents and disturbances (environment_factory.cpp); errors at environment.* keys.
std::shared_ptr<const environment::Environment> BuildEnvironment(const EnvironmentSpec& c, const SourceMap& map);

}  // namespace uvtrack::scenario
