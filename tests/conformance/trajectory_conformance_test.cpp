// Trajectory conformance suite: one battery of interface-level checks run over every example of
// every registered trajectory type (reference::TrajectoryExamples(), include/uvtrack/reference/
// registry.hpp). A new trajectory type gets the whole battery through its Registration's
// examples; BadFields() below must name one invalid field of it (a test fails until it does).
//
// The battery, on a time grid t_k = 0.37 + 1.713 k over [0, min(horizon, 400 s)) (off the
// examples' switch and hold times):
//   - every returned number is finite;
//   - each position derivative p[k+1] (k < the type's position_order) matches the central
//     difference of p[k], and p[k] is zero above position_order; each attitude derivative att[1],
//     att[2] matches the central difference of the one below where an attitude is defined;
//   - Evaluate allocates nothing;
//   - Evaluate is pure: the same t gives bit-identical points in any order of calls, whatever the
//     point held before;
//   - has_attitude is the same at every t, att is zero without it, and ReferenceGenerator
//     (attitude: trajectory) passes the trajectory's attitude through exactly (zero without one);
//   - the spec written in the scenario format and read back builds a trajectory with the same
//     values (every field the example sets is in its Serialize list);
// and, per type, a spec with one invalid field fails to build with Error::key() naming that field.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenario/archive.hpp"
#include "test_utilities/alloc_counter.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/reference/reference.hpp"
#include "uvtrack/reference/registry.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::reference {
namespace {

/// The context the examples are built with: vehicle names resolve to the shipped vehicles.
TrajectoryBuildContext ShippedVehicleContext() {
  TrajectoryBuildContext ctx;
  ctx.vehicle = [](const std::string& name) { return scenario::LoadVehicle(name).params; };
  return ctx;
}

struct Case {
  TrajectoryExample example;
  const TrajectoryTypeInfo* info = nullptr;
  std::shared_ptr<const Trajectory> trajectory;
};

const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = [] {
    std::vector<Case> v;
    for (TrajectoryExample& e : TrajectoryExamples()) {
      Case c;
      c.info = &TypeInfoOf(e.spec);
      c.trajectory = BuildTrajectory(e.spec, ShippedVehicleContext());
      c.example = std::move(e);
      v.push_back(std::move(c));
    }
    return v;
  }();
  return cases;
}

const Case& CaseNamed(const std::string& name) {
  for (const Case& c : Cases()) {
    if (c.example.name == name) return c;
  }
  throw std::logic_error("no example " + name);
}

std::vector<std::string> ExampleNames() {
  std::vector<std::string> names;
  for (const TrajectoryExample& e : TrajectoryExamples()) names.push_back(e.name);
  return names;
}

std::vector<double> TimeGrid(const Trajectory& t) {
  const double end = std::min(t.horizon(), 400.0);
  std::vector<double> grid;
  for (int k = 0; 0.37 + 1.713 * k < end; ++k) grid.push_back(0.37 + 1.713 * k);
  return grid;
}

/// Bitwise equality of two points (NaN-safe: a NaN never equals, which the finiteness check reports).
bool SamePoint(const TrajectoryPoint& a, const TrajectoryPoint& b) {
  for (int k = 0; k < 5; ++k) {
    if (a.p[k] != b.p[k]) return false;
  }
  for (int k = 0; k < 3; ++k) {
    if (a.att[k] != b.att[k]) return false;
  }
  return a.has_attitude == b.has_attitude;
}

// ---------------------------------------------------------------- the registry itself

TEST(TrajectoryRegistry, EveryRegisteredTypeHasAnExample) {
  const auto types = TrajectoryTypes();
  EXPECT_EQ(types.size(), std::variant_size_v<TrajectorySpec>);
  std::vector<int> count(types.size(), 0);
  std::set<std::string> names;
  for (const TrajectoryExample& e : TrajectoryExamples()) {
    ++count[e.spec.index()];
    EXPECT_TRUE(names.insert(e.name).second) << "duplicate example name " << e.name;
  }
  for (std::size_t i = 0; i < types.size(); ++i) {
    EXPECT_GT(count[i], 0) << "registered trajectory type " << types[i].tag << " has no example";
  }
}

