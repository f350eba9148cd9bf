// Seed 001's kinematic prediction model (eqs. 13-21) and condensed MPC problem (eqs. 23-30),
// docs/controllers/state_transform_mpc.md. The QP solver is not part of this (optim/ has its own);
// here the unconstrained problem is solved with Eigen's LDLT and a box-only problem with a small
// projected-gradient loop, both only in the test.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "test_utilities/alloc_counter.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/control/mpc/kinematic_prediction.hpp"
#include "uvtrack/control/mpc/mpc_problem.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/optim/qp_problem.hpp"
#include "uvtrack/reference/reference.hpp"
#include "uvtrack/reference/trajectories.hpp"
#include "uvtrack/scenario/vector_archive.hpp"

namespace uvtrack {
namespace {

using control::mpc::KinematicMatrix;
using control::mpc::KinematicPrediction;
using control::mpc::MpcConstraintRow;
using control::mpc::MpcGuidanceParams;
using control::mpc::MpcModel;
using control::mpc::MpcProblemBuilder;
using control::mpc::MpcRowKind;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kPi = std::numbers::pi;
constexpr double kInfinity() { return std::numeric_limits<double>::infinity(); }

VectorXd RandomVector(std::mt19937& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = d(rng);
  return v;
}

double Uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

/// J_5(k) of eq. (14) as the paper prints it (ψ written ϕ there), independent of math/rotations.
MatrixXd PaperJ5(double th, double ps) {
  const double ct = std::cos(th), st = std::sin(th), cp = std::cos(ps), sp = std::sin(ps);
  MatrixXd J(5, 5);
  J << ct * cp, -sp, st * cp, 0, 0,  //
      ct * sp, cp, st * sp, 0, 0,    //
      -st, 0, ct, 0, 0,              //
      0, 0, 0, 1, 0,                 //
      0, 0, 0, 0, 1.0 / ct;
  return J;
}

/// J_3(k) of eq. (14).
MatrixXd PaperJ3(double th) {
  const double ct = std::cos(th), st = std::sin(th);
  MatrixXd J(3, 3);
  J << ct, st, 0,  //
      -st, ct, 0,  //
      0, 0, 1;
  return J;
}

MatrixXd PaperJ(MpcModel m, double th, double ps) { return m == MpcModel::kFiveDof ? PaperJ5(th, ps) : PaperJ3(th); }

/// X(k+l|k), l = 1..Np, by stepping eq. (16) one sample at a time with J given by `jacobian(X)`.
template <class JacobianOf>
VectorXd SimulateSteps(int nv, int Np, double T, const VectorXd& X0, const VectorXd& dV, JacobianOf jacobian) {
  const int nx = 2 * nv;
  VectorXd out(Np * nx);
  VectorXd X = X0;
  for (int j = 0; j < Np; ++j) {
    const MatrixXd J = jacobian(X);
    const VectorXd v = X.tail(nv) + dV.segment(j * nv, nv);  // eq. (15): v(k+j) = v(k+j-1) + Δv(k+j)
    VectorXd Xn(nx);
    Xn.head(nv) = X.head(nv) + T * J * v;  // eq. (13)
    Xn.tail(nv) = v;
    X = Xn;
    out.segment(j * nx, nx) = X;
  }
  return out;
}

/// A random 6-DOF pose with roll 0 and |θ| < 1.2.
Vector6 RandomEta(std::mt19937& rng) {
  Vector6 eta;
  eta << Uniform(rng, -50, 50), Uniform(rng, -50, 50), Uniform(rng, 0, 80), 0.0, Uniform(rng, -1.2, 1.2),
      Uniform(rng, -3.0, 3.0);
  return eta;
}

Vector6 RandomNu(std::mt19937& rng) {
  Vector6 nu;
  nu << Uniform(rng, 0.5, 2.0), Uniform(rng, -0.3, 0.3), Uniform(rng, -0.3, 0.3), 0.0, Uniform(rng, -0.1, 0.1),
      Uniform(rng, -0.1, 0.1);
  return nu;
}

/// N samples whose pose is near `eta` (angles within ±0.5 rad, no wrapping across ±π).
std::vector<reference::ReferenceSample> RandomPreview(std::mt19937& rng, const Vector6& eta, int N) {
  std::vector<reference::ReferenceSample> s(static_cast<std::size_t>(N));
  for (auto& r : s) {
    r.eta = eta;
    for (int i = 0; i < 3; ++i) r.eta[i] += Uniform(rng, -3.0, 3.0);
    r.eta[4] += Uniform(rng, -0.5, 0.5);
    r.eta[5] += Uniform(rng, -0.5, 0.5);
    r.eta[3] = Uniform(rng, -1.0, 1.0);  // roll of the reference: not part of either model
  }
  return s;
}

/// Weights and limits different on every coordinate (so that an index mix-up shows).
MpcGuidanceParams DistinctParams(MpcModel model, int horizon) {
  MpcGuidanceParams p = model == MpcModel::kFiveDof ? MpcGuidanceParams::FiveDofPaper() : MpcGuidanceParams::ThreeDofPaper();
  p.horizon = horizon;
  p.sample_time = 0.07;
  p.pose_weight << 2.0, 3.0, 5.0, 7.0, 11.0, 13.0;
  p.increment_weight << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  p.increment_min << -0.1, -0.2, -0.3, -0.4, -0.5, -0.6;
  p.increment_max << 0.15, 0.25, 0.35, 0.45, 0.55, 0.65;
  p.pose_min << -10, -20, -30, -1, -1.1, -3.5;
  p.pose_max << 40, 50, 60, 1, 1.2, 3.6;
  p.velocity_min << -1, -2, -3, -4, -0.15, -0.25;
  p.velocity_max << 1.5, 2.5, 3.5, 4.5, 0.16, 0.26;
  return p;
}

/// The model's entries of a 6-vector.
VectorXd Pick(const Vector6& v, const std::array<int, 5>& index, int n) {
  VectorXd out(n);
  for (int c = 0; c < n; ++c) out[c] = v[index[c]];
  return out;
}

/// W(k) of eq. (25) evaluated directly: step-by-step prediction, sum of weighted squares.
double DirectCost(const MpcGuidanceParams& p, const Vector6& eta, const Vector6& nu_prev,
                  const std::vector<reference::ReferenceSample>& preview, const VectorXd& dV) {
  const auto& L = control::mpc::LayoutOf(p.model);
  const int nv = L.n, nx = 2 * nv;
  VectorXd X0(nx);
  X0 << Pick(eta, L.pose_index, nv), Pick(nu_prev, L.velocity_index, nv);
  const MatrixXd J = PaperJ(p.model, eta[4], eta[5]);
  const VectorXd Xs = SimulateSteps(nv, p.horizon, p.sample_time, X0, dV, [&](const VectorXd&) { return J; });
  const VectorXd qx = Pick(p.pose_weight, L.pose_index, nv), qu = Pick(p.increment_weight, L.velocity_index, nv);
  double W = 0.0;
  for (int l = 1; l <= p.horizon; ++l) {
    const VectorXd e = Xs.segment((l - 1) * nx, nv) - Pick(preview[static_cast<std::size_t>(l - 1)].eta, L.pose_index, nv);
    const VectorXd du = dV.segment((l - 1) * nv, nv);
    W += e.dot(qx.cwiseProduct(e)) + du.dot(qu.cwiseProduct(du));
  }
  return W;
}

// ---- the prediction model, eqs. (13)-(21) ----------------------------------------------------

TEST(MpcPrediction, KinematicMatrixIsThePaperEq14AndTheProjectJacobianAtZeroRoll) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const double th = Uniform(rng, -1.4, 1.4), ps = Uniform(rng, -kPi, kPi);
    control::mpc::JacobianMatrix J;
    KinematicMatrix(MpcModel::kFiveDof, th, ps, &J);
    EXPECT_LT((MatrixXd(J) - PaperJ5(th, ps)).cwiseAbs().maxCoeff(), 1e-14) << th << " " << ps;
    KinematicMatrix(MpcModel::kThreeDof, th, ps, &J);
    EXPECT_LT((MatrixXd(J) - PaperJ3(th)).cwiseAbs().maxCoeff(), 1e-14) << th;
    // The 5-DOF J is the project's J(eta) (Fossen eq. 2.53) without the roll row and column.
    const Matrix6 J6 = math::KinematicJacobian(Vector3(0.0, th, ps));
    const int idx[5] = {0, 1, 2, 4, 5};
    KinematicMatrix(MpcModel::kFiveDof, th, ps, &J);
    for (int r = 0; r < 5; ++r) {
      for (int c = 0; c < 5; ++c) EXPECT_EQ(J(r, c), J6(idx[r], idx[c]));
    }
    // What the dropped row would say: roll rate tan(theta) r at phi = 0 (zero under the locked-roll convention).
    EXPECT_NEAR(J6(3, 5), std::tan(th), 1e-12);
  }
}

