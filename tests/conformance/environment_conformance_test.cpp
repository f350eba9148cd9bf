// Environment conformance battery: interface-level checks over every example of every registered
// current and disturbance type (environment/registry.hpp). A new type gets the whole battery by
// its Registration's examples; the registry tests below fail when a type has no example or no
// invalid configuration in kInvalidDisturbances.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "test_utilities/alloc_counter.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/environment/registry.hpp"
#include "uvtrack/math/rotations.hpp"

namespace uvtrack::environment {
namespace {

constexpr double kDt = 0.01;    // plant step of the sequences, s
constexpr int kSteps = 20000;   // 200 s

// ================================================================ currents

TEST(CurrentRegistry, EveryRegisteredTypeHasAnExample) {
  const auto types = CurrentTypes();
  std::vector<int> count(types.size(), 0);
  for (const CurrentExample& e : CurrentExamples()) ++count[e.spec.index()];
  for (std::size_t i = 0; i < types.size(); ++i) {
    EXPECT_GT(count[i], 0) << "registered current type " << types[i].tag << " has no example";
  }
  EXPECT_EQ(types.size(), std::variant_size_v<CurrentSpec>);
}

TEST(CurrentRegistry, TagsAndBuiltTypesAgree) {
  std::set<std::string> seen;
  for (const auto& info : CurrentTypes()) {
    EXPECT_TRUE(seen.insert(std::string(info.tag)).second) << "duplicate tag " << info.tag;
    EXPECT_EQ(FindCurrentType(info.tag), &info);
    EXPECT_FALSE(info.summary.empty());
    EXPECT_EQ(info.doc, "docs/environment.md");
  }
  EXPECT_EQ(FindCurrentType("no_such_current"), nullptr);
  std::set<std::string> names;
  for (const CurrentExample& e : CurrentExamples()) {
    EXPECT_TRUE(names.insert(e.name).second) << "duplicate example name " << e.name;
    EXPECT_EQ(BuildCurrent(e.spec)->type(), TypeInfoOf(e.spec).tag) << e.name;
  }
}

class CurrentConformance : public ::testing::TestWithParam<CurrentExample> {
 protected:
  void SetUp() override { model_ = BuildCurrent(GetParam().spec); }
  bool stochastic() const { return TypeInfoOf(GetParam().spec).stochastic; }
  /// v_c at every step of a run seeded `seed` (state advanced after each sample).
  std::vector<Vector3> Sequence(std::uint64_t seed) const {
    const Environment env(model_);
    EnvironmentState s = env.CreateState(seed);
    std::vector<Vector3> v;
    v.reserve(kSteps);
    for (int k = 0; k < kSteps; ++k) {
      v.push_back(model_->VelocityN(k * kDt, s));
      env.Advance(kDt, &s);
    }
    return v;
  }
  std::shared_ptr<const CurrentModel> model_;
};

TEST_P(CurrentConformance, AccelerationIsTheDerivativeOfTheVelocity) {
  // Within a plant step the state is held, so d/dt v_c at the held state must be AccelerationN
  // for every type (zero for the piecewise-constant stochastic ones).
  const Environment env(model_);
  EnvironmentState s = env.CreateState(7);
  const double h = 1e-5;
  int checked = 0;
  for (int k = 0; k < 4000; ++k) {
    if (k % 97 == 0) {
      const double t = k * kDt + 0.3 * kDt;
      const Vector3 fd = (model_->VelocityN(t + h, s) - model_->VelocityN(t - h, s)) / (2.0 * h);
      const Vector3 a = model_->AccelerationN(t, s);
      EXPECT_TRUE(a.allFinite()) << "t = " << t;
      EXPECT_LE((fd - a).norm(), 1e-7 + 1e-6 * a.norm()) << "t = " << t << " fd " << fd.transpose() << " a "
                                                          << a.transpose();
      ++checked;
    }
    env.Advance(kDt, &s);
  }
  EXPECT_GT(checked, 40);
}

TEST_P(CurrentConformance, SameSeedSameSequenceAndOnlyStochasticTypesDependOnTheSeed) {
  const auto a = Sequence(42), b = Sequence(42), c = Sequence(43);
  bool differs = false;
  for (int k = 0; k < kSteps; ++k) {
    ASSERT_EQ(a[k], b[k]) << "step " << k;
    differs = differs || a[k] != c[k];
  }
  EXPECT_EQ(differs, stochastic()) << (stochastic() ? "a stochastic current ignores the seed"
                                                    : "a deterministic current depends on the seed");
}

TEST_P(CurrentConformance, VelocityStaysWithinTheDocumentedBound) {
  const double bound = model_->SpeedBound();
  ASSERT_TRUE(std::isfinite(bound));
  double max_speed = 0.0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    for (const Vector3& v : Sequence(seed)) {
      ASSERT_TRUE(v.allFinite());
      max_speed = std::max(max_speed, v.norm());
    }
  }
  EXPECT_LE(max_speed, bound * (1.0 + 1e-12));
  // MayBeNonZero (the lumped-added-mass check) must agree with what the model does.
  EXPECT_EQ(MayBeNonZero(GetParam().spec), max_speed > 0.0);
}

TEST_P(CurrentConformance, NoHeapAllocationInAdvanceVelocityOrAcceleration) {
  UVTRACK_SKIP_UNLESS_MALLOC_COUNTED();
  const Environment env(model_);
  EnvironmentState s = env.CreateState(3);
  Vector3 sum = Vector3::Zero();
  std::uint64_t allocations = 0;
  {
    uvtrack::testing::AllocationGuard guard;
    for (int k = 0; k < 500; ++k) {
      sum += model_->VelocityN(k * kDt, s) + model_->AccelerationN(k * kDt, s);
      model_->Advance(kDt, &s);
      env.Advance(kDt, &s);
    }
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(sum.allFinite());
}

INSTANTIATE_TEST_SUITE_P(Registered, CurrentConformance, ::testing::ValuesIn(CurrentExamples()),
                         [](const ::testing::TestParamInfo<CurrentExample>& info) { return info.param.name; });

// ================================================================ disturbances

TEST(DisturbanceRegistry, EveryRegisteredTypeHasAnExample) {
  const auto types = DisturbanceTypes();
  std::vector<int> count(types.size(), 0);
  for (const DisturbanceExample& e : DisturbanceExamples()) ++count[e.spec.index()];
  for (std::size_t i = 0; i < types.size(); ++i) {
    EXPECT_GT(count[i], 0) << "registered disturbance type " << types[i].tag << " has no example";
  }
  EXPECT_EQ(types.size(), std::variant_size_v<DisturbanceSpec>);
}

TEST(DisturbanceRegistry, TagsAndBuiltTypesAgree) {
  std::set<std::string> seen;
  for (const auto& info : DisturbanceTypes()) {
    EXPECT_TRUE(seen.insert(std::string(info.tag)).second) << "duplicate tag " << info.tag;
    EXPECT_EQ(FindDisturbanceType(info.tag), &info);
    EXPECT_FALSE(info.summary.empty());
    EXPECT_EQ(info.doc, "docs/environment.md");
  }
  EXPECT_EQ(FindDisturbanceType("no_such_disturbance"), nullptr);
  EXPECT_EQ(TypeInfoOf(DisturbanceSpec{DefaultDisturbance{}}).tag, DefaultDisturbance::kType);
  std::set<std::string> names;
  for (const DisturbanceExample& e : DisturbanceExamples()) {
    EXPECT_TRUE(names.insert(e.name).second) << "duplicate example name " << e.name;
    EXPECT_EQ(BuildDisturbance(e.spec)->type(), TypeInfoOf(e.spec).tag) << e.name;
  }
}

/// Invalid configurations and the field their build error must name (at least one per type).
struct InvalidDisturbance {
  std::string what;
  DisturbanceSpec spec;
  std::string key;
};
std::vector<InvalidDisturbance> InvalidDisturbances() {
  std::vector<InvalidDisturbance> v;
  DisturbanceTerm t;
  t.sine.omega = -1.0;
  v.push_back({"term with omega < 0", t, "omega"});
  t = DisturbanceTerm{};
  t.t_start = 5.0;
  t.t_end = 5.0;
  v.push_back({"term with an empty window", t, "t_end"});
  t = DisturbanceTerm{};
  t.constant = std::nan("");
  v.push_back({"term with a NaN constant", t, "constant"});
  GaussMarkovDisturbanceParams g;
  g.sigma = 1.0;
  g.time_constant = 0.0;
  v.push_back({"gauss_markov with T = 0", g, "time_constant"});
  g.time_constant = 10.0;
  g.sigma = -1.0;
  v.push_back({"gauss_markov with sigma < 0", g, "sigma"});
  g.sigma = 1.0;
  g.t_start = 2.0;
  g.t_end = 1.0;
  v.push_back({"gauss_markov with t_end < t_start", g, "t_end"});
  WaveDisturbanceParams w;
  w.significant_height = 1.0;
  w.peak_period = 8.0;
  w.length = 1.6;
  w.diameter = 0.19;
  WaveDisturbanceParams bad = w;
  bad.significant_height = 0.0;
  v.push_back({"waves with H_s = 0", bad, "significant_height"});
  bad = w;
  bad.gamma = 0.5;
  v.push_back({"waves with gamma < 1", bad, "gamma"});
  bad = w;
  bad.components = 0;
  v.push_back({"waves without components", bad, "components"});
  bad = w;
  bad.omega_min = 2.0;
  bad.omega_max = 1.0;
  v.push_back({"waves with omega_max < omega_min", bad, "omega_max"});
  bad = w;
  bad.omega_max = 20.0;  // k b = 3.9 for the 0.19 m body
  v.push_back({"waves too short for the body", bad, "omega_max"});
  bad = w;
  bad.length = 0.1;
  v.push_back({"waves on an oblate body", bad, "length"});
  bad = w;
  bad.inertia_coefficient = 3.0;
  v.push_back({"waves with C_M > 2", bad, "inertia_coefficient"});
  bad = w;
  bad.center = Vector3(0.0, std::nan(""), 0.0);
  v.push_back({"waves with a NaN centre", bad, "center"});
  return v;
}

TEST(DisturbanceRegistry, BuildErrorsNameTheFieldForEveryType) {
  std::vector<int> count(DisturbanceTypes().size(), 0);
  for (const InvalidDisturbance& c : InvalidDisturbances()) {
    ++count[c.spec.index()];
    try {
      BuildDisturbance(c.spec);
      ADD_FAILURE() << c.what << ": built without an error";
    } catch (const Error& e) {
      EXPECT_EQ(e.key(), c.key) << c.what << ": " << e.what();
      EXPECT_FALSE(e.located()) << c.what;
      EXPECT_FALSE(e.message().empty()) << c.what;
    }
  }
  for (std::size_t i = 0; i < count.size(); ++i) {
    EXPECT_GT(count[i], 0) << "registered disturbance type " << DisturbanceTypes()[i].tag
                           << " has no invalid configuration in this test";
  }
}

/// Plant states along a run: random poses and velocities (a disturbance may depend on them).
std::vector<DisturbanceInput> Inputs(int n) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-50.0, 50.0), vel(-2.0, 2.0), ang(-1.2, 1.2);
  std::vector<DisturbanceInput> v(n);
  for (int k = 0; k < n; ++k) {
    v[k].t = k * kDt;
    v[k].p_N = Vector3(pos(rng), pos(rng), std::abs(pos(rng)));
    v[k].R_NB = math::RotationFromEuler(ang(rng), ang(rng), 2.0 * ang(rng));
    for (int i = 0; i < 6; ++i) v[k].nu[i] = vel(rng);
    v[k].nu_c.head<3>() = Vector3(vel(rng), vel(rng), 0.0) * 0.1;
  }
  return v;
}

