// The trajectory registry: the ONE list of trajectory types (docs/design.md "Registries",
// docs/references.md §5).
//
// Every trajectory type is the struct its configuration is read into (a params struct with a
// static kType tag and a Serialize() field list, trajectories.hpp / virtual_vehicle.hpp) and one
// Registration in src/reference/registry.cpp (summary, docs page, derivative orders, how it is
// built, example configurations). The scenario format, `uvtrack list trajectories`, the
// conformance suite and the benchmarks all enumerate this list; dispatch is a std::visit over
// TrajectorySpec, and registry.cpp static_asserts that every alternative is registered, so a type
// added here without a Registration does not compile (tests/CMakeLists.txt checks that it does
// not).
//
// The reference as a whole (attitude rule, one trajectory or piecewise stages) is ReferenceSpec,
// built by BuildReference.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "uvtrack/common/registry.hpp"
#include "uvtrack/common/serialize.hpp"
#include "uvtrack/model/vehicle_params.hpp"
#include "uvtrack/reference/reference.hpp"
#include "uvtrack/reference/setpoint_filter.hpp"
#include "uvtrack/reference/trajectories.hpp"
#include "uvtrack/reference/trajectory.hpp"
#include "uvtrack/reference/virtual_vehicle.hpp"

namespace uvtrack::reference {

#ifdef UVTRACK_TRAJECTORY_REGISTRY_COMPILE_FAIL_PROBE
/// Only for the compile-fail test: a type in the list without a Registration.
struct UnregisteredTrajectoryProbe {
  static constexpr std::string_view kType = "unregistered_probe";
  template <class A>
  void Serialize(A*) {}
};
#define UVTRACK_TRAJECTORY_PROBE_ALTERNATIVE , UnregisteredTrajectoryProbe
#else
#define UVTRACK_TRAJECTORY_PROBE_ALTERNATIVE
#endif

/// Every registered trajectory type, as the struct its configuration is read into.
using TrajectorySpec = std::variant<SumOfSinusoidsParams, HelixParams, CosinePathParams, StraightLineParams,
                                    ConstantParams, VirtualVehicleSpec,
                                    SetpointFilterParams UVTRACK_TRAJECTORY_PROBE_ALTERNATIVE>;

/// What a trajectory is built with besides its spec.
struct TrajectoryBuildContext {
  /// The parameters of the vehicle a spec names (the virtual vehicle's model.vehicle: a shipped
  /// vehicle name or a path). Throws uvtrack::Error when it cannot. The scenario layer supplies
  /// it (reading vehicle files is not the reference library's business); empty: a spec that
  /// names a vehicle is rejected.
  std::function<model::VehicleParams(const std::string& name)> vehicle;
};

struct TrajectoryTypeInfo : ComponentTypeInfo {
  /// Highest position derivative Evaluate() provides; p[k] above it is zero (the virtual vehicle
  /// gives p[0..3]; the closed forms p[0..4]).
  int position_order = 4;
};

/// One entry per TrajectorySpec alternative, in the variant's order.
std::span<const TrajectoryTypeInfo> TrajectoryTypes();
/// The entry of the spec's alternative.
const TrajectoryTypeInfo& TypeInfoOf(const TrajectorySpec& spec);
/// The entry whose tag or alias is `tag`, or null.
const TrajectoryTypeInfo* FindTrajectoryType(std::string_view tag);

/// Builds the trajectory. Throws uvtrack::Error on invalid parameters (Error::key() names the
/// field, relative to the spec: "radius", "x.terms[0].omega", "model.vehicle", "segments[1].start").
std::shared_ptr<const Trajectory> BuildTrajectory(const TrajectorySpec& spec, const TrajectoryBuildContext& ctx);

/// A configuration of a registered type, for the conformance suite, the benchmarks and the docs.
/// Built with a context whose vehicle lookup reads the shipped vehicles (vehicles/<name>.yaml).
struct TrajectoryExample {
  std::string name;
  TrajectorySpec spec;
};
/// At least one example for every registered type.
std::vector<TrajectoryExample> TrajectoryExamples();

// ---------------------------------------------------------------- the reference as configured

/// A stage of a piecewise reference (reference.hpp Stage): the trajectory as configured.
struct StageSpec {
  TrajectorySpec trajectory;
  /// Local time at which the stage ends (or, with end_radius, the local time of its end point);
  /// required on every stage but the last, > 0.
  std::optional<double> end_time;
  double end_radius = 0.0;  ///< > 0: the stage ends when the vehicle is this close to its end point, m
  /// > 0: the stage ends when the measured depth (NED z) reaches this value, m (or at end_time).
  double end_depth = 0.0;
  /// The trajectory is an offset from the reference position at which the previous stage ended.
  bool relative = false;

  template <class A>
  void Serialize(A* a) {
    a->Visit("trajectory", &trajectory, kRequired);
    a->Visit("end_time", &end_time);
    a->Visit("end_radius", &end_radius);
    a->Visit("end_depth", &end_depth);
    a->Visit("relative", &relative);
  }
};

/// The reference generator as configured (scenario key `reference`): the attitude rule and
/// exactly one of a single trajectory, a list of stages or a waypoint guidance (guidance.hpp,
/// docs/guidance.md; it sets the attitude itself, so `attitude` must stay `trajectory`).
struct ReferenceSpec {
  AttitudeMode attitude = AttitudeMode::kTrajectory;
  Vector3 fixed_attitude = Vector3::Zero();  ///< (phi, theta, psi), rad; used by AttitudeMode::kFixed
  std::optional<TrajectorySpec> trajectory;
  std::vector<StageSpec> stages;
  std::optional<GuidanceSpec> guidance;

  template <class A>
  void Serialize(A* a) {
    a->Visit("attitude", &attitude);
    a->Visit("fixed_attitude", &fixed_attitude);
    a->Visit("trajectory", &trajectory);
    a->Visit("stages", &stages);
    a->Visit("guidance", &guidance);
  }
};

/// Validates the spec and builds its trajectories and the generator. Throws uvtrack::Error with
/// key() relative to the spec ("fixed_attitude", "trajectory.radius", "stages[1].end_time",
/// "guidance.lookahead", "" for the trajectory-stages-or-guidance choice).
std::shared_ptr<const ReferenceGenerator> BuildReference(const ReferenceSpec& spec, const TrajectoryBuildContext& ctx);

}  // namespace uvtrack::reference
