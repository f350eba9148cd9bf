// Simulator and plant checks with analytic answers: terminal velocity, small-angle restoring
// period, RK4 fourth-order convergence, energy conservation, exact locked DOFs, zero-order hold,
// current drift, determinism and the diverged status.
#include <gtest/gtest.h>

#include <cmath>

#include "test_utilities/simple_controllers.hpp"
#include "uvtrack/actuation/generalized_force.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/reference/trajectories.hpp"
#include "uvtrack/sim/plant_state.hpp"
#include "uvtrack/sim/simulator.hpp"

namespace uvtrack {
namespace {

using testing::ConstantForceController;

model::VehicleParams Sphere() {
  model::VehicleParams p;
  p.name = "sphere";
  p.mass = 50.0;
  p.inertia = Vector3(2.0, 2.0, 2.0).asDiagonal();
  p.M_A = Vector6(25, 25, 25, 0, 0, 0).asDiagonal();
  return p;
}

std::shared_ptr<sim::Simulator> MakeSim(const model::VehicleParams& p, std::shared_ptr<const control::Controller> c,
                                        sim::SimulationConfig cfg,
                                        std::shared_ptr<const environment::Environment> env = nullptr,
                                        DofMask actuated = DofMask::All()) {
  actuation::GeneralizedForceParams ap;
  ap.actuated = actuated;
  auto act = std::make_shared<actuation::GeneralizedForceActuation>(ap);
  if (!env) env = std::make_shared<environment::Environment>();
  auto plant = std::make_shared<sim::Plant>(std::make_shared<model::VehicleModel>(p), act, env);
  auto ref = std::make_shared<reference::ReferenceGenerator>(
      std::make_shared<reference::Constant>(reference::ConstantParams{}));
  return std::make_shared<sim::Simulator>(plant, ref, std::move(c), cfg);
}

TEST(SimulatorTest, TerminalVelocityUnderConstantThrust) {
  // m' u_dot = X - d_l u - d_q |u| u  ->  u_inf = (-d_l + sqrt(d_l^2 + 4 d_q X)) / (2 d_q).
  model::VehicleParams p = Sphere();
  p.D_lin(0, 0) = 5.0;
  p.D_quad[0] = 40.0;
  Vector6 tau = Vector6::Zero();
  tau[0] = 30.0;
  sim::SimulationConfig cfg;
  cfg.dt = 0.01;
  cfg.control_period = 0.01;
  cfg.duration = 120.0;
  auto s = MakeSim(p, std::make_shared<ConstantForceController>(tau), cfg);
  const auto r = s->Run({}, 1);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd);
  const double u_inf = (-5.0 + std::sqrt(25.0 + 4 * 40.0 * 30.0)) / (2 * 40.0);
  EXPECT_NEAR(r.log.column("u").back(), u_inf, 1e-9);
  EXPECT_NEAR(r.log.column("y").back(), 0.0, 1e-12);
}

TEST(SimulatorTest, SmallAnglePitchRestoringPeriod) {
  // Neutral body with CG below CB by BG: M55 theta_dd + W BG sin(theta) = 0 about the CO at the CB
  // (M55 = I_y about CO + A_55); for small angles the period is T = 2 pi sqrt(M55 / (W BG)).
  model::VehicleParams p = Sphere();
  p.r_g = Vector3(0, 0, 0.05);
  p.weight = p.buoyancy = 50.0 * 9.81;
  p.locked.set(0);  // keep it a pure pitch pendulum (surge couples through m z_g)
  sim::SimulationConfig cfg;
  cfg.dt = 0.005;
  cfg.control_period = 0.005;
  cfg.duration = 30.0;
  auto s = MakeSim(p, std::make_shared<ConstantForceController>(Vector6::Zero()), cfg);
  sim::InitialState x0;
  x0.rpy = Vector3(0, 0.01, 0);
  const auto r = s->Run(x0, 1);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd);
  const auto& t = r.log.column("t");
  const auto& th = r.log.column("theta");
  std::vector<double> crossings;
  for (std::size_t i = 1; i < th.size(); ++i) {
    if (th[i - 1] > 0 && th[i] <= 0) crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * th[i - 1] / (th[i - 1] - th[i]));
  }
  ASSERT_GE(crossings.size(), 3u);
  const double T_meas = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  const double M55 = 2.0;  // inertia is given about CO (= CB here), and M_A(5,5) = 0
  const double T = 2 * math::kPi * std::sqrt(M55 / (50.0 * 9.81 * 0.05));
  EXPECT_NEAR(T_meas, T, 1e-3 * T);  // small-angle (0.01 rad) nonlinearity is ~1e-5 relative
}

