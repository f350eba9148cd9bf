// The tuner (tune/tuner.hpp): Minimize finds known optima of synthetic objectives with each
// method, respects bounds, passes errors through NLopt's C frames and stops on request; Tune on
// a real scenario improves its objective, is deterministic for the same seeds, scores what the
// tuned scenario then does, and refuses bad options before any run.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "uvtrack/common/error.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/tune/tuner.hpp"

#ifndef UVTRACK_SOURCE_DIR
#error "UVTRACK_SOURCE_DIR must point at the source tree"
#endif

namespace uvtrack::tune {
namespace {

/// f(x) = sum_i w_i (x_i - c_i)^2 + coupling x_0 x_1, evaluated point by point; counts batches.
struct Quadratic {
  Quadratic(Eigen::VectorXd centre, Eigen::VectorXd weights, double xy = 0.0)
      : c(std::move(centre)), w(std::move(weights)), coupling(xy) {}
  Eigen::VectorXd c, w;
  double coupling = 0.0;
  mutable std::vector<std::size_t> batch_sizes;
  double operator()(const Eigen::VectorXd& x) const {
    return (w.array() * (x - c).array().square()).sum() + coupling * x[0] * x[1];
  }
  BatchObjective Batch() const {
    return [this](const std::vector<Eigen::VectorXd>& points) {
      batch_sizes.push_back(points.size());
      std::vector<double> v;
      for (const auto& p : points) v.push_back((*this)(p));
      return v;
    };
  }
};

TEST(TuneMinimize, SlsqpFindsTheOptimumOfAQuadraticInsideTheBounds) {
  Quadratic q{Eigen::Vector3d(3.0, -20.0, 0.5), Eigen::Vector3d(1.0, 0.01, 100.0)};
  const Eigen::Vector3d lo(0.0, -100.0, 0.0), hi(10.0, 100.0, 1.0), x0(9.0, 50.0, 0.9);
  MinimizeOptions o;
  o.max_iterations = 200;
  o.ftol_rel = 1e-12;
  o.xtol_rel = 1e-10;
  const MinimizeResult r = Minimize(q.Batch(), x0, lo, hi, o);
  EXPECT_NEAR(r.x[0], 3.0, 1e-3 * 10.0);
  EXPECT_NEAR(r.x[1], -20.0, 1e-3 * 200.0);
  EXPECT_NEAR(r.x[2], 0.5, 1e-3 * 1.0);
  EXPECT_LT(r.f, 1e-4);
  // A call that needs the gradient evaluates the point and one forward-difference point per
  // parameter at once; SLSQP's line-search calls need the value only.
  std::size_t total = 0, with_gradient = 0;
  for (std::size_t b : q.batch_sizes) {
    EXPECT_TRUE(b == 1u || b == 4u) << b;
    total += b;
    with_gradient += b == 4u ? 1 : 0;
  }
  EXPECT_GT(with_gradient, 0u);
  EXPECT_EQ(static_cast<std::size_t>(r.evaluations), total);
  EXPECT_EQ(q.batch_sizes.size(), static_cast<std::size_t>(r.iterations));
  ASSERT_EQ(r.history.size(), static_cast<std::size_t>(r.iterations));
  EXPECT_EQ(r.history.front().x, Eigen::VectorXd(x0)) << "the first iteration is the start point";
  for (std::size_t k = 1; k < r.history.size(); ++k) EXPECT_LE(r.history[k].best, r.history[k - 1].best);
}

TEST(TuneMinimize, AnOptimumOutsideTheBoxEndsOnTheBound) {
  Quadratic q{Eigen::Vector2d(-5.0, 2.0), Eigen::Vector2d(1.0, 1.0)};
  const MinimizeResult r = Minimize(q.Batch(), Eigen::Vector2d(4.0, 4.0), Eigen::Vector2d(0.0, 0.0),
                                    Eigen::Vector2d(5.0, 5.0), MinimizeOptions{});
  EXPECT_NEAR(r.x[0], 0.0, 1e-6);
  EXPECT_NEAR(r.x[1], 2.0, 1e-2);
}

TEST(TuneMinimize, DerivativeFreeMethodsFindTheOptimumToo) {
  for (Method m : {Method::kCobyla, Method::kBobyqa}) {
    SCOPED_TRACE(std::string(ToString(m)));
    Quadratic q{Eigen::Vector2d(1.0, 7.0), Eigen::Vector2d(2.0, 1.0), 0.5};
    MinimizeOptions o;
    o.method = m;
    o.max_iterations = 500;
    o.ftol_rel = 1e-12;
    o.xtol_rel = 1e-8;
    const MinimizeResult r = Minimize(q.Batch(), Eigen::Vector2d(8.0, 1.0), Eigen::Vector2d(-10.0, -10.0),
                                      Eigen::Vector2d(10.0, 10.0), o);
    // Stationary point of 2 (x-1)^2 + (y-7)^2 + 0.5 x y: 4(x-1) + 0.5 y = 0, 2(y-7) + 0.5 x = 0.
    const Eigen::Matrix2d A{{4.0, 0.5}, {0.5, 2.0}};
    const Eigen::Vector2d opt = A.colPivHouseholderQr().solve(Eigen::Vector2d(4.0, 14.0));
    EXPECT_NEAR(r.x[0], opt[0], 1e-3);
    EXPECT_NEAR(r.x[1], opt[1], 1e-3);
    for (std::size_t b : q.batch_sizes) EXPECT_EQ(b, 1u);
  }
}

TEST(TuneMinimize, ErrorsAndStops) {
  Quadratic q{Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(1.0, 1.0)};
  const Eigen::Vector2d lo(0.0, 0.0), hi(2.0, 2.0);
  EXPECT_THROW(Minimize(q.Batch(), Eigen::Vector2d(3.0, 1.0), lo, hi, {}), Error);               // outside
  EXPECT_THROW(Minimize(q.Batch(), Eigen::Vector2d(1.0, 1.0), hi, lo, {}), Error);               // lower > upper
  EXPECT_THROW(Minimize(q.Batch(), Eigen::Vector2d(1.0, 1.0), lo, Eigen::Vector2d(2.0, INFINITY), {}), Error);
  // An exception inside the objective crosses NLopt's C frames safely and reaches the caller.
  const BatchObjective throwing = [](const std::vector<Eigen::VectorXd>&) -> std::vector<double> {
    throw Error("objective failed");
  };
  EXPECT_THROW(Minimize(throwing, Eigen::Vector2d(1.5, 1.5), lo, hi, {}), Error);
  MinimizeOptions stop;
  stop.on_iteration = [](const IterationRecord& r) { return r.iteration < 3; };
  const MinimizeResult r = Minimize(q.Batch(), Eigen::Vector2d(0.1, 1.9), lo, hi, stop);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_EQ(r.stop_reason, "stopped by the caller");
  EXPECT_THROW(ParseMethod("newton"), Error);
}

TEST(TuneParse, ParametersAndObjective) {
  const auto p = ParseParameters("controllers[0].kp=0:200, controllers[0].kd[2]=-1e-3:5");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].name, "controllers[0].kp");
  EXPECT_EQ(p[0].upper, 200.0);
  EXPECT_EQ(p[1].lower, -1e-3);
  for (const char* bad : {"controllers[0].kp", "controllers[0].kp=1", "controllers[0].kp=5:1", "x=a:1", "=0:1", "a=0:1,",
                          "a=0:inf"}) {
    EXPECT_THROW(ParseParameters(bad), Error) << bad;
  }
  const auto o = ParseObjective("pos_rmse=1,effort=1e-6,x_itae");
  ASSERT_EQ(o.size(), 3u);
  EXPECT_EQ(o[1].weight, 1e-6);
  EXPECT_EQ(o[2].weight, 1.0);
  for (const char* bad : {"", "pos_rmse=x", "pos_rmse=1,pos_rmse=2", "=1"}) EXPECT_THROW(ParseObjective(bad), Error) << bad;
}

