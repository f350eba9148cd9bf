// Environment models (docs/environment.md): the disturbance term and the Gauss-Markov force against
// their equations, the currents' validation and default limits, a state-dependent disturbance
// through sim::Plant, and the scenario layer's reading of environment.* (the untyped default
// entry, located messages, `uvtrack list currents|disturbances`).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "test_utilities/cli_runner.hpp"
#include "test_utilities/test_vehicles.hpp"
#include "uvtrack/actuation/generalized_force.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/environment/registry.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/model/vehicle_model.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/sim/simulator.hpp"

namespace uvtrack::environment {
namespace {

/// The Error::key() of building `spec` ("" and a test failure when it builds).
template <class Build, class Spec>
std::string ErrorKey(const Build& build, const Spec& spec) {
  try {
    build(spec);
  } catch (const Error& e) {
    EXPECT_FALSE(e.located());
    return e.key();
  }
  ADD_FAILURE() << "built without an error";
  return "";
}
std::string CurrentKey(const CurrentSpec& s) { return ErrorKey(BuildCurrent, s); }

// ---------------------------------------------------------------- the term

TEST(TermDisturbance, IsConstantPlusSinusoidOnItsDofInsideItsWindow) {
  DisturbanceTerm p;
  p.dof = Dof::kPitch;
  p.constant = 1.5;
  p.sine = {2.0, 0.7, 0.3};
  p.t_start = 1.0;
  p.t_end = 4.0;
  const TermDisturbance d(p);
  for (double t : {0.0, 0.999, 1.0, 2.5, 3.999, 4.0, 10.0}) {
    DisturbanceInput in;
    in.t = t;
    const Vector6 f = d.Force(in, nullptr);
    Vector6 expected = Vector6::Zero();
    if (t >= 1.0 && t < 4.0) expected[4] = 1.5 + 2.0 * std::sin(0.7 * t + 0.3);
    EXPECT_EQ(f, expected) << "t = " << t;  // bit for bit: the formula the scenarios were run with
  }
  EXPECT_EQ(d.window().t_start, 1.0);
  EXPECT_EQ(d.window().t_end, 4.0);
  EXPECT_TRUE(std::isinf(TermDisturbance(DisturbanceTerm{}).window().t_end));
}

TEST(TermDisturbance, TermsOnOneDofAddInListOrder) {
  std::vector<DisturbanceTerm> terms(3);
  terms[0].dof = Dof::kYaw;
  terms[0].sine = {5.0, 0.05, 0.0};
  terms[1].dof = Dof::kYaw;
  terms[1].sine = {5.0, 0.02, 1.5707963267948966};
  terms[2].dof = Dof::kSurge;
  terms[2].constant = 20.0;
  const Environment env(nullptr, TermDisturbances(terms));
  const EnvironmentState s = env.CreateState(1);
  DisturbanceInput in;
  in.t = 12.3;
  const Vector6 f = env.DisturbanceForce(in, s);
  double yaw = 0.0;
  yaw += 5.0 * std::sin(0.05 * in.t + 0.0);
  yaw += 5.0 * std::sin(0.02 * in.t + 1.5707963267948966);
  EXPECT_EQ(f[5], yaw);
  EXPECT_EQ(f[0], 20.0);
  EXPECT_EQ(f[1], 0.0);
}

// ---------------------------------------------------------------- the Gauss-Markov force

struct Moments {
  double mean = 0.0, std = 0.0, lag1 = 0.0;
};
Moments SampleMoments(const GaussMarkovDisturbanceParams& p, double dt, int n, std::uint64_t seed) {
  const GaussMarkovDisturbance d(p);
  auto state = d.CreateState(seed);
  std::vector<double> b(n);
  DisturbanceInput in;
  for (int k = 0; k < n; ++k) {
    in.t = k * dt;
    b[k] = d.Force(in, state.get())[static_cast<int>(p.dof)];
    d.Advance(dt, state.get());
  }
  Moments m;
  for (double x : b) m.mean += x / n;
  double var = 0.0, cov = 0.0;
  for (int k = 0; k < n; ++k) var += (b[k] - m.mean) * (b[k] - m.mean) / n;
  for (int k = 0; k + 1 < n; ++k) cov += (b[k] - m.mean) * (b[k + 1] - m.mean) / (n - 1);
  m.std = std::sqrt(var);
  m.lag1 = cov / var;
  return m;
}

TEST(GaussMarkovDisturbance, StationaryStdAndCorrelationMatchTheContinuousProcess) {
  GaussMarkovDisturbanceParams p;
  p.dof = Dof::kSway;
  p.sigma = 3.0;
  p.time_constant = 2.0;
  // dt << T and dt = 1.5 T: the exact discretisation keeps the stationary std sigma and the
  // correlation exp(-dt/T) at any step (Euler-Maruyama would give sigma sqrt(2 / (2 - dt/T)) ...).
  for (double dt : {0.05, 3.0}) {
    SCOPED_TRACE("dt = " + std::to_string(dt));
    const Moments m = SampleMoments(p, dt, 400000, 17);
    const double n_eff = 400000.0 * (1.0 - std::exp(-dt / p.time_constant)) / (1.0 + std::exp(-dt / p.time_constant));
    EXPECT_NEAR(m.mean, 0.0, 5.0 * p.sigma / std::sqrt(n_eff));
    EXPECT_NEAR(m.std, p.sigma, 0.03 * p.sigma);
    EXPECT_NEAR(m.lag1, std::exp(-dt / p.time_constant), 0.01);
  }
}

TEST(GaussMarkovDisturbance, ZeroSigmaIsZeroForceAndTheForceIsOnItsDofOnly) {
  GaussMarkovDisturbanceParams p;
  p.dof = Dof::kRoll;
  p.time_constant = 1.0;
  const GaussMarkovDisturbance quiet(p);
  auto s = quiet.CreateState(1);
  DisturbanceInput in;
  for (int k = 0; k < 100; ++k) {
    EXPECT_TRUE(quiet.Force(in, s.get()).isZero(0.0));
    quiet.Advance(0.1, s.get());
  }
  p.sigma = 1.0;
  const GaussMarkovDisturbance loud(p);
  auto t = loud.CreateState(1);
  Vector6 f = loud.Force(in, t.get());
  EXPECT_NE(f[3], 0.0);
  EXPECT_EQ(f[3], static_cast<const GaussMarkovDisturbance::State*>(t.get())->b);
  f[3] = 0.0;
  EXPECT_TRUE(f.isZero(0.0));
}

TEST(DisturbanceSeed, StreamsDifferPerIndexAndPerRunSeed) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t run : {0u, 1u, 2u, 42u}) {
    for (std::size_t i = 0; i < 8; ++i) seeds.insert(DisturbanceSeed(run, i));
    seeds.insert(run);  // and none equals a run seed (the current's stream)
  }
  EXPECT_EQ(seeds.size(), 4u * 9u);
  EXPECT_EQ(DisturbanceSeed(42, 3), DisturbanceSeed(42, 3));
}