class DisturbanceConformance : public ::testing::TestWithParam<DisturbanceExample> {
 protected:
  void SetUp() override {
    model_ = BuildDisturbance(GetParam().spec);
    env_ = std::make_shared<Environment>(nullptr, DisturbanceList{model_});
  }
  bool stochastic() const { return TypeInfoOf(GetParam().spec).stochastic; }
  /// tau_d at every step of a run seeded `seed`, at the inputs of Inputs().
  std::vector<Vector6> Sequence(std::uint64_t seed, const std::vector<DisturbanceInput>& in) const {
    EnvironmentState s = env_->CreateState(seed);
    std::vector<Vector6> f;
    f.reserve(in.size());
    for (const auto& x : in) {
      f.push_back(env_->DisturbanceForce(x, s));
      env_->Advance(kDt, &s);
    }
    return f;
  }
  std::shared_ptr<const DisturbanceModel> model_;
  std::shared_ptr<const Environment> env_;
};

TEST_P(DisturbanceConformance, ForceIsFiniteAndTheModelsForceIsTheEnvironments) {
  const auto in = Inputs(kSteps);
  EnvironmentState s = env_->CreateState(5);
  ASSERT_EQ(s.disturbances.size(), 1u);
  bool nonzero = false;
  for (const auto& x : in) {
    const Vector6 f = model_->Force(x, s.disturbances[0].get());
    ASSERT_TRUE(f.allFinite()) << "t = " << x.t;
    ASSERT_EQ(f, env_->DisturbanceForce(x, s)) << "t = " << x.t;
    nonzero = nonzero || !f.isZero(0.0);
    env_->Advance(kDt, &s);
  }
  EXPECT_TRUE(nonzero) << "the example never produces a force";
}