TEST(SimulatorTest, Rk4IsFourthOrder) {
  // A tumbling, damped, restoring body: errors at t = 4 s vs a dt/64 reference shrink ~16x per halving.
  model::VehicleParams p = Sphere();
  p.inertia = Vector3(1.0, 3.0, 4.0).asDiagonal();
  p.M_A = Vector6(5, 30, 40, 0.2, 1.0, 1.5).asDiagonal();
  p.r_g = Vector3(0, 0, 0.1);
  p.weight = p.buoyancy = 400.0;
  p.D_quad = Vector6(5, 5, 5, 0.5, 0.5, 0.5);
  auto final_state = [&](double dt) {
    sim::SimulationConfig cfg;
    cfg.dt = dt;
    cfg.control_period = dt;
    cfg.duration = 4.0;
    cfg.log_period = 0.0;
    Vector6 tau;
    tau << 10, -5, 3, 0.5, -1, 2;
    auto s = MakeSim(p, std::make_shared<ConstantForceController>(tau), cfg);
    sim::InitialState x0;
    x0.nu << 0.5, 0.1, -0.2, 1.5, -0.8, 0.6;
    const auto r = s->Run(x0, 1);
    Eigen::VectorXd v(9);
    v << r.log.column("x").back(), r.log.column("y").back(), r.log.column("z").back(), r.log.column("u").back(),
        r.log.column("v").back(), r.log.column("w").back(), r.log.column("p").back(), r.log.column("q").back(),
        r.log.column("r").back();
    return v;
  };
  const Eigen::VectorXd ref = final_state(0.1 / 64);
  const double e1 = (final_state(0.1) - ref).norm();
  const double e2 = (final_state(0.05) - ref).norm();
  const double e3 = (final_state(0.025) - ref).norm();
  EXPECT_GT(e1 / e2, 12.0);
  EXPECT_LT(e1 / e2, 20.0);
  EXPECT_GT(e2 / e3, 12.0);
  EXPECT_LT(e2 / e3, 20.0);
}

TEST(SimulatorTest, UnforcedUndampedBodyConservesKineticEnergy) {
  model::VehicleParams p = Sphere();
  p.inertia = Vector3(1.0, 3.0, 4.0).asDiagonal();
  p.M_A = Vector6(5, 30, 40, 0.2, 1.0, 1.5).asDiagonal();
  sim::SimulationConfig cfg;
  cfg.dt = 0.002;
  cfg.control_period = 0.002;
  cfg.duration = 20.0;
  auto s = MakeSim(p, std::make_shared<ConstantForceController>(Vector6::Zero()), cfg);
  sim::InitialState x0;
  x0.nu << 1.0, 0.3, -0.2, 0.8, -0.5, 0.4;
  const auto r = s->Run(x0, 1);
  const model::VehicleModel m(p);
  auto energy = [&](std::size_t k) {
    Vector6 nu;
    for (int i = 0; i < 6; ++i) nu[i] = r.log.column(std::string(kNuNames[i]))[k];
    return m.KineticEnergy(nu);
  };
  const double e0 = energy(0);
  EXPECT_NEAR(energy(r.log.rows() - 1), e0, 1e-7 * e0);
}