TEST(MpcPrediction, OneStepMatricesAreEq16) {
  for (MpcModel m : {MpcModel::kFiveDof, MpcModel::kThreeDof}) {
    KinematicPrediction pred(m, 4, 0.1);
    const double th = 0.3, ps = -2.0;
    pred.Linearize(th, ps);
    const int nv = pred.num_velocities(), nx = pred.num_states();
    ASSERT_EQ(nx, 2 * nv);
    MatrixXd A = MatrixXd::Identity(nx, nx), B = MatrixXd::Zero(nx, nv), C = MatrixXd::Zero(nv, nx);
    A.topRightCorner(nv, nv) = 0.1 * PaperJ(m, th, ps);
    B.topRows(nv) = 0.1 * PaperJ(m, th, ps);
    B.bottomRows(nv).setIdentity();
    C.leftCols(nv).setIdentity();
    EXPECT_LT((MatrixXd(pred.A()) - A).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((MatrixXd(pred.B()) - B).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_EQ(MatrixXd(pred.C()), C);
  }
}

TEST(MpcPrediction, CondensedMatricesAreTheMatrixPowersOfEq21) {
  for (MpcModel m : {MpcModel::kFiveDof, MpcModel::kThreeDof}) {
    for (int Np : {1, 2, 5, 9}) {
      KinematicPrediction pred(m, Np, 0.1);
      pred.Linearize(-0.4, 1.1);
      pred.Condense();
      const int nv = pred.num_velocities(), nx = pred.num_states();
      const MatrixXd A = pred.A(), B = pred.B();
      ASSERT_EQ(pred.A_bar().rows(), Np * nx);
      ASSERT_EQ(pred.B_bar().cols(), Np * nv);
      MatrixXd Al = MatrixXd::Identity(nx, nx);
      for (int l = 1; l <= Np; ++l) {
        Al = A * Al;  // A^l
        EXPECT_LT((pred.A_bar().block((l - 1) * nx, 0, nx, nx) - Al).cwiseAbs().maxCoeff(), 1e-13) << l;
        for (int j = 0; j < Np; ++j) {
          MatrixXd expected = MatrixXd::Zero(nx, nv);
          if (j < l) {
            MatrixXd P = MatrixXd::Identity(nx, nx);
            for (int i = 0; i < l - 1 - j; ++i) P = A * P;  // A^(l-1-j)
            expected = P * B;
          }
          EXPECT_LT((pred.B_bar().block((l - 1) * nx, j * nv, nx, nv) - expected).cwiseAbs().maxCoeff(), 1e-13)
              << "Np " << Np << " l " << l << " j " << j;
        }
      }
    }
  }
}

TEST(MpcPrediction, CondensedPredictionEqualsStepByStepSimulationOfEq16) {
  std::mt19937 rng(2);
  for (MpcModel m : {MpcModel::kFiveDof, MpcModel::kThreeDof}) {
    for (int Np : {1, 5, 12}) {
      KinematicPrediction pred(m, Np, 0.1);
      const int nv = pred.num_velocities(), nx = pred.num_states();
      for (int trial = 0; trial < 20; ++trial) {
        const Vector6 eta = RandomEta(rng), nu = RandomNu(rng);
        VectorXd X0(nx);
        pred.AugmentedState(eta, nu, X0);
        const VectorXd dV = RandomVector(rng, Np * nv, -0.8, 0.8);
        pred.Linearize(eta[4], eta[5]);
        pred.Condense();
        VectorXd X_bar(Np * nx);
        pred.Predict(X0, dV, X_bar);
        const MatrixXd J = PaperJ(m, eta[4], eta[5]);
        const VectorXd sim = SimulateSteps(nv, Np, 0.1, X0, dV, [&](const VectorXd&) { return J; });
        EXPECT_LT((X_bar - sim).cwiseAbs().maxCoeff(), 1e-11) << "model " << static_cast<int>(m) << " Np " << Np;
        // And the explicit product of eq. (20).
        const VectorXd direct = pred.A_bar() * X0 + pred.B_bar() * dV;
        EXPECT_LT((X_bar - direct).cwiseAbs().maxCoeff(), 1e-11);
      }
    }
  }
}

TEST(MpcPrediction, JacobianIsFrozenAtTheCurrentAttitudeOverTheHorizon) {
  // With pitch and yaw rates the predicted attitude changes along the horizon; eq. (21) still
  // uses J(k) in every block. Stepping with J re-evaluated at the predicted attitude differs.
  KinematicPrediction pred(MpcModel::kFiveDof, 10, 0.1);
  Vector6 eta = Vector6::Zero(), nu = Vector6::Zero();
  eta[4] = 0.2;
  eta[5] = 0.5;
  nu << 1.5, 0.0, 0.0, 0.0, 0.0, 0.0;
  VectorXd X0(10);
  pred.AugmentedState(eta, nu, X0);
  VectorXd dV = VectorXd::Zero(50);
  dV[3] = 0.3;  // q increment at k: pitch rate 0.3 rad/s for the whole horizon
  dV[4] = 0.4;  // r increment at k
  pred.Linearize(eta[4], eta[5]);
  pred.Condense();
  VectorXd X_bar(100);
  pred.Predict(X0, dV, X_bar);
  const VectorXd frozen = SimulateSteps(5, 10, 0.1, X0, dV, [&](const VectorXd&) { return PaperJ5(eta[4], eta[5]); });
  const VectorXd moving = SimulateSteps(5, 10, 0.1, X0, dV, [&](const VectorXd& X) { return PaperJ5(X[3], X[4]); });
  EXPECT_LT((X_bar - frozen).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ((X_bar - moving).head(10).cwiseAbs().maxCoeff(), 0.0);  // X(k+1|k): both use J(k)
  EXPECT_GT((X_bar - moving).segment(90, 3).cwiseAbs().maxCoeff(), 0.05);  // X(k+10|k): positions differ
}

TEST(MpcPrediction, PoseAndVelocityLayouts) {
  KinematicPrediction p5(MpcModel::kFiveDof, 3, 0.1), p3(MpcModel::kThreeDof, 3, 0.1);
  Vector6 eta, nu;
  eta << 1, 2, 3, 4, 5, 6;
  nu << 7, 8, 9, 10, 11, 12;
  VectorXd X5(10), X3(6);
  p5.AugmentedState(eta, nu, X5);
  p3.AugmentedState(eta, nu, X3);
  EXPECT_EQ(X5, (VectorXd(10) << 1, 2, 3, 5, 6, 7, 8, 9, 11, 12).finished());
  EXPECT_EQ(X3, (VectorXd(6) << 1, 3, 5, 7, 9, 11).finished());
  EXPECT_EQ(p3.ScatterVelocity(X3.tail(3)), (Vector6() << 7, 0, 9, 0, 11, 0).finished());
  EXPECT_EQ(p5.ScatterVelocity(X5.tail(5)), (Vector6() << 7, 8, 9, 0, 11, 12).finished());
}

TEST(MpcPrediction, RejectsBadHorizonAndSampleTime) {
  try {
    KinematicPrediction p(MpcModel::kFiveDof, 0, 0.1);
    FAIL() << "horizon 0 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "horizon");
  }
  try {
    KinematicPrediction p(MpcModel::kThreeDof, 5, -0.1);
    FAIL() << "negative sample time accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "sample_time");
  }
}

// ---- the MPC problem, eqs. (23)-(30) ---------------------------------------------------------

TEST(MpcProblem, DefaultsAreThePaperTables) {
  const MpcGuidanceParams p5 = MpcGuidanceParams::FiveDofPaper();
  const MpcGuidanceParams p3 = MpcGuidanceParams::ThreeDofPaper();
  EXPECT_EQ(p5.model, MpcModel::kFiveDof);
  EXPECT_EQ(p3.model, MpcModel::kThreeDof);
  for (const auto* p : {&p5, &p3}) {
    EXPECT_EQ(p->horizon, 5);         // Table 1: N_p = 5
    EXPECT_EQ(p->sample_time, 0.1);   // Table 1: T = 0.1
    for (int i : {0, 1, 2, 4, 5}) {
      EXPECT_EQ(p->pose_weight[i], 1e5);       // Q_x = diag(10^5, ...)
      EXPECT_EQ(p->increment_weight[i], 1e-4);  // Q_u = diag(10^-4, ...)
      EXPECT_EQ(p->increment_max[i], 0.8);
      EXPECT_EQ(p->increment_min[i], -0.8);
      EXPECT_EQ(p->pose_min[i], -p->pose_max[i]);
      EXPECT_EQ(p->velocity_min[i], -p->velocity_max[i]);
    }
    EXPECT_EQ(p->pose_max[0], 200.0);
    EXPECT_EQ(p->pose_max[2], 200.0);
    EXPECT_EQ(p->pose_max[4], 2.0 * kPi);
    EXPECT_EQ(p->velocity_max[0], 10.0);
    EXPECT_EQ(p->velocity_max[2], 10.0);
  }
  EXPECT_EQ(p5.velocity_max[4], kPi / 20.0);  // Table 2: q <= pi/20
  EXPECT_EQ(p5.velocity_max[5], kPi / 25.0);  // Table 2: r <= pi/25
  EXPECT_EQ(p3.velocity_max[4], kPi / 25.0);  // Table 3: q <= pi/25
  // Sizes: n = N_p n_v; all paper limits finite: 2 n box rows + 2 N_p n_x state rows.
  const MpcProblemBuilder b5(p5), b3(p3);
  EXPECT_EQ(b5.num_variables(), 25);
  EXPECT_EQ(b5.num_inequalities(), 50 + 100);
  EXPECT_EQ(b3.num_variables(), 15);
  EXPECT_EQ(b3.num_inequalities(), 30 + 60);
  EXPECT_EQ(b5.preview_request().samples, 5);
  EXPECT_EQ(b5.preview_request().spacing, 0.1);
}

struct KeyRecorder {
  std::vector<std::string> keys;
  template <class T>
  void Visit(const char* key, T*, bool = false) {
    keys.emplace_back(key);
  }
};

TEST(MpcProblem, SerializeVisitsEveryField) {
  MpcGuidanceParams p;
  KeyRecorder rec;
  p.Serialize(&rec);
  const std::vector<std::string> expected = {"model", "horizon", "sample_time", "pose_weight", "increment_weight",
                                             "increment_min", "increment_max", "pose_min", "pose_max",
                                             "velocity_min", "velocity_max", "theta_max"};
  EXPECT_EQ(rec.keys, expected);
  // The numeric fields as the project's VectorArchive sees them, written through their addresses.
  auto fields = scenario::internal::CollectFields(&p);
  EXPECT_EQ(fields.size(), 2u + 8u * 6u);  // sample_time, theta_max, eight 6-vectors
  for (auto& [name, ptr] : fields) {
    if (name == "pose_weight[4]") *ptr = 42.0;
  }
  EXPECT_EQ(p.pose_weight[4], 42.0);
  EXPECT_EQ(EnumName(MpcModel::kThreeDof), "three_dof");
  EXPECT_EQ(EnumFromName<MpcModel>("five_dof"), MpcModel::kFiveDof);
}

TEST(MpcProblem, ValidationNamesTheKey) {
  auto key_of = [](MpcGuidanceParams p) -> std::string {
    try {
      MpcProblemBuilder b(p);
    } catch (const Error& e) {
      return e.key();
    }
    return "(accepted)";
  };
  MpcGuidanceParams p;
  EXPECT_EQ(key_of(p), "(accepted)");
  p.horizon = 0;
  EXPECT_EQ(key_of(p), "horizon");
  p = {};
  p.sample_time = 0.0;
  EXPECT_EQ(key_of(p), "sample_time");
  p = {};
  p.pose_weight[4] = -1.0;
  EXPECT_EQ(key_of(p), "pose_weight.theta");
  p = {};
  p.increment_weight[5] = 0.0;
  EXPECT_EQ(key_of(p), "increment_weight.yaw");
  p = {};
  p.increment_max[0] = -1.0;  // below increment_min.surge = -0.8
  EXPECT_EQ(key_of(p), "increment_max.surge");
  p = {};
  p.pose_min[2] = std::nan("");
  EXPECT_EQ(key_of(p), "pose_min.z");
  p = {};
  p.velocity_max[4] = -1.0;
  EXPECT_EQ(key_of(p), "velocity_max.pitch");
  p = {};
  p.theta_max = 1.6;
  EXPECT_EQ(key_of(p), "theta_max");
  // Coordinates the model does not have are not read: the 3-DOF model ignores sway and yaw.
  p = MpcGuidanceParams::ThreeDofPaper();
  p.increment_weight[1] = -5.0;
  p.pose_weight[5] = std::nan("");
  EXPECT_EQ(key_of(p), "(accepted)");
  p.increment_weight[2] = 0.0;
  EXPECT_EQ(key_of(p), "increment_weight.heave");
  // Infinite limits are allowed (no limit).
  p = {};
  p.pose_max[0] = kInfinity();
  EXPECT_EQ(key_of(p), "(accepted)");
}

TEST(MpcProblem, QpCostEqualsTheDirectSumOfSquares) {
  std::mt19937 rng(3);
  for (MpcModel m : {MpcModel::kFiveDof, MpcModel::kThreeDof}) {
    for (int Np : {1, 5, 11}) {
      const MpcGuidanceParams p = DistinctParams(m, Np);
      MpcProblemBuilder b(p);
      optim::QpProblem qp = b.MakeProblem();
      for (int trial = 0; trial < 10; ++trial) {
        const Vector6 eta = RandomEta(rng), nu = RandomNu(rng);
        const auto preview = RandomPreview(rng, eta, Np + 2);  // longer previews are fine
        b.Build(eta, nu, preview, &qp);
        EXPECT_TRUE(qp.H.isApprox(qp.H.transpose(), 0.0)) << "H not exactly symmetric";
        for (int k = 0; k < 5; ++k) {
          const VectorXd dV = RandomVector(rng, b.num_variables(), -1.0, 1.0);
          const double direct = DirectCost(p, eta, nu, preview, dV);
          EXPECT_NEAR(qp.Cost(dV) + b.cost_constant(), direct, 1e-9 * std::max(1.0, direct));
        }
        // At dV = 0 the cost is the constant: the free response's tracking error.
        EXPECT_NEAR(b.cost_constant(), DirectCost(p, eta, nu, preview, VectorXd::Zero(b.num_variables())), 1e-9 * (1.0 + b.cost_constant()));
      }
    }
  }
}

TEST(MpcProblem, HessianAndGradientAreTheCondensedForms) {
  // H = 2 (Θ' Q̄x Θ + Q̄u), g = 2 Θ' Q̄x (C̄ Ā X - P_d) with Θ = C̄ B̄, by explicit matrix products.
  std::mt19937 rng(4);
  for (MpcModel m : {MpcModel::kFiveDof, MpcModel::kThreeDof}) {
    const int Np = 6;
    const MpcGuidanceParams p = DistinctParams(m, Np);
    MpcProblemBuilder b(p);
    optim::QpProblem qp = b.MakeProblem();
    const Vector6 eta = RandomEta(rng), nu = RandomNu(rng);
    const auto preview = RandomPreview(rng, eta, Np);
    b.Build(eta, nu, preview, &qp);
    const auto& pred = b.prediction();
    const int nv = pred.num_velocities(), nx = pred.num_states(), n = Np * nv;
    MatrixXd Cbar = MatrixXd::Zero(Np * nv, Np * nx);
    for (int l = 0; l < Np; ++l) Cbar.block(l * nv, l * nx, nv, nx) = pred.C();
    const MatrixXd Theta = Cbar * pred.B_bar();
    const auto& L = pred.layout();
    VectorXd qx(Np * nv), qu(Np * nv);
    for (int l = 0; l < Np; ++l) {
      qx.segment(l * nv, nv) = Pick(p.pose_weight, L.pose_index, nv);
      qu.segment(l * nv, nv) = Pick(p.increment_weight, L.velocity_index, nv);
    }
    VectorXd X0(nx);
    pred.AugmentedState(eta, nu, X0);
    VectorXd Pd(Np * nv);
    for (int l = 0; l < Np; ++l) Pd.segment(l * nv, nv) = Pick(preview[static_cast<std::size_t>(l)].eta, L.pose_index, nv);
    const VectorXd E = Cbar * pred.A_bar() * X0 - Pd;
    const MatrixXd H = 2.0 * (Theta.transpose() * qx.asDiagonal() * Theta + MatrixXd(qu.asDiagonal()));
    const VectorXd g = 2.0 * Theta.transpose() * qx.asDiagonal() * E;
    EXPECT_LT((qp.H - H).cwiseAbs().maxCoeff(), 1e-10 * H.cwiseAbs().maxCoeff());
    EXPECT_LT((qp.g - g).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + g.cwiseAbs().maxCoeff()));
    EXPECT_NEAR(b.cost_constant(), E.dot(qx.cwiseProduct(E)), 1e-10 * (1.0 + b.cost_constant()));
    EXPECT_EQ(qp.num_equalities(), 0);
    EXPECT_EQ(qp.num_variables(), n);
    // Strictly convex (Q_u > 0).
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(qp.H);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  }
}

TEST(MpcProblem, InequalityRowsAreExactlyTheBoxAndStateLimits) {
  std::mt19937 rng(5);
  for (MpcModel m : {MpcModel::kFiveDof, MpcModel::kThreeDof}) {
    for (int Np : {1, 4, 7}) {
      const MpcGuidanceParams p = DistinctParams(m, Np);
      MpcProblemBuilder b(p);
      optim::QpProblem qp = b.MakeProblem();
      const auto& L = b.prediction().layout();
      const int nv = L.n, nx = 2 * nv;
      ASSERT_EQ(b.num_inequalities(), 2 * Np * nv + 2 * Np * nx);
      const VectorXd umax = Pick(p.increment_max, L.velocity_index, nv), umin = Pick(p.increment_min, L.velocity_index, nv);
      VectorXd xmax(nx), xmin(nx);
      xmax << Pick(p.pose_max, L.pose_index, nv), Pick(p.velocity_max, L.velocity_index, nv);
      xmin << Pick(p.pose_min, L.pose_index, nv), Pick(p.velocity_min, L.velocity_index, nv);
      for (int trial = 0; trial < 10; ++trial) {
        Vector6 eta = RandomEta(rng);
        eta.head<3>() = Vector3(Uniform(rng, -5, 35), Uniform(rng, -15, 45), Uniform(rng, -25, 55));
        eta[4] = Uniform(rng, -0.9, 0.9);
        eta[5] = Uniform(rng, -3.0, 3.0);
        Vector6 nu = RandomNu(rng);
        nu[0] = Uniform(rng, -0.9, 1.4);
        const auto preview = RandomPreview(rng, eta, Np);
        b.Build(eta, nu, preview, &qp);
        VectorXd X0(nx);
        b.prediction().AugmentedState(eta, nu, X0);
        const MatrixXd J = PaperJ(m, eta[4], eta[5]);
        for (int k = 0; k < 5; ++k) {
          const VectorXd dV = RandomVector(rng, Np * nv, -0.7, 0.7);
          const VectorXd X = SimulateSteps(nv, Np, p.sample_time, X0, dV, [&](const VectorXd&) { return J; });
          const VectorXd slack = qp.A_in * dV - qp.b_in;  // <= 0 where satisfied
          // Brute force: every limit, in the order of eq. (30).
          std::vector<double> expected;
          for (int j = 0; j < Np; ++j)
            for (int c = 0; c < nv; ++c) expected.push_back(dV[j * nv + c] - umax[c]);
          for (int j = 0; j < Np; ++j)
            for (int c = 0; c < nv; ++c) expected.push_back(umin[c] - dV[j * nv + c]);
          for (int l = 1; l <= Np; ++l)
            for (int c = 0; c < nx; ++c) expected.push_back(X[(l - 1) * nx + c] - xmax[c]);
          for (int l = 1; l <= Np; ++l)
            for (int c = 0; c < nx; ++c) expected.push_back(xmin[c] - X[(l - 1) * nx + c]);
          ASSERT_EQ(static_cast<int>(expected.size()), slack.size());
          bool feasible_direct = true;
          for (int r = 0; r < slack.size(); ++r) {
            EXPECT_NEAR(slack[r], expected[static_cast<std::size_t>(r)], 1e-10) << "row " << r;
            feasible_direct = feasible_direct && expected[static_cast<std::size_t>(r)] <= 0.0;
          }
          EXPECT_EQ(feasible_direct, (slack.array() <= 0.0).all());
        }
      }
      // The row descriptions say the same.
      const auto rows = b.constraint_rows();
      EXPECT_EQ(rows[0].kind, MpcRowKind::kIncrementMax);
      EXPECT_EQ(rows[static_cast<std::size_t>(Np * nv)].kind, MpcRowKind::kIncrementMin);
      const MpcConstraintRow& s = rows[static_cast<std::size_t>(2 * Np * nv + (Np - 1) * nx + 1)];
      EXPECT_EQ(s.kind, MpcRowKind::kStateMax);
      EXPECT_EQ(s.step, Np);
      EXPECT_EQ(s.component, 1);
      EXPECT_EQ(s.limit, xmax[1]);
      EXPECT_EQ(rows.back().kind, MpcRowKind::kStateMin);
      EXPECT_EQ(rows.back().step, Np);
      EXPECT_EQ(rows.back().component, nx - 1);
    }
  }
}

TEST(MpcProblem, InfiniteLimitsLeaveTheirRowsOut) {
  MpcGuidanceParams p = MpcGuidanceParams::FiveDofPaper();
  p.pose_min = Vector6::Constant(-kInfinity());
  p.pose_max = Vector6::Constant(kInfinity());
  p.velocity_max[0] = kInfinity();  // no upper surge-speed limit
  p.increment_min[5] = -kInfinity();
  MpcProblemBuilder b(p);
  const int Np = 5;
  // Box: 25 max rows + 20 min rows (no yaw lower bound); states: velocity rows only, 4 max + 5 min per step.
  EXPECT_EQ(b.num_inequalities(), 25 + 20 + Np * 4 + Np * 5);
  for (const MpcConstraintRow& r : b.constraint_rows()) {
    EXPECT_TRUE(std::isfinite(r.limit));
    if (r.kind == MpcRowKind::kStateMax || r.kind == MpcRowKind::kStateMin) {
      EXPECT_GE(r.component, 5);
    }
    if (r.kind == MpcRowKind::kStateMax) {
      EXPECT_NE(r.component, 5);  // v(k+l-1).u has no max
    }
    if (r.kind == MpcRowKind::kIncrementMin) {
      EXPECT_NE(r.component, 4);  // Δv.r has no min
    }
  }
  optim::QpProblem qp = b.MakeProblem();
  std::mt19937 rng(6);
  const Vector6 eta = RandomEta(rng), nu = RandomNu(rng);
  b.Build(eta, nu, RandomPreview(rng, eta, Np), &qp);
  EXPECT_TRUE(qp.b_in.allFinite());
  EXPECT_TRUE(qp.A_in.allFinite());
}

TEST(MpcProblem, ReLinearizationUsesTheCurrentAttitude) {
  MpcProblemBuilder b(MpcGuidanceParams::FiveDofPaper());
  optim::QpProblem qp = b.MakeProblem();
  const double T = 0.1;
  Vector6 nu = Vector6::Zero();
  nu[0] = 1.0;
  for (const auto& att : {std::pair{0.3, -1.0}, std::pair{-0.6, 2.5}, std::pair{0.0, 0.0}}) {
    Vector6 eta = Vector6::Zero();
    eta << 1.0, 2.0, 3.0, 0.0, att.first, att.second;
    // The reference attitude differs from the measured one: J(k) must use the measured attitude.
    std::vector<reference::ReferenceSample> preview(5);
    for (auto& s : preview) {
      s.eta = eta;
      s.eta[4] = 0.1;
      s.eta[5] = 0.7;
    }
    b.Build(eta, nu, preview, &qp);
    const MatrixXd J = PaperJ5(att.first, att.second);
    EXPECT_LT((MatrixXd(b.prediction().J()) - J).cwiseAbs().maxCoeff(), 1e-14);
    // The X_max rows of the pose at k+3 are 3 T J, 2 T J, 1 T J on Δv(k), Δv(k+1), Δv(k+2): the same
    // J(k) at every step of the horizon.
    const int first_state_max_row = 2 * 25;
    for (int c = 0; c < 5; ++c) {
      const int r = first_state_max_row + 2 * 10 + c;  // X(k+3|k), component c
      for (int j = 0; j < 5; ++j) {
        const double coef = j < 3 ? (3 - j) * T : 0.0;
        for (int i = 0; i < 5; ++i) EXPECT_NEAR(qp.A_in(r, j * 5 + i), coef * J(c, i), 1e-14) << r << " " << j << " " << i;
      }
    }
  }
  // Pitch guard (not in the paper): J(k) at theta_max, reported.
  Vector6 eta = Vector6::Zero();
  eta[4] = 1.5;
  std::vector<reference::ReferenceSample> preview(5);
  for (auto& s : preview) s.eta = eta;
  EXPECT_TRUE(b.Build(eta, nu, preview, &qp).pitch_guard_acted);
  EXPECT_LT((MatrixXd(b.prediction().J()) - PaperJ5(1.4, 0.0)).cwiseAbs().maxCoeff(), 1e-14);
  eta[4] = 1.3;
  EXPECT_FALSE(b.Build(eta, nu, preview, &qp).pitch_guard_acted);
}

TEST(MpcProblem, ReferenceAnglesAreUnwrappedAlongTheHorizon) {
  MpcProblemBuilder b(MpcGuidanceParams::FiveDofPaper());
  optim::QpProblem qp = b.MakeProblem();
  Vector6 eta = Vector6::Zero();
  eta[5] = 3.0;  // heading near +pi
  const double psi_ref[5] = {3.1, -3.1, -3.0, 3.0, -2.9};  // crossing ±pi and back
  std::vector<reference::ReferenceSample> preview(5);
  for (int l = 0; l < 5; ++l) {
    preview[static_cast<std::size_t>(l)].eta = eta;
    preview[static_cast<std::size_t>(l)].eta[5] = psi_ref[l];
  }
  b.Build(eta, Vector6::Zero(), preview, &qp);
  const double expected[5] = {3.1, 2 * kPi - 3.1, 2 * kPi - 3.0, 3.0, 2 * kPi - 2.9};
  for (int l = 0; l < 5; ++l) EXPECT_NEAR(b.reference_poses()[l * 5 + 4], expected[l], 1e-12) << l;
  const VectorXd g = qp.g;
  const double c = b.cost_constant();
  // The same problem as with the continuous reference written out directly.
  for (int l = 0; l < 5; ++l) preview[static_cast<std::size_t>(l)].eta[5] = expected[l];
  b.Build(eta, Vector6::Zero(), preview, &qp);
  EXPECT_LT((qp.g - g).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(b.cost_constant(), c, 1e-9);
  EXPECT_LT(c, 1e5 * 5 * 0.4 * 0.4);  // the heading errors are all < 0.4 rad, not ~2π
}

/// The unconstrained minimizer: H x = -g (LDLT).
VectorXd SolveUnconstrained(const optim::QpProblem& qp) { return qp.H.ldlt().solve(-qp.g); }

TEST(MpcProblem, UnconstrainedMinimizerIsTheBruteForceMinimumOfTheDirectCost) {
  std::mt19937 rng(7);
  for (MpcModel m : {MpcModel::kFiveDof, MpcModel::kThreeDof}) {
    const MpcGuidanceParams p = DistinctParams(m, 4);
    MpcProblemBuilder b(p);
    optim::QpProblem qp = b.MakeProblem();
    const Vector6 eta = RandomEta(rng), nu = RandomNu(rng);
    const auto preview = RandomPreview(rng, eta, 4);
    b.Build(eta, nu, preview, &qp);
    const VectorXd x = SolveUnconstrained(qp);
    const double best = DirectCost(p, eta, nu, preview, x);
    for (int k = 0; k < 200; ++k) {
      const VectorXd d = RandomVector(rng, b.num_variables(), -1e-2, 1e-2);
      EXPECT_GE(DirectCost(p, eta, nu, preview, x + d), best);
    }
    // Stationarity of the direct cost by central differences.
    for (int i = 0; i < b.num_variables(); ++i) {
      VectorXd e = VectorXd::Zero(b.num_variables());
      e[i] = 1e-4;
      const double slope = (DirectCost(p, eta, nu, preview, x + e) - DirectCost(p, eta, nu, preview, x - e)) / 2e-4;
      EXPECT_NEAR(slope, 0.0, 1e-6 * (1.0 + best));
    }
  }
}

/// Nonlinear kinematics of the model (eqs. 6, 7 = J(η) v with the current attitude), RK4 over one
/// sample with the velocity held: the "plant" of a closed loop with a perfect velocity loop.
VectorXd PropagateKinematics(MpcModel m, const VectorXd& G, const VectorXd& v, double T, int substeps) {
  auto f = [&](const VectorXd& g) -> VectorXd {
    const double th = m == MpcModel::kFiveDof ? g[3] : g[2];
    const double ps = m == MpcModel::kFiveDof ? g[4] : 0.0;
    return PaperJ(m, th, ps) * v;
  };
  VectorXd x = G;
  const double h = T / substeps;
  for (int s = 0; s < substeps; ++s) {
    const VectorXd k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

TEST(MpcProblem, UnconstrainedMinimizerDrivesAStraightLineTrackingErrorDown) {
  for (MpcModel m : {MpcModel::kFiveDof, MpcModel::kThreeDof}) {
    MpcGuidanceParams p = m == MpcModel::kFiveDof ? MpcGuidanceParams::FiveDofPaper() : MpcGuidanceParams::ThreeDofPaper();
    MpcProblemBuilder b(p);
    optim::QpProblem qp = b.MakeProblem();
    reference::StraightLineParams line;
    line.start = Vector3(0.0, 0.0, 2.0);
    line.velocity = m == MpcModel::kFiveDof ? Vector3(1.0, 0.5, 0.25) : Vector3(1.0, 0.0, 0.25);
    const reference::ReferenceGenerator gen(std::make_shared<reference::StraightLine>(line),
                                            reference::AttitudeMode::kFromVelocity);
    const reference::ReferenceState rs = gen.CreateState();
    const auto& L = b.prediction().layout();
    const int nv = L.n;
    // Start as in the paper's simulations, eta(0) = (0.5, 0, 0, 0, 0) off the line, at rest.
    Vector6 eta = Vector6::Zero(), nu_prev = Vector6::Zero();
    eta[0] = 0.5;
    std::vector<reference::ReferenceSample> preview(5);
    auto position_error = [&](double t) {
      reference::ReferenceSample r;
      gen.Sample(t, rs, &r);
      return (r.eta.head<3>() - eta.head<3>()).norm();
    };
    const double e0 = position_error(0.0);
    double e_max_late = 0.0, att_err_late = 0.0;
    const double T = p.sample_time;
    for (int k = 0; k < 100; ++k) {
      const double t = k * T;
      for (int l = 1; l <= 5; ++l) gen.Sample(t + l * T, rs, &preview[static_cast<std::size_t>(l - 1)]);
      b.Build(eta, nu_prev, preview, &qp);
      const VectorXd x = SolveUnconstrained(qp);
      const Vector6 nu_d = b.DesiredVelocity(nu_prev, x);  // eq. (27)
      VectorXd G(nv), v(nv);
      b.prediction().PoseOf(eta, G);
      b.prediction().VelocityOf(nu_d, v);
      const VectorXd G1 = PropagateKinematics(m, G, v, T, 10);
      for (int c = 0; c < nv; ++c) eta[L.pose_index[c]] = G1[c];
      nu_prev = nu_d;
      if (k >= 50) {
        e_max_late = std::max(e_max_late, position_error(t + T));
        reference::ReferenceSample r;
        gen.Sample(t + T, rs, &r);
        att_err_late = std::max({att_err_late, std::abs(r.eta[4] - eta[4]),
                                 m == MpcModel::kFiveDof ? std::abs(math::WrapAngle(r.eta[5] - eta[5])) : 0.0});
      }
    }
    EXPECT_GT(e0, 0.4);
    EXPECT_LT(e_max_late, 1e-3 * e0) << "model " << EnumName(m);
    EXPECT_LT(att_err_late, 1e-3) << "model " << EnumName(m);
    // The commanded surge speed approaches the line's speed.
    EXPECT_NEAR(nu_prev[0], line.velocity.norm(), 1e-3);
  }
}

TEST(MpcProblem, BoxConstrainedMinimizerSaturatesTheFirstIncrement) {
  // Only the increment box (state limits removed): solve the box QP by projected gradient (the box
  // is read from the QP's own rows) and check KKT; the reference is far ahead, so the first
  // surge increment is at U_max = 0.8.
  MpcGuidanceParams p = MpcGuidanceParams::ThreeDofPaper();
  p.horizon = 3;
  p.pose_weight << 1.0, 0.0, 1.0, 0.0, 1.0, 0.0;
  p.increment_weight = Vector6::Constant(0.05);
  p.pose_min = Vector6::Constant(-kInfinity());
  p.pose_max = Vector6::Constant(kInfinity());
  p.velocity_min = Vector6::Constant(-kInfinity());
  p.velocity_max = Vector6::Constant(kInfinity());
  MpcProblemBuilder b(p);
  ASSERT_EQ(b.num_inequalities(), 2 * b.num_variables());
  optim::QpProblem qp = b.MakeProblem();
  Vector6 eta = Vector6::Zero(), nu_prev = Vector6::Zero();
  nu_prev[0] = 0.5;
  std::vector<reference::ReferenceSample> preview(3);
  for (int l = 1; l <= 3; ++l) preview[static_cast<std::size_t>(l - 1)].eta[0] = 20.0 + l;  // 20 m ahead
  b.Build(eta, nu_prev, preview, &qp);
  const int n = b.num_variables();
  VectorXd lo = VectorXd::Constant(n, -kInfinity()), hi = VectorXd::Constant(n, kInfinity());
  for (int r = 0; r < qp.num_inequalities(); ++r) {
    int col = -1;
    for (int c = 0; c < n; ++c) {
      if (qp.A_in(r, c) != 0.0) {
        ASSERT_EQ(col, -1) << "a box row with two entries";
        col = c;
      }
    }
    ASSERT_GE(col, 0);
    if (qp.A_in(r, col) > 0) {
      hi[col] = std::min(hi[col], qp.b_in[r] / qp.A_in(r, col));
    } else {
      lo[col] = std::max(lo[col], qp.b_in[r] / qp.A_in(r, col));
    }
  }
  EXPECT_EQ(hi, VectorXd::Constant(n, 0.8));
  EXPECT_EQ(lo, VectorXd::Constant(n, -0.8));
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(qp.H);
  const double step = 1.0 / es.eigenvalues().maxCoeff();
  VectorXd x = VectorXd::Zero(n);
  for (int it = 0; it < 20000; ++it) x = (x - step * (qp.H * x + qp.g)).cwiseMax(lo).cwiseMin(hi);
  const VectorXd grad = qp.H * x + qp.g;
  for (int i = 0; i < n; ++i) {
    if (x[i] >= hi[i] - 1e-9) {
      EXPECT_LE(grad[i], 1e-7) << i;  // pushing up against U_max
    } else if (x[i] <= lo[i] + 1e-9) {
      EXPECT_GE(grad[i], -1e-7) << i;  // pushing down against U_min
    } else {
      EXPECT_NEAR(grad[i], 0.0, 1e-7) << i;
    }
  }
  EXPECT_NEAR(x[0], 0.8, 1e-12);  // first surge increment saturated
  EXPECT_TRUE((qp.A_in * x - qp.b_in).maxCoeff() <= 1e-12);
  // The unconstrained minimizer violates the box (so the box rows matter).
  EXPECT_GT(SolveUnconstrained(qp).cwiseAbs().maxCoeff(), 0.8);
  const Vector6 nu_d = b.DesiredVelocity(nu_prev, x);
  EXPECT_NEAR(nu_d[0], 1.3, 1e-12);  // v_d(k) = v(k-1) + Δv*(k|k), eq. (27)
}

TEST(MpcProblem, DesiredVelocityIsThePreviousVelocityPlusTheFirstIncrement) {
  for (MpcModel m : {MpcModel::kFiveDof, MpcModel::kThreeDof}) {
    MpcGuidanceParams p;
    p.model = m;
    MpcProblemBuilder b(p);
    const int n = b.num_variables(), nv = b.prediction().num_velocities();
    VectorXd dV = VectorXd::LinSpaced(n, 1.0, static_cast<double>(n));
    Vector6 nu_prev;
    nu_prev << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
    const Vector6 nu_d = b.DesiredVelocity(nu_prev, dV);
    const auto& L = b.prediction().layout();
    Vector6 expected = Vector6::Zero();
    for (int c = 0; c < nv; ++c) expected[L.velocity_index[c]] = nu_prev[L.velocity_index[c]] + dV[c];
    EXPECT_EQ(nu_d, expected);
    EXPECT_EQ(nu_d[3], 0.0);  // roll rate never commanded
  }
}

TEST(MpcProblem, BuildDoesNotAllocate) {
  std::mt19937 rng(8);
  if (testing::MallocIsCounted()) {  // the counter sees Eigen's heap allocations
    testing::AllocationGuard probe;
    const VectorXd v = RandomVector(rng, 64, 0.0, 1.0);
    EXPECT_GT(probe.count(), 0u);
    EXPECT_GT(v.sum(), 0.0);
  }
  for (MpcModel m : {MpcModel::kFiveDof, MpcModel::kThreeDof}) {
    for (int Np : {1, 5, 40}) {
      MpcGuidanceParams p = m == MpcModel::kFiveDof ? MpcGuidanceParams::FiveDofPaper() : MpcGuidanceParams::ThreeDofPaper();
      p.horizon = Np;
      MpcProblemBuilder b(p);
      optim::QpProblem qp = b.MakeProblem();
      KinematicPrediction pred(m, Np, 0.1);
      const Vector6 eta = RandomEta(rng), nu = RandomNu(rng);
      const auto preview = RandomPreview(rng, eta, Np);
      const VectorXd dV = RandomVector(rng, b.num_variables(), -0.5, 0.5);
      VectorXd X0(pred.num_states()), X_bar(Np * pred.num_states());
      pred.AugmentedState(eta, nu, X0);
      Vector6 nu_d = Vector6::Zero();
      testing::AllocationGuard guard;
      for (int k = 0; k < 3; ++k) {
        b.Build(eta, nu, preview, &qp);
        nu_d += b.DesiredVelocity(nu, dV);
        pred.Linearize(eta[4], eta[5]);
        pred.Condense();
        pred.Predict(X0, dV, X_bar);
      }
      EXPECT_EQ(guard.count(), 0u) << EnumName(m) << " Np " << Np;
      EXPECT_TRUE(nu_d.allFinite());
    }
  }
}

}  // namespace
}  // namespace uvtrack
