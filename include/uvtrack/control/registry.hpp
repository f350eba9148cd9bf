// The controller registry: the ONE list of controller types (docs/design.md "Registries").
//
// Every controller type is the struct its configuration is read into (a Params/Spec struct with a
// static kType tag and a Serialize() field list) and one Registration in src/control/registry.cpp
// (summary, whether it takes a nominal model, how it is built, example configurations). The
// scenario format, `uvtrack list controllers`, the conformance suite and the benchmarks all
// enumerate this list; dispatch is a std::visit over ControllerSpec, and registry.cpp
// static_asserts that every alternative is registered, so a type added here without a
// Registration does not compile (tests/compile_fail checks that it does not).
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "uvtrack/common/registry.hpp"
#include "uvtrack/control/computed_torque.hpp"
#include "uvtrack/control/controller.hpp"
#include "uvtrack/control/inner_outer.hpp"
#include "uvtrack/control/open_loop.hpp"
#include "uvtrack/control/pid.hpp"
#include "uvtrack/control/se3_adaptive.hpp"
#include "uvtrack/control/state_transform_mpc.hpp"
#include "uvtrack/control/ntsmc_backstepping.hpp"
#include "uvtrack/control/saturated_adaptive_backstepping.hpp"
#include "uvtrack/control/torpedo_autopilot.hpp"
#include "uvtrack/control/zigzag.hpp"
#include "uvtrack/model/vehicle_params.hpp"

namespace uvtrack::control {

#ifdef UVTRACK_REGISTRY_COMPILE_FAIL_PROBE
/// Only for the compile-fail test: a type in the list without a Registration.
struct UnregisteredProbeParams {
  static constexpr std::string_view kType = "unregistered_probe";
  template <class A>
  void Serialize(A*) {}
};
#define UVTRACK_REGISTRY_PROBE_ALTERNATIVE , UnregisteredProbeParams
#else
#define UVTRACK_REGISTRY_PROBE_ALTERNATIVE
#endif

/// Every registered controller type, as the struct its configuration is read into.
using ControllerSpec =
    std::variant<PidParams, ComputedTorqueParams, TorpedoAutopilotParams, NtsmcBacksteppingParams, SaturatedAdaptiveBacksteppingSpec,
                 Se3PdParams, Se3MbcParams, Se3AmbcSpec, OpenLoopParams,
                 StateTransformMpcParams, InnerOuterFlcParams, InnerOuterSmcParams,
                 InnerOuterAtsmcParams, ZigZagParams UVTRACK_REGISTRY_PROBE_ALTERNATIVE>;

/// What a controller is built with besides its spec.
struct ControllerBuildContext {
  ControlContext control;
  /// The controller's own model of the vehicle (never the plant's truth). Needed by the types
  /// whose info says uses_nominal (PID only with a compensation option).
  std::optional<model::VehicleParams> nominal;
};

struct ControllerTypeInfo : ComponentTypeInfo {
  bool uses_nominal = false;  ///< takes a nominal model (scenario keys nominal_vehicle, nominal_overrides)
};

/// One entry per ControllerSpec alternative, in the variant's order.
std::span<const ControllerTypeInfo> ControllerTypes();
/// The entry of the spec's alternative.
const ControllerTypeInfo& TypeInfoOf(const ControllerSpec& spec);
/// The entry whose tag or alias is `tag`, or null.
const ControllerTypeInfo* FindControllerType(std::string_view tag);

/// Builds the controller. Throws uvtrack::Error on invalid parameters (Error::key() names the
/// field when the check is about one field, relative to the spec).
std::shared_ptr<const Controller> BuildController(const ControllerSpec& spec, const ControllerBuildContext& ctx);

/// A configuration of a registered type on a shipped vehicle, for the conformance suite, the
/// benchmarks and the docs: build it with the context of `vehicle`'s default actuation restricted
/// to `actuated` (unlimited when the vehicle has none) and the vehicle as nominal model.
struct ControllerExample {
  std::string name;
  ControllerSpec spec;
  std::string vehicle;  ///< a shipped vehicle (vehicles/<name>.yaml)
  DofMask actuated = DofMask::All();
  double period = 0.02;  ///< s
};
/// At least one example for every registered type.
std::vector<ControllerExample> ControllerExamples();

}  // namespace uvtrack::control