// ---------------------------------------------------------------- currents

TEST(Currents, ValidationNamesTheField) {
  TimeVaryingCurrentParams tv;
  tv.north = {{0.1, 0.2, 0.0}, {0.1, -0.2, 0.0}};
  EXPECT_EQ(CurrentKey(tv), "north[1].omega");
  tv.north.clear();
  tv.down = {{std::nan(""), 0.2, 0.0}};
  EXPECT_EQ(CurrentKey(tv), "down[0].amplitude");
  ConstantCurrentParams c;
  c.velocity = Vector3(0.1, std::numeric_limits<double>::infinity(), 0.0);
  EXPECT_EQ(CurrentKey(c), "velocity");
  GaussMarkovCurrentParams gm;
  gm.speed.mean = 0.2;
  gm.speed.mu = -1.0;
  EXPECT_EQ(CurrentKey(gm), "speed.mu");
  gm.speed.mu = 0.1;
  gm.alpha.sigma = -0.1;
  EXPECT_EQ(CurrentKey(gm), "alpha.sigma");
  gm.alpha.sigma = 0.0;
  gm.beta.min = 1.0;
  gm.beta.max = -1.0;
  EXPECT_EQ(CurrentKey(gm), "beta");
  gm.beta = {};
  gm.speed.max = 0.1;
  EXPECT_EQ(CurrentKey(gm), "speed.mean");
}

TEST(Currents, GaussMarkovDefaultLimitsAreTheDocumentedOnes) {
  GaussMarkovCurrentParams p;
  p.speed.mean = 0.3;
  const GaussMarkovCurrent c(p);
  EXPECT_EQ(c.speed().min, 0.0);
  EXPECT_EQ(c.speed().max, 0.3 * 10 + 5.0);
  EXPECT_EQ(c.alpha().min, -1.5707963267948966);
  EXPECT_EQ(c.alpha().max, 1.5707963267948966);
  EXPECT_EQ(c.beta().min, -1e9);
  EXPECT_EQ(c.beta().max, 1e9);
  EXPECT_EQ(c.SpeedBound(), 8.0);
  p.speed.mean = -1.0;  // a negative mean speed: the default upper limit is 5 (and min must be given)
  p.speed.min = -2.0;
  const GaussMarkovCurrent n(p);
  EXPECT_EQ(n.speed().max, 5.0);
  EXPECT_EQ(n.SpeedBound(), 5.0);
}