TEST(SimulatorTest, LockedRollHoldsEulerRollExactly) {
  model::VehicleParams p = Sphere();
  p.M_A = Vector6(5, 30, 40, 0.2, 1.0, 1.5).asDiagonal();
  p.D_lin = Vector6(20, 20, 20, 2, 2, 2).asDiagonal();
  p.r_g = Vector3(0, 0, 0.05);  // pitch restoring keeps theta away from the Euler singularity
  p.weight = p.buoyancy = 50.0 * 9.81;
  p.locked.set(3);
  Vector6 tau;
  tau << 20, 5, 3, 7, 2, 1.5;  // roll torque is ignored
  sim::SimulationConfig cfg;
  cfg.dt = 0.01;
  cfg.control_period = 0.01;
  cfg.duration = 10.0;
  auto s = MakeSim(p, std::make_shared<ConstantForceController>(tau), cfg);
  const auto r = s->Run({}, 1);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd);
  double max_theta = 0, max_psi_rate = 0;
  for (std::size_t k = 0; k < r.log.rows(); ++k) {
    EXPECT_NEAR(r.log.column("phi")[k], 0.0, 1e-12);
    EXPECT_EQ(r.log.column("p")[k], 0.0);
    max_theta = std::max(max_theta, std::abs(r.log.column("theta")[k]));
    max_psi_rate = std::max(max_psi_rate, std::abs(r.log.column("r")[k]));
  }
  EXPECT_GT(max_theta, 0.1);  // the body did pitch and yaw, so the lock was exercised
  EXPECT_GT(max_psi_rate, 0.1);
}

TEST(SimulatorTest, ControllerRunsAtItsPeriodWithZeroOrderHold) {
  sim::SimulationConfig cfg;
  cfg.dt = 0.01;
  cfg.control_period = 0.05;
  cfg.log_period = 0.01;
  cfg.duration = 1.0;
  auto s = MakeSim(Sphere(), std::make_shared<testing::TimeStampController>(), cfg);
  const auto r = s->Run({}, 1);
  const auto& t = r.log.column("t");
  const auto& cmd = r.log.column("tau_cmd.X");
  ASSERT_EQ(t.size(), 101u);
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double t_sample = 0.05 * std::floor(t[k] / 0.05 + 1e-9);
    EXPECT_NEAR(cmd[k], t_sample, 1e-12) << "t = " << t[k];
    EXPECT_NEAR(r.log.column("tel.t_sample")[k], t_sample, 1e-12);
  }
  EXPECT_THROW(MakeSim(Sphere(), std::make_shared<testing::TimeStampController>(),
                       sim::SimulationConfig{0.01, 0.015, 1.0}),
               Error);
}

TEST(SimulatorTest, BodyDriftsWithAConstantCurrent) {
  // With only damping acting, the relative velocity decays: the body ends up moving with the current.
  model::VehicleParams p = Sphere();
  p.D_lin = Vector6(50, 50, 50, 5, 5, 5).asDiagonal();
  const Vector3 vc(0.3, -0.2, 0.1);
  auto env = std::make_shared<environment::Environment>(std::make_shared<environment::ConstantCurrent>(vc));
  sim::SimulationConfig cfg;
  cfg.dt = 0.01;
  cfg.control_period = 0.01;
  cfg.duration = 40.0;
  auto s = MakeSim(p, std::make_shared<ConstantForceController>(Vector6::Zero()), cfg, env);
  sim::InitialState x0;
  x0.rpy = Vector3(0.0, 0.2, 1.0);
  const auto r = s->Run(x0, 1);
  const Matrix3 R = math::RotationFromEuler(x0.rpy);
  const Vector3 v_expected = R.transpose() * vc;
  EXPECT_NEAR(r.log.column("u").back(), v_expected.x(), 1e-6);
  EXPECT_NEAR(r.log.column("v").back(), v_expected.y(), 1e-6);
  EXPECT_NEAR(r.log.column("w").back(), v_expected.z(), 1e-6);
  EXPECT_NEAR(r.log.column("current.n").back(), vc.x(), 0.0);
}

