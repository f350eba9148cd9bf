// The dense QP solvers of optim/ (docs/qp_solver.md): the Goldfarb-Idnani active-set solver on
// problems with known solutions (built from the KKT conditions), degenerate, infeasible and
// non-convex problems, limits, warm start, allocation, misuse; and the SLSQP and Ipopt baselines
// against it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "test_utilities/alloc_counter.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/optim/qp_baselines.hpp"
#include "uvtrack/optim/qp_problem.hpp"
#include "uvtrack/optim/qp_solver.hpp"

namespace uvtrack::optim {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd RandomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = normal(*rng);
  }
  return m;
}

double Uniform(double lo, double hi, std::mt19937* rng) { return std::uniform_real_distribution<double>(lo, hi)(*rng); }

/// A random symmetric positive definite matrix with eigenvalues in about [0.5, 5 n].
MatrixXd RandomSpd(Eigen::Index n, std::mt19937* rng) {
  const MatrixXd m = RandomMatrix(n, n, rng);
  return m * m.transpose() + 0.5 * MatrixXd::Identity(n, n);
}

/// A QP with a known solution: x*, lambda* chosen first, then g and b from the KKT conditions
///   H x* + g + A_eq' l_eq + A_in' l_in = 0,  A_eq x* = b_eq,  A_in x* <= b_in,
///   l_in >= 0,  l_in_i (A_in x* - b_in)_i = 0,
/// with `num_active` inequality rows active (l_i in [0.5, 2], strictly complementary) and the others
/// inactive by a slack in [0.1, 1]. With independent active rows x* and lambda* are unique.
struct KnownQp {
  QpProblem p;
  VectorXd x, lambda_eq, lambda_in;
  std::vector<int> active;
};

KnownQp MakeKnownQp(Eigen::Index n, Eigen::Index m_eq, Eigen::Index m_in, Eigen::Index num_active, std::mt19937* rng) {
  KnownQp k;
  k.p = QpProblem(n, m_eq, m_in);
  k.p.H = RandomSpd(n, rng);
  k.p.A_eq = RandomMatrix(m_eq, n, rng);
  k.p.A_in = RandomMatrix(m_in, n, rng);
  k.x = RandomMatrix(n, 1, rng);
  k.lambda_eq = RandomMatrix(m_eq, 1, rng);
  k.lambda_in = VectorXd::Zero(m_in);
  std::vector<int> rows(static_cast<std::size_t>(m_in));
  std::iota(rows.begin(), rows.end(), 0);
  std::shuffle(rows.begin(), rows.end(), *rng);
  k.active.assign(rows.begin(), rows.begin() + num_active);
  k.p.b_eq = k.p.A_eq * k.x;
  k.p.b_in = k.p.A_in * k.x;
  for (Eigen::Index i = 0; i < m_in; ++i) {
    if (std::find(k.active.begin(), k.active.end(), static_cast<int>(i)) != k.active.end()) {
      k.lambda_in[i] = Uniform(0.5, 2.0, rng);
    } else {
      k.p.b_in[i] += Uniform(0.1, 1.0, rng);
    }
  }
  k.p.g = -(k.p.H * k.x + k.p.A_eq.transpose() * k.lambda_eq + k.p.A_in.transpose() * k.lambda_in);
  return k;
}

void ExpectKkt(const QpInfo& info, double tol) {
  EXPECT_LE(info.primal_residual_eq, tol);
  EXPECT_LE(info.primal_residual_in, tol);
  EXPECT_LE(info.dual_residual, tol);
  EXPECT_LE(info.dual_infeasibility, tol);
  EXPECT_LE(info.complementarity, tol);
}

QpSettings Cold() {
  QpSettings s;
  s.warm_start = false;
  return s;
}

// ---- the active-set solver on problems with known solutions ----

TEST(QpSolver, RandomKktProblemsAreSolvedToKktTolerance) {
  std::mt19937 rng(20240611);
  int solved = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Index n = 1 + static_cast<Eigen::Index>(rng() % 30);
    const Eigen::Index m_eq = static_cast<Eigen::Index>(rng() % (n / 2 + 1));
    const Eigen::Index m_in = static_cast<Eigen::Index>(rng() % (4 * n + 1));
    const Eigen::Index num_active = std::min<Eigen::Index>(m_in, static_cast<Eigen::Index>(rng() % (n - m_eq + 1)));
    const KnownQp k = MakeKnownQp(n, m_eq, m_in, num_active, &rng);
    const ActiveSetQpSolver solver(n, m_eq, m_in, Cold());
    QpWorkspace ws = solver.CreateWorkspace();
    VectorXd x;
    const QpInfo info = solver.Solve(k.p, &ws, &x);
    ASSERT_EQ(info.status, QpStatus::kSolved) << "trial " << trial << " n " << n << " m_eq " << m_eq << " m_in " << m_in;
    ExpectKkt(info, 1e-9);
    EXPECT_LE((x - k.x).lpNorm<Eigen::Infinity>(), 1e-8) << "trial " << trial;
    EXPECT_LE((ws.multipliers_in() - k.lambda_in).lpNorm<Eigen::Infinity>(), 1e-7) << "trial " << trial;
    if (m_eq > 0) {
      EXPECT_LE((ws.multipliers_eq() - k.lambda_eq).lpNorm<Eigen::Infinity>(), 1e-7) << "trial " << trial;
    }
    EXPECT_EQ(info.num_active, num_active) << "trial " << trial;
    std::vector<int> got(ws.active_set().begin(), ws.active_set().end());
    std::vector<int> want = k.active;
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want) << "trial " << trial;
    EXPECT_NEAR(info.objective, k.p.Cost(k.x), 1e-8 * (1.0 + std::abs(info.objective)));
    solved += info.status == QpStatus::kSolved ? 1 : 0;
  }
  EXPECT_EQ(solved, 300);
}

