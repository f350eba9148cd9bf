// The trajectory registry (registry.hpp): one Registration per TrajectorySpec alternative, and the
// reference generator built from a ReferenceSpec.
//
// To add a trajectory type: its params struct (kType + Serialize) and class in a header of this
// folder, the struct in the TrajectorySpec list, and a Registration below (docs/references.md
// "How to add a trajectory").
#include "uvtrack/reference/registry.hpp"

#include <array>
#include <cmath>
#include <type_traits>

#include "uvtrack/common/error.hpp"
#include "uvtrack/math/rotations.hpp"

namespace uvtrack::reference {
namespace {

/// The primary template is only declared: a TrajectorySpec alternative without a specialization
/// below is an incomplete type, which the static_assert after the list reports.
template <class Spec>
struct Registration;

constexpr double kHalfPi = 0.5 * math::kPi;

// ---------------------------------------------------------------- the registrations

template <>
struct Registration<SumOfSinusoidsParams> {
  static constexpr std::string_view kSummary =
      "per-DOF offset + rate t + sum of sinusoids, with attitude (seed 000 Table I)";
  static constexpr std::string_view kDoc = "docs/references.md";
  static constexpr int kPositionOrder = 4;
  static std::shared_ptr<const Trajectory> Build(const SumOfSinusoidsParams& p, const TrajectoryBuildContext&) {
    return std::make_shared<SumOfSinusoids>(p);
  }
  static std::vector<TrajectoryExample> Examples() {
    // Seed 000 Table I RefTraj1 as in scenarios/studies/jhu-ambc/reftraj1_*.yaml (phase pi/2: cosines).
    SumOfSinusoidsParams ref1;
    const double amp[6] = {0.5, 0.5, 0.3, 0.12042771838760873, 0.15009831567151233, 2.356194490192345};
    const double w[6] = {0.242, 0.21, 0.185, 0.5, 0.6, 0.21};
    for (std::size_t i = 0; i < 6; ++i) ref1.dof[i].terms = {SinusoidTerm(amp[i], w[i], kHalfPi)};
    ref1.dof[2].offset = 2.0;
    // Drift, several terms per channel and terms given by their period.
    SumOfSinusoidsParams mixed;
    mixed.dof[0].rate = 0.2;
    mixed.dof[0].terms = {SinusoidTerm::WithPeriod(1.0, 20.0)};
    mixed.dof[1].terms = {SinusoidTerm(0.5, 0.3), SinusoidTerm::WithPeriod(0.2, 7.0, 1.0)};
    mixed.dof[2].offset = 3.0;
    mixed.dof[2].terms = {SinusoidTerm::WithPeriod(0.4, 30.0, -0.5)};
    mixed.dof[3].terms = {SinusoidTerm(0.05, 0.8, 0.3)};
    mixed.dof[4].offset = 0.1;
    mixed.dof[4].terms = {SinusoidTerm(0.2, 0.4)};
    mixed.dof[5].rate = 0.05;
    mixed.dof[5].terms = {SinusoidTerm(0.3, 0.25, 2.0)};
    return {{"sum_of_sinusoids_reftraj1", ref1}, {"sum_of_sinusoids_drift_and_periods", mixed}};
  }
};

template <>
struct Registration<HelixParams> {
  static constexpr std::string_view kSummary = "circle about a vertical axis with constant dz/dt (seed 003 eq. 34)";
  static constexpr std::string_view kDoc = "docs/references.md";
  static constexpr int kPositionOrder = 4;
  static std::shared_ptr<const Trajectory> Build(const HelixParams& p, const TrajectoryBuildContext&) {
    return std::make_shared<Helix>(p);
  }
  static std::vector<TrajectoryExample> Examples() {
    HelixParams rov;  // scenarios/default.yaml
    rov.centre = Vector3(0.0, 0.0, 2.0);
    rov.radius = 4.0;
    rov.omega = 0.05;
    rov.vertical_rate = 0.02;
    HelixParams spiral;  // seed 003 eq. (34), scenarios/studies/underactuated-ntsmc/spiral.yaml
    spiral.radius = 100.0;
    spiral.omega = -0.01;
    spiral.phase = kHalfPi;
    spiral.vertical_rate = 0.1;
    return {{"helix_default", rov}, {"helix_seed3_spiral", spiral}};
  }
};

template <>
struct Registration<CosinePathParams> {
  static constexpr std::string_view kSummary = "p0 + v t + A cos(omega t + phase) (seed 003 eq. 35)";
  static constexpr std::string_view kDoc = "docs/references.md";
  static constexpr int kPositionOrder = 4;
  static std::shared_ptr<const Trajectory> Build(const CosinePathParams& p, const TrajectoryBuildContext&) {
    return std::make_shared<CosinePath>(p);
  }
  static std::vector<TrajectoryExample> Examples() {
    CosinePathParams p;  // seed 003 eq. (35), scenarios/studies/underactuated-ntsmc/cosine.yaml
    p.offset = Vector3(0.0, 0.0, 100.0);
    p.velocity = Vector3(1.0, 0.0, 0.0);
    p.amplitude = Vector3(0.0, 100.0, -100.0);
    p.omega = 0.01;
    return {{"cosine_path_seed3", p}};
  }
};

template <>
struct Registration<StraightLineParams> {
  static constexpr std::string_view kSummary = "p0 + v t, optionally holding the end point after a duration";
  static constexpr std::string_view kDoc = "docs/references.md";
  static constexpr int kPositionOrder = 4;
  static std::shared_ptr<const Trajectory> Build(const StraightLineParams& p, const TrajectoryBuildContext&) {
    return std::make_shared<StraightLine>(p);
  }
  static std::vector<TrajectoryExample> Examples() {
    StraightLineParams cruise;  // 1.5 m/s on a 45 deg course at 10 m depth, facing along it
    cruise.start = Vector3(0.0, 0.0, 10.0);
    cruise.velocity = Vector3(1.5 * std::cos(0.25 * math::kPi), 1.5 * std::sin(0.25 * math::kPi), 0.0);
    cruise.attitude = Vector3(0.0, 0.0, 0.25 * math::kPi);
    // From (0, 0, 1) to (30, 40, 11) at 2.5 m/s, then holding: the velocity jumps to zero at
    // t = sqrt(2600) / 2.5 = 20.396 s (not differentiable there).
    const StraightLineParams go = StraightLineBetween(Vector3(0.0, 0.0, 1.0), Vector3(30.0, 40.0, 11.0), 2.5);
    return {{"straight_line_cruise", cruise}, {"straight_line_to_a_hold", go}};
  }
};

template <>
struct Registration<ConstantParams> {
  static constexpr std::string_view kSummary = "a fixed pose (station keeping)";
  static constexpr std::string_view kDoc = "docs/references.md";
  static constexpr int kPositionOrder = 4;
  static std::shared_ptr<const Trajectory> Build(const ConstantParams& p, const TrajectoryBuildContext&) {
    return std::make_shared<Constant>(p);
  }
  static std::vector<TrajectoryExample> Examples() {
    ConstantParams p;
    p.position = Vector3(1.0, -2.0, 5.0);
    p.attitude = Vector3(0.1, -0.05, 1.2);
    return {{"constant_pose", p}};
  }
};

template <>
struct Registration<VirtualVehicleSpec> {
  static constexpr std::string_view kSummary =
      "5-DOF AUV model driven by a schedule of reference inputs, integrated once (seed 004 eq. 3)";
  static constexpr std::string_view kDoc = "docs/references.md";
  static constexpr int kPositionOrder = 3;  // p[4] is not provided (virtual_vehicle.hpp)
  static std::shared_ptr<const Trajectory> Build(const VirtualVehicleSpec& s, const TrajectoryBuildContext& ctx) {
    std::optional<model::VehicleParams> named;
    if (s.model.vehicle) {
      if (!ctx.vehicle) {
        throw Error::ForKey("model.vehicle", "this build context cannot look up vehicles; give all eleven "
                                             "coefficients instead of 'vehicle'");
      }
      try {
        named = ctx.vehicle(*s.model.vehicle);
      } catch (const Error& e) {
        throw Error::ForKey("model.vehicle", e.what());
      }
    }
    VirtualVehicleParams p = s.motion;
    try {
      p.model = s.model.Resolve(named ? &*named : nullptr);
    } catch (const Error& e) {
      throw Error::ForKey(e.key().empty() ? "model" : "model." + e.key(), e.message());
    }
    return std::make_shared<VirtualVehicle>(std::move(p));
  }
  static std::vector<TrajectoryExample> Examples() {
    // The paper's Sec. V schedule as in scenarios/studies/adaptive-backstepping/helix.yaml (surge
    // constant 127.5 N = 5 d11 of seed4_auv), on a 300 s horizon.
    VirtualVehicleSpec paper;
    paper.model.vehicle = "seed4_auv";
    paper.model.restoring = 69.42;
    paper.motion.position = Vector3(0.0, 0.0, -20.0);
    paper.motion.velocity = {30.0, 0.0, 0.0, 0.0, 0.0};
    VirtualVehicleSegment line;
    line.surge.cancel_coriolis = true;
    line.surge.constant = 127.5;
    line.pitch.cancel_coriolis = true;
    line.pitch.cancel_damping = true;
    line.pitch.cancel_restoring = true;
    line.pitch.hold = VirtualVehicleHold{0.2, 1.0, 1.0};
    line.yaw.cancel_coriolis = true;
    VirtualVehicleSegment helix = line;
    helix.start = 150.0;
    helix.yaw.sinusoids = {SinusoidTerm(5.0, 0.003), SinusoidTerm(-0.5, 0.005)};
    paper.motion.segments = {line, helix};
    paper.motion.duration = 300.0;
    // Holds on every channel, a yaw input given by its period, a switch at t = 40 s.
    VirtualVehicleSpec holds;
    holds.model.vehicle = "seed4_auv";
    holds.motion.position = Vector3(5.0, -3.0, 8.0);
    holds.motion.velocity = {2.0, 0.0, 0.0, 0.0, 0.0};
    VirtualVehicleSegment first;
    first.surge.hold = VirtualVehicleHold{3.0, 0.1, 0.0};
    first.pitch.cancel_restoring = true;
    first.pitch.hold = VirtualVehicleHold{-0.1, 0.25, 1.0};
    first.yaw.sinusoids = {SinusoidTerm::WithPeriod(20.0, 60.0)};
    VirtualVehicleSegment second = first;
    second.start = 40.0;
    second.surge.cancel_damping = true;
    second.yaw.sinusoids.clear();
    second.yaw.hold = VirtualVehicleHold{0.5, 0.05, 0.5};
    holds.motion.segments = {first, second};
    holds.motion.duration = 120.0;
    return {{"virtual_vehicle_seed4_paper", paper}, {"virtual_vehicle_holds", holds}};
  }
};

template <>
struct Registration<SetpointFilterParams> {
  static constexpr std::string_view kSummary =
      "depth/heading/speed set points through a saturated third-order reference model (Fossen 2021 §12.1.1)";
  static constexpr std::string_view kDoc = "docs/guidance.md";
  static constexpr int kPositionOrder = 2;  // p[3], p[4] are not provided (setpoint_filter.cpp)
  static std::shared_ptr<const Trajectory> Build(const SetpointFilterParams& p, const TrajectoryBuildContext&) {
    return std::make_shared<SetpointFilter>(p);
  }
  static std::vector<TrajectoryExample> Examples() {
    // A REMUS-style mission: cruise at 1.5 m/s, dive from 5 to 20 m at <= 0.5 m/s, turn to
    // 1.2 rad at <= 0.1 rad/s, slow down to 1 m/s.
    SetpointFilterParams dive;
    dive.setpoints = {Setpoint{0.0, 5.0, 0.0, 1.5}, Setpoint{20.5, 20.0, std::nullopt, std::nullopt},
                      Setpoint{60.3, std::nullopt, 1.2, std::nullopt}, Setpoint{110.9, std::nullopt, std::nullopt, 1.0}};
    dive.depth = SetpointChannel{0.15, 1.0, 0.5, std::nullopt};
    dive.heading = SetpointChannel{0.3, 0.9, 0.1, 0.05};
    dive.speed = SetpointChannel{0.4, 1.0, std::nullopt, std::nullopt};
    dive.duration = 160.0;
    // Unsaturated, with a heading set point across +-pi (the filter turns through pi).
    SetpointFilterParams wrap;
    wrap.north = 10.0;
    wrap.east = -5.0;
    wrap.setpoints = {Setpoint{0.0, 2.0, 2.8, 0.5}, Setpoint{30.2, 4.0, -2.9, std::nullopt}};
    wrap.duration = 90.0;
    wrap.dt = 0.02;
    return {{"setpoint_filter_dive_and_turn", dive}, {"setpoint_filter_heading_across_pi", wrap}};
  }
};

// ---------------------------------------------------------------- the checks over the list

using Table = registry::RegistryTable<Registration, TrajectorySpec>;
static_assert(Table::kComplete,
              "a TrajectorySpec alternative is not registered: add a Registration<> for it in src/reference/registry.cpp");

constexpr auto kInfos = Table::InfosWith<TrajectoryTypeInfo>(
    []<class T>(TrajectoryTypeInfo* info) { info->position_order = Registration<T>::kPositionOrder; });

}  // namespace

std::span<const TrajectoryTypeInfo> TrajectoryTypes() { return kInfos; }

const TrajectoryTypeInfo& TypeInfoOf(const TrajectorySpec& spec) { return TrajectoryTypes()[spec.index()]; }

const TrajectoryTypeInfo* FindTrajectoryType(std::string_view tag) { return FindComponentType(TrajectoryTypes(), tag); }

std::shared_ptr<const Trajectory> BuildTrajectory(const TrajectorySpec& spec, const TrajectoryBuildContext& ctx) {
  return std::visit(
      [&](const auto& s) -> std::shared_ptr<const Trajectory> {
        return Registration<std::decay_t<decltype(s)>>::Build(s, ctx);
      },
      spec);
}

std::vector<TrajectoryExample> TrajectoryExamples() { return Table::Examples<TrajectoryExample>(); }

// ---------------------------------------------------------------- the reference generator

namespace {

/// BuildTrajectory with the error's key placed under `prefix` (the spec's key of the trajectory).
std::shared_ptr<const Trajectory> BuildAt(const TrajectorySpec& spec, const TrajectoryBuildContext& ctx,
                                          const std::string& prefix) {
  try {
    return BuildTrajectory(spec, ctx);
  } catch (const Error& e) {
    if (e.located()) throw;
    throw Error::ForKey(e.key().empty() ? prefix : prefix + "." + e.key(), e.message());
  }
}

}  // namespace

std::shared_ptr<const ReferenceGenerator> BuildReference(const ReferenceSpec& spec, const TrajectoryBuildContext& ctx) {
  if (std::abs(spec.fixed_attitude[1]) >= kHalfPi) {
    throw Error::ForKey("fixed_attitude", "pitch must be inside (-pi/2, pi/2)");
  }
  if (!spec.fixed_attitude.allFinite()) throw Error::ForKey("fixed_attitude", "must be finite (rad)");
  const int given = (spec.trajectory ? 1 : 0) + (spec.stages.empty() ? 0 : 1) + (spec.guidance ? 1 : 0);
  if (given != 1) {
    throw Error::ForKey("", "give exactly one of 'trajectory' (a single trajectory), 'stages' (a piecewise reference) "
                            "or 'guidance' (waypoint line-of-sight guidance)");
  }
  if (spec.guidance) {
    if (spec.attitude != AttitudeMode::kTrajectory) {
      throw Error::ForKey("attitude", "a guidance reference sets the attitude itself (heading and pitch commands): "
                                      "leave 'attitude' at 'trajectory'");
    }
    std::shared_ptr<const Guidance> g;
    try {
      g = std::make_shared<Guidance>(*spec.guidance);
    } catch (const Error& e) {
      if (e.located()) throw;
      throw Error::ForKey(e.key().empty() ? "guidance" : "guidance." + e.key(), e.message());
    }
    return std::make_shared<ReferenceGenerator>(std::move(g));
  }
  std::vector<Stage> stages;
  if (spec.trajectory) {
    stages.push_back({BuildAt(*spec.trajectory, ctx, "trajectory"), 1e300, 0.0, 0.0, false});
  } else {
    for (std::size_t i = 0; i < spec.stages.size(); ++i) {
      const StageSpec& s = spec.stages[i];
      const std::string key = "stages[" + std::to_string(i) + "]";
      Stage st;
      st.trajectory = BuildAt(s.trajectory, ctx, key + ".trajectory");
      const bool last = i + 1 == spec.stages.size();
      if (!(s.end_radius >= 0.0) || !std::isfinite(s.end_radius)) {
        throw Error::ForKey(key + ".end_radius", "end_radius must be >= 0 m");
      }
      if (!(s.end_depth >= 0.0) || !std::isfinite(s.end_depth)) {
        throw Error::ForKey(key + ".end_depth", "end_depth must be >= 0 m (NED depth at which the stage ends)");
      }
      if (s.end_depth > 0.0 && s.end_radius > 0.0) {
        throw Error::ForKey(key + ".end_depth", "give end_radius or end_depth, not both");
      }
      if (s.relative && i == 0) {
        throw Error::ForKey(key + ".relative", "the first stage cannot be relative (there is no previous stage to "
                                               "continue from)");
      }
      if (!last && !s.end_time && !(s.end_depth > 0.0)) {
        throw Error::ForKey(key, "a stage other than the last needs end_time (the switch time, or with end_radius "
                                 "the local time of its end point) or end_depth");
      }
      if (s.end_time && !(*s.end_time > 0.0)) throw Error::ForKey(key + ".end_time", "end_time must be > 0 s");
      st.end_time = s.end_time.value_or(1e300);
      st.end_radius = s.end_radius;
      st.end_depth = s.end_depth;
      st.relative = s.relative;
      stages.push_back(st);
    }
  }
  return std::make_shared<ReferenceGenerator>(std::move(stages), spec.attitude, spec.fixed_attitude);
}

}  // namespace uvtrack::reference