TEST(SimulatorTest, SameSeedSameLogDifferentSeedDifferentGaussMarkovCurrent) {
  environment::GaussMarkovParams speed{0.3, 0.05, 0.05, 0.0, 1.0};
  environment::GaussMarkovParams alpha{0.0, 0.0, 0.0, -1.0, 1.0};
  environment::GaussMarkovParams beta{0.5, 0.1, 0.1, -3.0, 3.0};
  auto env = std::make_shared<environment::Environment>(
      std::make_shared<environment::GaussMarkovCurrent>(speed, alpha, beta));
  model::VehicleParams p = Sphere();
  p.D_lin = Vector6(50, 50, 50, 5, 5, 5).asDiagonal();
  sim::SimulationConfig cfg{0.01, 0.01, 20.0};
  auto s = MakeSim(p, std::make_shared<ConstantForceController>(Vector6::Zero()), cfg, env);
  const auto a = s->Run({}, 42);
  const auto b = s->Run({}, 42);
  const auto c = s->Run({}, 43);
  ASSERT_EQ(a.log.rows(), b.log.rows());
  for (int col = 0; col < a.log.num_columns(); ++col) {
    if (!a.log.deterministic(col)) continue;
    EXPECT_EQ(a.log.column(col), b.log.column(col)) << a.log.names()[col];
  }
  EXPECT_NE(a.log.column("x").back(), c.log.column("x").back());
  // The speed stays inside its clip range.
  for (double n : a.log.column("current.n")) EXPECT_LE(std::abs(n), 1.0 + 1e-12);
}

TEST(SimulatorTest, DivergenceStopsWithStatusAndKeepsTheLog) {
  Vector6 tau = Vector6::Zero();
  tau[0] = 1e4;  // no damping: the speed grows without bound
  sim::SimulationConfig cfg{0.01, 0.01, 100.0};
  cfg.max_speed = 5.0;
  auto s = MakeSim(Sphere(), std::make_shared<ConstantForceController>(tau), cfg);
  const auto r = s->Run({}, 1);
  // A configured bound is its own status, and the reason names the key to change.
  EXPECT_EQ(r.status, sim::RunStatus::kBoundReached);
  EXPECT_EQ(sim::ToString(r.status), "bound_reached");
  EXPECT_NE(r.reason.find("simulation.max_speed = 5 m/s"), std::string::npos) << r.reason;
  EXPECT_LT(r.t_end, 100.0);
  EXPECT_GT(r.log.rows(), 2u);
  EXPECT_NEAR(r.log.column("t").back(), r.t_end, 1e-9 + 0.01);
}

TEST(SimulatorTest, LeavingMaxDistanceIsBoundReachedAndNamesTheKey) {
  // A long survey that passes the default 10 km is not a divergence: the status says a configured
  // bound stopped it, and the reason says which key to raise.
  Vector6 tau = Vector6::Zero();
  tau[0] = 1e4;
  sim::SimulationConfig cfg{0.01, 0.01, 100.0};
  cfg.max_distance = 3.0;
  auto s = MakeSim(Sphere(), std::make_shared<ConstantForceController>(tau), cfg);
  const auto r = s->Run({}, 1);
  EXPECT_EQ(r.status, sim::RunStatus::kBoundReached);
  EXPECT_NE(r.reason.find("simulation.max_distance = 3 m"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("raise simulation.max_distance"), std::string::npos) << r.reason;
  EXPECT_LT(r.t_end, 100.0);
}

TEST(SimulatorTest, DisturbanceWindowsApplyExactly) {
  environment::DisturbanceTerm d;
  d.dof = Dof::kSway;
  d.constant = 2.0;
  d.sine = {1.0, 0.5, 0.0};
  d.t_start = 1.0;
  d.t_end = 3.0;
  const environment::TermDisturbance dist(d);
  auto force = [&](double t) { return dist.Force({.t = t}, nullptr); };
  EXPECT_EQ(force(0.5)[1], 0.0);
  EXPECT_DOUBLE_EQ(force(2.0)[1], 2.0 + std::sin(1.0));
  EXPECT_EQ(force(3.0)[1], 0.0);
}

}  // namespace
}  // namespace uvtrack