TEST_P(DisturbanceConformance, SameSeedSameForcesAndOnlyStochasticTypesDependOnTheSeed) {
  const auto in = Inputs(kSteps);
  const auto a = Sequence(42, in), b = Sequence(42, in), c = Sequence(43, in);
  bool differs = false;
  for (int k = 0; k < kSteps; ++k) {
    ASSERT_EQ(a[k], b[k]) << "step " << k;
    differs = differs || a[k] != c[k];
  }
  EXPECT_EQ(differs, stochastic()) << (stochastic() ? "a stochastic disturbance ignores the seed"
                                                    : "a deterministic disturbance depends on the seed");
  // Two disturbances of one environment draw from independent streams (their seeds differ).
  if (stochastic()) {
    const Environment two(nullptr, DisturbanceList{model_, model_});
    EnvironmentState s = two.CreateState(42);
    DisturbanceInput x = in[std::size(in) / 2];
    if (std::isfinite(model_->window().t_start)) x.t = model_->window().t_start;  // inside the window
    bool independent = false;
    for (int k = 0; k < 100 && !independent; ++k) {
      independent = model_->Force(x, s.disturbances[0].get()) != model_->Force(x, s.disturbances[1].get());
      two.Advance(kDt, &s);
    }
    EXPECT_TRUE(independent) << "two disturbances of one environment draw the same sequence";
  }
}

