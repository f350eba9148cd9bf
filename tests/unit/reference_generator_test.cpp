// Tests of ReferenceGenerator, AttitudeFromVelocity and CompleteSample
// (include/uvtrack/reference/reference.hpp).
//
// Finite-difference checks compare an exact derivative with the central difference of the
// quantity one order lower, step h. The error is the truncation h^2/6 |f'''| (f''' of the lower
// quantity, i.e. two orders above the checked one) plus rounding ~ eps |f| / h. Where no
// analytic bound on f''' is at hand (derived attitudes, body velocities), it is estimated by a
// second difference of the exact derivative itself and the tolerance is
//   tol = h^2/6 * (2 |f'''_est| + 1) + 16 eps (|f| + 1) / h,
// i.e. a factor 2 and an absolute 1 unit/s^3 above the estimate. A wrong formula produces errors
// of the size of the derivative itself (>= 1e-2 here), far above tol (~1e-7).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "test_utilities/alloc_counter.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/reference/reference.hpp"
#include "uvtrack/reference/trajectories.hpp"

namespace uvtrack::reference {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

SinusoidChannel Channel(double offset, double rate, std::vector<SinusoidTerm> terms) {
  SinusoidChannel c;
  c.offset = offset;
  c.rate = rate;
  c.terms = std::move(terms);
  return c;
}

/// Position-only 3-D motion whose horizontal speed never vanishes (x' >= 1 - 0.24 > 0), so the
/// velocity-derived heading is smooth and stays in (-pi/2, pi/2).
std::shared_ptr<const Trajectory> WavyTransit() {
  SumOfSinusoidsParams p;
  p.dof[0] = Channel(0.0, 1.0, {{0.3, 0.8, 0.0}});
  p.dof[1] = Channel(2.0, 0.2, {{0.5, 0.6, 0.3}});
  p.dof[2] = Channel(5.0, 0.1, {{0.4, 0.9, -0.2}});
  return std::make_shared<SumOfSinusoids>(p);
}

/// Large, fast attitude motion (the trajectory defines the attitude).
std::shared_ptr<const Trajectory> Tumbling() {
  SumOfSinusoidsParams p;
  p.dof[0] = Channel(1.0, 0.1, {{0.5, 0.242, 0.3}});
  p.dof[1] = Channel(-2.0, 0.0, {{0.5, 0.21, 1.1}});
  p.dof[2] = Channel(5.0, 0.0, {{0.3, 0.185, 0.0}});
  p.dof[3] = Channel(0.2, 0.0, {{0.6, 0.5, 0.2}, {0.1, 1.5, 0.0}});
  p.dof[4] = Channel(0.1, 0.0, {{0.7, 0.6, -0.4}});
  p.dof[5] = Channel(0.5, 0.05, {{2.3, 0.21, 0.9}, {0.2, 1.7, 2.0}});
  return std::make_shared<SumOfSinusoids>(p);
}

std::shared_ptr<const Trajectory> ClimbingHelix() {
  HelixParams p;
  p.centre = Vector3(3.0, -4.0, 10.0);
  p.radius = 7.5;
  p.omega = 0.4;
  p.phase = 0.4;
  p.vertical_rate = -0.3;
  return std::make_shared<Helix>(p);
}

std::array<Vector3, 3> DerivedAttitude(const Trajectory& traj, double t) {
  TrajectoryPoint pt;
  traj.Evaluate(t, &pt);
  std::array<Vector3, 3> att;
  AttitudeFromVelocity(pt.p, &att);
  return att;
}

/// Central difference of a vector quantity; angles (rows flagged in `angle`) are differenced
/// after wrapping so a +-pi jump of atan2 does not count.
template <int N>
Eigen::Matrix<double, N, 1> CentralDiff(const Eigen::Matrix<double, N, 1>& plus,
                                        const Eigen::Matrix<double, N, 1>& minus, double h, unsigned angle_rows) {
  Eigen::Matrix<double, N, 1> d = plus - minus;
  for (int i = 0; i < N; ++i) {
    if ((angle_rows >> i) & 1u) d[i] = math::WrapAngle(d[i]);
  }
  return d / (2.0 * h);
}

/// Estimate of the second derivative of g from samples at t - step, t, t + step.
double SecondDiff(double g_minus, double g0, double g_plus, double step) {
  return (g_plus - 2.0 * g0 + g_minus) / (step * step);
}

/// tol for an exact derivative checked against the central difference (step h) of a quantity f
/// of size f_scale, with f3_est an estimate of the third derivative of f.
double Tolerance(double f3_est, double f_scale, double h) {
  return h * h / 6.0 * (2.0 * std::abs(f3_est) + 1.0) + 16.0 * kEps * (std::abs(f_scale) + 1.0) / h;
}

// ---------------------------------------------------------------------------------------------
// AttitudeFromVelocity
// ---------------------------------------------------------------------------------------------

TEST(AttitudeFromVelocity, BodyXAxisPointsAlongTheVelocity) {
  // psi = atan2(y', x'), theta = -atan2(z', |(x', y')|), phi = 0: R_NB(0, theta, psi) e_x is the
  // unit velocity. In NED z points down, so descending (z' > 0) needs theta < 0 (nose down).
  const std::vector<Vector3> velocities = {{1.0, 0.0, 0.0},   {0.0, 2.0, 0.0},  {-1.0, -1.0, 0.5},
                                           {0.3, -0.8, -0.4}, {-2.0, 0.1, 3.0}, {0.5, 0.5, -0.1}};
  for (const Vector3& v : velocities) {
    std::array<Vector3, 5> p;  // Eigen vectors are not zeroed by {}: set every entry
    for (auto& pk : p) pk.setZero();
    p[1] = v;
    std::array<Vector3, 3> att;
    AttitudeFromVelocity(p, &att);
    EXPECT_EQ(att[0][0], 0.0);
    const Vector3 x_B = math::RotationFromEuler(att[0]).col(0);
    EXPECT_NEAR((x_B - v.normalized()).norm(), 0.0, 1e-14) << v.transpose();
    if (v.z() > 0.0) {
      EXPECT_LT(att[0][1], 0.0) << "descending must pitch nose down";
    }
    if (v.z() < 0.0) {
      EXPECT_GT(att[0][1], 0.0) << "ascending must pitch nose up";
    }
    // Constant velocity: the attitude is constant.
    EXPECT_EQ(att[1], Vector3::Zero());
    EXPECT_EQ(att[2], Vector3::Zero());
  }
}

TEST(AttitudeFromVelocity, VerticalAndStationaryCases) {
  std::array<Vector3, 5> p;
  for (auto& pk : p) pk.setZero();
  std::array<Vector3, 3> att;
  p[1] = Vector3(0.0, 0.0, 0.7);  // diving straight down: nose down, just short of -pi/2
  AttitudeFromVelocity(p, &att);
  EXPECT_LT(att[0][1], -math::kPi / 2.0 + 2e-2);
  // Outside the simulator's singularity guard for locked-rotation models (margin 1e-2 rad).
  EXPECT_FALSE(math::PitchIsSingular(att[0][1], 0.9e-2));
  p[1] = Vector3(0.0, 0.0, -0.7);  // rising
  AttitudeFromVelocity(p, &att);
  EXPECT_GT(att[0][1], math::kPi / 2.0 - 2e-2);
  EXPECT_FALSE(math::PitchIsSingular(att[0][1], 0.9e-2));
  p[1].setZero();  // at rest: no direction, zero attitude
  AttitudeFromVelocity(p, &att);
  EXPECT_EQ(att[0], Vector3::Zero());
}

TEST(AttitudeFromVelocity, DerivativesMatchFiniteDifferences) {
  constexpr double h = 1e-3;
  for (const auto& traj :
       {WavyTransit(), ClimbingHelix(),
        std::shared_ptr<const Trajectory>(std::make_shared<CosinePath>(CosinePathParams{
            Vector3(0.0, 0.0, 100.0), Vector3(1.0, 0.0, 0.0), Vector3(0.0, 100.0, -100.0), 0.01, 0.0}))}) {
    SCOPED_TRACE(std::string(traj->type()));
    double max_rate = 0.0;
    for (double t : {0.0, 0.7, 3.3, 9.1, 25.0, 61.0}) {
      const auto am = DerivedAttitude(*traj, t - h), a0 = DerivedAttitude(*traj, t), ap = DerivedAttitude(*traj, t + h);
      const auto am2 = DerivedAttitude(*traj, t - 2 * h), ap2 = DerivedAttitude(*traj, t + 2 * h);
      const Vector3 fd1 = CentralDiff<3>(ap[0], am[0], h, 0x7u);
      const Vector3 fd2 = CentralDiff<3>(ap[1], am[1], h, 0u);
      for (int i = 0; i < 3; ++i) {
        // First derivative against the difference of the angle; f''' of the angle = g'' of the rate.
        EXPECT_NEAR(a0[1][i], fd1[i], Tolerance(SecondDiff(am[1][i], a0[1][i], ap[1][i], h), math::kPi, h))
            << "d/dt " << kEtaNames[3 + i] << " at t = " << t;
        // Second derivative against the difference of the rate; g'' estimated from att[2] at +-2h.
        const double tol2 = Tolerance(SecondDiff(am2[2][i], a0[2][i], ap2[2][i], 2.0 * h), a0[1][i], h);
        EXPECT_NEAR(a0[2][i], fd2[i], tol2) << "d2/dt2 " << kEtaNames[3 + i] << " at t = " << t;
        max_rate = std::max(max_rate, std::abs(a0[1][i]));
      }
    }
    EXPECT_GT(max_rate, 1e-3) << "the check must exercise non-zero attitude rates";
  }
}

// ---------------------------------------------------------------------------------------------
// Sample and CompleteSample: nu_d = J(eta_d)^{-1} eta_d_dot and nu_d_dot
// ---------------------------------------------------------------------------------------------

struct GeneratorCase {
  std::string name;
  std::shared_ptr<const Trajectory> trajectory;
  AttitudeMode mode;
  Vector3 fixed = Vector3::Zero();
  bool steady = false;  ///< nu_d is constant (helix flown along its tangent)
};

std::vector<GeneratorCase> GeneratorCases() {
  return {
      {"trajectory_attitude", Tumbling(), AttitudeMode::kTrajectory},
      {"from_velocity_wavy", WavyTransit(), AttitudeMode::kFromVelocity},
      {"from_velocity_helix", ClimbingHelix(), AttitudeMode::kFromVelocity, Vector3::Zero(), true},
      {"fixed_helix", ClimbingHelix(), AttitudeMode::kFixed, Vector3(0.1, -0.2, 1.0)},
      {"heading_from_velocity_wavy", WavyTransit(), AttitudeMode::kHeadingFromVelocity},
  };
}

ReferenceSample SampleAt(const ReferenceGenerator& gen, double t) {
  ReferenceSample s;
  gen.Sample(t, gen.CreateState(), &s);
  return s;
}

TEST(ReferenceGenerator, SampleIsConsistentWithTheTrajectory) {
  for (const GeneratorCase& c : GeneratorCases()) {
    SCOPED_TRACE(c.name);
    const ReferenceGenerator gen(c.trajectory, c.mode, c.fixed);
    for (double t : {0.0, 1.3, 7.7, 42.0}) {
      TrajectoryPoint tp;
      c.trajectory->Evaluate(t, &tp);
      const ReferenceSample s = SampleAt(gen, t);
      EXPECT_EQ(s.stage, 0);
      EXPECT_EQ(Vector3(s.eta.head<3>()), tp.p[0]);
      EXPECT_EQ(Vector3(s.eta_dot.head<3>()), tp.p[1]);
      EXPECT_EQ(Vector3(s.eta_ddot.head<3>()), tp.p[2]);
      EXPECT_EQ(s.p_dddot, tp.p[3]);
      EXPECT_EQ(s.p_ddddot, tp.p[4]);
      switch (c.mode) {
        case AttitudeMode::kTrajectory:
          EXPECT_EQ(Vector3(s.eta.tail<3>()), tp.att[0]);
          EXPECT_EQ(Vector3(s.eta_dot.tail<3>()), tp.att[1]);
          EXPECT_EQ(Vector3(s.eta_ddot.tail<3>()), tp.att[2]);
          break;
        case AttitudeMode::kFixed:
          EXPECT_EQ(Vector3(s.eta.tail<3>()), c.fixed);
          EXPECT_EQ(Vector3(s.eta_dot.tail<3>()), Vector3::Zero());
          EXPECT_EQ(Vector3(s.eta_ddot.tail<3>()), Vector3::Zero());
          break;
        case AttitudeMode::kFromVelocity: {
          std::array<Vector3, 3> att;
          AttitudeFromVelocity(tp.p, &att);
          EXPECT_EQ(Vector3(s.eta.tail<3>()), att[0]);
          EXPECT_EQ(Vector3(s.eta_dot.tail<3>()), att[1]);
          EXPECT_EQ(Vector3(s.eta_ddot.tail<3>()), att[2]);
          break;
        }
        case AttitudeMode::kHeadingFromVelocity: {
          // Level (phi = theta = 0), heading and its derivatives as in kFromVelocity.
          std::array<Vector3, 3> att;
          AttitudeFromVelocity(tp.p, &att);
          EXPECT_EQ(Vector3(s.eta.tail<3>()), Vector3(0.0, 0.0, att[0][2]));
          EXPECT_EQ(Vector3(s.eta_dot.tail<3>()), Vector3(0.0, 0.0, att[1][2]));
          EXPECT_EQ(Vector3(s.eta_ddot.tail<3>()), Vector3(0.0, 0.0, att[2][2]));
          break;
        }
      }
      // q_ND is the attitude eta_d expressed as a quaternion.
      const Matrix3 R = math::RotationFromEuler(Vector3(s.eta.tail<3>()));
      EXPECT_NEAR((s.q_ND.toRotationMatrix() - R).norm(), 0.0, 1e-14);
    }
  }
}

TEST(ReferenceGenerator, TrajectoryModeWithoutAttitudeGivesZeroAttitude) {
  const ReferenceGenerator gen(ClimbingHelix(), AttitudeMode::kTrajectory);
  const ReferenceSample s = SampleAt(gen, 3.0);
  EXPECT_EQ(Vector3(s.eta.tail<3>()), Vector3::Zero());
  EXPECT_EQ(Vector3(s.nu.tail<3>()), Vector3::Zero());
  // Level attitude: the body velocity is the NED velocity.
  EXPECT_NEAR((s.nu.head<3>() - s.eta_dot.head<3>()).norm(), 0.0, 1e-15);
}

TEST(ReferenceGenerator, BodyVelocityIsJInverseEtaDot) {
  for (const GeneratorCase& c : GeneratorCases()) {
    SCOPED_TRACE(c.name);
    const ReferenceGenerator gen(c.trajectory, c.mode, c.fixed);
    for (double t : {0.0, 1.3, 7.7, 42.0}) {
      const ReferenceSample s = SampleAt(gen, t);
      const Matrix6 J = math::KinematicJacobian(Vector3(s.eta.tail<3>()));
      EXPECT_NEAR((J * s.nu - s.eta_dot).norm(), 0.0, 1e-12 * (1.0 + s.eta_dot.norm())) << "t = " << t;
      // Speed is frame independent.
      EXPECT_NEAR(s.nu.head<3>().norm(), s.eta_dot.head<3>().norm(), 1e-12);
    }
  }
}

TEST(ReferenceGenerator, DerivativesMatchFiniteDifferences) {
  constexpr double h = 1e-3;
  constexpr unsigned kAngles = 0x38u;  // rows 3..5 of eta are angles
  for (const GeneratorCase& c : GeneratorCases()) {
    SCOPED_TRACE(c.name);
    const ReferenceGenerator gen(c.trajectory, c.mode, c.fixed);
    double max_nu_dot = 0.0;
    for (double t : {0.5, 2.9, 11.0, 37.5}) {
      const ReferenceSample m = SampleAt(gen, t - h), s = SampleAt(gen, t), p = SampleAt(gen, t + h);
      const ReferenceSample m2 = SampleAt(gen, t - 2 * h), p2 = SampleAt(gen, t + 2 * h);
      const Vector6 fd_eta = CentralDiff<6>(p.eta, m.eta, h, kAngles);
      const Vector6 fd_eta_dot = CentralDiff<6>(p.eta_dot, m.eta_dot, h, 0u);
      const Vector6 fd_nu = CentralDiff<6>(p.nu, m.nu, h, 0u);
      for (int i = 0; i < 6; ++i) {
        EXPECT_NEAR(s.eta_dot[i], fd_eta[i],
                    Tolerance(SecondDiff(m.eta_dot[i], s.eta_dot[i], p.eta_dot[i], h), s.eta[i], h))
            << "eta_dot " << kEtaNames[i] << " t = " << t;
        EXPECT_NEAR(s.eta_ddot[i], fd_eta_dot[i],
                    Tolerance(SecondDiff(m2.eta_ddot[i], s.eta_ddot[i], p2.eta_ddot[i], 2.0 * h), s.eta_dot[i], h))
            << "eta_ddot " << kEtaNames[i] << " t = " << t;
        // nu_dot = d/dt nu (both in the desired body frame).
        EXPECT_NEAR(s.nu_dot[i], fd_nu[i],
                    Tolerance(SecondDiff(m2.nu_dot[i], s.nu_dot[i], p2.nu_dot[i], 2.0 * h), s.nu[i], h))
            << "nu_dot " << kNuNames[i] << " t = " << t;
        max_nu_dot = std::max(max_nu_dot, std::abs(s.nu_dot[i]));
      }
    }
    if (!c.steady) {
      EXPECT_GT(max_nu_dot, 1e-2) << "the check must exercise a non-zero nu_dot";
    }
  }
}

/// A helix flown along its tangent (from_velocity) is a steady turn: psi = omega t + const,
/// theta = -atan2(dz/dt, R |omega|) constant, phi = 0, so nu_d = (V, 0, 0, -sin(theta) omega, 0,
/// cos(theta) omega) with V the path speed, and nu_d_dot = 0.
TEST(ReferenceGenerator, HelixAlongItsTangentIsASteadyTurn) {
  const auto traj = ClimbingHelix();
  const HelixParams& hp = static_cast<const Helix&>(*traj).params();
  const ReferenceGenerator gen(traj, AttitudeMode::kFromVelocity);
  const double V = std::hypot(hp.radius * hp.omega, hp.vertical_rate);
  const double theta = -std::atan2(hp.vertical_rate, hp.radius * std::abs(hp.omega));
  EXPECT_GT(theta, 0.0);  // climbing (dz/dt < 0 in NED) is nose up
  Vector6 expected;
  expected << V, 0.0, 0.0, -std::sin(theta) * hp.omega, 0.0, std::cos(theta) * hp.omega;
  for (double t : {0.0, 3.0, 17.0, 100.0}) {
    const ReferenceSample s = SampleAt(gen, t);
    EXPECT_NEAR(s.eta[4], theta, 1e-14);
    EXPECT_NEAR((s.nu - expected).norm(), 0.0, 1e-13) << "t = " << t << ": " << s.nu.transpose();
    EXPECT_NEAR(s.nu_dot.norm(), 0.0, 1e-13) << "t = " << t;
  }
}

/// A body moving with the body velocity nu_d from eta_d(t0) follows eta_d: integrating
/// eta' = J(eta) nu_d(t) and nu' = nu_d_dot(t) with RK4 reproduces eta_d(t1) and nu_d(t1).
TEST(ReferenceGenerator, IntegratingNuReproducesEta) {
  constexpr double dt = 0.01, t0 = 0.3, t1 = 20.3;
  for (const GeneratorCase& c : GeneratorCases()) {
    SCOPED_TRACE(c.name);
    const ReferenceGenerator gen(c.trajectory, c.mode, c.fixed);
    Vector6 eta = SampleAt(gen, t0).eta;
    Vector6 nu = SampleAt(gen, t0).nu;
    const auto eta_rate = [&](double t, const Vector6& e) {
      return Vector6(math::KinematicJacobian(Vector3(e.tail<3>())) * SampleAt(gen, t).nu);
    };
    const auto nu_rate = [&](double t) { return SampleAt(gen, t).nu_dot; };
    const int steps = static_cast<int>(std::lround((t1 - t0) / dt));
    for (int k = 0; k < steps; ++k) {
      const double t = t0 + k * dt;
      const Vector6 k1 = eta_rate(t, eta);
      const Vector6 k2 = eta_rate(t + dt / 2, eta + dt / 2 * k1);
      const Vector6 k3 = eta_rate(t + dt / 2, eta + dt / 2 * k2);
      const Vector6 k4 = eta_rate(t + dt, eta + dt * k3);
      eta += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      nu += dt / 6.0 * (nu_rate(t) + 4.0 * nu_rate(t + dt / 2) + nu_rate(t + dt));  // Simpson = RK4 for nu' = f(t)
    }
    const ReferenceSample end = SampleAt(gen, t1);
    // RK4/Simpson global error ~ (t1 - t0) dt^4 max|f^(5)| / 2880; the motions here have
    // frequencies <= 1.7 rad/s and amplitudes <= 2.3, so |f^(5)| <= ~100 and the error is below
    // 20 * 1e-8 * 100 / 2880 ~ 1e-8; 1e-7 leaves margin (observed ~1e-10).
    Vector6 e = eta - end.eta;
    for (int i = 3; i < 6; ++i) e[i] = math::WrapAngle(e[i]);
    EXPECT_LT(e.cwiseAbs().maxCoeff(), 1e-7) << e.transpose();
    EXPECT_LT((nu - end.nu).cwiseAbs().maxCoeff(), 1e-7) << (nu - end.nu).transpose();
  }
}

// ---------------------------------------------------------------------------------------------
// Piecewise stages
// ---------------------------------------------------------------------------------------------

std::shared_ptr<const Trajectory> Hold(const Vector3& p) {
  ConstantParams c;
  c.position = p;
  return std::make_shared<Constant>(c);
}

std::shared_ptr<const Trajectory> Line(const Vector3& from, const Vector3& velocity) {
  StraightLineParams s;
  s.start = from;
  s.velocity = velocity;
  return std::make_shared<StraightLine>(s);
}

TEST(ReferenceGenerator, StagesSwitchByTime) {
  const ReferenceGenerator gen(
      {Stage{Hold(Vector3(1, 0, 0)), 5.0, 0.0, 0.0, false}, Stage{Line(Vector3(0, 0, 2), Vector3(1, 0, 0)), 5.0, 0.0, 0.0, false},
       Stage{Hold(Vector3(0, 0, 9)), 1e300, 0.0, 0.0, false}},
      AttitudeMode::kFixed);
  ASSERT_EQ(gen.num_stages(), 3);
  ReferenceState st = gen.CreateState();
  const Vector3 far(100, 100, 100);  // the measured position does not matter for time stages
  gen.Update(4.999, far, &st);
  EXPECT_EQ(st.stage, 0);
  gen.Update(5.0, far, &st);
  EXPECT_EQ(st.stage, 1);
  EXPECT_EQ(st.stage_start, 5.0);
  ReferenceSample s;
  gen.Sample(7.0, st, &s);  // local time 2 of the line
  EXPECT_EQ(s.stage, 1);
  EXPECT_EQ(Vector3(s.eta.head<3>()), Vector3(2, 0, 2));
  EXPECT_EQ(Vector3(s.eta_dot.head<3>()), Vector3(1, 0, 0));
  gen.Update(9.99, far, &st);
  EXPECT_EQ(st.stage, 1);
  gen.Update(1e9, far, &st);  // the last stage never ends
  EXPECT_EQ(st.stage, 2);
  EXPECT_EQ(st.stage_start, 10.0);
  gen.Sample(1e9, st, &s);
  EXPECT_EQ(s.stage, 2);
  EXPECT_EQ(Vector3(s.eta.head<3>()), Vector3(0, 0, 9));
}

TEST(ReferenceGenerator, LateUpdateSkipsStagesWithExactStartTimes) {
  const ReferenceGenerator gen({Stage{Hold(Vector3::Zero()), 2.5, 0.0, 0.0, false}, Stage{Hold(Vector3::Ones()), 4.0, 0.0, 0.0, false},
                                Stage{Line(Vector3::Zero(), Vector3(0, 1, 0)), 1e300, 0.0, 0.0, false}},
                               AttitudeMode::kTrajectory);
  ReferenceState st = gen.CreateState();
  gen.Update(8.0, Vector3::Zero(), &st);  // both 2.5 s and 6.5 s boundaries passed
  EXPECT_EQ(st.stage, 2);
  EXPECT_EQ(st.stage_start, 6.5);
  ReferenceSample s;
  gen.Sample(8.0, st, &s);
  EXPECT_EQ(Vector3(s.eta.head<3>()), Vector3(0, 1.5, 0));
}

TEST(ReferenceGenerator, StagesSwitchByRadius) {
  // Stage 0: go from the origin to (10, 0, 0) at 1 m/s (holding there from local time 10 s);
  // it ends when the vehicle is within 0.5 m of the stage's position at local time 10 s.
  auto go = std::make_shared<StraightLine>(StraightLineBetween(Vector3::Zero(), Vector3(10, 0, 0), 1.0));
  const ReferenceGenerator gen({Stage{go, 10.0, 0.5, 0.0, false}, Stage{Line(Vector3(10, 0, 0), Vector3(0, 0, 0.5)), 1e300, 0.0, 0.0, false}},
                               AttitudeMode::kFixed);
  ReferenceState st = gen.CreateState();
  gen.Update(8.0, Vector3(9.4, 0, 0), &st);  // 0.6 m away
  EXPECT_EQ(st.stage, 0);
  gen.Update(30.0, Vector3(10.0, 0.6, 0.0), &st);  // time alone does not end a radius stage
  EXPECT_EQ(st.stage, 0);
  ReferenceSample s;
  gen.Sample(30.0, st, &s);
  EXPECT_EQ(Vector3(s.eta.head<3>()), Vector3(10, 0, 0));  // holding the goal
  EXPECT_EQ(Vector3(s.eta_dot.head<3>()), Vector3::Zero());
  gen.Update(31.0, Vector3(10.0, 0.3, 0.3), &st);  // 0.42 m away
  EXPECT_EQ(st.stage, 1);
  EXPECT_EQ(st.stage_start, 31.0);  // the next stage starts at the switching time
  gen.Sample(33.0, st, &s);
  EXPECT_EQ(s.stage, 1);
  EXPECT_EQ(Vector3(s.eta.head<3>()), Vector3(10, 0, 1.0));
}

TEST(ReferenceGenerator, UpdateAndSampleDoNotAllocate) {
  auto go = std::make_shared<StraightLine>(StraightLineBetween(Vector3::Zero(), Vector3(10, 0, 0), 1.0));
  for (AttitudeMode mode : {AttitudeMode::kTrajectory, AttitudeMode::kFixed, AttitudeMode::kFromVelocity,
                            AttitudeMode::kHeadingFromVelocity}) {
    const ReferenceGenerator gen(
        {Stage{Tumbling(), 3.0, 0.0, 0.0, false}, Stage{go, 10.0, 0.5, 0.0, false}, Stage{ClimbingHelix(), 1e300, 0.0, 0.0, false}}, mode,
        Vector3(0.1, 0.2, 0.3));
    ReferenceState st = gen.CreateState();
    ReferenceSample s;
    double checksum = 0.0;
    std::uint64_t allocations = 0;
    {
      uvtrack::testing::AllocationGuard guard;
      for (int k = 0; k < 400; ++k) {
        const double t = 0.05 * k;
        gen.Update(t, Vector3(0.5 * t, 0.0, 0.0), &st);
        gen.Sample(t, st, &s);
        checksum += s.eta.sum() + s.nu_dot.sum();
      }
      allocations = guard.count();
    }
    EXPECT_EQ(allocations, 0u);
    EXPECT_TRUE(std::isfinite(checksum));
    // Both switches happened inside the guarded loop: by time at t = 3 s, and by radius once the
    // vehicle at (0.5 t, 0, 0) came within 0.5 m of (10, 0, 0), i.e. after t = 19 s.
    EXPECT_EQ(st.stage, 2);
  }
}

TEST(ReferenceGenerator, RejectsMissingStagesOrTrajectories) {
  EXPECT_THROW(ReferenceGenerator(std::vector<Stage>{}, AttitudeMode::kTrajectory), Error);
  EXPECT_THROW(ReferenceGenerator({Stage{Hold(Vector3::Zero()), 1.0, 0.0, 0.0, false}, Stage{nullptr, 1e300, 0.0, 0.0, false}},
                                  AttitudeMode::kTrajectory),
               Error);
  EXPECT_THROW(ReferenceGenerator(std::shared_ptr<const Trajectory>{}, AttitudeMode::kTrajectory), Error);
}

TEST(ReferenceGenerator, DepthStageEndsAtTheDepthAndARelativeStageContinuesFromItsEnd) {
  // Seed 001's mission (docs/references.md §4): dive along x at 4 m/s towards depth 20 m (a step in
  // depth), then, once the vehicle is 18 m deep, search relative to where the dive stopped.
  const Stage dive{Line(Vector3(0, 0, 20), Vector3(4, 0, 0)), 1e300, 0.0, 18.0, false};
  const Stage search{Line(Vector3::Zero(), Vector3(0, 1, 0)), 1e300, 0.0, 0.0, true};
  const ReferenceGenerator gen({dive, search}, AttitudeMode::kFixed);
  ReferenceState st = gen.CreateState();
  gen.Update(3.0, Vector3(11, 0, 17.9), &st);
  EXPECT_EQ(st.stage, 0);
  gen.Update(100.0, Vector3(11, 0, 17.99), &st);  // no end_time: time alone does not end it
  EXPECT_EQ(st.stage, 0);
  gen.Update(101.5, Vector3(12, 0, 18.0), &st);  // reached the depth
  EXPECT_EQ(st.stage, 1);
  EXPECT_EQ(st.stage_start, 101.5);
  EXPECT_EQ(st.offset, Vector3(4 * 101.5, 0, 20));  // the dive's reference at the switch
  ReferenceSample s;
  gen.Sample(101.5, st, &s);
  EXPECT_EQ(Vector3(s.eta.head<3>()), Vector3(406, 0, 20));  // continuous in position
  gen.Sample(104.5, st, &s);
  EXPECT_EQ(Vector3(s.eta.head<3>()), Vector3(406, 3, 20));
  EXPECT_EQ(Vector3(s.eta_dot.head<3>()), Vector3(0, 1, 0));
}

TEST(ReferenceGenerator, DepthStageAlsoEndsAtItsEndTimeAndOffsetsAccumulate) {
  const Stage dive{Line(Vector3::Zero(), Vector3(1, 0, 1)), 5.0, 0.0, 50.0, false};
  const Stage hold{Hold(Vector3(0, 0, 1)), 2.0, 0.0, 0.0, true};
  const Stage next{Hold(Vector3(1, 0, 0)), 1e300, 0.0, 0.0, true};
  const ReferenceGenerator gen({dive, hold, next}, AttitudeMode::kFixed);
  ReferenceState st = gen.CreateState();
  gen.Update(7.5, Vector3(5, 0, 5), &st);  // past 5 s (not 50 m deep) and past the 2 s hold
  EXPECT_EQ(st.stage, 2);
  EXPECT_EQ(st.stage_start, 7.0);
  // The dive ended at (5, 0, 5); the relative hold stood at (5, 0, 5) + (0, 0, 1); the last stage
  // continues from there.
  EXPECT_EQ(st.offset, Vector3(5, 0, 6));
  ReferenceSample s;
  gen.Sample(8.0, st, &s);
  EXPECT_EQ(Vector3(s.eta.head<3>()), Vector3(6, 0, 6));
}

TEST(ReferenceGenerator, RejectsBadDepthAndRelativeStages) {
  const auto h = Hold(Vector3::Zero());
  EXPECT_THROW(ReferenceGenerator({Stage{h, 1e300, 0.0, 0.0, true}}, AttitudeMode::kFixed), Error);
  EXPECT_THROW(ReferenceGenerator({Stage{h, 1.0, 0.5, 2.0, false}, Stage{h, 1e300, 0.0, 0.0, false}}, AttitudeMode::kFixed),
               Error);
  EXPECT_THROW(ReferenceGenerator({Stage{h, 1.0, 0.0, -1.0, false}, Stage{h, 1e300, 0.0, 0.0, false}}, AttitudeMode::kFixed),
               Error);
  // A stage that ends by depth alone needs no end_time.
  EXPECT_NO_THROW(ReferenceGenerator({Stage{h, 1e300, 0.0, 2.0, false}, Stage{h, 1e300, 0.0, 0.0, true}},
                                     AttitudeMode::kFixed));
}

}  // namespace
}  // namespace uvtrack::reference