TEST(QpSolver, UnconstrainedIsTheNewtonPoint) {
  std::mt19937 rng(1);
  for (Eigen::Index n : {1, 4, 25}) {
    QpProblem p(n, 0, 0);
    p.H = RandomSpd(n, &rng);
    p.g = RandomMatrix(n, 1, &rng);
    const ActiveSetQpSolver solver(n, 0, 0);
    QpWorkspace ws = solver.CreateWorkspace();
    VectorXd x;
    const QpInfo info = solver.Solve(p, &ws, &x);
    ASSERT_EQ(info.status, QpStatus::kSolved);
    const VectorXd x_ref = -p.H.ldlt().solve(p.g);
    EXPECT_LE((x - x_ref).lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_EQ(info.iterations, 0);
    EXPECT_EQ(info.num_active, 0);
    ExpectKkt(info, 1e-10);
  }
}

TEST(QpSolver, EqualityOnlyMatchesTheKktSystem) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Index n = 3 + trial, m_eq = 1 + trial / 2;
    QpProblem p(n, m_eq, 0);
    p.H = RandomSpd(n, &rng);
    p.g = RandomMatrix(n, 1, &rng);
    p.A_eq = RandomMatrix(m_eq, n, &rng);
    p.b_eq = RandomMatrix(m_eq, 1, &rng);
    // [H A'; A 0] [x; l] = [-g; b]
    MatrixXd kkt = MatrixXd::Zero(n + m_eq, n + m_eq);
    kkt.topLeftCorner(n, n) = p.H;
    kkt.topRightCorner(n, m_eq) = p.A_eq.transpose();
    kkt.bottomLeftCorner(m_eq, n) = p.A_eq;
    VectorXd rhs(n + m_eq);
    rhs << -p.g, p.b_eq;
    const VectorXd sol = kkt.fullPivLu().solve(rhs);
    const ActiveSetQpSolver solver(n, m_eq, 0);
    QpWorkspace ws = solver.CreateWorkspace();
    VectorXd x;
    const QpInfo info = solver.Solve(p, &ws, &x);
    ASSERT_EQ(info.status, QpStatus::kSolved);
    EXPECT_LE((x - sol.head(n)).lpNorm<Eigen::Infinity>(), 1e-9);
    EXPECT_LE((ws.multipliers_eq() - sol.tail(m_eq)).lpNorm<Eigen::Infinity>(), 1e-8);
    ExpectKkt(info, 1e-9);
  }
}

// min 1/2 x^2 - x: x* = 1 unconstrained. With x <= 0.5: x = 0.5 and x - 1 + l = 0, l = 0.5. With
// x = 2: 2 - 1 + l = 0, l = -1. The signs are those of the Lagrangian f + l (a'x - b).
TEST(QpSolver, MultiplierSignsFollowTheLagrangian) {
  QpProblem p(1, 0, 1);
  p.H(0, 0) = 1.0;
  p.g[0] = -1.0;
  p.A_in(0, 0) = 1.0;
  p.b_in[0] = 0.5;
  const ActiveSetQpSolver s_in(1, 0, 1);
  QpWorkspace w_in = s_in.CreateWorkspace();
  VectorXd x;
  QpInfo info = s_in.Solve(p, &w_in, &x);
  ASSERT_EQ(info.status, QpStatus::kSolved);
  EXPECT_DOUBLE_EQ(x[0], 0.5);
  EXPECT_DOUBLE_EQ(w_in.multipliers_in()[0], 0.5);
  EXPECT_EQ(info.num_active, 1);
  EXPECT_DOUBLE_EQ(info.objective, 0.125 - 0.5);

  QpProblem e(1, 1, 0);
  e.H(0, 0) = 1.0;
  e.g[0] = -1.0;
  e.A_eq(0, 0) = 1.0;
  e.b_eq[0] = 2.0;
  const ActiveSetQpSolver s_eq(1, 1, 0);
  QpWorkspace w_eq = s_eq.CreateWorkspace();
  info = s_eq.Solve(e, &w_eq, &x);
  ASSERT_EQ(info.status, QpStatus::kSolved);
  EXPECT_DOUBLE_EQ(x[0], 2.0);
  EXPECT_DOUBLE_EQ(w_eq.multipliers_eq()[0], -1.0);
}

TEST(QpSolver, OnlyTheLowerTriangleOfHIsRead) {
  std::mt19937 rng(3);
  KnownQp k = MakeKnownQp(8, 2, 20, 4, &rng);
  for (Eigen::Index j = 1; j < 8; ++j) {
    for (Eigen::Index i = 0; i < j; ++i) k.p.H(i, j) = 100.0 + i;  // garbage above the diagonal
  }
  const ActiveSetQpSolver solver(8, 2, 20);
  QpWorkspace ws = solver.CreateWorkspace();
  VectorXd x;
  const QpInfo info = solver.Solve(k.p, &ws, &x);
  ASSERT_EQ(info.status, QpStatus::kSolved);
  EXPECT_LE((x - k.x).lpNorm<Eigen::Infinity>(), 1e-9);
  ExpectKkt(info, 1e-9);
}

// ---- degenerate problems ----

// Weakly active rows: a_i' x* = b_i with lambda_i = 0 (no strict complementarity), mixed with
// strongly active ones. x* and lambda* are still the unique solution.
TEST(QpSolver, WeaklyActiveRowsKeepTheSolution) {
  std::mt19937 rng(15);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Index n = 2 + static_cast<Eigen::Index>(rng() % 40);
    const Eigen::Index m_in = 2 * n + static_cast<Eigen::Index>(rng() % (4 * n));
    const Eigen::Index num_active = 1 + static_cast<Eigen::Index>(rng() % n);
    KnownQp k = MakeKnownQp(n, 0, m_in, num_active, &rng);
    // Half of the active rows lose their multiplier: g is rebuilt without them.
    for (std::size_t j = 0; j < k.active.size(); j += 2) k.lambda_in[k.active[j]] = 0.0;
    k.p.g = -(k.p.H * k.x + k.p.A_in.transpose() * k.lambda_in);
    for (const bool warm : {false, true}) {
      QpSettings s;
      s.warm_start = warm;
      const ActiveSetQpSolver solver(n, 0, m_in, s);
      QpWorkspace ws = solver.CreateWorkspace();
      if (warm) ws.SetWarmStart(k.active);
      VectorXd x;
      const QpInfo info = solver.Solve(k.p, &ws, &x);
      ASSERT_EQ(info.status, QpStatus::kSolved) << "trial " << trial;
      EXPECT_LE((x - k.x).lpNorm<Eigen::Infinity>(), 1e-8) << "trial " << trial;
      EXPECT_LE((ws.multipliers_in() - k.lambda_in).lpNorm<Eigen::Infinity>(), 1e-7) << "trial " << trial;
      // Up to n = 41 with up to n random active rows: the working-set system is a random square
      // matrix (condition ~1e4), so the residuals are held relative to ||g|| (~10..100 here).
      ExpectKkt(info, 1e-10 * (1.0 + k.p.g.lpNorm<Eigen::Infinity>()));
    }
  }
}

