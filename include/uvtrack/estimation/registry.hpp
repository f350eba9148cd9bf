// The observer registry: the ONE list of disturbance-observer types (docs/observers.md,
// docs/design.md "Registries"). A controller that can use an observer holds an
// `std::optional<ObserverSpec>` in its params and builds it with BuildObserver.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "uvtrack/common/registry.hpp"
#include "uvtrack/estimation/nonlinear_disturbance_observer.hpp"
#include "uvtrack/estimation/observer.hpp"
#include "uvtrack/estimation/prescribed_time_disturbance_observer.hpp"
#include "uvtrack/model/vehicle_params.hpp"

namespace uvtrack::estimation {

#ifdef UVTRACK_OBSERVER_REGISTRY_COMPILE_FAIL_PROBE
/// Only for the compile-fail test: a type in the list without a Registration.
struct UnregisteredObserverProbe {
  static constexpr std::string_view kType = "unregistered_observer_probe";
  template <class A>
  void Serialize(A*) {}
};
#define UVTRACK_OBSERVER_PROBE_ALTERNATIVE , UnregisteredObserverProbe
#else
#define UVTRACK_OBSERVER_PROBE_ALTERNATIVE
#endif

/// Every registered observer type, as the struct its configuration is read into.
using ObserverSpec = std::variant<NonlinearDisturbanceObserverParams,
                                  PrescribedTimeDisturbanceObserverParams UVTRACK_OBSERVER_PROBE_ALTERNATIVE>;

/// What an observer is built with besides its spec: the owning controller's sample period and
/// nominal model of the vehicle.
struct ObserverBuildContext {
  double period = 0.01;  ///< s
  model::VehicleParams nominal;
};

std::span<const ComponentTypeInfo> ObserverTypes();
const ComponentTypeInfo& TypeInfoOf(const ObserverSpec& spec);
const ComponentTypeInfo* FindObserverType(std::string_view tag);

/// Throws uvtrack::Error on invalid parameters (Error::key() names the field, relative to the spec).
std::shared_ptr<const DisturbanceObserver> BuildObserver(const ObserverSpec& spec, const ObserverBuildContext& ctx);

/// A controller's optional `disturbance_observer:` built (null when absent), its errors keyed
/// "disturbance_observer" or "disturbance_observer.<field>" relative to the controller's params.
std::shared_ptr<const DisturbanceObserver> BuildControllerObserver(const std::optional<ObserverSpec>& spec,
                                                                   const ObserverBuildContext& ctx);

/// A configuration of a registered type on a shipped vehicle (vehicles/<vehicle>.yaml), for the
/// observer conformance tests and the docs.
struct ObserverExample {
  std::string name;
  ObserverSpec spec;
  std::string vehicle;
  double period = 0.01;  ///< s
};
/// At least one example for every registered type.
std::vector<ObserverExample> ObserverExamples();

}  // namespace uvtrack::estimation