// ---------------------------------------------------------------------------------------------
// Tune on scenarios/default.yaml (BlueROV2 Heavy, PID), shortened.

scenario::ScenarioSpec ShortDefault() {
  return scenario::Scenario::Load(std::filesystem::path(UVTRACK_SOURCE_DIR) / "scenarios" / "default.yaml",
                                  {"simulation.duration=80"})
      .spec();
}

TuneOptions SmallTuning() {
  TuneOptions o;
  o.params = {{"controllers[0].kp[0]", 1.0, 200.0}, {"controllers[0].kd[0]", 1.0, 300.0}};
  o.seeds = 2;
  o.threads = 2;
  o.minimize.max_iterations = 6;
  return o;
}

TEST(TuneScenario, ImprovesTheObjectiveDeterministicallyAndScoresTheTunedScenario) {
  const scenario::ScenarioSpec spec = ShortDefault();
  const TuneResult a = Tune(spec, SmallTuning());
  EXPECT_TRUE(a.initial.feasible);
  EXPECT_TRUE(a.tuned.feasible);
  EXPECT_LT(a.tuned.objective, a.initial.objective);
  EXPECT_EQ(a.x0, Eigen::Vector2d(60.0, 80.0));
  EXPECT_EQ(a.names, (std::vector<std::string>{"controllers[0].kp[0]", "controllers[0].kd[0]"}));
  // The tuned spec holds the tuned values, and evaluating it gives the tuned objective.
  const scenario::VectorArchive va(spec, SmallTuning().params);
  EXPECT_EQ(va.Get(a.tuned_spec), a.x);
  EXPECT_EQ(EvaluateScenario(spec, va, a.x, SmallTuning(), a.penalty).objective, a.tuned.objective);
  EXPECT_EQ(a.tuned.objective, a.run.f);
  // Same spec, same seeds, other thread count: the same optimisation, value for value.
  TuneOptions one_thread = SmallTuning();
  one_thread.threads = 1;
  const TuneResult b = Tune(spec, one_thread);
  EXPECT_EQ(b.x, a.x);
  ASSERT_EQ(b.run.history.size(), a.run.history.size());
  for (std::size_t k = 0; k < a.run.history.size(); ++k) EXPECT_EQ(b.run.history[k].f, a.run.history[k].f);
  EXPECT_EQ(b.threads, 1u);
  // The objective is the mean over the realisations: one seed differs from two.
  TuneOptions one_seed = SmallTuning();
  one_seed.seeds = 1;
  EXPECT_NE(EvaluateScenario(spec, va, a.x0, one_seed, 1.0).objective, a.initial.objective);
}