// Active rows duplicated (the same row twice with the same bound) and a row that is the sum of two
// active rows: x* is unchanged, the multipliers are no longer unique but the KKT conditions hold.
TEST(QpSolver, DuplicatedAndDependentActiveRowsKeepTheSolution) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Index n = 4 + trial % 10;
    const KnownQp k = MakeKnownQp(n, 1, 3 * n, 3, &rng);
    QpProblem p(n, 1, 3 * n + 4);
    p.H = k.p.H;
    p.g = k.p.g;
    p.A_eq = k.p.A_eq;
    p.b_eq = k.p.b_eq;
    p.A_in.topRows(3 * n) = k.p.A_in;
    p.b_in.head(3 * n) = k.p.b_in;
    const int a0 = k.active[0], a1 = k.active[1], a2 = k.active[2];
    p.A_in.row(3 * n) = k.p.A_in.row(a0);  // duplicates
    p.b_in[3 * n] = k.p.b_in[a0];
    p.A_in.row(3 * n + 1) = k.p.A_in.row(a1);
    p.b_in[3 * n + 1] = k.p.b_in[a1];
    p.A_in.row(3 * n + 2) = k.p.A_in.row(a0) + k.p.A_in.row(a2);  // sum of two active rows, active too
    p.b_in[3 * n + 2] = k.p.b_in[a0] + k.p.b_in[a2];
    p.A_in.row(3 * n + 3) = 2.0 * k.p.A_in.row(a2);  // a scaled copy
    p.b_in[3 * n + 3] = 2.0 * k.p.b_in[a2];
    const ActiveSetQpSolver solver(n, 1, 3 * n + 4, Cold());
    QpWorkspace ws = solver.CreateWorkspace();
    VectorXd x;
    const QpInfo info = solver.Solve(p, &ws, &x);
    ASSERT_EQ(info.status, QpStatus::kSolved) << "trial " << trial;
    EXPECT_LE((x - k.x).lpNorm<Eigen::Infinity>(), 1e-8) << "trial " << trial;
    ExpectKkt(info, 1e-9);
    EXPECT_LE(info.num_active, 3);  // independent rows only
  }
}

// A degenerate vertex: in R^2, x1 <= 0, x2 <= 0 and x1 + x2 <= 0 all active at the origin, more
// rows than the working set can hold independent ones on a line (x1 <= 0 three times).
TEST(QpSolver, DegenerateVertexWithMoreActiveRowsThanVariables) {
  QpProblem p(2, 0, 6);
  p.H = MatrixXd::Identity(2, 2);
  p.g << -1.0, -2.0;  // unconstrained minimum (1, 2)
  p.A_in << 1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 2.0, 0.0, 1.0, 2.0;
  p.b_in.setZero();
  const ActiveSetQpSolver solver(2, 0, 6);
  QpWorkspace ws = solver.CreateWorkspace();
  VectorXd x;
  const QpInfo info = solver.Solve(p, &ws, &x);
  ASSERT_EQ(info.status, QpStatus::kSolved);
  EXPECT_LE(x.lpNorm<Eigen::Infinity>(), 1e-12);
  ExpectKkt(info, 1e-12);
  EXPECT_LE(info.num_active, 2);
}

TEST(QpSolver, RedundantEqualitiesAreAcceptedAndInconsistentOnesAreInfeasible) {
  std::mt19937 rng(5);
  const KnownQp k = MakeKnownQp(6, 2, 10, 2, &rng);
  QpProblem p(6, 4, 10);
  p.H = k.p.H;
  p.g = k.p.g;
  p.A_in = k.p.A_in;
  p.b_in = k.p.b_in;
  p.A_eq.topRows(2) = k.p.A_eq;
  p.b_eq.head(2) = k.p.b_eq;
  p.A_eq.row(2) = k.p.A_eq.row(0);  // duplicate
  p.b_eq[2] = k.p.b_eq[0];
  p.A_eq.row(3) = 3.0 * k.p.A_eq.row(0) - k.p.A_eq.row(1);  // combination
  p.b_eq[3] = 3.0 * k.p.b_eq[0] - k.p.b_eq[1];
  const ActiveSetQpSolver solver(6, 4, 10);
  QpWorkspace ws = solver.CreateWorkspace();
  VectorXd x;
  QpInfo info = solver.Solve(p, &ws, &x);
  ASSERT_EQ(info.status, QpStatus::kSolved);
  EXPECT_LE((x - k.x).lpNorm<Eigen::Infinity>(), 1e-9);
  ExpectKkt(info, 1e-9);

  p.b_eq[3] += 1e-3;  // now inconsistent
  info = solver.Solve(p, &ws, &x);
  EXPECT_EQ(info.status, QpStatus::kPrimalInfeasible);
  EXPECT_GT(info.primal_residual_eq, 1e-4);
}

// ---- infeasible and non-convex problems: statuses, not exceptions ----