TEST(TrajectoryRegistry, TagsAliasesAndBuiltTypesAgree) {
  std::set<std::string> seen;
  for (const auto& info : TrajectoryTypes()) {
    EXPECT_TRUE(seen.insert(std::string(info.tag)).second) << "duplicate tag " << info.tag;
    for (std::string_view a : info.aliases) EXPECT_TRUE(seen.insert(std::string(a)).second) << "duplicate alias " << a;
    EXPECT_EQ(FindTrajectoryType(info.tag), &info);
    for (std::string_view a : info.aliases) EXPECT_EQ(FindTrajectoryType(a), &info);
    EXPECT_FALSE(info.summary.empty()) << info.tag;
    EXPECT_FALSE(info.doc.empty()) << info.tag;
    EXPECT_TRUE(info.position_order >= 0 && info.position_order <= 4) << info.tag;
  }
  EXPECT_EQ(FindTrajectoryType("no_such_trajectory"), nullptr);
  for (const Case& c : Cases()) {
    EXPECT_EQ(c.trajectory->type(), c.info->tag) << c.example.name;
    const std::string_view ktype = std::visit([](const auto& s) { return std::string_view(s.kType); }, c.example.spec);
    EXPECT_EQ(ktype, c.info->tag) << c.example.name;
  }
}

// ---------------------------------------------------------------- the battery

class TrajectoryBattery : public ::testing::TestWithParam<std::string> {
 protected:
  const Case& c() const { return CaseNamed(GetParam()); }
};

TEST_P(TrajectoryBattery, OutputsAreFiniteOverTheTimeGrid) {
  const Trajectory& traj = *c().trajectory;
  const std::vector<double> grid = TimeGrid(traj);
  ASSERT_GE(grid.size(), 10u);
  for (double t : grid) {
    TrajectoryPoint pt;
    traj.Evaluate(t, &pt);
    for (int k = 0; k < 5; ++k) EXPECT_TRUE(pt.p[k].allFinite()) << "t " << t << " p[" << k << "]";
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(pt.att[k].allFinite()) << "t " << t << " att[" << k << "]";
  }
}

TEST_P(TrajectoryBattery, DerivativesMatchCentralDifferences) {
  // FD of f_k with step h against f_{k+1}: truncation h^2/6 |f_{k+3}| (relative (omega h)^2 / 6 <
  // 2e-7 for the examples' omega <= 1 rad/s), rounding ~ eps |f_k| / h; the virtual vehicle's
  // derivatives agree with its interpolated state to O(dt^3) (virtual_vehicle.hpp). Tolerance:
  // 1e-6 of the largest |f_{k+1}| on the grid + 1e-9 of the largest |f_k| + 1e-12. A sign or
  // factor error in a derivative changes it by O(|f_{k+1}|).
  const Trajectory& traj = *c().trajectory;
  const int order = c().info->position_order;
  const std::vector<double> grid = TimeGrid(traj);
  const double h = 1e-3;
  std::array<double, 5> sp{};
  std::array<double, 3> sa{};
  for (double t : grid) {
    TrajectoryPoint pt;
    traj.Evaluate(t, &pt);
    for (int k = 0; k < 5; ++k) sp[k] = std::max(sp[k], pt.p[k].norm());
    for (int k = 0; k < 3; ++k) sa[k] = std::max(sa[k], pt.att[k].norm());
  }
  for (double t : grid) {
    TrajectoryPoint a, b, m;
    traj.Evaluate(t - h, &a);
    traj.Evaluate(t, &m);
    traj.Evaluate(t + h, &b);
    for (int k = 0; k < order; ++k) {
      const Vector3 fd = (b.p[k] - a.p[k]) / (2.0 * h);
      const double tol = 1e-6 * sp[k + 1] + 1e-9 * sp[k] + 1e-12;
      EXPECT_LE((fd - m.p[k + 1]).norm(), tol) << "t " << t << ": p[" << k + 1 << "] vs d/dt p[" << k << "]";
    }
    for (int k = order + 1; k < 5; ++k) EXPECT_EQ(m.p[k], Vector3::Zero()) << "t " << t << " p[" << k << "]";
    if (!m.has_attitude) continue;
    for (int k = 0; k < 2; ++k) {
      const Vector3 fd = (b.att[k] - a.att[k]) / (2.0 * h);
      const double tol = 1e-6 * sa[k + 1] + 1e-9 * sa[k] + 1e-12;
      EXPECT_LE((fd - m.att[k + 1]).norm(), tol) << "t " << t << ": att[" << k + 1 << "] vs d/dt att[" << k << "]";
    }
  }
}

TEST_P(TrajectoryBattery, EvaluateDoesNotAllocate) {
  const Trajectory& traj = *c().trajectory;
  const std::vector<double> grid = TimeGrid(traj);
  TrajectoryPoint pt;
  double sink = 0.0;
  std::uint64_t n = 0;
  {
    testing::AllocationGuard guard;
    for (double t : grid) {
      traj.Evaluate(t, &pt);
      sink += pt.p[0].x();
    }
    n = guard.count();
  }
  EXPECT_EQ(n, 0u) << "allocations in " << grid.size() << " Evaluate calls";
  EXPECT_TRUE(std::isfinite(sink));
}