TEST(Currents, GaussMarkovIsClippedToItsLimits) {
  GaussMarkovCurrentParams p;
  p.speed = {0.3, 0.01, 0.5, 0.2, 0.4};
  p.beta = {0.0, 0.0, 0.3, -0.1, 0.1};
  const Environment env(std::make_shared<GaussMarkovCurrent>(p));
  EnvironmentState s = env.CreateState(5);
  bool hit_min = false, hit_max = false;
  for (int k = 0; k < 10000; ++k) {
    env.Advance(0.01, &s);
    ASSERT_GE(s.speed, 0.2);
    ASSERT_LE(s.speed, 0.4);
    ASSERT_LE(std::abs(s.beta), 0.1);
    hit_min = hit_min || s.speed == 0.2;
    hit_max = hit_max || s.speed == 0.4;
  }
  EXPECT_TRUE(hit_min && hit_max);
}

// ---------------------------------------------------------------- a state-dependent disturbance

/// Linear drag on the relative velocity, tau_d = -k (nu - nu_c): depends on the plant's state.
class RelativeDrag final : public DisturbanceModel {
 public:
  explicit RelativeDrag(double k) : k_(k) {}
  std::string_view type() const override { return "test_relative_drag"; }
  Vector6 Force(const DisturbanceInput& in, const DisturbanceState*) const override { return -k_ * (in.nu - in.nu_c); }

 private:
  double k_;
};

TEST(DisturbanceModel, PlantPassesItsStateAndTheCurrentToTheDisturbance) {
  const model::VehicleParams v = testing::BlueRov2Heavy();
  const Vector3 vc_N(0.2, -0.1, 0.05);
  auto env = std::make_shared<Environment>(std::make_shared<ConstantCurrent>(vc_N),
                                           DisturbanceList{std::make_shared<RelativeDrag>(3.0)});
  const sim::Plant plant(std::make_shared<model::VehicleModel>(v),
                         std::make_shared<actuation::GeneralizedForceActuation>(actuation::GeneralizedForceParams{}),
                         env);
  const Vector3 rpy(0.1, -0.2, 0.7);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(plant.num_states());
  const Quaternion q = math::QuaternionFromEuler(rpy);
  x.segment<4>(3) << q.w(), q.x(), q.y(), q.z();
  Vector6 nu;
  nu << 0.5, 0.1, -0.2, 0.01, 0.02, -0.03;
  x.segment<6>(7) = nu;
  auto act = plant.actuation().CreateState();
  const EnvironmentState es = env->CreateState(1);
  Eigen::VectorXd xdot(plant.num_states());
  Vector6 tau_d;
  plant.Derivative(0.0, x, *act, es, &xdot, nullptr, &tau_d);
  Vector6 nu_c = Vector6::Zero();
  nu_c.head<3>() = math::RotationFromEuler(rpy).transpose() * vc_N;
  const Vector6 expected = -3.0 * (nu - nu_c);
  EXPECT_LE((tau_d - expected).norm(), 1e-12) << tau_d.transpose() << " vs " << expected.transpose();
}

}  // namespace
}  // namespace uvtrack::environment

// ---------------------------------------------------------------- the scenario layer