TEST(QpSolver, InfeasibleInequalitiesArePrimalInfeasible) {
  std::mt19937 rng(6);
  for (Eigen::Index n : {1, 3, 10}) {
    // x_0 <= -1 and x_0 >= 1 among random harmless rows.
    QpProblem p(n, 0, 6);
    p.H = RandomSpd(n, &rng);
    p.g = RandomMatrix(n, 1, &rng);
    p.A_in.topRows(4) = RandomMatrix(4, n, &rng);
    p.b_in.head(4).setConstant(100.0);
    p.A_in(4, 0) = 1.0;
    p.b_in[4] = -1.0;
    p.A_in(5, 0) = -1.0;
    p.b_in[5] = -1.0;
    const ActiveSetQpSolver solver(n, 0, 6);
    QpWorkspace ws = solver.CreateWorkspace();
    VectorXd x;
    const QpInfo info = solver.Solve(p, &ws, &x);
    EXPECT_EQ(info.status, QpStatus::kPrimalInfeasible) << "n " << n;
    EXPECT_GT(info.primal_residual_in, 0.5);
  }
  // A zero row with a negative bound: 0 <= -1.
  QpProblem z(2, 0, 1);
  z.H = MatrixXd::Identity(2, 2);
  z.b_in[0] = -1.0;
  const ActiveSetQpSolver solver(2, 0, 1);
  QpWorkspace ws = solver.CreateWorkspace();
  VectorXd x;
  EXPECT_EQ(solver.Solve(z, &ws, &x).status, QpStatus::kPrimalInfeasible);
  // A simplex sum(x) = 1, x >= 0 with the extra row x_0 + x_1 >= 2 in R^3 (infeasible only
  // through the equality).
  QpProblem s(3, 1, 4);
  s.H = MatrixXd::Identity(3, 3);
  s.A_eq.setOnes();
  s.b_eq[0] = 1.0;
  s.A_in.topRows(3) = -MatrixXd::Identity(3, 3);
  s.A_in.row(3) << -1.0, -1.0, 0.0;
  s.b_in[3] = -2.0;
  const ActiveSetQpSolver s_solver(3, 1, 4);
  QpWorkspace s_ws = s_solver.CreateWorkspace();
  EXPECT_EQ(s_solver.Solve(s, &s_ws, &x).status, QpStatus::kPrimalInfeasible);
  s.b_in[3] = -0.9;  // feasible again
  const QpInfo ok = s_solver.Solve(s, &s_ws, &x);
  EXPECT_EQ(ok.status, QpStatus::kSolved);
  ExpectKkt(ok, 1e-12);
}

TEST(QpSolver, NonPositiveDefiniteHessianIsNonConvex) {
  const ActiveSetQpSolver solver(3, 0, 2);
  QpWorkspace ws = solver.CreateWorkspace();
  VectorXd x;
  QpProblem p(3, 0, 2);
  p.A_in.setIdentity();
  p.b_in.setOnes();
  p.g.setOnes();
  p.H = Eigen::Vector3d(1.0, -1.0, 2.0).asDiagonal();  // indefinite
  EXPECT_EQ(solver.Solve(p, &ws, &x).status, QpStatus::kNonConvex);
  p.H = Eigen::Vector3d(1.0, 0.0, 2.0).asDiagonal();  // semidefinite
  EXPECT_EQ(solver.Solve(p, &ws, &x).status, QpStatus::kNonConvex);
  p.H = -MatrixXd::Identity(3, 3);  // negative definite
  EXPECT_EQ(solver.Solve(p, &ws, &x).status, QpStatus::kNonConvex);
  p.H.setZero();
  EXPECT_EQ(solver.Solve(p, &ws, &x).status, QpStatus::kNonConvex);
  // Positive definite but with a pivot below the tolerance: 1e-15 relative to 1.
  p.H = Eigen::Vector3d(1.0, 1e-15, 1.0).asDiagonal();
  EXPECT_EQ(solver.Solve(p, &ws, &x).status, QpStatus::kNonConvex);
  p.H = Eigen::Vector3d(1.0, 1e-12, 1.0).asDiagonal();  // above it: solved
  EXPECT_EQ(solver.Solve(p, &ws, &x).status, QpStatus::kSolved);
}

// ---- limits ----

TEST(QpSolver, MaxIterationsStopsWithADualFeasibleIterate) {
  std::mt19937 rng(7);
  const KnownQp k = MakeKnownQp(12, 1, 40, 8, &rng);
  QpSettings s = Cold();
  s.max_iterations = 3;
  const ActiveSetQpSolver solver(12, 1, 40, s);
  QpWorkspace ws = solver.CreateWorkspace();
  VectorXd x;
  const QpInfo info = solver.Solve(k.p, &ws, &x);
  ASSERT_EQ(info.status, QpStatus::kMaxIterations);
  EXPECT_EQ(info.iterations, 3);
  // Stopped early: still infeasible, but the dual iterate is exact (H x + g + A' lambda = 0 with
  // lambda >= 0), which is what the dual method maintains at every step.
  EXPECT_GT(info.primal_residual_in, 1e-6);
  EXPECT_LE(info.dual_residual, 1e-9);
  EXPECT_LE(info.dual_infeasibility, 0.0);
  // With enough iterations the same problem is solved.
  const ActiveSetQpSolver full(12, 1, 40, Cold());
  QpWorkspace ws2 = full.CreateWorkspace();
  EXPECT_EQ(full.Solve(k.p, &ws2, &x).status, QpStatus::kSolved);
}

TEST(QpSolver, AnExpiredTimeLimitIsReported) {
  std::mt19937 rng(8);
  const KnownQp k = MakeKnownQp(10, 0, 30, 6, &rng);
  QpSettings s = Cold();
  s.time_limit = 1e-12;  // expired before the first iteration can start
  const ActiveSetQpSolver solver(10, 0, 30, s);
  QpWorkspace ws = solver.CreateWorkspace();
  VectorXd x;
  const QpInfo info = solver.Solve(k.p, &ws, &x);
  EXPECT_EQ(info.status, QpStatus::kTimeLimit);
  EXPECT_EQ(info.iterations, 0);
  EXPECT_LE(info.dual_residual, 1e-9);
}

// ---- warm start ----

/// A condensed MPC of a kinematic vehicle model p_{k+1} = p_k + T B u_k (n_u inputs, n_u pose
/// states) over N_p steps, in the input increments du: cost sum |p_j - r_j|^2_Q + |du_j|^2_R,
/// limits |du| <= du_max and u_min <= u <= u_max (4 n rows). H is the same at every sample; g and
/// b_in move with the state, the previous input and the reference.
struct MpcSequence {
  int n_u, horizon;
  double T = 0.1;
  MatrixXd B, Gamma;
  VectorXd u_max, du_max;
  QpProblem p;