namespace uvtrack {
namespace {

TEST(SimulatorTest, StateBoundsAreCheckedInOrder) {
  using sim::BoundViolation;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(13);
  x[sim::kStateQuaternion] = 1.0;
  const Vector3 start = Vector3::Zero();
  const sim::StateBounds none;  // every bound infinite
  sim::StateBounds b;
  b.max_distance = 10.0;
  b.max_speed = 2.0;
  b.max_angular_rate = 1.0;
  EXPECT_EQ(sim::CheckStateBounds(x, start, b), BoundViolation::kNone);
  x.segment<3>(sim::kStatePosition) << 6.0, 8.0, 0.1;  // |p| > 10
  EXPECT_EQ(sim::CheckStateBounds(x, start, b), BoundViolation::kDistance);
  EXPECT_EQ(sim::CheckStateBounds(x, Vector3(6.0, 8.0, 0.0), b), BoundViolation::kNone);
  x[sim::kStateVelocity + 1] = 3.0;  // speed > 2 as well: distance is reported first
  EXPECT_EQ(sim::CheckStateBounds(x, start, b), BoundViolation::kDistance);
  EXPECT_EQ(sim::CheckStateBounds(x, Vector3(6.0, 8.0, 0.0), b), BoundViolation::kSpeed);
  x[sim::kStateVelocity + 1] = 0.0;
  x[sim::kStateVelocity + 5] = -1.5;
  EXPECT_EQ(sim::CheckStateBounds(x, Vector3(6.0, 8.0, 0.0), b), BoundViolation::kAngularRate);
  EXPECT_EQ(sim::CheckStateBounds(x, start, none), BoundViolation::kNone);
  x[sim::kStateVelocity] = std::nan("");
  EXPECT_EQ(sim::CheckStateBounds(x, start, none), BoundViolation::kNotFinite);
  x[sim::kStateVelocity] = 0.0;
  x.segment<4>(sim::kStateQuaternion).setZero();
  EXPECT_EQ(sim::CheckStateBounds(x, start, none), BoundViolation::kNotFinite);
}

TEST(SimulatorTest, RenormalizeQuaternionTouchesOnlyTheQuaternion) {
  Eigen::VectorXd x = Eigen::VectorXd::Constant(13, 2.0);
  sim::RenormalizeQuaternion(&x);
  EXPECT_DOUBLE_EQ(x.segment<4>(sim::kStateQuaternion).norm(), 1.0);
  EXPECT_EQ(x[sim::kStateQuaternion], 0.5);
  EXPECT_EQ(x[sim::kStateVelocity], 2.0);
  EXPECT_EQ(x[0], 2.0);
  x.segment<4>(sim::kStateQuaternion).setZero();
  sim::RenormalizeQuaternion(&x);  // a zero quaternion stays zero (the bound check reports it)
  EXPECT_TRUE(x.segment<4>(sim::kStateQuaternion).isZero(0.0));
}

TEST(SimulatorTest, RunIntoReusesTheLogAndGivesTheSameResult) {
  model::VehicleParams p = Sphere();
  p.D_lin = Vector6(50, 50, 50, 5, 5, 5).asDiagonal();
  Vector6 tau;
  tau << 20, -5, 3, 0.5, -1, 2;
  auto s = MakeSim(p, std::make_shared<ConstantForceController>(tau), sim::SimulationConfig{0.01, 0.01, 5.0});
  const sim::RunResult fresh = s->Run({}, 3);
  sim::RunResult reused;
  s->RunInto({}, 3, &reused);
  const double* first_buffer = reused.log.column(0).data();
  sim::InitialState other;
  other.nu[0] = 1.0;
  s->RunInto(other, 3, &reused);  // a different run in between
  s->RunInto({}, 3, &reused);
  EXPECT_EQ(reused.log.column(0).data(), first_buffer);  // same memory: nothing re-allocated
  ASSERT_EQ(reused.log.names(), fresh.log.names());
  ASSERT_EQ(reused.log.rows(), fresh.log.rows());
  for (int c = 0; c < fresh.log.num_columns(); ++c) {
    if (fresh.log.deterministic(c)) {
      EXPECT_EQ(reused.log.column(c), fresh.log.column(c)) << fresh.log.names()[c];
    }
  }
  EXPECT_EQ(reused.status, fresh.status);
  EXPECT_EQ(reused.steps, fresh.steps);
}


// ---------------------------------------------------------------------------------------------
// Streaming: the log in chunks (bounded memory for long runs, issue 14 item 5).

/// Collects the chunks it receives; optionally refuses after `fail_after` chunks.
class CollectingSink final : public sim::LogSink {
 public:
  explicit CollectingSink(int fail_after = -1) : fail_after_(fail_after) {}
  bool Consume(const sim::Log& rows) override {
    if (fail_after_ >= 0 && chunks_ >= fail_after_) return false;
    ++chunks_;
    max_chunk_ = std::max(max_chunk_, rows.rows());
    if (columns_.empty()) columns_.resize(static_cast<std::size_t>(rows.num_columns()));
    for (int c = 0; c < rows.num_columns(); ++c) {
      const auto& v = rows.column(c);
      columns_[static_cast<std::size_t>(c)].insert(columns_[static_cast<std::size_t>(c)].end(), v.begin(), v.end());
    }
    return true;
  }
  int chunks_ = 0;
  std::size_t max_chunk_ = 0;
  std::vector<std::vector<double>> columns_;