TEST(TuneScenario, InfeasiblePointsArePenalisedAndBadOptionsRefused) {
  const scenario::ScenarioSpec spec = ShortDefault();
  const scenario::VectorArchive va(spec, {{"controllers[0].kp[0]", -1e6, 1e6}});
  // A gain the PID refuses (negative) is an invalid scenario: twice the penalty.
  Eigen::VectorXd bad(1);
  bad << -5.0;
  const Evaluation e = EvaluateScenario(spec, va, bad, SmallTuning(), 7.0);
  EXPECT_FALSE(e.feasible);
  EXPECT_EQ(e.objective, 14.0);
  EXPECT_NE(e.problem.find("invalid scenario"), std::string::npos) << e.problem;

  TuneOptions o = SmallTuning();
  o.params = {{"controllers[0].kq", 0.0, 1.0}};
  EXPECT_THROW(Tune(spec, o), Error);  // unknown field
  o.params = {{"controllers[0].kp[0]", 70.0, 90.0}};
  EXPECT_THROW(Tune(spec, o), Error);  // start outside the bounds
  o = SmallTuning();
  o.objective = {{"no_such_metric", 1.0}};
  EXPECT_THROW(Tune(spec, o), Error);
  o = SmallTuning();
  o.controller = 9;
  EXPECT_THROW(Tune(spec, o), Error);
  // A start that does not reach the end of the run.
  scenario::ScenarioSpec bounded = spec;
  bounded.simulation.max_speed = 1e-3;
  EXPECT_THROW(Tune(bounded, SmallTuning()), Error);
}

}  // namespace
}  // namespace uvtrack::tune