  MpcSequence(int inputs, int steps) : n_u(inputs), horizon(steps) {
    const int n = n_u * horizon;
    B = MatrixXd::Identity(n_u, n_u);
    B(0, 1) = -0.3;
    B(1, 0) = 0.3;
    u_max = VectorXd::LinSpaced(n_u, 1.0, 0.4);
    du_max = 0.15 * u_max;
    Gamma = MatrixXd::Zero(n, n);
    for (int j = 0; j < horizon; ++j) {
      for (int i = 0; i <= j; ++i) Gamma.block(j * n_u, i * n_u, n_u, n_u) = (j - i + 1) * T * B;
    }
    p = QpProblem(n, 0, 4 * n);
    p.H = 2.0 * (Gamma.transpose() * Gamma + 0.05 * MatrixXd::Identity(n, n));
    MatrixXd cum = MatrixXd::Zero(n, n);  // u_j = u_prev + sum_{i <= j} du_i
    for (int j = 0; j < horizon; ++j) {
      for (int i = 0; i <= j; ++i) cum.block(j * n_u, i * n_u, n_u, n_u).setIdentity();
    }
    p.A_in << MatrixXd::Identity(n, n), -MatrixXd::Identity(n, n), cum, -cum;
  }

  /// Fills g and b_in for pose error e (the reference minus the pose, held over the horizon plus
  /// a drift per step) and previous input u_prev.
  void Set(const VectorXd& e, const VectorXd& drift, const VectorXd& u_prev) {
    const int n = n_u * horizon;
    VectorXd free(n);  // predicted error without increments
    for (int j = 0; j < horizon; ++j) free.segment(j * n_u, n_u) = -e - (j + 1) * drift + (j + 1) * T * B * u_prev;
    p.g = 2.0 * Gamma.transpose() * free;
    for (int j = 0; j < horizon; ++j) {
      p.b_in.segment(j * n_u, n_u) = du_max;
      p.b_in.segment(n + j * n_u, n_u) = du_max;
      p.b_in.segment(2 * n + j * n_u, n_u) = u_max - u_prev;
      p.b_in.segment(3 * n + j * n_u, n_u) = u_max + u_prev;
    }
  }
};

TEST(QpSolver, WarmStartGivesTheColdAnswerWithFewerIterations) {
  MpcSequence mpc(5, 5);
  const Eigen::Index n = 25, m_in = 100;
  QpSettings warm_settings;
  warm_settings.warm_start = true;
  const ActiveSetQpSolver warm(n, 0, m_in, warm_settings);
  const ActiveSetQpSolver cold(n, 0, m_in, Cold());
  QpWorkspace ws_warm = warm.CreateWorkspace(), ws_cold = cold.CreateWorkspace();
  VectorXd x_warm, x_cold;
  VectorXd e(5), drift(5), u_prev = VectorXd::Zero(5);
  e << 3.0, -2.0, 1.0, 0.5, -0.8;
  drift << 0.05, 0.02, 0.0, 0.0, 0.01;
  int it_warm = 0, it_cold = 0, active_samples = 0;
  for (int k = 0; k < 80; ++k) {
    mpc.Set(e, drift, u_prev);
    const QpInfo iw = warm.Solve(mpc.p, &ws_warm, &x_warm);
    const QpInfo ic = cold.Solve(mpc.p, &ws_cold, &x_cold);
    ASSERT_EQ(iw.status, QpStatus::kSolved) << "sample " << k;
    ASSERT_EQ(ic.status, QpStatus::kSolved) << "sample " << k;
    EXPECT_LE((x_warm - x_cold).lpNorm<Eigen::Infinity>(), 1e-9) << "sample " << k;
    ExpectKkt(iw, 1e-9);
    it_warm += iw.iterations;
    it_cold += ic.iterations;
    active_samples += ic.num_active > 0 ? 1 : 0;
    // Closed loop on the model: apply the first input, move the error.
    u_prev += x_cold.head(5);
    e += drift - mpc.T * mpc.B * u_prev;
  }
  // Over the sequence the warm start needs fewer than half the working-set changes. (Not at every
  // sample: when the unconstrained minimum becomes feasible a cold solve needs 0 changes and a
  // warm one must drop the previous rows.)
  EXPECT_GT(active_samples, 20);  // the sequence exercises the constraints
  EXPECT_LT(it_warm, it_cold / 2) << "warm " << it_warm << " cold " << it_cold;
  std::printf("warm-start sequence: %d working-set changes warm, %d cold over 80 samples\n", it_warm, it_cold);
}

TEST(QpSolver, WarmStartRepairsADependentOrWrongSet) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::Index n = 6 + trial % 6;
    const KnownQp base = MakeKnownQp(n, 1, 3 * n, 3, &rng);
    // One more row: a duplicate of the first active row (active too, x* unchanged).
    KnownQp k = base;
    k.p = QpProblem(n, 1, 3 * n + 1);
    k.p.H = base.p.H;
    k.p.g = base.p.g;
    k.p.A_eq = base.p.A_eq;
    k.p.b_eq = base.p.b_eq;
    k.p.A_in.topRows(3 * n) = base.p.A_in;
    k.p.b_in.head(3 * n) = base.p.b_in;
    k.p.A_in.row(3 * n) = base.p.A_in.row(base.active[0]);
    k.p.b_in[3 * n] = base.p.b_in[base.active[0]];
    const ActiveSetQpSolver solver(n, 1, 3 * n + 1);
    QpWorkspace ws = solver.CreateWorkspace();
    VectorXd x;
    // (a) every row (dependent: more than n - 1 rows; most not active at x*).
    std::vector<int> all(static_cast<std::size_t>(n));
    std::iota(all.begin(), all.end(), 0);
    for (int i = 0; i < 3; ++i) all[static_cast<std::size_t>(i)] = k.active[static_cast<std::size_t>(i)];
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    ws.SetWarmStart(all);
    QpInfo info = solver.Solve(k.p, &ws, &x);
    ASSERT_EQ(info.status, QpStatus::kSolved) << "trial " << trial;
    EXPECT_LE((x - k.x).lpNorm<Eigen::Infinity>(), 1e-8);
    ExpectKkt(info, 1e-9);
    // (b) the active row and its duplicate (dependent pair).
    const int pair[2] = {k.active[0], static_cast<int>(3 * n)};
    ws.SetWarmStart(pair);
    info = solver.Solve(k.p, &ws, &x);
    ASSERT_EQ(info.status, QpStatus::kSolved);
    EXPECT_LE((x - k.x).lpNorm<Eigen::Infinity>(), 1e-8);
    ExpectKkt(info, 1e-9);
    // (c) only rows inactive at x* (their multipliers come out negative or the rows are dropped).
    std::vector<int> inactive;
    for (int i = 0; i < 3 * n && static_cast<Eigen::Index>(inactive.size()) < n - 1; ++i) {
      if (std::find(k.active.begin(), k.active.end(), i) == k.active.end()) inactive.push_back(i);
    }
    ws.SetWarmStart(inactive);
    info = solver.Solve(k.p, &ws, &x);
    ASSERT_EQ(info.status, QpStatus::kSolved);
    EXPECT_LE((x - k.x).lpNorm<Eigen::Infinity>(), 1e-8);
    ExpectKkt(info, 1e-9);
    // (d) the exact set: no iteration at all.
    ws.SetWarmStart(k.active);
    info = solver.Solve(k.p, &ws, &x);
    ASSERT_EQ(info.status, QpStatus::kSolved);
    EXPECT_EQ(info.iterations, 0);
    EXPECT_LE((x - k.x).lpNorm<Eigen::Infinity>(), 1e-9);
  }
}