TEST_P(TrajectoryBattery, EvaluationIsPure) {
  const Trajectory& traj = *c().trajectory;
  const std::vector<double> grid = TimeGrid(traj);
  std::vector<TrajectoryPoint> forward(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) traj.Evaluate(grid[i], &forward[i]);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t j = grid.size(); j-- > 0;) {  // backwards, into a point full of garbage
    TrajectoryPoint p;
    for (auto& v : p.p) v.setConstant(nan);
    for (auto& v : p.att) v.setConstant(nan);
    p.has_attitude = !forward[j].has_attitude;
    traj.Evaluate(grid[j], &p);
    EXPECT_TRUE(SamePoint(p, forward[j])) << "t " << grid[j] << " evaluated backwards";
  }
  for (std::size_t i = 0; i < grid.size(); ++i) {  // interleaved with far-away times
    TrajectoryPoint p, q;
    traj.Evaluate(grid[grid.size() - 1 - i], &q);
    traj.Evaluate(grid[i], &p);
    EXPECT_TRUE(SamePoint(p, forward[i])) << "t " << grid[i] << " after t " << grid[grid.size() - 1 - i];
  }
}

TEST_P(TrajectoryBattery, HasAttitudeIsConsistent) {
  const auto traj = c().trajectory;
  const std::vector<double> grid = TimeGrid(*traj);
  TrajectoryPoint first;
  traj->Evaluate(grid.front(), &first);
  const ReferenceGenerator gen(traj, AttitudeMode::kTrajectory);
  const ReferenceState rs = gen.CreateState();
  for (double t : grid) {
    TrajectoryPoint pt;
    traj->Evaluate(t, &pt);
    EXPECT_EQ(pt.has_attitude, first.has_attitude) << "t " << t;
    ReferenceSample s;
    gen.Sample(t, rs, &s);
    EXPECT_EQ(s.eta.head<3>(), pt.p[0]) << "t " << t;
    if (pt.has_attitude) {
      EXPECT_EQ(s.eta.tail<3>(), pt.att[0]) << "t " << t;
      EXPECT_EQ(s.eta_dot.tail<3>(), pt.att[1]) << "t " << t;
      EXPECT_EQ(s.eta_ddot.tail<3>(), pt.att[2]) << "t " << t;
    } else {
      for (int k = 0; k < 3; ++k) EXPECT_EQ(pt.att[k], Vector3::Zero()) << "t " << t << " att[" << k << "]";
      EXPECT_EQ(s.eta.tail<3>(), Vector3::Zero()) << "t " << t;
    }
  }
}