 private:
  int fail_after_;
};

TEST(SimulatorStreaming, ChunksConcatenateToTheInMemoryLog) {
  model::VehicleParams p = Sphere();
  p.D_lin = Vector6(50, 50, 50, 5, 5, 5).asDiagonal();
  Vector6 tau;
  tau << 20, -5, 3, 0.5, -1, 2;
  auto s = MakeSim(p, std::make_shared<ConstantForceController>(tau), sim::SimulationConfig{0.01, 0.01, 5.0});
  const sim::RunResult whole = s->Run({}, 3);
  EXPECT_LE(whole.log.rows(), s->max_log_rows());
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{7}, std::size_t{4096}}) {
    CollectingSink sink;
    sim::RunResult streamed;
    s->RunStreaming({}, 3, &sink, &streamed, {}, chunk);
    EXPECT_EQ(streamed.status, whole.status);
    EXPECT_EQ(streamed.steps, whole.steps);
    EXPECT_EQ(streamed.log.names(), whole.log.names());
    EXPECT_EQ(streamed.log.rows(), 0u) << "the rows went to the sink";
    EXPECT_LE(sink.max_chunk_, chunk);
    EXPECT_EQ(static_cast<std::size_t>(sink.chunks_), (whole.log.rows() + chunk - 1) / chunk);
    ASSERT_EQ(sink.columns_.size(), static_cast<std::size_t>(whole.log.num_columns()));
    for (int c = 0; c < whole.log.num_columns(); ++c) {
      if (whole.log.deterministic(c)) {
        EXPECT_EQ(sink.columns_[static_cast<std::size_t>(c)], whole.log.column(c)) << whole.log.names()[c];
      }
    }
  }
}

TEST(SimulatorStreaming, ASinkThatFailsStopsTheRun) {
  auto s = MakeSim(Sphere(), std::make_shared<ConstantForceController>(Vector6::Zero()),
                   sim::SimulationConfig{0.01, 0.01, 5.0});
  CollectingSink sink(/*fail_after=*/2);
  sim::RunResult r;
  s->RunStreaming({}, 1, &sink, &r, {}, 10);
  EXPECT_EQ(r.status, sim::RunStatus::kStopped);
  EXPECT_NE(r.reason.find("log output failed"), std::string::npos) << r.reason;
  EXPECT_EQ(sink.chunks_, 2);
  EXPECT_LT(r.t_end, 1.0);
}

TEST(SimulatorStreaming, AnInMemoryLogThatCannotFitIsRefusedBeforeTheRun) {
  // 1e12 steps: a log of ~1e12 rows cannot be reserved on any machine; the run refuses with the
  // keys to change instead of dying with bad_alloc.
  sim::SimulationConfig cfg{0.01, 0.01, 1e10};
  auto s = MakeSim(Sphere(), std::make_shared<ConstantForceController>(Vector6::Zero()), cfg);
  try {
    (void)s->Run({}, 1);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("GiB in memory"), std::string::npos) << what;
    EXPECT_NE(what.find("simulation.log_period"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace uvtrack