// Parallel rows x_0 <= 1 and x_0 <= 2 as a warm set: held as equalities they are inconsistent; the
// second is dependent on the first and is left out.
TEST(QpSolver, WarmStartFromAnInconsistentSetIsRepaired) {
  QpProblem p(2, 0, 2);
  p.H = MatrixXd::Identity(2, 2);
  p.g << -3.0, 0.0;  // unconstrained minimum (3, 0)
  p.A_in << 1.0, 0.0, 1.0, 0.0;
  p.b_in << 1.0, 2.0;
  const ActiveSetQpSolver solver(2, 0, 2);
  QpWorkspace ws = solver.CreateWorkspace();
  VectorXd x;
  for (const std::vector<int>& set : {std::vector<int>{0, 1}, std::vector<int>{1, 0}, std::vector<int>{1}}) {
    ws.SetWarmStart(set);
    const QpInfo info = solver.Solve(p, &ws, &x);
    ASSERT_EQ(info.status, QpStatus::kSolved);
    EXPECT_NEAR(x[0], 1.0, 1e-14);
    EXPECT_NEAR(x[1], 0.0, 1e-14);
    ExpectKkt(info, 1e-12);
  }
}

// The warm start keeps the factorization of H only while H is unchanged: a new H must be used.
TEST(QpSolver, WarmStartRefactorsAChangedHessian) {
  std::mt19937 rng(10);
  const ActiveSetQpSolver solver(10, 2, 30);
  QpWorkspace ws = solver.CreateWorkspace();
  VectorXd x;
  for (int trial = 0; trial < 10; ++trial) {
    const KnownQp k = MakeKnownQp(10, 2, 30, 4, &rng);
    const QpInfo info = solver.Solve(k.p, &ws, &x);
    ASSERT_EQ(info.status, QpStatus::kSolved);
    EXPECT_LE((x - k.x).lpNorm<Eigen::Infinity>(), 1e-8);
    ExpectKkt(info, 1e-9);
  }
  // Same H, new g: the reused factorization gives the right answer too.
  KnownQp a = MakeKnownQp(10, 2, 30, 4, &rng);
  ASSERT_EQ(solver.Solve(a.p, &ws, &x).status, QpStatus::kSolved);
  const VectorXd x_star = RandomMatrix(10, 1, &rng);
  VectorXd l_in = VectorXd::Zero(30);
  l_in[a.active[0]] = 1.0;
  a.p.b_in = a.p.A_in * x_star + VectorXd::Constant(30, 0.5);
  a.p.b_in[a.active[0]] -= 0.5;
  a.p.b_eq = a.p.A_eq * x_star;
  a.p.g = -(a.p.H * x_star + a.p.A_in.transpose() * l_in);
  const QpInfo info = solver.Solve(a.p, &ws, &x);
  ASSERT_EQ(info.status, QpStatus::kSolved);
  EXPECT_LE((x - x_star).lpNorm<Eigen::Infinity>(), 1e-8);
  ws.ClearWarmStart();
  EXPECT_TRUE(ws.active_set().empty());
}

// ---- allocation and misuse ----

TEST(QpSolver, SolveDoesNotAllocate) {
  UVTRACK_SKIP_UNLESS_MALLOC_COUNTED();  // the solver's matrices are Eigen's: malloc must be seen
  std::mt19937 rng(11);
  const KnownQp k = MakeKnownQp(25, 2, 100, 8, &rng);
  const KnownQp k2 = MakeKnownQp(25, 2, 100, 12, &rng);
  MpcSequence mpc(5, 5);
  VectorXd e(5), drift = VectorXd::Constant(5, 0.01), u_prev = VectorXd::Zero(5);
  e << 3.0, -2.0, 1.0, 0.5, -0.8;
  mpc.Set(e, drift, u_prev);
  const ActiveSetQpSolver warm(25, 2, 100);
  const ActiveSetQpSolver cold(25, 2, 100, Cold());
  const ActiveSetQpSolver mpc_solver(25, 0, 100);
  QpWorkspace ws = warm.CreateWorkspace(), ws_cold = cold.CreateWorkspace(), ws_mpc = mpc_solver.CreateWorkspace();
  VectorXd x = VectorXd::Zero(25);
  QpProblem infeasible = k.p;
  infeasible.A_in.row(0) = -infeasible.A_in.row(1);
  infeasible.b_in[0] = -infeasible.b_in[1] - 1.0;
  QpProblem non_convex = k.p;
  non_convex.H(3, 3) = -1.0;
  const int warm_rows[3] = {5, 6, 7};
  std::uint64_t allocations = 0;
  int solved = 0, other = 0;
  {
    uvtrack::testing::AllocationGuard guard;
    for (int rep = 0; rep < 3; ++rep) {
      solved += warm.Solve(k.p, &ws, &x).status == QpStatus::kSolved;
      solved += warm.Solve(k2.p, &ws, &x).status == QpStatus::kSolved;
      solved += cold.Solve(k.p, &ws_cold, &x).status == QpStatus::kSolved;
      solved += mpc_solver.Solve(mpc.p, &ws_mpc, &x).status == QpStatus::kSolved;
      other += warm.Solve(infeasible, &ws, &x).status == QpStatus::kPrimalInfeasible;
      other += warm.Solve(non_convex, &ws, &x).status == QpStatus::kNonConvex;
      ws.SetWarmStart(warm_rows);
    }
    allocations = guard.count();
  }
  EXPECT_EQ(solved, 12);
  EXPECT_EQ(other, 6);
  EXPECT_EQ(allocations, 0u);
}

