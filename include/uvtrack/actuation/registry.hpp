// The actuation registry: the ONE list of actuation types (docs/design.md "Registries",
// docs/actuation.md §7).
//
// Every actuation type is the struct its configuration is read into (a Params/Spec struct with a
// static kType tag and a Serialize() field list) and one Registration in src/actuation/registry.cpp
// (summary, docs page, how it is built, example configurations). The scenario and vehicle formats,
// `uvtrack list actuations`, the conformance suite and the benchmarks all enumerate this list;
// dispatch is a std::visit over ActuationSpec, and registry.cpp static_asserts that every
// alternative is registered, so a type added here without a Registration does not compile
// (tests/CMakeLists.txt has a compile_fail test that proves it).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "uvtrack/actuation/actuation.hpp"
#include "uvtrack/actuation/fins_propeller.hpp"
#include "uvtrack/actuation/generalized_force.hpp"
#include "uvtrack/actuation/thrusters.hpp"
#include "uvtrack/common/registry.hpp"

namespace uvtrack::actuation {

#ifdef UVTRACK_ACTUATION_REGISTRY_COMPILE_FAIL_PROBE
/// Only for the compile-fail test: a type in the list without a Registration.
struct UnregisteredActuationProbe {
  static constexpr std::string_view kType = "unregistered_probe";
  template <class A>
  void Serialize(A*) {}
};
#define UVTRACK_ACTUATION_PROBE_ALTERNATIVE , UnregisteredActuationProbe
#else
#define UVTRACK_ACTUATION_PROBE_ALTERNATIVE
#endif

/// Every registered actuation type, as the struct its configuration is read into.
using ActuationSpec =
    std::variant<GeneralizedForceSpec, ThrusterParams, FinsPropellerSpec UVTRACK_ACTUATION_PROBE_ALTERNATIVE>;

/// What an actuation is built with besides its spec: facts of the simulation it will run in.
struct ActuationBuildContext {
  /// The controller period h_c (s): a generalized-force rate limit allows rate * h_c per
  /// controller sample. Required (> 0) only by a spec with a rate limit.
  double control_period = 0.0;
};

/// One entry per ActuationSpec alternative, in the variant's order.
std::span<const ComponentTypeInfo> ActuationTypes();
/// The entry of the spec's alternative.
const ComponentTypeInfo& TypeInfoOf(const ActuationSpec& spec);
/// The entry whose tag or alias is `tag`, or null.
const ComponentTypeInfo* FindActuationType(std::string_view tag);

/// Builds the actuation. Throws uvtrack::Error on invalid parameters; Error::key() names the
/// field relative to the spec (`dofs[1]`, `thrusters[0].direction`, `time_constant`, ...).
std::shared_ptr<const Actuation> BuildActuation(const ActuationSpec& spec, const ActuationBuildContext& ctx);

/// A configuration of a registered type for the conformance suite, the benchmarks and the docs:
/// a shipped vehicle's default actuation, a shipped layout of vehicles/actuation/, or a variant of
/// one of them that exercises an option (a rate limit, a saturation rule, thruster dynamics).
struct ActuationExample {
  std::string name;
  ActuationSpec spec;
  std::string vehicle;  ///< the shipped vehicle it is for (vehicles/<name>.yaml)
  /// True when `spec` is exactly the `actuation:` of vehicles/<vehicle>.yaml (the conformance
  /// suite checks that the file builds the same actuation).
  bool vehicle_default = false;
  double control_period = 0.01;  ///< s, the build context's controller period
  /// The body velocity relative to the water (u v w p q r) at which the conformance suite and the
  /// benchmarks evaluate the example, also passed to SetCommand as the sensed velocity: zero for
  /// actuations that do not depend on the speed, the design speed forward for fins_propeller.
  Vector6 nu_r = Vector6::Zero();
};
/// At least one example for every registered type.
std::vector<ActuationExample> ActuationExamples();

}  // namespace uvtrack::actuation