namespace uvtrack {
namespace {

using scenario::Scenario;

const std::string kHead =
    "name: env_test\n"
    "vehicle: bluerov2_heavy\n"
    "reference:\n"
    "  trajectory: {type: constant, position: [0, 0, 1]}\n"
    "controllers:\n"
    "  - {name: pid, type: pid, kp: [60, 60, 60, 20, 20, 20], kd: [80, 80, 80, 8, 8, 8]}\n"
    "simulation: {dt: 0.01, duration: 2.0}\n";

Scenario FromText(const std::string& text) { return Scenario::FromText(text, "env.yaml", testing::SourceDir()); }

std::string LoadError(const std::string& text) {
  try {
    FromText(text);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no uvtrack::Error for\n" << text;
  return "";
}

bool Contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

TEST(EnvironmentScenario, EntriesWithoutTypeAreTermsAndAreWrittenWithoutOne) {
  const Scenario s = FromText(kHead +
                              "environment:\n"
                              "  disturbances:\n"
                              "    - {dof: yaw, constant: 0.5}\n"
                              "    - {type: term, dof: surge, amplitude: 1.0, omega: 0.5, t_end: 1.5}\n"
                              "    - {type: gauss_markov, dof: sway, sigma: 2.0, time_constant: 5.0}\n");
  const auto& d = s.plant().environment().disturbances();
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0]->type(), "term");
  EXPECT_EQ(d[1]->type(), "term");
  EXPECT_EQ(d[2]->type(), "gauss_markov");
  const std::string resolved = s.ResolvedYaml();
  EXPECT_TRUE(Contains(resolved, "  disturbances:\n    - dof: yaw\n      constant: 0.5\n")) << resolved;
  EXPECT_TRUE(Contains(resolved, "    - dof: surge\n")) << resolved;
  EXPECT_TRUE(Contains(resolved, "      t_end: 1.5\n")) << resolved;
  EXPECT_TRUE(Contains(resolved, "    - type: gauss_markov\n      dof: sway\n      sigma: 2\n      time_constant: 5\n"))
      << resolved;
  // The resolved scenario is a fixed point.
  EXPECT_EQ(FromText(resolved).ResolvedYaml(), resolved);
}

TEST(EnvironmentScenario, BadEntriesAreLocatedAtTheirKey) {
  const std::string env = kHead + "environment:\n  disturbances:\n";  // the entries start at line 10
  std::string m = LoadError(env + "    - {dof: yaw}\n    - {type: gauss_markov, dof: sway, sigma: 1, time_constant: 0}\n");
  EXPECT_TRUE(Contains(m, "env.yaml:11:")) << m;
  EXPECT_TRUE(Contains(m, "environment.disturbances[1].time_constant: ")) << m;
  m = LoadError(env + "    - {dof: yaw, t_start: 2, t_end: 1}\n");
  EXPECT_TRUE(Contains(m, "env.yaml:10:")) << m;
  EXPECT_TRUE(Contains(m, "environment.disturbances[0].t_end: t_end must be later than t_start")) << m;
  m = LoadError(env + "    - {dof: yaw, sigma: 1}\n");  // a gauss_markov key in an untyped (term) entry
  EXPECT_TRUE(Contains(m, "sigma")) << m;
  m = LoadError(env + "    - {type: gust, dof: yaw}\n");
  EXPECT_TRUE(Contains(m, "environment.disturbances[0].type: unknown type 'gust'; one of: term, gauss_markov")) << m;
  m = LoadError(kHead + "environment:\n  current: {type: time_varying, north: [{amplitude: 0.1, omega: -1}]}\n");
  EXPECT_TRUE(Contains(m, "env.yaml:9:")) << m;
  EXPECT_TRUE(Contains(m, "environment.current.north[0].omega: omega must be >= 0 rad/s")) << m;
  m = LoadError(kHead + "environment:\n  current: {type: gauss_markov, speed: {mean: 0.1, mu: -1}}\n");
  EXPECT_TRUE(Contains(m, "environment.current.speed.mu: mu must be >= 0 (1/s)")) << m;
}

TEST(EnvironmentScenario, GaussMarkovForceIsLoggedAndSeededByTheRun) {
  const Scenario s = FromText(kHead +
                              "environment:\n"
                              "  disturbances:\n"
                              "    - {type: gauss_markov, dof: heave, sigma: 4.0, time_constant: 0.5}\n");
  const auto run = [&](std::uint64_t seed) {
    const scenario::RunSetup r = s.Realize(0, seed);
    return r.simulator->Run(r.initial_state, r.seed).log.column("tau_d.Z");
  };
  const auto a = run(1), b = run(1), c = run(2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double sum_sq = 0.0;
  for (double z : a) {
    ASSERT_TRUE(std::isfinite(z));
    sum_sq += z * z;
  }
  EXPECT_GT(sum_sq, 0.0);
  const sim::RunResult r = s.Build(0).simulator->Run({}, 1);
  for (double y : r.log.column("tau_d.Y")) EXPECT_EQ(y, 0.0);  // the force acts on heave only
}

TEST(EnvironmentScenario, ListCommandsEnumerateTheRegistries) {
  auto tags = [](const auto& types) {
    std::vector<std::string> v;
    for (const auto& t : types) v.emplace_back(t.tag);
    return v;
  };
  auto listed = [](const char* kind) {
    std::vector<std::string> v;
    for (const auto& [tag, summary] : scenario::ListComponentTypes(kind)) {
      EXPECT_FALSE(summary.empty()) << tag;
      v.push_back(tag);
    }
    return v;
  };
  EXPECT_EQ(listed("currents"), tags(environment::CurrentTypes()));
  EXPECT_EQ(listed("disturbances"), tags(environment::DisturbanceTypes()));
  EXPECT_EQ(listed("currents"), (std::vector<std::string>{"none", "constant", "time_varying", "gauss_markov"}));
}

}  // namespace
}  // namespace uvtrack