TEST(QpSolver, MisuseThrows) {
  std::mt19937 rng(12);
  const KnownQp k = MakeKnownQp(4, 1, 6, 2, &rng);
  const ActiveSetQpSolver solver(4, 1, 6);
  QpWorkspace ws = solver.CreateWorkspace();
  VectorXd x;
  ASSERT_EQ(solver.Solve(k.p, &ws, &x).status, QpStatus::kSolved);
  auto bad = [&](auto mutate) {
    QpProblem p = k.p;
    mutate(&p);
    EXPECT_THROW(solver.Solve(p, &ws, &x), Error);
  };
  bad([](QpProblem* p) { p->H = MatrixXd::Identity(5, 5); });
  bad([](QpProblem* p) { p->H = MatrixXd::Identity(4, 3); });
  bad([](QpProblem* p) { p->g = VectorXd::Zero(3); });
  bad([](QpProblem* p) { p->A_eq = MatrixXd::Zero(2, 4); });
  bad([](QpProblem* p) { p->b_eq = VectorXd::Zero(2); });
  bad([](QpProblem* p) { p->A_in = MatrixXd::Zero(6, 5); });
  bad([](QpProblem* p) { p->b_in = VectorXd::Zero(5); });
  bad([](QpProblem* p) { p->g[1] = std::numeric_limits<double>::quiet_NaN(); });
  bad([](QpProblem* p) { p->H(2, 1) = std::numeric_limits<double>::infinity(); });
  bad([](QpProblem* p) { p->A_in(5, 3) = std::numeric_limits<double>::infinity(); });
  bad([](QpProblem* p) { p->b_eq[0] = std::numeric_limits<double>::quiet_NaN(); });
  // A workspace of another solver.
  const ActiveSetQpSolver other(4, 0, 6);
  QpWorkspace other_ws = other.CreateWorkspace();
  EXPECT_THROW(solver.Solve(k.p, &other_ws, &x), Error);
  EXPECT_THROW(solver.Solve(k.p, nullptr, &x), Error);
  // Warm-start rows outside A_in, repeated, or more than n.
  const int out_of_range[1] = {6};
  const int repeated[2] = {1, 1};
  const int too_many[5] = {0, 1, 2, 3, 4};
  EXPECT_THROW(ws.SetWarmStart(out_of_range), Error);
  EXPECT_THROW(ws.SetWarmStart(repeated), Error);
  EXPECT_THROW(ws.SetWarmStart(too_many), Error);
  // The solver still works after the refused calls.
  EXPECT_EQ(solver.Solve(k.p, &ws, &x).status, QpStatus::kSolved);
  EXPECT_THROW(ActiveSetQpSolver(0, 0, 0), Error);
  EXPECT_THROW(ActiveSetQpSolver(3, -1, 0), Error);
}

TEST(QpSolver, InvalidSettingsNameTheirKey) {
  auto key_of = [](auto mutate) {
    QpSettings s;
    mutate(&s);
    try {
      const ActiveSetQpSolver solver(3, 0, 1, s);
      (void)solver;
    } catch (const Error& e) {
      return e.key();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(key_of([](QpSettings* s) { s->max_iterations = 0; }), "max_iterations");
  EXPECT_EQ(key_of([](QpSettings* s) { s->time_limit = -1.0; }), "time_limit");
  EXPECT_EQ(key_of([](QpSettings* s) { s->time_limit = std::numeric_limits<double>::infinity(); }), "time_limit");
  EXPECT_EQ(key_of([](QpSettings* s) { s->primal_tolerance = 0.0; }), "primal_tolerance");
  EXPECT_EQ(key_of([](QpSettings* s) { s->dual_tolerance = std::numeric_limits<double>::quiet_NaN(); }), "dual_tolerance");
  EXPECT_EQ(key_of([](QpSettings* s) { s->linear_dependence_tolerance = 1.0; }), "linear_dependence_tolerance");
  EXPECT_EQ(key_of([](QpSettings* s) { s->cholesky_pivot_tolerance = -1e-3; }), "cholesky_pivot_tolerance");
  EXPECT_EQ(key_of([](QpSettings*) {}), "(accepted)");
}

TEST(QpSolver, StatusNames) {
  EXPECT_EQ(ToString(QpStatus::kUnsolved), "unsolved");
  EXPECT_EQ(ToString(QpStatus::kSolved), "solved");
  EXPECT_EQ(ToString(QpStatus::kSolvedInaccurate), "solved_inaccurate");
  EXPECT_EQ(ToString(QpStatus::kMaxIterations), "max_iterations");
  EXPECT_EQ(ToString(QpStatus::kTimeLimit), "time_limit");
  EXPECT_EQ(ToString(QpStatus::kPrimalInfeasible), "primal_infeasible");
  EXPECT_EQ(ToString(QpStatus::kNonConvex), "non_convex");
  EXPECT_EQ(ToString(QpStatus::kNumericalError), "numerical_error");
}

// ---- baselines ----

TEST(QpBaselines, SlsqpAndIpoptAgreeWithTheActiveSetSolver) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Index n = 2 + trial % 14;
    const Eigen::Index m_eq = trial % 3 == 0 ? 1 : 0;
    const Eigen::Index m_in = 3 * n;
    const Eigen::Index num_active = std::min<Eigen::Index>(n - m_eq, 1 + trial % 5);
    const KnownQp k = MakeKnownQp(n, m_eq, m_in, num_active, &rng);
    const ActiveSetQpSolver solver(n, m_eq, m_in, Cold());
    QpWorkspace ws = solver.CreateWorkspace();
    VectorXd x_as, x_sl, x_ip, le, li;
    const QpInfo as = solver.Solve(k.p, &ws, &x_as);
    ASSERT_EQ(as.status, QpStatus::kSolved);
    const double cost_scale = 1.0 + std::abs(as.objective);

    const QpInfo sl = SolveQpWithSlsqp(k.p, SlsqpSettings{}, nullptr, &x_sl, &le, &li);
    ASSERT_EQ(sl.status, QpStatus::kSolved) << "trial " << trial << " code " << sl.solver_code;
    EXPECT_LE((x_sl - x_as).lpNorm<Eigen::Infinity>(), 1e-6) << "trial " << trial;
    EXPECT_LE(std::abs(sl.objective - as.objective), 1e-8 * cost_scale) << "trial " << trial;
    EXPECT_LE(sl.primal_residual_in, 1e-9);
    EXPECT_LE((li - ws.multipliers_in()).lpNorm<Eigen::Infinity>(), 1e-4) << "trial " << trial;

    // Ipopt stops at complementarity ~compl_inf_tol = 1e-9 per row: the cost can be off by about
    // m_in * 1e-9 and the multipliers by ~1e-6.
    const QpInfo ip = SolveQpWithIpopt(k.p, IpoptSettings{}, nullptr, &x_ip, &le, &li);
    ASSERT_EQ(ip.status, QpStatus::kSolved) << "trial " << trial << " code " << ip.solver_code;
    EXPECT_LE((x_ip - x_as).lpNorm<Eigen::Infinity>(), 1e-6) << "trial " << trial;
    EXPECT_LE(std::abs(ip.objective - as.objective), 1e-7 * cost_scale) << "trial " << trial;
    EXPECT_LE((li - ws.multipliers_in()).lpNorm<Eigen::Infinity>(), 1e-5) << "trial " << trial;
    if (m_eq > 0) {
      EXPECT_LE((le - ws.multipliers_eq()).lpNorm<Eigen::Infinity>(), 1e-5) << "trial " << trial;
    }
    EXPECT_LE(ip.dual_residual, 1e-8);
    EXPECT_EQ(ip.num_active, as.num_active) << "trial " << trial;
  }
}