TEST_P(DisturbanceConformance, ZeroOutsideTheActiveWindow) {
  const ActiveWindow w = model_->window();
  auto in = Inputs(kSteps);
  EnvironmentState s = env_->CreateState(9);
  int outside = 0, inside_nonzero = 0;
  for (auto& x : in) {
    const Vector6 f = env_->DisturbanceForce(x, s);
    if (!w.contains(x.t)) {
      EXPECT_TRUE(f.isZero(0.0)) << "t = " << x.t << " outside [" << w.t_start << ", " << w.t_end << ")";
      ++outside;
    } else if (!f.isZero(0.0)) {
      ++inside_nonzero;
    }
    env_->Advance(kDt, &s);
  }
  EXPECT_GT(inside_nonzero, 0);
  // The window's edges: t_start is inside, t_end outside.
  if (std::isfinite(w.t_start)) {
    DisturbanceInput x = in[0];
    x.t = std::nextafter(w.t_start, -1e300);
    EXPECT_TRUE(model_->Force(x, s.disturbances[0].get()).isZero(0.0));
  }
  if (std::isfinite(w.t_end)) {
    DisturbanceInput x = in[0];
    x.t = w.t_end;
    EXPECT_TRUE(model_->Force(x, s.disturbances[0].get()).isZero(0.0));
    EXPECT_GT(outside, 0);
  }
}

TEST_P(DisturbanceConformance, NoHeapAllocationInAdvanceOrForce) {
  UVTRACK_SKIP_UNLESS_MALLOC_COUNTED();
  const auto in = Inputs(500);
  EnvironmentState s = env_->CreateState(3);
  Vector6 sum = Vector6::Zero();
  std::uint64_t allocations = 0;
  {
    uvtrack::testing::AllocationGuard guard;
    for (const auto& x : in) {
      sum += model_->Force(x, s.disturbances[0].get()) + env_->DisturbanceForce(x, s);
      model_->Advance(kDt, s.disturbances[0].get());
      env_->Advance(kDt, &s);
    }
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(sum.allFinite());
}

INSTANTIATE_TEST_SUITE_P(Registered, DisturbanceConformance, ::testing::ValuesIn(DisturbanceExamples()),
                         [](const ::testing::TestParamInfo<DisturbanceExample>& info) { return info.param.name; });

}  // namespace
}  // namespace uvtrack::environment