TEST_P(TrajectoryBattery, SpecReadBackFromTheScenarioFormatBuildsTheSameTrajectory) {
  const Case& cs = c();
  const std::string text = scenario::EmitYaml(scenario::YamlWriter::ToNode(cs.example.spec));
  scenario::SourceMap map;
  scenario::FileAttribution files{"example.yaml", "", {}};
  const YAML::Node node = scenario::ParseYaml(text, "example.yaml");
  scenario::YamlReader reader(YAML::Node(), "", &files, &map);
  TrajectorySpec back;
  reader.Read(node, "", &back);
  EXPECT_EQ(back.index(), cs.example.spec.index());
  EXPECT_EQ(scenario::EmitYaml(scenario::YamlWriter::ToNode(back)), text);
  const auto rebuilt = BuildTrajectory(back, ShippedVehicleContext());
  for (double t : TimeGrid(*cs.trajectory)) {
    TrajectoryPoint a, b;
    cs.trajectory->Evaluate(t, &a);
    rebuilt->Evaluate(t, &b);
    EXPECT_TRUE(SamePoint(a, b)) << "t " << t << "\n" << text;
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, TrajectoryBattery, ::testing::ValuesIn(ExampleNames()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

// ---------------------------------------------------------------- build errors name the field

struct BadField {
  std::string what;
  TrajectorySpec spec;
  std::string key;  ///< the expected Error::key()
};

TrajectorySpec ExampleOf(std::string_view tag) {
  for (const TrajectoryExample& e : TrajectoryExamples()) {
    if (TypeInfoOf(e.spec).tag == tag) return e.spec;
  }
  throw std::logic_error("no example of " + std::string(tag));
}

template <class T>
T ExampleParams() {
  return std::get<T>(ExampleOf(T::kType));
}

std::vector<BadField> BadFields() {
  std::vector<BadField> v;
  {
    auto s = ExampleParams<SumOfSinusoidsParams>();
    s.dof[1].terms[0].omega = -0.5;
    v.push_back({"negative omega", s, "y.terms[0].omega"});
    s = ExampleParams<SumOfSinusoidsParams>();
    s.dof[0].terms[0].period = 3.0;  // omega given as well
    v.push_back({"omega and period", s, "x.terms[0]"});
    s = ExampleParams<SumOfSinusoidsParams>();
    s.dof[2].terms = {SinusoidTerm::WithPeriod(0.1, 0.0)};
    v.push_back({"zero period", s, "z.terms[0].period"});
    s = ExampleParams<SumOfSinusoidsParams>();
    s.dof[4].rate = 0.01;
    v.push_back({"pitch drift", s, "theta.rate"});
  }
  {
    auto h = ExampleParams<HelixParams>();
    h.radius = 0.0;
    v.push_back({"zero radius", h, "radius"});
    h = ExampleParams<HelixParams>();
    h.centre.y() = std::numeric_limits<double>::infinity();
    v.push_back({"infinite centre", h, "centre[1]"});
  }
  {
    auto p = ExampleParams<CosinePathParams>();
    p.omega = 0.0;
    v.push_back({"zero omega", p, "omega"});
  }
  {
    auto l = ExampleParams<StraightLineParams>();
    l.duration = -1.0;
    v.push_back({"negative duration", l, "duration"});
    l = ExampleParams<StraightLineParams>();
    l.attitude = Vector3(0.0, 1.5708, 0.0);
    v.push_back({"singular pitch", l, "attitude"});
  }
  {
    auto k = ExampleParams<ConstantParams>();
    k.position.z() = std::numeric_limits<double>::quiet_NaN();
    v.push_back({"NaN position", k, "position[2]"});
  }
  {
    auto vv = ExampleParams<VirtualVehicleSpec>();
    vv.motion.segments[1].start = vv.motion.segments[0].start;
    v.push_back({"segment starts not increasing", vv, "segments[1].start"});
    vv = ExampleParams<VirtualVehicleSpec>();
    vv.model.m11 = -1.0;
    v.push_back({"negative mass", vv, "model.m11"});
    vv = ExampleParams<VirtualVehicleSpec>();
    vv.model.vehicle = "no_such_vehicle";
    v.push_back({"unknown vehicle", vv, "model.vehicle"});
    vv = ExampleParams<VirtualVehicleSpec>();
    vv.model.vehicle.reset();
    v.push_back({"no vehicle and not all coefficients", vv, "model"});
    vv = ExampleParams<VirtualVehicleSpec>();
    vv.motion.velocity = {1.0, 0.0, 0.0};
    v.push_back({"three initial velocities", vv, "velocity"});
    vv = ExampleParams<VirtualVehicleSpec>();
    vv.motion.segments[0].surge.hold = VirtualVehicleHold{1.0, 1.0, 1.0};
    v.push_back({"surge hold with kd", vv, "segments[0].surge.hold.kd"});
    vv = ExampleParams<VirtualVehicleSpec>();
    vv.motion.segments[1].yaw.sinusoids[0].omega = 0.0;
    v.push_back({"zero omega of an input", vv, "segments[1].yaw.sinusoids[0].omega"});
  }
  {
    auto f = ExampleParams<SetpointFilterParams>();
    f.setpoints[2].time = f.setpoints[1].time;
    v.push_back({"set-point times not increasing", f, "setpoints[2].time"});
    f = ExampleParams<SetpointFilterParams>();
    f.heading.omega = 0.0;
    v.push_back({"zero natural frequency", f, "heading.omega"});
    f = ExampleParams<SetpointFilterParams>();
    f.depth.max_rate = -1.0;
    v.push_back({"negative rate limit", f, "depth.max_rate"});
    f = ExampleParams<SetpointFilterParams>();
    f.setpoints[0].heading.reset();
    v.push_back({"first set point without heading", f, "setpoints[0].heading"});
  }
  return v;
}

TEST(TrajectoryBuildErrors, NameTheInvalidFieldForEveryRegisteredType) {
  std::vector<int> count(TrajectoryTypes().size(), 0);
  for (const BadField& b : BadFields()) {
    SCOPED_TRACE(std::string(TypeInfoOf(b.spec).tag) + ": " + b.what);
    ++count[b.spec.index()];
    try {
      BuildTrajectory(b.spec, ShippedVehicleContext());
      ADD_FAILURE() << "no uvtrack::Error";
    } catch (const Error& e) {
      EXPECT_EQ(e.key(), b.key) << e.what();
      EXPECT_FALSE(e.message().empty());
    }
  }
  for (std::size_t i = 0; i < count.size(); ++i) {
    EXPECT_GT(count[i], 0) << "no invalid-field case for registered type " << TrajectoryTypes()[i].tag
                           << " (add one to BadFields())";
  }
}

TEST(TrajectoryBuildErrors, AVehicleNameNeedsALookup) {
  try {
    BuildTrajectory(ExampleOf("virtual_vehicle"), TrajectoryBuildContext{});
    FAIL() << "no uvtrack::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "model.vehicle") << e.what();
  }
}

}  // namespace
}  // namespace uvtrack::reference