TEST(QpBaselines, SlsqpAndIpoptOnTheMpcSequence) {
  MpcSequence mpc(3, 5);
  VectorXd e(3), drift(3), u_prev = VectorXd::Zero(3);
  e << 2.0, -1.0, 0.6;
  drift << 0.03, 0.0, 0.01;
  const ActiveSetQpSolver solver(15, 0, 60);
  QpWorkspace ws = solver.CreateWorkspace();
  VectorXd x_as, x_sl, x_ip, x_prev = VectorXd::Zero(15);
  for (int k = 0; k < 10; ++k) {
    mpc.Set(e, drift, u_prev);
    ASSERT_EQ(solver.Solve(mpc.p, &ws, &x_as).status, QpStatus::kSolved);
    const QpInfo sl = SolveQpWithSlsqp(mpc.p, SlsqpSettings{}, &x_prev, &x_sl);
    const QpInfo ip = SolveQpWithIpopt(mpc.p, IpoptSettings{}, &x_prev, &x_ip);
    ASSERT_EQ(sl.status, QpStatus::kSolved) << "sample " << k << " code " << sl.solver_code;
    ASSERT_EQ(ip.status, QpStatus::kSolved) << "sample " << k;
    EXPECT_LE((x_sl - x_as).lpNorm<Eigen::Infinity>(), 1e-6) << "sample " << k;
    EXPECT_LE((x_ip - x_as).lpNorm<Eigen::Infinity>(), 1e-6) << "sample " << k;
    x_prev = x_as;
    u_prev += x_as.head(3);
    e += drift - mpc.T * mpc.B * u_prev;
  }
}

TEST(QpBaselines, StatusesForInfeasibleNonConvexAndLimits) {
  QpProblem p(2, 0, 2);
  p.H = MatrixXd::Identity(2, 2);
  p.A_in << 1.0, 0.0, -1.0, 0.0;
  p.b_in << -1.0, -1.0;  // x_0 <= -1 and x_0 >= 1
  VectorXd x;
  EXPECT_EQ(SolveQpWithIpopt(p, IpoptSettings{}, nullptr, &x).status, QpStatus::kPrimalInfeasible);
  const QpInfo sl = SolveQpWithSlsqp(p, SlsqpSettings{}, nullptr, &x);
  EXPECT_NE(sl.status, QpStatus::kSolved);  // SLSQP cannot certify it, but must not claim success
  EXPECT_GT(sl.primal_residual_in, 0.5);

  QpProblem nc = p;
  nc.b_in << 1.0, 1.0;
  nc.H(1, 1) = -1.0;
  EXPECT_EQ(SolveQpWithIpopt(nc, IpoptSettings{}, nullptr, &x).status, QpStatus::kNonConvex);
  EXPECT_EQ(SolveQpWithSlsqp(nc, SlsqpSettings{}, nullptr, &x).status, QpStatus::kNonConvex);

  std::mt19937 rng(14);
  const KnownQp k = MakeKnownQp(10, 0, 30, 6, &rng);
  SlsqpSettings sls;
  sls.max_evaluations = 2;
  EXPECT_EQ(SolveQpWithSlsqp(k.p, sls, nullptr, &x).status, QpStatus::kMaxIterations);
  IpoptSettings ips;
  ips.max_iterations = 1;
  const QpInfo ip = SolveQpWithIpopt(k.p, ips, nullptr, &x);
  EXPECT_EQ(ip.status, QpStatus::kMaxIterations);
  EXPECT_EQ(ip.iterations, 1);
}

TEST(QpBaselines, MisuseThrows) {
  QpProblem p(2, 0, 1);
  p.H.setIdentity();
  VectorXd x;
  const VectorXd x0_bad = VectorXd::Zero(3);
  EXPECT_THROW(SolveQpWithSlsqp(p, SlsqpSettings{}, &x0_bad, &x), Error);
  EXPECT_THROW(SolveQpWithIpopt(p, IpoptSettings{}, &x0_bad, &x), Error);
  QpProblem bad = p;
  bad.b_in = VectorXd::Zero(2);
  EXPECT_THROW(SolveQpWithSlsqp(bad, SlsqpSettings{}, nullptr, &x), Error);
  EXPECT_THROW(SolveQpWithIpopt(bad, IpoptSettings{}, nullptr, &x), Error);
  SlsqpSettings s;
  s.active_tolerance = 0.0;
  try {
    SolveQpWithSlsqp(p, s, nullptr, &x);
    ADD_FAILURE() << "accepted active_tolerance = 0";
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "active_tolerance");
  }
  IpoptSettings i;
  i.print_level = 13;
  try {
    SolveQpWithIpopt(p, i, nullptr, &x);
    ADD_FAILURE() << "accepted print_level = 13";
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "print_level");
  }
}

}  // namespace
}  // namespace uvtrack::optim
