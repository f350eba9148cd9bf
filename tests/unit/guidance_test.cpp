// Waypoint guidance (LOS, ILOS, 2-D and 3-D ALOS), the lawnmower generator, leg switching, the
// set-point filter and the path-following metrics (docs/guidance.md, docs/metrics.md).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "test_utilities/cli_runner.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/metrics/path_metrics.hpp"
#include "uvtrack/reference/guidance.hpp"
#include "uvtrack/reference/registry.hpp"
#include "uvtrack/reference/setpoint_filter.hpp"
#include "uvtrack/scenario/runner.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::reference {
namespace {

constexpr double kPi = math::kPi;

GuidanceSpec LineSpec(LosLaw law) {
  GuidanceSpec g;
  g.law = law;
  g.waypoints = {Vector3(0.0, 0.0, 10.0), Vector3(10000.0, 0.0, 10.0)};
  g.lookahead = 15.0;
  g.lookahead_vertical = 20.0;
  g.gamma_h = 0.01;
  g.gamma_v = 0.01;
  g.kappa = 0.5;
  g.speed = 1.5;
  return g;
}

// ---------------------------------------------------------------- geometry

TEST(GuidanceGeometry, LegErrorsMatchHandComputedValues) {
  LegErrors e = LegErrorsOf(Vector3(0, 0, 10), Vector3(100, 0, 10), Vector3(30, 5, 12));
  EXPECT_NEAR(e.pi_h, 0.0, 1e-15);
  EXPECT_NEAR(e.pi_v, 0.0, 1e-15);
  EXPECT_NEAR(e.x_e, 30.0, 1e-12);
  EXPECT_NEAR(e.y_e, 5.0, 1e-12);   // east of a north-going leg: starboard, > 0
  EXPECT_NEAR(e.z_e, 2.0, 1e-12);   // deeper than the leg: > 0
  // A leg to the north-east: (0, 10), due east of its start, is 7.071 m along it and 7.071 m
  // to starboard; (10, 0), due north, is 7.071 m to port.
  e = LegErrorsOf(Vector3(0, 0, 0), Vector3(10, 10, 0), Vector3(0, 10, 0));
  EXPECT_NEAR(e.pi_h, kPi / 4.0, 1e-15);
  EXPECT_NEAR(e.x_e, 10.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(e.y_e, 10.0 / std::sqrt(2.0), 1e-12);
  e = LegErrorsOf(Vector3(0, 0, 0), Vector3(10, 10, 0), Vector3(10, 0, 0));
  EXPECT_NEAR(e.y_e, -10.0 / std::sqrt(2.0), 1e-12);
  // A descending leg at 45 deg (pi_v = -pi/4): a point 10 m below the start is 7.071 m along
  // the leg and 7.071 m below it.
  e = LegErrorsOf(Vector3(0, 0, 0), Vector3(100, 0, 100), Vector3(0, 0, 10));
  EXPECT_NEAR(e.pi_v, -kPi / 4.0, 1e-15);
  EXPECT_NEAR(e.x_e, 10.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(e.y_e, 0.0, 1e-12);
  EXPECT_NEAR(e.z_e, 10.0 / std::sqrt(2.0), 1e-12);
}

TEST(GuidanceGeometry, HeadingAndPitchCommandsMatchHandComputedValues) {
  // North-going leg at 10 m; the vehicle 5 m east (starboard) and 4 m deep of it.
  const Vector3 p(30.0, 5.0, 14.0);
  for (LosLaw law : {LosLaw::kLos, LosLaw::kIlos, LosLaw::kAlos, LosLaw::kAlos3d}) {
    GuidanceSpec spec = LineSpec(law);
    spec.lookahead = 20.0;
    const Guidance g(spec);
    GuidanceState s;
    g.Update(0.0, p, &s);
    EXPECT_NEAR(s.e.y_e, 5.0, 1e-12);
    EXPECT_NEAR(s.psi_d, -std::atan(5.0 / 20.0), 1e-12) << "estimates start at zero: psi_d = -atan(y_e / Delta)";
    if (law == LosLaw::kAlos3d) {
      EXPECT_NEAR(s.theta_d, std::atan(4.0 / 20.0), 1e-12) << "theta_d = atan(z_e / Delta_v): nose up when deep";
    } else {
      EXPECT_NEAR(s.theta_d, 0.0, 1e-15) << "2-D laws command the path's elevation";
    }
    ReferenceSample r;
    g.Sample(0.0, s, &r);
    EXPECT_NEAR(r.eta[5], -std::atan(0.25), 1e-12);
    // The sample's position is the vehicle's projection on the leg, moving at the speed.
    EXPECT_NEAR((r.eta.head<3>() - Vector3(30.0, 0.0, 10.0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((r.eta_dot.head<3>() - Vector3(1.5, 0.0, 0.0)).norm(), 0.0, 1e-12);
    g.Sample(2.0, s, &r);
    EXPECT_NEAR(r.eta[0], 33.0, 1e-12);
    EXPECT_EQ(r.stage, 0);
  }
}

TEST(GuidanceGeometry, ProjectionHoldsTheEstimateNearItsBound) {
  EXPECT_EQ(ProjectEstimate(0.2, 1.0, 0.5), 1.0);
  EXPECT_EQ(ProjectEstimate(0.6, -1.0, 0.5), -1.0);  // pointing inwards: unchanged
  EXPECT_EQ(ProjectEstimate(0.6, 1.0, 0.5), 0.0);    // beyond M + 0.001: c = 1
  const double half = ProjectEstimate(std::sqrt(0.25 + 0.5 * (0.501 * 0.501 - 0.25)), 1.0, 0.5);
  EXPECT_NEAR(half, 0.5, 1e-12);
}

// ---------------------------------------------------------------- waypoints and legs

TEST(GuidanceWaypoints, LawnmowerPattern) {
  SurveySpec s;
  s.origin = Vector3(0, 0, 10);
  s.leg_length = 100;
  s.leg_spacing = 20;
  s.legs = 3;
  const std::vector<Vector3> wp = LawnmowerWaypoints(s);
  const std::vector<Vector3> want = {Vector3(0, 0, 10),  Vector3(100, 0, 10), Vector3(100, 20, 10),
                                     Vector3(0, 20, 10), Vector3(0, 40, 10),  Vector3(100, 40, 10)};
  ASSERT_EQ(wp.size(), want.size());
  for (std::size_t i = 0; i < wp.size(); ++i) EXPECT_NEAR((wp[i] - want[i]).norm(), 0.0, 1e-12) << i;
  // Heading east, spacing < 0: the next leg to port (north).
  s.heading = kPi / 2.0;
  s.leg_spacing = -20;
  s.legs = 2;
  const std::vector<Vector3> wp2 = LawnmowerWaypoints(s);
  const std::vector<Vector3> want2 = {Vector3(0, 0, 10), Vector3(0, 100, 10), Vector3(20, 100, 10), Vector3(20, 0, 10)};
  ASSERT_EQ(wp2.size(), want2.size());
  for (std::size_t i = 0; i < wp2.size(); ++i) EXPECT_NEAR((wp2[i] - want2[i]).norm(), 0.0, 1e-12) << i;
}

TEST(GuidanceWaypoints, LegsSwitchOnTheCircleOrTheNormalPlane) {
  GuidanceSpec spec = LineSpec(LosLaw::kLos);
  spec.waypoints = {Vector3(0, 0, 0), Vector3(100, 0, 0), Vector3(100, 100, 0)};
  spec.acceptance_radius = 10.0;
  {
    const Guidance g(spec);
    GuidanceState s;
    g.Update(0.0, Vector3(85, 0, 0), &s);
    EXPECT_EQ(s.leg, 0);
    g.Update(0.1, Vector3(91, 3, 0), &s);  // 9.5 m from waypoint 1
    EXPECT_EQ(s.leg, 1);
    g.Update(0.2, Vector3(100, 500, 0), &s);  // beyond the last waypoint: the last leg goes on
    EXPECT_EQ(s.leg, 1);
    ReferenceSample r;
    g.Sample(0.2, s, &r);
    EXPECT_EQ(r.stage, 1);
    EXPECT_NEAR(r.eta[1], 500.0, 1e-9);
  }
  {
    GuidanceSpec np = spec;
    np.switching = LegSwitching::kNormalPlane;
    np.acceptance_radius = 5.0;
    const Guidance g(np);
    GuidanceState s;
    g.Update(0.0, Vector3(94, 0, 0), &s);
    EXPECT_EQ(s.leg, 0);
    g.Update(0.1, Vector3(96, -40, 0), &s);  // far off the leg, but past the plane 5 m before waypoint 1
    EXPECT_EQ(s.leg, 1);
  }
  {
    GuidanceSpec circ = spec;  // the circle does not switch far off the leg
    const Guidance g(circ);
    GuidanceState s;
    g.Update(0.0, Vector3(96, -40, 0), &s);
    EXPECT_EQ(s.leg, 0);
  }
}

// ---------------------------------------------------------------- closed loop on a kinematic model

/// Kinematic vehicle: ground velocity U (cos theta cos psi, cos theta sin psi, -sin theta) + v_c
/// with psi = psi_d and theta = theta_d (perfect attitude tracking), forward Euler at step h.
GuidanceState RunKinematic(const GuidanceSpec& spec, const Vector3& current, double duration, double h = 0.05) {
  const Guidance g(spec);
  GuidanceState s;
  Vector3 p(0.0, 20.0, 10.0);  // starts 20 m to starboard of the leg
  for (int k = 0; k * h <= duration; ++k) {
    g.Update(k * h, p, &s);
    const double psi = s.psi_d, theta = spec.law == LosLaw::kAlos3d ? s.theta_d : 0.0;
    const Vector3 v = spec.speed * Vector3(std::cos(theta) * std::cos(psi), std::cos(theta) * std::sin(psi),
                                           spec.law == LosLaw::kAlos3d ? -std::sin(theta) : 0.0) +
                      (spec.law == LosLaw::kAlos3d ? current : Vector3(current.x(), current.y(), 0.0));
    p += h * v;
  }
  return s;
}

TEST(GuidanceClosedLoop, LosLeavesTheHandComputedCrossTrackOffsetInACurrent) {
  // psi = -atan(y_e / Delta) must equal -asin(0.3 / 1.5) at equilibrium: y_e = Delta tan(asin 0.2).
  const GuidanceState s = RunKinematic(LineSpec(LosLaw::kLos), Vector3(0, 0.3, 0), 600.0);
  EXPECT_NEAR(s.e.y_e, 15.0 * std::tan(std::asin(0.2)), 1e-3);
}

TEST(GuidanceClosedLoop, AlosCrabEstimateConvergesToTheTrueCrabAngle) {
  const double truth = std::asin(0.3 / 1.5);
  const GuidanceState s = RunKinematic(LineSpec(LosLaw::kAlos), Vector3(0, 0.3, 0), 1500.0);
  std::printf("ALOS (kinematic): beta_hat %.6f rad, true crab angle %.6f rad, y_e %.2e m\n", s.beta_hat, truth, s.e.y_e);
  EXPECT_NEAR(s.beta_hat, truth, 1e-3);
  EXPECT_NEAR(s.e.y_e, 0.0, 1e-2);
  // Current from the other side: the estimate changes sign.
  const GuidanceState m = RunKinematic(LineSpec(LosLaw::kAlos), Vector3(0, -0.3, 0), 1500.0);
  EXPECT_NEAR(m.beta_hat, -truth, 1e-3);
}

TEST(GuidanceClosedLoop, AlosProjectionBoundsTheEstimate) {
  GuidanceSpec spec = LineSpec(LosLaw::kAlos);
  spec.crab_limit = 0.1;  // below the true 0.2014 rad
  const GuidanceState s = RunKinematic(spec, Vector3(0, 0.3, 0), 1500.0);
  EXPECT_LE(s.beta_hat, 0.1 + 0.001);
  EXPECT_GT(s.beta_hat, 0.099);
  EXPECT_GT(s.e.y_e, 1.0) << "with the estimate held at the bound a cross-track offset remains";
}

TEST(GuidanceClosedLoop, IlosIntegralRemovesTheCrossTrackOffset) {
  const GuidanceSpec spec = LineSpec(LosLaw::kIlos);
  const GuidanceState s = RunKinematic(spec, Vector3(0, 0.3, 0), 3000.0);
  EXPECT_NEAR(s.e.y_e, 0.0, 1e-2);
  // At equilibrium atan(kappa y_int / Delta) is the crab angle asin(0.2).
  EXPECT_NEAR(s.y_int, spec.lookahead * std::tan(std::asin(0.2)) / spec.kappa, 2e-2);
}

TEST(GuidanceClosedLoop, Alos3dEstimatesHorizontalAndVerticalCrabAngles) {
  const Vector3 current(0.0, 0.3, 0.1);  // 0.1 m/s downwards
  const GuidanceState s = RunKinematic(LineSpec(LosLaw::kAlos3d), current, 2000.0);
  const double alpha = std::asin(0.1 / 1.5);                       // -U sin theta + w_c = 0
  const double beta = std::asin(0.3 / (1.5 * std::cos(alpha)));    // U cos theta sin psi + v_c = 0
  std::printf("ALOS 3-D (kinematic): alpha_hat %.6f (truth %.6f), beta_hat %.6f (truth %.6f) rad\n", s.alpha_hat, alpha,
              s.beta_hat, beta);
  EXPECT_NEAR(s.alpha_hat, alpha, 1e-3);
  EXPECT_NEAR(s.beta_hat, beta, 1e-3);
  EXPECT_NEAR(s.e.z_e, 0.0, 1e-2);
  EXPECT_NEAR(s.e.y_e, 0.0, 1e-2);
}

// ---------------------------------------------------------------- specs

std::string KeyOf(const ReferenceSpec& spec) {
  try {
    BuildReference(spec, TrajectoryBuildContext{});
  } catch (const Error& e) {
    return e.key();
  }
  return "(built)";
}

TEST(GuidanceSpecs, BadSpecsNameTheKey) {
  ReferenceSpec ok;
  ok.guidance = LineSpec(LosLaw::kAlos);
  EXPECT_EQ(KeyOf(ok), "(built)");
  auto with = [&](auto change) {
    ReferenceSpec r = ok;
    change(&*r.guidance);
    return KeyOf(r);
  };
  EXPECT_EQ(with([](GuidanceSpec* g) { g->waypoints.clear(); }), "guidance.waypoints");
  EXPECT_EQ(with([](GuidanceSpec* g) { g->waypoints.resize(1); }), "guidance.waypoints");
  EXPECT_EQ(with([](GuidanceSpec* g) { g->lookahead = 0.0; }), "guidance.lookahead");
  EXPECT_EQ(with([](GuidanceSpec* g) { g->lookahead = -3.0; }), "guidance.lookahead");
  EXPECT_EQ(with([](GuidanceSpec* g) { g->waypoints.push_back(g->waypoints.back()); }), "guidance.waypoints[2]");
  EXPECT_EQ(with([](GuidanceSpec* g) { g->speed = 0.0; }), "guidance.speed");
  EXPECT_EQ(with([](GuidanceSpec* g) { g->gamma_h = 0.0; }), "guidance.gamma_h");
  EXPECT_EQ(with([](GuidanceSpec* g) { g->crab_limit = 2.0; }), "guidance.crab_limit");
  EXPECT_EQ(with([](GuidanceSpec* g) { g->acceptance_radius = 20000.0; }), "guidance.acceptance_radius");
  EXPECT_EQ(with([](GuidanceSpec* g) { g->acceptance_radius = 0.0; }), "guidance.acceptance_radius");
  EXPECT_EQ(with([](GuidanceSpec* g) { g->waypoints.push_back(Vector3(10000, 0, 200)); }), "guidance.waypoints[2]");
  EXPECT_EQ(with([](GuidanceSpec* g) {
              g->law = LosLaw::kIlos;
              g->kappa = -1.0;
            }),
            "guidance.kappa");
  EXPECT_EQ(with([](GuidanceSpec* g) {
              g->law = LosLaw::kAlos3d;
              g->lookahead_vertical = 0.0;
            }),
            "guidance.lookahead_vertical");
  EXPECT_EQ(with([](GuidanceSpec* g) {
              g->survey = SurveySpec{Vector3::Zero(), 100.0, 20.0, 2, 0.0};
            }),
            "guidance.waypoints");  // both a list and a survey
  EXPECT_EQ(with([](GuidanceSpec* g) {
              g->waypoints.clear();
              g->survey = SurveySpec{Vector3::Zero(), 100.0, 20.0, 0, 0.0};
            }),
            "guidance.survey.legs");
  EXPECT_EQ(with([](GuidanceSpec* g) {
              g->waypoints.clear();
              g->survey = SurveySpec{Vector3::Zero(), -1.0, 20.0, 2, 0.0};
            }),
            "guidance.survey.leg_length");
  ReferenceSpec att = ok;
  att.attitude = AttitudeMode::kFromVelocity;
  EXPECT_EQ(KeyOf(att), "attitude");
  ReferenceSpec two = ok;
  two.trajectory = ConstantParams{};
  EXPECT_EQ(KeyOf(two), "");
}

TEST(GuidanceSpecs, ScenarioErrorsAreLocatedAtTheKey) {
  const std::string text =
      "name: guidance_spec_test\n"
      "vehicle: remus100\n"
      "controllers:\n"
      "  - {name: ap, type: torpedo_autopilot, heading_reference: reference_yaw}\n"
      "simulation: {dt: 0.02, control_period: 0.02, duration: 2.0}\n"
      "reference:\n"
      "  guidance:\n"
      "    law: alos\n"
      "    waypoints: [[0, 0, 5], [100, 0, 5], [100, 0, 5]]\n"
      "    lookahead: 15\n";
  try {
    scenario::Scenario::FromText(text, "test.yaml", testing::SourceDir());
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("reference.guidance.waypoints[2]"), std::string::npos) << m;
    EXPECT_NE(m.find("repeats waypoint 1"), std::string::npos) << m;
  }
  std::string bad = text;
  bad.replace(bad.find("[100, 0, 5]]"), 12, "[100, 50, 5]]");
  bad.replace(bad.find("lookahead: 15"), 13, "lookahead: -1");
  try {
    scenario::Scenario::FromText(bad, "test.yaml", testing::SourceDir());
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("test.yaml:10:"), std::string::npos) << m;
    EXPECT_NE(m.find("reference.guidance.lookahead"), std::string::npos) << m;
  }
}

// ---------------------------------------------------------------- set-point filter

/// Closed-form unit step response of (F1) from rest, zeta < 1.
double StepResponse(double w, double zeta, double t) {
  using C = std::complex<double>;
  const double wd = w * std::sqrt(1.0 - zeta * zeta);
  const C p(-zeta * w, wd);
  // Residue of w^3 / (s (s + w) (s^2 + 2 zeta w s + w^2)) at p (the conjugate pole gives the conjugate).
  const C R = w * w * w / (p * (p + w) * (p - std::conj(p)));
  return 1.0 - std::exp(-w * t) / (2.0 * (1.0 - zeta)) + 2.0 * std::real(R * std::exp(p * t));
}

TEST(SetpointFilterTest, StepResponseMatchesTheClosedForm) {
  EXPECT_NEAR(StepResponse(0.5, 0.8, 0.0), 0.0, 1e-12);
  SetpointFilterParams p;
  p.setpoints = {Setpoint{0.0, 2.0, 0.0, std::nullopt}, Setpoint{10.0, 5.0, std::nullopt, std::nullopt}};
  p.depth = SetpointChannel{0.5, 0.8, std::nullopt, std::nullopt};
  p.duration = 60.0;
  const SetpointFilter f(p);
  double worst = 0.0;
  for (double tau = 0.0; tau <= 50.0; tau += 0.137) {
    const double z = f.SignalAt(SetpointFilter::kDepth, 10.0 + tau)[0];
    worst = std::max(worst, std::abs(z - (2.0 + 3.0 * StepResponse(0.5, 0.8, tau))));
  }
  std::printf("set-point filter vs closed-form step response: max |error| %.3e m (step 3 m)\n", worst);
  EXPECT_LT(worst, 1e-7);
  // Before the step: at rest on the first set point.
  EXPECT_EQ(f.SignalAt(SetpointFilter::kDepth, 5.0)[0], 2.0);
}

TEST(SetpointFilterTest, RateAndAccelerationLimitsHold) {
  SetpointFilterParams p;
  p.setpoints = {Setpoint{0.0, 0.0, 0.0, 1.5}, Setpoint{5.0, 50.0, std::nullopt, std::nullopt}};
  p.depth = SetpointChannel{0.5, 1.0, 0.5, 0.1};
  p.duration = 200.0;
  const SetpointFilter f(p);
  double vmax = 0.0, amax = 0.0;
  for (double t = 0.0; t <= 200.0; t += 0.01) {
    const auto z = f.SignalAt(SetpointFilter::kDepth, t);
    vmax = std::max(vmax, std::abs(z[1]));
    amax = std::max(amax, std::abs(z[2]));
  }
  std::printf("set-point filter limits: max |z'| %.6f (limit 0.5), max |z''| %.6f (limit 0.1)\n", vmax, amax);
  EXPECT_LE(vmax, 0.5 + 1e-6);
  EXPECT_GE(vmax, 0.5 - 1e-6) << "a 50 m step reaches the rate limit";
  EXPECT_LE(amax, 0.1 + 1e-3);
  EXPECT_NEAR(f.SignalAt(SetpointFilter::kDepth, 200.0)[0], 50.0, 1e-3);
  // The horizontal position is dead-reckoned at the filtered speed (1.5 m/s north).
  TrajectoryPoint pt;
  f.Evaluate(100.0, &pt);
  EXPECT_NEAR(pt.p[0].x(), 150.0, 1e-9);
}

TEST(SetpointFilterTest, HeadingTurnsThroughTheSmallestSignedAngle) {
  SetpointFilterParams p;
  p.setpoints = {Setpoint{0.0, 0.0, 3.0, std::nullopt}, Setpoint{1.0, std::nullopt, -3.0, std::nullopt}};
  p.duration = 120.0;
  const SetpointFilter f(p);
  const double psi = f.SignalAt(SetpointFilter::kHeading, 120.0)[0];
  EXPECT_NEAR(psi, 2.0 * kPi - 3.0, 1e-4) << "from 3 rad to -3 rad through pi (+0.283 rad), not back (-6 rad)";
  EXPECT_NEAR(math::WrapAngle(psi), -3.0, 1e-4);
}

}  // namespace
}  // namespace uvtrack::reference

// ---------------------------------------------------------------- path metrics

namespace uvtrack::metrics {
namespace {

/// A log of a vehicle at p(t) with surge u(t) on leg `stage`, rows every 0.1 s over [0, T].
template <class P, class U>
sim::Log Synthetic(double T, P p, U u, int stage = 0) {
  std::vector<std::vector<double>> cols(6);
  for (int k = 0; k * 0.1 <= T + 1e-9; ++k) {
    const double t = k * 0.1;
    const Vector3 x = p(t);
    cols[0].push_back(t);
    cols[1].push_back(x.x());
    cols[2].push_back(x.y());
    cols[3].push_back(x.z());
    cols[4].push_back(u(t));
    cols[5].push_back(stage);
  }
  return sim::Log::FromColumns({"t", "x", "y", "z", "u", "stage"}, cols);
}

const std::vector<Vector3> kLeg = {Vector3(0, 0, 10), Vector3(100, 0, 10)};

TEST(PathMetrics, OffsetVehicleOnALeg) {
  const sim::Log log = Synthetic(50.0, [](double t) { return Vector3(1.5 * t, 2.0, 11.0); }, [](double) { return 1.6; });
  PathMetricOptions o;
  o.speed = 1.5;
  const MetricSet m = ComputePathMetrics(log, kLeg, o);
  EXPECT_NEAR(m.Value("path_cross_track_rmse"), 2.0, 1e-12);
  EXPECT_NEAR(m.Value("path_cross_track_max"), 2.0, 1e-12);
  EXPECT_NEAR(m.Value("path_vertical_track_rmse"), 1.0, 1e-12);
  EXPECT_NEAR(m.Value("path_progress"), 75.0, 1e-9);
  EXPECT_NEAR(m.Value("path_progress_fraction"), 0.75, 1e-12);
  EXPECT_NEAR(m.Value("path_course_error_rmse"), 0.0, 1e-12);
  EXPECT_NEAR(m.Value("path_speed_error_rmse"), 0.1, 1e-12);
  EXPECT_EQ(m.Value("path_reverse_time_max"), 0.0);
  EXPECT_EQ(m.Value("path_reversed"), 0.0);
  // Without a commanded speed there is no speed error.
  EXPECT_EQ(ComputePathMetrics(log, kLeg).Find("path_speed_error_rmse"), nullptr);
}

TEST(PathMetrics, ALegSailedBackwardsIsFlagged) {
  // On the path (zero cross-track error) but going from the end to the start at -1.5 m/s.
  const sim::Log log = Synthetic(50.0, [](double t) { return Vector3(90.0 - 1.5 * t, 0.0, 10.0); }, [](double) { return -1.5; });
  const MetricSet m = ComputePathMetrics(log, kLeg);
  EXPECT_NEAR(m.Value("path_cross_track_rmse"), 0.0, 1e-12);
  EXPECT_NEAR(m.Value("path_reverse_time_max"), 50.0, 1e-9);
  EXPECT_EQ(m.Value("path_reversed"), 1.0);
  EXPECT_NEAR(m.Value("path_course_error_max"), math::kPi, 1e-9);
  EXPECT_NEAR(m.Value("path_progress"), 15.0, 1e-9);
  // Pushed backwards by a current while the surge is positive: flagged by the along-track velocity.
  const sim::Log drift = Synthetic(50.0, [](double t) { return Vector3(90.0 - 0.5 * t, 0.0, 10.0); }, [](double) { return 0.3; });
  EXPECT_EQ(ComputePathMetrics(drift, kLeg).Value("path_reversed"), 1.0);
  // Reversing surge while drifting forwards: flagged by the surge.
  const sim::Log astern = Synthetic(50.0, [](double t) { return Vector3(0.2 * t, 0.0, 10.0); }, [](double) { return -1.0; });
  EXPECT_EQ(ComputePathMetrics(astern, kLeg).Value("path_reversed"), 1.0);
}

TEST(PathMetrics, AShortReversalIsNotFlagged) {
  const auto x = [](double t) { return t < 10.0 ? 1.5 * t : (t < 13.0 ? 15.0 - 1.0 * (t - 10.0) : 12.0 + 1.5 * (t - 13.0)); };
  const sim::Log log = Synthetic(40.0, [&](double t) { return Vector3(x(t), 0.0, 10.0); }, [](double) { return 1.5; });
  const MetricSet m = ComputePathMetrics(log, kLeg);
  EXPECT_NEAR(m.Value("path_reverse_time_max"), 3.0, 0.11);
  EXPECT_EQ(m.Value("path_reversed"), 0.0);
}

TEST(PathMetrics, StreamingEqualsOneChunkAndErrorsAreReported) {
  const std::vector<Vector3> path = {Vector3(0, 0, 10), Vector3(100, 0, 10), Vector3(100, 50, 10)};
  const sim::Log a = Synthetic(20.0, [](double t) { return Vector3(4.0 * t, 1.0 + 0.1 * t, 10.0); }, [](double) { return 1.5; });
  const MetricSet whole = ComputePathMetrics(a, path);
  // The same rows in two chunks.
  std::vector<std::vector<double>> c1(6), c2(6);
  for (int j = 0; j < 6; ++j) {
    const auto& col = a.column(j);
    c1[static_cast<std::size_t>(j)].assign(col.begin(), col.begin() + 77);
    c2[static_cast<std::size_t>(j)].assign(col.begin() + 77, col.end());
  }
  PathMetricsAccumulator acc(a.names(), path, {});
  acc.Add(sim::Log::FromColumns(a.names(), c1));
  acc.Add(sim::Log::FromColumns(a.names(), c2));
  const MetricSet parts = acc.Finish();
  ASSERT_EQ(parts.size(), whole.size());
  for (std::size_t i = 0; i < whole.size(); ++i) EXPECT_EQ(parts.metrics[i].value, whole.metrics[i].value) << whole.metrics[i].name;
  // A stage that is not a leg.
  const sim::Log bad = Synthetic(5.0, [](double t) { return Vector3(t, 0.0, 10.0); }, [](double) { return 1.0; }, 2);
  EXPECT_THROW(ComputePathMetrics(bad, path), Error);
  // A missing column.
  EXPECT_THROW(ComputePathMetrics(sim::Log::FromColumns({"t", "x"}, {{0.0, 1.0}, {0.0, 1.0}}), path), Error);
  // A path with a repeated waypoint.
  EXPECT_THROW(ComputePathMetrics(a, std::vector<Vector3>{Vector3(0, 0, 0), Vector3(0, 0, 0)}), Error);
}

// ---------------------------------------------------------------- the shipped survey

TEST(GuidanceSurvey, RemusFollowsTheLawnmowerWithAlosInACurrent) {
  const scenario::Scenario s = scenario::Scenario::Load(testing::SourceDir() / "scenarios/remus100_survey_alos.yaml");
  const reference::Guidance* g = s.reference().guidance();
  ASSERT_NE(g, nullptr);
  const sim::RunResult r = scenario::Simulate(s, 0);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd) << r.reason;
  const MetricSet m = scenario::ScenarioMetrics(s, r.log);
  std::printf("survey: cross-track rmse %.3f m, max %.3f m, vertical rmse %.3f m, progress %.3f, course rmse %.4f rad, "
              "speed rmse %.4f m/s, reversed %g\n",
              m.Value("path_cross_track_rmse"), m.Value("path_cross_track_max"), m.Value("path_vertical_track_rmse"),
              m.Value("path_progress_fraction"), m.Value("path_course_error_rmse"), m.Value("path_speed_error_rmse"),
              m.Value("path_reversed"));
  EXPECT_EQ(m.Value("path_reversed"), 0.0);
  EXPECT_GT(m.Value("path_progress_fraction"), 0.99);

  // Replay the guidance over the logged positions (the log holds every control update): the
  // legs agree with the logged stage, and the crab-angle estimate at the end of the last leg
  // agrees with the crab angle measured in the log (course minus heading) there.
  const auto& t = r.log.column("t");
  const auto& x = r.log.column("x");
  const auto& y = r.log.column("y");
  const auto& z = r.log.column("z");
  const auto& psi = r.log.column("psi");
  const auto& stage = r.log.column("stage");
  reference::GuidanceState st;
  std::vector<double> beta(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    g->Update(t[k], Vector3(x[k], y[k], z[k]), &st);
    ASSERT_EQ(st.leg, static_cast<int>(stage[k])) << "t " << t[k];
    beta[k] = st.beta_hat;
  }
  ASSERT_EQ(st.leg, g->num_legs() - 1);
  // Crab angle over the last 40 s (on the last leg): mean of wrap(course - heading).
  double crab = 0.0;
  int n = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (t[k] < t.back() - 40.0) continue;
    const double chi = std::atan2(y[k] - y[k - 1], x[k] - x[k - 1]);
    crab += math::WrapAngle(chi - psi[k]);
    ++n;
  }
  crab /= n;
  std::printf("survey: crab angle from the log (last 40 s) %.4f rad, ALOS beta_hat %.4f rad\n", crab, beta.back());
  EXPECT_NEAR(beta.back(), crab, 0.02);
}

}  // namespace
}  // namespace uvtrack::metrics
