// Unit tests of ThrusterActuation (include/uvtrack/actuation/thrusters.hpp).
#include "uvtrack/actuation/thrusters.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "test_utilities/alloc_counter.hpp"
#include "uvtrack/common/error.hpp"
#include "test_utilities/scenario_errors.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::actuation {
namespace {

using Saturation = ThrusterParams::Saturation;
using Dynamics = ThrusterParams::Dynamics;

// BlueROV2 Heavy, 8 x T200: von Benzon et al. (2022), J. Mar. Sci. Eng. 10(12):1898 ([VB22]),
// geometry as reproduced by ViktorNfa/bluerov2_dynamics BlueROV2.py (docs/vehicles/bluerov2_heavy.md
// §2). The directions are given with the 4-digit 0.7071 of the table, so the constructor's
// normalization is exercised. Limits +-30.4 N: the thrust curve F(V) of [VB22] eq. 18 at V = +-1.
ThrusterSpec Thruster(std::string name, Vector3 r, Vector3 e, double f_min, double f_max) {
  ThrusterSpec s;
  s.name = std::move(name);
  s.position = r;
  s.direction = e;
  s.f_min = f_min;
  s.f_max = f_max;
  return s;
}

ThrusterParams BlueRov2Heavy(Saturation sat = Saturation::kClip) {
  const double a = 0.7071;
  ThrusterParams p;
  auto add = [&](const char* name, Vector3 r, Vector3 e) {
    p.thrusters.push_back(Thruster(name, r, e, -30.4, 30.4));
  };
  add("T1", {0.156, 0.111, 0.085}, {a, -a, 0});
  add("T2", {0.156, -0.111, 0.085}, {a, a, 0});
  add("T3", {-0.156, 0.111, 0.085}, {-a, -a, 0});
  add("T4", {-0.156, -0.111, 0.085}, {-a, a, 0});
  add("T5", {0.120, 0.218, 0.0}, {0, 0, -1});
  add("T6", {0.120, -0.218, 0.0}, {0, 0, -1});
  add("T7", {-0.120, 0.218, 0.0}, {0, 0, -1});
  add("T8", {-0.120, -0.218, 0.0}, {0, 0, -1});
  p.saturation = sat;
  return p;
}

// Three surge thrusters on the body x axis: only X is actuated and the weighted allocation has
// the closed form f_i = (1/w_i) / sum_k(1/w_k) * X.
ThrusterParams CollinearSurge(Vector3 f_max, Vector3 weights, Saturation sat = Saturation::kClip) {
  ThrusterParams p;
  for (int i = 0; i < 3; ++i) {
    p.thrusters.push_back(
        Thruster(std::string("S") + std::to_string(i + 1), Vector3(0.1 * i, 0, 0), Vector3::UnitX(), -f_max[i], f_max[i]));
    p.weights.push_back(weights[i]);
  }
  p.saturation = sat;
  return p;
}

std::string ErrorMessage(const ThrusterParams& p) {
  try {
    ThrusterActuation a(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

Vector6 Applied(const ThrusterActuation& a, const ActuationState& s, std::vector<double>* channels = nullptr) {
  Vector6 tau;
  std::vector<double> ch(a.num_thrusters());
  std::vector<double> x(a.num_states() + 1, 0.0), xd(a.num_states() + 1, 0.0);
  a.Evaluate(x.data(), s, Vector6::Zero(), xd.data(), &tau, ch.data());
  if (channels) *channels = ch;
  return tau;
}

TEST(ThrusterActuation, ConfigurationMatrixOfBlueRov2HeavyMatchesReference) {
  const ThrusterActuation a(BlueRov2Heavy());
  // Columns [e_i; r_i x e_i] computed by hand from the geometry above, rows X Y Z K M N, as
  // printed in docs/vehicles/bluerov2_heavy.md §2.
  Eigen::Matrix<double, 6, 8> ref;
  ref << 0.7071, 0.7071, -0.7071, -0.7071, 0, 0, 0, 0,       //
      -0.7071, 0.7071, -0.7071, 0.7071, 0, 0, 0, 0,          //
      0, 0, 0, 0, -1, -1, -1, -1,                            //
      0.0601, -0.0601, 0.0601, -0.0601, -0.218, 0.218, -0.218, 0.218,  //
      0.0601, 0.0601, -0.0601, -0.0601, 0.120, 0.120, -0.120, -0.120,  //
      -0.1888, 0.1888, 0.1888, -0.1888, 0, 0, 0, 0;
  ASSERT_EQ(a.configuration_matrix().cols(), 8);
  // The reference is printed with 4 significant digits: agreement to 1e-3 is what it supports.
  EXPECT_LT((a.configuration_matrix() - ref).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(a.actuated(), DofMask::All());
  EXPECT_EQ(a.num_states(), 0);
  EXPECT_EQ(a.type(), "thrusters");
  ASSERT_EQ(a.channel_names().size(), 8u);
  EXPECT_EQ(a.channel_names()[0], "T1");
  EXPECT_EQ(a.channel_names()[7], "T8");
  // Directions were normalized: each force column is a unit vector.
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(a.configuration_matrix().col(i).head<3>().norm(), 1.0, 1e-15);
}

TEST(ThrusterActuation, DirectionLengthIsIgnored) {
  ThrusterParams p = BlueRov2Heavy();
  ThrusterParams q = p;
  for (auto& t : q.thrusters) t.direction *= 3.7;
  const ThrusterActuation a(p), b(q);
  EXPECT_LT((a.configuration_matrix() - b.configuration_matrix()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(b.params().thrusters[0].direction.norm(), 1.0, 1e-15);
}

TEST(ThrusterActuation, WeightedAllocationHasClosedFormForCollinearThrusters) {
  const Vector3 w(1.0, 2.0, 4.0);
  const ThrusterActuation a(CollinearSurge(Vector3(100, 100, 100), w));
  DofMask only_x;
  only_x.set(0);
  EXPECT_EQ(a.actuated(), only_x);
  ThrusterActuation::ThrustVector f;
  Vector6 tau = Vector6::Zero();
  tau[0] = 14.0;
  tau[1] = 50.0;  // unactuated: ignored
  EXPECT_FALSE(a.Allocate(tau, &f));
  const double sum_inv_w = 1.0 + 0.5 + 0.25;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f[i], (1.0 / w[i]) / sum_inv_w * 14.0, 1e-12);
  // tau_max along X: the first thruster (largest share 4/7) meets 100 N first.
  EXPECT_NEAR(a.tau_max()[0], 100.0 / (1.0 / sum_inv_w), 1e-9);
  EXPECT_NEAR(a.tau_min()[0], -100.0 / (1.0 / sum_inv_w), 1e-9);
  for (int j = 1; j < 6; ++j) {
    EXPECT_EQ(a.tau_max()[j], 0.0);
    EXPECT_EQ(a.tau_min()[j], 0.0);
  }
}

TEST(ThrusterActuation, AllocationIsTheWeightedMinimumNormSolution) {
  ThrusterParams p = BlueRov2Heavy();
  const double weights[8] = {1.0, 2.0, 0.5, 1.5, 3.0, 1.0, 0.7, 1.2};
  p.weights.assign(weights, weights + 8);
  const ThrusterActuation a(p);
  // Independent solution: minimise f^T W f s.t. T f = tau  <=>  f = W^-1/2 (T W^-1/2)^+ tau.
  const Eigen::MatrixXd T = a.configuration_matrix();
  Eigen::VectorXd w_inv_sqrt(8);
  for (int i = 0; i < 8; ++i) w_inv_sqrt[i] = 1.0 / std::sqrt(weights[i]);
  const Eigen::MatrixXd Tw = T * w_inv_sqrt.asDiagonal();
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(Tw);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    Vector6 tau;
    for (int j = 0; j < 6; ++j) tau[j] = u(rng) * (j < 3 ? 5.0 : 0.5);
    ThrusterActuation::ThrustVector f;
    a.Allocate(tau, &f);
    const Eigen::VectorXd f_ref = w_inv_sqrt.asDiagonal() * cod.solve(Eigen::VectorXd(tau));
    EXPECT_LT((Eigen::VectorXd(f) - f_ref).cwiseAbs().maxCoeff(), 1e-9) << "sample " << k;
  }
}

TEST(ThrusterActuation, FeasibleTauIsReproducedExactly) {
  const ThrusterActuation a(BlueRov2Heavy());
  auto state = a.CreateState();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    // A point of the cross-polytope with vertices tau_max_j e_j, tau_min_j e_j, shrunk to 0.9:
    // the documented guarantee is that such a tau is allocated without saturation.
    Vector6 c;
    for (int j = 0; j < 6; ++j) c[j] = u(rng);
    c *= 0.9 / c.cwiseAbs().sum();
    Vector6 tau;
    for (int j = 0; j < 6; ++j) tau[j] = c[j] * (c[j] > 0 ? a.tau_max()[j] : -a.tau_min()[j]);
    a.SetCommand(0.0, tau, Vector6::Zero(), state.get());
    EXPECT_FALSE(state->saturated);
    std::vector<double> f;
    const Vector6 applied = Applied(a, *state, &f);
    EXPECT_LT((applied - tau).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + tau.cwiseAbs().maxCoeff()));
    for (double fi : f) EXPECT_LE(std::abs(fi), 30.4);
  }
}

TEST(ThrusterActuation, PureDofLimitsAreTheSaturationThreshold) {
  const ThrusterActuation a(BlueRov2Heavy());
  const ThrusterActuation scale(BlueRov2Heavy(Saturation::kScale));
  ThrusterActuation::ThrustVector f;
  for (int j = 0; j < 6; ++j) {
    ASSERT_GT(a.tau_max()[j], 0.0);
    ASSERT_LT(a.tau_min()[j], 0.0);
    // Symmetric thrust box: symmetric limits.
    EXPECT_NEAR(a.tau_max()[j], -a.tau_min()[j], 1e-9 * a.tau_max()[j]);
    Vector6 tau = Vector6::Zero();
    tau[j] = a.tau_max()[j] * (1.0 - 1e-9);
    EXPECT_FALSE(a.Allocate(tau, &f)) << kDofNames[j];
    EXPECT_NEAR(f.cwiseAbs().maxCoeff(), 30.4, 1e-6) << kDofNames[j];  // one thruster at its limit
    tau[j] = a.tau_max()[j] * 1.01;
    EXPECT_TRUE(a.Allocate(tau, &f)) << kDofNames[j];
    // With scale saturation a pure command beyond the limit is applied as exactly the limit.
    tau[j] = -3.0 * a.tau_max()[j];
    EXPECT_TRUE(scale.Allocate(tau, &f));
    Vector6 expected = Vector6::Zero();
    expected[j] = scale.tau_min()[j];
    EXPECT_LT((scale.configuration_matrix() * f - expected).cwiseAbs().maxCoeff(), 1e-9) << kDofNames[j];
  }
  // Closed forms. Surge: the four horizontal thrusters share X equally, |f| = X / (4 cos45), and
  // the verticals only cancel the resulting pitch moment with smaller thrusts, so the horizontals
  // saturate first: X_max = 4 * 30.4 * cos45. Heave: four verticals, Z_max = 4 * 30.4. Yaw: the
  // horizontals with lever arm (0.156 + 0.111) cos45 each: N_max = 4 * 30.4 * 0.267 cos45.
  const double c45 = std::sqrt(0.5);
  EXPECT_NEAR(a.tau_max()[0], 4 * 30.4 * c45, 1e-9);
  EXPECT_NEAR(a.tau_max()[2], 4 * 30.4, 1e-9);
  EXPECT_NEAR(a.tau_max()[5], 4 * 30.4 * 0.267 * c45, 1e-9);
}

TEST(ThrusterActuation, ClipClampsEachThrusterAndScaleKeepsTheDirection) {
  const ThrusterActuation clip(BlueRov2Heavy(Saturation::kClip));
  const ThrusterActuation scale(BlueRov2Heavy(Saturation::kScale));
  Vector6 tau;
  tau << 150.0, 60.0, -40.0, 2.0, -3.0, 12.0;  // far outside what 8 x 30.4 N can allocate

  const ThrusterActuation::ThrustVector f_unc = clip.allocation_matrix() * tau;
  ASSERT_GT(f_unc.cwiseAbs().maxCoeff(), 30.4);

  auto s_clip = clip.CreateState();
  clip.SetCommand(0.0, tau, Vector6::Zero(), s_clip.get());
  EXPECT_TRUE(s_clip->saturated);
  std::vector<double> f_clip;
  const Vector6 applied_clip = Applied(clip, *s_clip, &f_clip);
  for (int i = 0; i < 8; ++i) EXPECT_DOUBLE_EQ(f_clip[i], std::clamp(f_unc[i], -30.4, 30.4));

  auto s_scale = scale.CreateState();
  scale.SetCommand(0.0, tau, Vector6::Zero(), s_scale.get());
  EXPECT_TRUE(s_scale->saturated);
  std::vector<double> f_scale;
  const Vector6 applied_scale = Applied(scale, *s_scale, &f_scale);
  // Worst thruster just meets its limit; every thrust is the same fraction s of the unconstrained one.
  const double s = 30.4 / f_unc.cwiseAbs().maxCoeff();
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(f_scale[i], s * f_unc[i], 1e-12);
  EXPECT_NEAR(Eigen::Map<const Eigen::VectorXd>(f_scale.data(), 8).cwiseAbs().maxCoeff(), 30.4, 1e-12);
  // Applied tau = s * tau: the direction of tau is kept exactly.
  EXPECT_LT((applied_scale - s * tau).cwiseAbs().maxCoeff(), 1e-10);
  const double cos_scale = applied_scale.dot(tau) / (applied_scale.norm() * tau.norm());
  const double cos_clip = applied_clip.dot(tau) / (applied_clip.norm() * tau.norm());
  EXPECT_NEAR(cos_scale, 1.0, 1e-12);
  // Clipping the thrusters independently turns the applied force away from tau in this case.
  EXPECT_LT(cos_clip, 1.0 - 1e-3);
}

TEST(ThrusterActuation, RedistributionRecoversTauThatClipAndScaleMiss) {
  // Three surge thrusters, the first two weak (10 N) and the third strong (100 N), equal weights.
  // X = 90 N: pseudo-inverse asks 30 N from each. clip -> 10 + 10 + 30 = 50 N; scale -> s = 1/3,
  // 30 N; redistribute fixes the weak pair at 10 N and gives the remaining 70 N to the third.
  const Vector3 f_max(10, 10, 100), w(1, 1, 1);
  Vector6 tau = Vector6::Zero();
  tau[0] = 90.0;
  ThrusterActuation::ThrustVector f;
  const ThrusterActuation clip(CollinearSurge(f_max, w, Saturation::kClip));
  EXPECT_TRUE(clip.Allocate(tau, &f));
  EXPECT_NEAR(f.sum(), 50.0, 1e-12);
  const ThrusterActuation scale(CollinearSurge(f_max, w, Saturation::kScale));
  EXPECT_TRUE(scale.Allocate(tau, &f));
  EXPECT_NEAR(f.sum(), 30.0, 1e-12);
  const ThrusterActuation redis(CollinearSurge(f_max, w, Saturation::kRedistribute));
  EXPECT_TRUE(redis.Allocate(tau, &f));
  EXPECT_NEAR(f[0], 10.0, 1e-12);
  EXPECT_NEAR(f[1], 10.0, 1e-12);
  EXPECT_NEAR(f[2], 70.0, 1e-12);
  // Beyond the total capacity (120 N) it saturates everything at the limit.
  tau[0] = 500.0;
  EXPECT_TRUE(redis.Allocate(tau, &f));
  EXPECT_NEAR(f.sum(), 120.0, 1e-12);
}

TEST(ThrusterActuation, RedistributionOnBlueRov2CompensatesTheClippedThrusters) {
  const ThrusterActuation clip(BlueRov2Heavy(Saturation::kClip));
  const ThrusterActuation redis(BlueRov2Heavy(Saturation::kRedistribute));
  // Pure surge 20 % beyond the pure-DOF limit. The four horizontal thrusters (which carry X and,
  // through their 8.5 cm z offset, a pitch moment) saturate. Clipping leaves the vertical thrusters
  // cancelling the pitch moment of the *unclipped* horizontals, so a pitch error remains;
  // redistribution re-allocates the residual over the free verticals (they span Z, K, M), so the
  // only error left is the surge deficit that no thruster can supply.
  Vector6 tau = Vector6::Zero();
  tau[0] = 1.2 * clip.tau_max()[0];
  ThrusterActuation::ThrustVector f_c, f_r;
  EXPECT_TRUE(clip.Allocate(tau, &f_c));
  EXPECT_TRUE(redis.Allocate(tau, &f_r));
  EXPECT_LE(f_r.cwiseAbs().maxCoeff(), 30.4);
  const Vector6 err_clip = clip.configuration_matrix() * f_c - tau;
  const Vector6 err_redis = redis.configuration_matrix() * f_r - tau;
  EXPECT_GT(std::abs(err_clip[4]), 1e-3) << err_clip.transpose();
  EXPECT_LT(err_redis.tail<5>().cwiseAbs().maxCoeff(), 1e-9) << err_redis.transpose();
  EXPECT_LE(std::abs(err_redis[0]), std::abs(err_clip[0]) + 1e-9);
}

TEST(ThrusterActuation, DeadbandZeroesSmallThrusts) {
  ThrusterParams p = CollinearSurge(Vector3(100, 100, 100), Vector3(1, 1, 1));
  p.deadband = 1.0;
  const ThrusterActuation a(p);
  ThrusterActuation::ThrustVector f;
  Vector6 tau = Vector6::Zero();
  tau[0] = 2.7;  // 0.9 N each, inside the deadband
  EXPECT_FALSE(a.Allocate(tau, &f));
  EXPECT_EQ(f.cwiseAbs().maxCoeff(), 0.0);
  tau[0] = 3.3;  // 1.1 N each, outside
  a.Allocate(tau, &f);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f[i], 1.1, 1e-12);
  tau[0] = -3.3;
  a.Allocate(tau, &f);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f[i], -1.1, 1e-12);
}

TEST(ThrusterActuation, FirstOrderDynamicsHaveTheGivenTimeConstant) {
  ThrusterParams p = CollinearSurge(Vector3(100, 100, 100), Vector3(1, 1, 1));
  p.dynamics = Dynamics::kFirstOrder;
  p.time_constant = 0.2;
  const ThrusterActuation a(p);
  ASSERT_EQ(a.num_states(), 3);
  auto state = a.CreateState();
  Eigen::VectorXd x(3);
  a.InitialStates(x.data());
  EXPECT_EQ(x.cwiseAbs().maxCoeff(), 0.0);

  Vector6 tau = Vector6::Zero();
  tau[0] = 30.0;  // step: 10 N per thruster
  a.SetCommand(0.0, tau, Vector6::Zero(), state.get());
  auto f = [&](const Eigen::VectorXd& xs, Eigen::VectorXd* xd, Vector6* tau_out, double* ch) {
    a.Evaluate(xs.data(), *state, Vector6::Zero(), xd->data(), tau_out, ch);
  };
  // Classic RK4 with h = T/1000 (global error ~ (h/T)^4: far below the 1e-9 tolerance).
  const double h = p.time_constant / 1000.0;
  Eigen::VectorXd k1(3), k2(3), k3(3), k4(3);
  Vector6 tau_out;
  for (int step = 0; step < 1000; ++step) {
    f(x, &k1, &tau_out, nullptr);
    f(x + 0.5 * h * k1, &k2, &tau_out, nullptr);
    f(x + 0.5 * h * k2, &k3, &tau_out, nullptr);
    f(x + h * k3, &k4, &tau_out, nullptr);
    x += (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  // After one time constant: 1 - e^-1 of the step.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(x[i], 10.0 * (1.0 - std::exp(-1.0)), 1e-9);
  // The applied force and channels are the states.
  double ch[3];
  Eigen::VectorXd xd(3);
  f(x, &xd, &tau_out, ch);
  EXPECT_NEAR(tau_out[0], x.sum(), 1e-12);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(ch[i], x[i]);
    EXPECT_NEAR(xd[i], (10.0 - x[i]) / 0.2, 1e-12);
  }
  // Without dynamics there are no states and the command is applied at once.
  const ThrusterActuation none(CollinearSurge(Vector3(100, 100, 100), Vector3(1, 1, 1)));
  EXPECT_EQ(none.num_states(), 0);
}

TEST(ThrusterActuation, UnderactuatedLayoutActuatesOnlyTheReachedDofs) {
  // Two surge thrusters at y = +-0.2 m and one vertical thruster at the origin: X, Z and N.
  ThrusterParams p;
  p.thrusters.push_back(Thruster("port", {0, -0.2, 0}, {1, 0, 0}, -50, 50));
  p.thrusters.push_back(Thruster("stbd", {0, 0.2, 0}, {1, 0, 0}, -50, 50));
  p.thrusters.push_back(Thruster("vert", {0, 0, 0}, {0, 0, 1}, -50, 50));
  const ThrusterActuation a(p);
  DofMask expected;
  expected.set(0);
  expected.set(2);
  expected.set(5);
  EXPECT_EQ(a.actuated(), expected);
  auto s = a.CreateState();
  Vector6 tau;
  tau << 20.0, 30.0, -10.0, 5.0, 5.0, 4.0;
  a.SetCommand(0.0, tau, Vector6::Zero(), s.get());
  std::vector<double> f;
  const Vector6 applied = Applied(a, *s, &f);
  // Square T_a: unique solution. N = 0.2 (f_port - f_stbd), X = f_port + f_stbd.
  EXPECT_NEAR(f[0], 0.5 * (20.0 + 4.0 / 0.2), 1e-12);
  EXPECT_NEAR(f[1], 0.5 * (20.0 - 4.0 / 0.2), 1e-12);
  EXPECT_NEAR(f[2], -10.0, 1e-12);
  EXPECT_NEAR(applied[0], 20.0, 1e-12);
  EXPECT_NEAR(applied[2], -10.0, 1e-12);
  EXPECT_NEAR(applied[5], 4.0, 1e-12);
  EXPECT_EQ(applied[1], 0.0);
  EXPECT_EQ(applied[3], 0.0);
  EXPECT_EQ(applied[4], 0.0);
}

TEST(ThrusterActuation, NonFiniteCommandHoldsZeroThrust) {
  const ThrusterActuation a(BlueRov2Heavy());
  auto s = a.CreateState();
  Vector6 tau = Vector6::Constant(5.0);
  tau[3] = std::numeric_limits<double>::quiet_NaN();
  a.SetCommand(0.0, tau, Vector6::Zero(), s.get());
  EXPECT_TRUE(s->saturated);
  EXPECT_EQ(Applied(a, *s).cwiseAbs().maxCoeff(), 0.0);
}

TEST(ThrusterActuation, RankDeficientGeometryThrows) {
  // Two identical thrusters: rows X and N are non-zero, but both columns are equal (rank 1 < 2).
  ThrusterParams twins;
  twins.thrusters.push_back(Thruster("A", {0, 0.1, 0}, {1, 0, 0}, -10, 10));
  twins.thrusters.push_back(Thruster("B", {0, 0.1, 0}, {1, 0, 0}, -10, 10));
  const std::string m1 = ErrorMessage(twins);
  EXPECT_NE(m1.find("rank 1 < 2"), std::string::npos) << m1;
  EXPECT_NE(m1.find("X (surge)"), std::string::npos) << m1;
  // The four horizontal thrusters of the BlueROV2 Heavy alone: their common z offset
  // z = 0.085 m gives non-zero K and M rows, but for directions in the xy plane r x e has
  // K = -z e_y and M = z e_x, so those rows are multiples of the Y and X rows: rank 3 < 5.
  ThrusterParams horizontal = BlueRov2Heavy();
  horizontal.thrusters.resize(4);
  const std::string m2 = ErrorMessage(horizontal);
  EXPECT_NE(m2.find("rank 3 < 5"), std::string::npos) << m2;
}

TEST(ThrusterActuation, InvalidParametersThrowWithAMessageThatSaysWhatToChange) {
  struct Case {
    const char* what;
    void (*edit)(ThrusterParams*);
    const char* expect;
  };
  const Case cases[] = {
      {"no thrusters", [](ThrusterParams* p) { p->thrusters.clear(); }, "at least one"},
      {"too many", [](ThrusterParams* p) { p->thrusters.resize(kMaxThrusters + 1, p->thrusters[0]); }, "at most 16"},
      {"zero direction", [](ThrusterParams* p) { p->thrusters[2].direction.setZero(); }, "thrusters[2].direction: direction must be a non-zero vector (it is zero for thruster 'T3')"},
      {"inverted limits",
       [](ThrusterParams* p) {
         p->thrusters[0].f_min = 10;
         p->thrusters[0].f_max = -10;
       },
       "thrusters[0]: inverted thrust limits: min must be < max"},
      {"box without zero", [](ThrusterParams* p) { p->thrusters[1].f_min = 2; }, "must contain zero"},
      {"weight",
       [](ThrusterParams* p) {
         p->weights.assign(8, 1.0);
         p->weights[1] = 0;
       },
       "weights[1]: the allocation weight of thruster 'T2' must be a positive"},
      {"weights count", [](ThrusterParams* p) { p->weights = {1.0, 2.0}; }, "weights: expected one weight per thruster (8), got 2"},
      {"negative deadband", [](ThrusterParams* p) { p->deadband = -1; }, "deadband must be >= 0"},
      {"huge deadband", [](ThrusterParams* p) { p->deadband = 31; }, "reduce the deadband"},
      {"first order without T",
       [](ThrusterParams* p) {
         p->dynamics = Dynamics::kFirstOrder;
         p->time_constant = 0;
       },
       "time_constant > 0"},
      {"duplicate name", [](ThrusterParams* p) { p->thrusters[3].name = "T1"; }, "used twice"},
      {"empty name", [](ThrusterParams* p) { p->thrusters[3].name = ""; }, "non-empty name"},
      {"infinite limit",
       [](ThrusterParams* p) { p->thrusters[3].f_max = std::numeric_limits<double>::infinity(); }, "finite"},
  };
  for (const Case& c : cases) {
    ThrusterParams p = BlueRov2Heavy();
    c.edit(&p);
    const std::string msg = ErrorMessage(p);
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.what << ": got '" << msg << "'";
  }
  // The unmodified layout is valid, with every dynamics/saturation option.
  for (Saturation s : {Saturation::kClip, Saturation::kScale, Saturation::kRedistribute}) {
    ThrusterParams p = BlueRov2Heavy(s);
    p.dynamics = Dynamics::kFirstOrder;
    p.time_constant = 0.076;
    EXPECT_EQ(ErrorMessage(p), "");
  }
}

TEST(ThrusterActuation, OptionNamesMatchTheConfigurationSchema) {
  EXPECT_EQ(ToString(Saturation::kClip), "clip");
  EXPECT_EQ(ToString(Saturation::kScale), "scale");
  EXPECT_EQ(ToString(Saturation::kRedistribute), "redistribute");
  EXPECT_EQ(ToString(Dynamics::kNone), "none");
  EXPECT_EQ(ToString(Dynamics::kFirstOrder), "first_order");
  EXPECT_EQ(ToString(Dynamics::kPropellerSpeed), "propeller_speed");
}

// ---------------------------------------------------------------------------------------------
// Propeller-speed dynamics and reversal stiction (seed 000 §III-A, Fig. 3).

// One surge thruster at the origin: T = e_X, so the allocated thrust equals the commanded X.
ThrusterParams OneSurgeThruster(Dynamics d, double k, double T, double reversal) {
  ThrusterParams p;
  p.thrusters.push_back(Thruster("S", Vector3::Zero(), Vector3::UnitX(), -100.0, 100.0));
  p.dynamics = d;
  p.time_constant = T;
  p.thrust_coefficient = k;
  p.reversal_threshold = reversal;
  return p;
}

Vector6 SurgeCommand(double X) {
  Vector6 tau = Vector6::Zero();
  tau[0] = X;
  return tau;
}

// Integrates the actuator states over [0, duration] with classic RK4 (step h) under the held command.
void IntegrateActuator(const ThrusterActuation& a, const ActuationState& s, double duration, double h,
                       Eigen::VectorXd* x) {
  const int n = a.num_states();
  Eigen::VectorXd k1(n), k2(n), k3(n), k4(n);
  Vector6 tau;
  auto f = [&](const Eigen::VectorXd& xs, Eigen::VectorXd* xd) {
    a.Evaluate(xs.data(), s, Vector6::Zero(), xd->data(), &tau, nullptr);
  };
  const long steps = std::lround(duration / h);
  for (long k = 0; k < steps; ++k) {
    f(*x, &k1);
    f(*x + 0.5 * h * k1, &k2);
    f(*x + 0.5 * h * k2, &k3);
    f(*x + h * k3, &k4);
    *x += (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
  }
}

/// Applied thrust and the two channels (applied, command) of thruster 0.
struct Out1 {
  double applied, channel, command;
};
Out1 Output(const ThrusterActuation& a, const ActuationState& s, const Eigen::VectorXd& x) {
  Vector6 tau;
  std::vector<double> ch(a.channel_names().size());
  Eigen::VectorXd xd(std::max(1, a.num_states()));
  a.Evaluate(x.data(), s, Vector6::Zero(), xd.data(), &tau, ch.data());
  return {tau[0], ch[0], ch.size() > 1 ? ch[1] : std::numeric_limits<double>::quiet_NaN()};
}

TEST(ThrusterPropeller, ReversalGateFollowsTheDocumentedRules) {
  int d = 0;
  // From rest: below the threshold nothing happens, at the threshold the thruster engages.
  EXPECT_EQ(ThrusterActuation::ReversalGate(4.99, 5.0, &d), 0.0);
  EXPECT_EQ(d, 0);
  EXPECT_EQ(ThrusterActuation::ReversalGate(-4.99, 5.0, &d), 0.0);
  EXPECT_EQ(d, 0);
  EXPECT_EQ(ThrusterActuation::ReversalGate(5.0, 5.0, &d), 5.0);
  EXPECT_EQ(d, 1);
  // Engaged: the same direction passes any size, zero keeps the direction.
  EXPECT_EQ(ThrusterActuation::ReversalGate(0.5, 5.0, &d), 0.5);
  EXPECT_EQ(ThrusterActuation::ReversalGate(0.0, 5.0, &d), 0.0);
  EXPECT_EQ(d, 1);
  EXPECT_EQ(ThrusterActuation::ReversalGate(0.1, 5.0, &d), 0.1);
  // A small reverse command disengages (stuck at zero), a large one reverses at once.
  EXPECT_EQ(ThrusterActuation::ReversalGate(-1.0, 5.0, &d), 0.0);
  EXPECT_EQ(d, 0);
  EXPECT_EQ(ThrusterActuation::ReversalGate(1.0, 5.0, &d), 0.0);  // stuck also for the old direction
  EXPECT_EQ(ThrusterActuation::ReversalGate(-7.0, 5.0, &d), -7.0);
  EXPECT_EQ(d, -1);
  EXPECT_EQ(ThrusterActuation::ReversalGate(6.0, 5.0, &d), 6.0);
  EXPECT_EQ(d, 1);
  // Threshold 0: the gate is transparent.
  int d0 = 0;
  for (double c : {0.0, 1e-12, -3.0, 2.0, -1e-9}) EXPECT_EQ(ThrusterActuation::ReversalGate(c, 0.0, &d0), c);
}

TEST(ThrusterPropeller, ReversalKeepsTheOutputAtZeroUntilTheCommandReachesTheThreshold) {
  // Ideal (no dynamics) thruster with the paper's 5 N threshold: the applied thrust equals the
  // command exactly, except after a sign change while |command| < 5 N, where it is exactly 0.
  const ThrusterActuation a(OneSurgeThruster(Dynamics::kNone, 0.0, 0.0, 5.0));
  ASSERT_TRUE(a.has_reversal_gate());
  ASSERT_EQ(a.channel_names(), (std::vector<std::string>{"S", "S.cmd"}));
  auto s = a.CreateState();
  Eigen::VectorXd x(1);
  // A triangle wave 20 N -> -20 N -> 20 N in 0.1 N steps (the paper's pitch thrusters oscillate).
  std::vector<double> cmd;
  for (int k = 0; k <= 400; ++k) cmd.push_back((200 - k) / 10.0);  // exact at 5 N and 0 N
  for (int k = 1; k <= 400; ++k) cmd.push_back((k - 200) / 10.0);
  int zero_held = 0;
  bool engaged = false;  // expected direction state from rest
  int dir = 0;
  for (double c : cmd) {
    a.SetCommand(0.0, SurgeCommand(c), Vector6::Zero(), s.get());
    const Out1 o = Output(a, *s, x);
    EXPECT_EQ(o.command, c);
    EXPECT_EQ(o.channel, o.applied);
    // Independent expectation: direction engages at |c| >= 5 with the sign of c; an opposite-sign
    // command below 5 N releases it.
    const int sc = c > 0 ? 1 : (c < 0 ? -1 : 0);
    if (dir == 0 && sc != 0 && std::abs(c) >= 5.0) dir = sc;
    else if (dir != 0 && sc == -dir) dir = std::abs(c) >= 5.0 ? sc : 0;
    engaged = dir != 0;
    const double expected = engaged ? c : 0.0;
    EXPECT_EQ(o.applied, expected) << "command " << c;
    if (!engaged && c != 0.0) ++zero_held;
  }
  // Each reversal (20 -> -20 and -20 -> 20) holds zero for the 49 commands with 0 < |c| < 5 N
  // (0.1 .. 4.9 N); the start from rest at 20 N engages at once.
  EXPECT_EQ(zero_held, 2 * 49);
}

TEST(ThrusterPropeller, PropellerSpeedFollowsTheSquaredLagAndSettlesOnTheCommand) {
  // omega(t) = omega_c (1 - e^-t/T) for a step from rest, so f = k omega^2 = F (1 - e^-t/T)^2.
  const double k = 0.011, T = 0.1, F = 40.0;
  const ThrusterActuation a(OneSurgeThruster(Dynamics::kPropellerSpeed, k, T, 0.0));
  ASSERT_EQ(a.num_states(), 1);
  EXPECT_EQ(a.channel_names(), (std::vector<std::string>{"S", "S.cmd"}));
  auto s = a.CreateState();
  Eigen::VectorXd x(1);
  a.InitialStates(x.data());
  EXPECT_EQ(x[0], 0.0);
  a.SetCommand(0.0, SurgeCommand(F), Vector6::Zero(), s.get());
  EXPECT_EQ(Output(a, *s, x).applied, 0.0);  // at rest: no thrust yet
  IntegrateActuator(a, *s, T, T / 1000.0, &x);
  const double w_c = std::sqrt(F / k);
  EXPECT_NEAR(x[0], w_c * (1.0 - std::exp(-1.0)), 1e-9 * w_c);
  EXPECT_NEAR(Output(a, *s, x).applied, F * std::pow(1.0 - std::exp(-1.0), 2), 1e-9 * F);
  // Steady state (40 T more: e^-40): the applied thrust equals the command, f = k w|w|.
  IntegrateActuator(a, *s, 40 * T, T / 100.0, &x);
  Out1 o = Output(a, *s, x);
  EXPECT_NEAR(o.applied, F, 1e-9 * F);
  EXPECT_EQ(o.applied, k * x[0] * std::abs(x[0]));
  EXPECT_EQ(o.command, F);
  // Reverse command: the propeller turns the other way and f = k w|w| < 0 settles on it.
  a.SetCommand(0.0, SurgeCommand(-25.0), Vector6::Zero(), s.get());
  IntegrateActuator(a, *s, 40 * T, T / 100.0, &x);
  o = Output(a, *s, x);
  EXPECT_LT(x[0], 0.0);
  EXPECT_NEAR(o.applied, -25.0, 1e-9 * 25.0);
  EXPECT_EQ(o.applied, k * x[0] * std::abs(x[0]));
}

TEST(ThrusterPropeller, ReversalWithPropellerDynamicsProducesNoReverseThrustBelowTheThreshold) {
  // Fig. 3 of seed 000: the command sweeps from +20 N through zero to -20 N (10 N/s, controller
  // at 100 Hz). While the reversed command is below 5 N the propeller only spins down: the thrust
  // never becomes negative and decays to zero; once |command| >= 5 N it tracks k w|w| -> command.
  const double k = 0.011, T = 0.1, h_c = 0.01;
  const ThrusterActuation a(OneSurgeThruster(Dynamics::kPropellerSpeed, k, T, 5.0));
  auto s = a.CreateState();
  Eigen::VectorXd x(1);
  a.InitialStates(x.data());
  a.SetCommand(0.0, SurgeCommand(20.0), Vector6::Zero(), s.get());
  IntegrateActuator(a, *s, 40 * T, h_c / 4, &x);
  ASSERT_NEAR(Output(a, *s, x).applied, 20.0, 1e-9 * 20);
  double f_at_crossing = 0.0, f_at_release = 0.0;
  bool released = false;
  for (int k_s = 1; k_s <= 400; ++k_s) {
    const double c = (200 - k_s) / 10.0;
    a.SetCommand(k_s * h_c, SurgeCommand(c), Vector6::Zero(), s.get());
    IntegrateActuator(a, *s, h_c, h_c / 4, &x);
    const double f = Output(a, *s, x).applied;
    if (std::abs(c) < 1e-9) f_at_crossing = f;
    if (c < 0.0 && c > -5.0 + 1e-9) {
      EXPECT_GE(f, 0.0) << "no reverse thrust before the threshold, command " << c;
      EXPECT_LE(f, f_at_crossing + 1e-12) << "spinning down, command " << c;
      EXPECT_GE(x[0], 0.0);
      f_at_release = f;
    }
    if (c <= -5.0 - 1e-9) released = true;
  }
  ASSERT_TRUE(released);
  // From the zero command at the crossing to the last stuck command (-4.9 N) the target speed is
  // 0 for 49 samples (0.49 s): w = w_0 e^-t/T, so f = k w^2 = f_0 e^-2t/T = f_0 e^-9.8.
  ASSERT_GT(f_at_crossing, 0.0);
  EXPECT_NEAR(f_at_release, f_at_crossing * std::exp(-2.0 * 0.49 / T), 1e-6 * f_at_crossing);
  // Held at -20 N: settles on the command with f = k w|w|.
  IntegrateActuator(a, *s, 40 * T, h_c / 4, &x);
  const Out1 o = Output(a, *s, x);
  EXPECT_NEAR(o.applied, -20.0, 1e-9 * 20);
  EXPECT_EQ(o.applied, k * x[0] * std::abs(x[0]));
  EXPECT_EQ(o.command, -20.0);
}

TEST(ThrusterPropeller, PerThrusterCoefficientAndThresholdOverrideTheDefaults) {
  ThrusterParams p = CollinearSurge(Vector3(100, 100, 100), Vector3(1, 1, 1));
  p.dynamics = Dynamics::kPropellerSpeed;
  p.time_constant = 0.05;
  p.thrust_coefficient = 0.02;
  p.reversal_threshold = 5.0;
  p.thrusters[1].thrust_coefficient = 0.005;  // the others keep the actuation-wide 0.02
  p.thrusters[2].reversal_threshold = 0.0;     // the others keep the actuation-wide 5 N
  const ThrusterActuation a(p);
  EXPECT_EQ(a.thrust_coefficient(0), 0.02);
  EXPECT_EQ(a.thrust_coefficient(1), 0.005);
  EXPECT_EQ(a.reversal_threshold(0), 5.0);
  EXPECT_EQ(a.reversal_threshold(2), 0.0);
  // X = 9 N -> 3 N per thruster: below 5 N the first two stay at rest, the third tracks it.
  auto s = a.CreateState();
  Eigen::VectorXd x(3);
  a.InitialStates(x.data());
  a.SetCommand(0.0, SurgeCommand(9.0), Vector6::Zero(), s.get());
  IntegrateActuator(a, *s, 2.0, 0.005, &x);
  double ch[6];
  Vector6 tau;
  Eigen::VectorXd xd(3);
  a.Evaluate(x.data(), *s, Vector6::Zero(), xd.data(), &tau, ch);
  EXPECT_EQ(ch[0], 0.0);
  EXPECT_EQ(ch[1], 0.0);
  EXPECT_NEAR(ch[2], 3.0, 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(ch[3 + i], 3.0, 1e-12);  // the commands
  // The propeller speeds of the engaged thruster: w = sqrt(f / k).
  EXPECT_NEAR(x[2], std::sqrt(3.0 / 0.02), 1e-9);
}

TEST(ThrusterPropeller, SetCommandAndEvaluateDoNotAllocate) {
  ThrusterParams p = BlueRov2Heavy(Saturation::kRedistribute);
  p.dynamics = Dynamics::kPropellerSpeed;
  p.time_constant = 0.05;
  p.thrust_coefficient = 0.003;
  p.reversal_threshold = 5.0;
  const ThrusterActuation a(p);
  auto s = a.CreateState();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(a.num_states()), xd(a.num_states());
  std::vector<double> ch(a.channel_names().size());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-80.0, 80.0);
  std::vector<Vector6> cmds(300);
  for (auto& c : cmds) {
    for (int j = 0; j < 6; ++j) c[j] = u(rng);
  }
  Vector6 tau;
  double sum = 0.0;
  std::uint64_t count = 0;
  {
    uvtrack::testing::AllocationGuard guard;
    for (const auto& c : cmds) {
      a.SetCommand(0.0, c, Vector6::Zero(), s.get());
      for (int sub = 0; sub < 4; ++sub) {
        a.Evaluate(x.data(), *s, Vector6::Zero(), xd.data(), &tau, ch.data());
        for (int i = 0; i < x.size(); ++i) x[i] += 0.0025 * xd[i];  // explicit Euler: no temporaries
        sum += tau.sum();
      }
    }
    count = guard.count();
  }
  EXPECT_EQ(count, 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(ThrusterPropeller, BadParametersThrowWithAMessageThatSaysWhatToChange) {
  auto msg = [](ThrusterParams p) { return ErrorMessage(p); };
  EXPECT_NE(msg(OneSurgeThruster(Dynamics::kPropellerSpeed, 0.0, 0.1, 0.0)).find("thrust_coefficient: propeller_speed dynamics need thrust_coefficient > 0"),
            std::string::npos);
  EXPECT_NE(msg(OneSurgeThruster(Dynamics::kPropellerSpeed, 0.01, 0.0, 0.0)).find("propeller_speed dynamics need "
                                                                                 "time_constant > 0 s"),
            std::string::npos);
  EXPECT_NE(msg(OneSurgeThruster(Dynamics::kNone, 0.0, 0.0, -1.0)).find("reversal_threshold: the reversal threshold must be >= 0 N"),
            std::string::npos);
  EXPECT_NE(msg(OneSurgeThruster(Dynamics::kNone, 0.0, 0.0, 150.0)).find("could never start"), std::string::npos);
  EXPECT_NE(msg(OneSurgeThruster(Dynamics::kNone, -1.0, 0.0, 0.0)).find("thrust_coefficient must be a finite number"),
            std::string::npos);
  ThrusterParams p = OneSurgeThruster(Dynamics::kPropellerSpeed, 0.01, 0.1, 0.0);
  p.thrusters[0].thrust_coefficient = -0.5;
  EXPECT_NE(msg(p).find("thrusters[0].thrust_coefficient: the thrust coefficient k (f = k w|w|) must be > 0"),
            std::string::npos)
      << msg(p);
  p = OneSurgeThruster(Dynamics::kPropellerSpeed, 0.0, 0.1, 0.0);
  p.thrusters[0].thrust_coefficient = 0.01;  // per-thruster k alone is enough
  EXPECT_EQ(msg(p), "");
  p.thrusters[0].reversal_threshold = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(msg(p).find("thrusters[0].reversal_threshold: the reversal threshold must be >= 0 N"), std::string::npos)
      << msg(p);
  // The existing behaviour is untouched: no gate, no extra channels, no states.
  const ThrusterActuation plain(OneSurgeThruster(Dynamics::kNone, 0.0, 0.0, 0.0));
  EXPECT_FALSE(plain.has_command_channels());
  EXPECT_EQ(plain.channel_names(), (std::vector<std::string>{"S"}));
}

// ---- scenario wiring: the JHU ROV layout file and the strict keys ----

const char* kJhuScenario = R"(
name: jhu_thrusters
vehicle: jhu_rov
actuation_file: jhu_rov_thrusters
reference: {trajectory: {type: constant, position: [0, 0, 0]}}
controllers: [{name: hold, type: pid, kp: [1, 1, 1, 1, 1, 1]}]
simulation: {dt: 0.01, duration: 1}
)";

scenario::Scenario LoadScenario(const std::string& text, const std::vector<std::string>& sets = {}) {
  return scenario::Scenario::FromText(text, "test.yaml", ".", sets);
}

TEST(ThrusterScenario, JhuRovLayoutHasFullAuthorityAndTwoPitchThrusters) {
  const scenario::Scenario s = LoadScenario(kJhuScenario);
  const scenario::RunSetup r = s.Build(0);
  const auto* a = dynamic_cast<const ThrusterActuation*>(&r.simulator->plant().actuation());
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->num_thrusters(), 6);
  EXPECT_EQ(a->actuated().count(), 6);  // full 6-DOF authority (the constructor checked rank 6)
  const auto& T = a->configuration_matrix();
  int pitch = 0;
  for (int i = 0; i < 6; ++i) pitch += std::abs(T(4, i)) > 1e-12 ? 1 : 0;
  EXPECT_EQ(pitch, 2) << "seed 000 Sec. III-C: 'the two thrusters actuating vehicle pitch'";
  EXPECT_EQ(a->params().dynamics, Dynamics::kNone);  // shipped as ideal thrusters
  EXPECT_FALSE(a->has_reversal_gate());
  // The resolved scenario writes the effective actuation inline and runs again.
  const std::string resolved = s.ResolvedYaml();
  EXPECT_EQ(resolved.find("\nactuation_file:"), std::string::npos);
  EXPECT_NE(resolved.find("\nactuation:\n  type: thrusters"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("vert_fore"), std::string::npos);
  EXPECT_EQ(LoadScenario(resolved).ResolvedYaml(), resolved);
}

TEST(ThrusterScenario, ActuationOverridesSelectTheRealThrusters) {
  const std::string text = std::string(kJhuScenario) +
                           "actuation_overrides: {dynamics: propeller_speed, reversal_threshold: 5.0}\n";
  const scenario::Scenario s = LoadScenario(text);
  const auto r = s.Build(0);
  const auto* a = dynamic_cast<const ThrusterActuation*>(&r.simulator->plant().actuation());
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->params().dynamics, Dynamics::kPropellerSpeed);
  EXPECT_EQ(a->num_states(), 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(a->reversal_threshold(i), 5.0);
    EXPECT_EQ(a->thrust_coefficient(i), 0.011);
  }
  // The run logs the applied thrust and the command of each thruster.
  const auto run = r.simulator->Run(r.initial_state, r.seed);
  EXPECT_TRUE(run.log.has("act.vert_fore"));
  EXPECT_TRUE(run.log.has("act.vert_fore.cmd"));
  // --set reaches the overrides (ideal vs real from one file).
  const auto ideal = LoadScenario(text, {"actuation_overrides.dynamics=none"}).Build(0);
  EXPECT_EQ(dynamic_cast<const ThrusterActuation&>(ideal.simulator->plant().actuation()).params().dynamics,
            Dynamics::kNone);
}

TEST(ThrusterScenario, BadThrusterKeysAreRejectedWithTheKeyPath) {
  const std::string base = kJhuScenario;
  EXPECT_NE(uvtrack::testing::ScenarioLoadError(base + "actuation_overrides: {dynamics: propeller}\n").find("unknown dynamics 'propeller'; "
                                                                                   "use none, first_order, "
                                                                                   "propeller_speed, one_state or "
                                                                                   "two_state"),
            std::string::npos);
  // The physical models have no default parameters: the first missing one is named at its key.
  const std::string one_state = uvtrack::testing::ScenarioLoadError(base + "actuation_overrides: {dynamics: one_state}\n");
  EXPECT_NE(one_state.find("actuation.rotor_inertia"), std::string::npos) << one_state;
  EXPECT_NE(one_state.find("one_state dynamics need rotor_inertia > 0"), std::string::npos) << one_state;
  const std::string two_state = uvtrack::testing::ScenarioLoadError(
      base + "actuation_overrides: {dynamics: two_state, rotor_inertia: 0.01, fluid_density: 1000}\n");
  EXPECT_NE(two_state.find("actuation.blade_area"), std::string::npos) << two_state;
  EXPECT_NE(uvtrack::testing::ScenarioLoadError(base + "actuation_overrides: {reversal_threshold: -1}\n").find("reversal threshold must be >= 0"),
            std::string::npos);
  EXPECT_NE(uvtrack::testing::ScenarioLoadError(base + "actuation_overrides: {dynamics: propeller_speed, thrust_coefficient: 0}\n")
                .find("need thrust_coefficient > 0"),
            std::string::npos);
  EXPECT_NE(uvtrack::testing::ScenarioLoadError(base + "actuation_overrides: {reversal_thresh: 5}\n").find("reversal_thresh"),
            std::string::npos);
  EXPECT_NE(uvtrack::testing::ScenarioLoadError(base + "actuation: {type: generalized_force}\n").find("not both"), std::string::npos);
  EXPECT_NE(uvtrack::testing::ScenarioLoadError(base, {"actuation_file=no_such_layout"}).find("unknown actuation file 'no_such_layout'"),
            std::string::npos);
  const std::string no_file = R"(
name: x
vehicle: jhu_rov
actuation_overrides: {dynamics: none}
reference: {trajectory: {type: constant, position: [0, 0, 0]}}
controllers: [{name: hold, type: pid, kp: [1, 1, 1, 1, 1, 1]}]
simulation: {dt: 0.01, duration: 1}
)";
  EXPECT_NE(uvtrack::testing::ScenarioLoadError(no_file).find("actuation_overrides modify an 'actuation_file'"), std::string::npos);
  // The inline form accepts the new keys too.
  const std::string inline_form = R"(
name: x
vehicle: jhu_rov
actuation:
  type: thrusters
  dynamics: propeller_speed
  time_constant: 0.1
  reversal_threshold: 5
  thrusters:
    - {name: a, position: [0, 0, 0], direction: [1, 0, 0], min: -10, max: 10, thrust_coefficient: 0.01}
reference: {trajectory: {type: constant, position: [0, 0, 0]}}
controllers: [{name: hold, type: pid, kp: [1, 1, 1, 1, 1, 1]}]
simulation: {dt: 0.01, duration: 1}
)";
  EXPECT_EQ(uvtrack::testing::ScenarioLoadError(inline_form), "");
}

}  // namespace
}  // namespace uvtrack::actuation
