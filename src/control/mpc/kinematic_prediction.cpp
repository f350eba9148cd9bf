// Kinematic prediction model of seed 001, eqs. (13)-(21)
// (include/uvtrack/control/mpc/kinematic_prediction.hpp, docs/controllers/state_transform_mpc.md).
#include "uvtrack/control/mpc/kinematic_prediction.hpp"

#include <cmath>
#include <string>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/math/rotations.hpp"

namespace uvtrack::control::mpc {

namespace {

constexpr ModelLayout kFiveDofLayout{5, {0, 1, 2, 4, 5}, {0, 1, 2, 4, 5}, 3};
constexpr ModelLayout kThreeDofLayout{3, {0, 2, 4, 0, 0}, {0, 2, 4, 0, 0}, 2};

}  // namespace

const ModelLayout& LayoutOf(MpcModel model) {
  return model == MpcModel::kFiveDof ? kFiveDofLayout : kThreeDofLayout;
}

void KinematicMatrix(MpcModel model, double theta, double psi, JacobianMatrix* J) {
  const ModelLayout& L = LayoutOf(model);
  // The project's J(η) = blkdiag(R_NB, T(Θ)) at φ = 0 (docs/conventions.md); the φ row is dropped
  // (roll locked: the locked Euler rate is zero), as are the columns of the absent velocities.
  const Matrix6 J6 = math::KinematicJacobian(Vector3(0.0, theta, model == MpcModel::kFiveDof ? psi : 0.0));
  J->resize(L.n, L.n);
  for (int r = 0; r < L.n; ++r) {
    for (int c = 0; c < L.n; ++c) (*J)(r, c) = J6(L.pose_index[r], L.velocity_index[c]);
  }
}

KinematicPrediction::KinematicPrediction(MpcModel model, int horizon, double sample_time)
    : model_(model), layout_(&LayoutOf(model)), horizon_(horizon), T_(sample_time) {
  if (horizon < 1) {
    throw Error::ForKey("horizon", "the prediction horizon N_p must be >= 1 (got " + std::to_string(horizon) + ")");
  }
  if (!(std::isfinite(sample_time) && sample_time > 0.0)) {
    throw Error::ForKey("sample_time", "the sample time T must be finite and > 0 (got " + FormatNumber(sample_time, 6) + ")");
  }
  nv_ = layout_->n;
  nx_ = 2 * nv_;
  J_ = JacobianMatrix::Zero(nv_, nv_);
  A_ = StateMatrix::Identity(nx_, nx_);
  B_ = InputMatrix::Zero(nx_, nv_);
  B_.bottomRows(nv_).setIdentity();
  C_ = OutputMatrix::Zero(nv_, nx_);
  C_.leftCols(nv_).setIdentity();
  A_bar_ = Eigen::MatrixXd::Zero(horizon_ * nx_, nx_);
  B_bar_ = Eigen::MatrixXd::Zero(horizon_ * nx_, horizon_ * nv_);
  Linearize(0.0, 0.0);
  Condense();
}

void KinematicPrediction::Linearize(double theta, double psi) {
  KinematicMatrix(model_, theta, psi, &J_);
  // Eq. (16): A = [I  T J; O  I], B = [T J; I] (the identity blocks are set at construction).
  A_.topRightCorner(nv_, nv_) = T_ * J_;
  B_.topRows(nv_) = T_ * J_;
}

void KinematicPrediction::Condense() {
  // Eq. (21) with A^l = [I  l T J; O  I] (the block T J of A is nilpotent in A - I) and
  // A^(l-1-j) B = [(l - j) T J; I]: row block l = 1..Np is X(k+l|k), column block j = 0..Np-1 is
  // Δv(k+j|k). J(k) is the same in every block (frozen over the horizon).
  const auto TJ = B_.topRows(nv_);
  for (int l = 1; l <= horizon_; ++l) {
    const int r = (l - 1) * nx_;
    auto Al = A_bar_.block(r, 0, nx_, nx_);
    Al.setIdentity();
    Al.topRightCorner(nv_, nv_) = static_cast<double>(l) * TJ;
    for (int j = 0; j < horizon_; ++j) {
      auto Blj = B_bar_.block(r, j * nv_, nx_, nv_);
      if (j < l) {
        Blj.topRows(nv_) = static_cast<double>(l - j) * TJ;
        Blj.bottomRows(nv_).setIdentity();
      } else {
        Blj.setZero();
      }
    }
  }
}

void KinematicPrediction::Predict(const Eigen::Ref<const Eigen::VectorXd>& X0,
                                  const Eigen::Ref<const Eigen::VectorXd>& delta_V,
                                  Eigen::Ref<Eigen::VectorXd> X_bar) const {
  UVTRACK_CHECK(X0.size() == nx_ && delta_V.size() == num_inputs() && X_bar.size() == horizon_ * nx_,
                "KinematicPrediction::Predict: wrong vector sizes");
  // Block by block along the horizon (B̄ is block lower triangular): no temporaries.
  for (int l = 1; l <= horizon_; ++l) {
    const int r = (l - 1) * nx_;
    auto Xl = X_bar.segment(r, nx_);
    Xl.noalias() = A_bar_.block(r, 0, nx_, nx_) * X0;
    Xl.noalias() += B_bar_.block(r, 0, nx_, l * nv_) * delta_V.head(l * nv_);
  }
}

void KinematicPrediction::PoseOf(const Vector6& eta, Eigen::Ref<Eigen::VectorXd> G) const {
  UVTRACK_CHECK(G.size() == nv_, "KinematicPrediction::PoseOf: wrong size");
  for (int c = 0; c < nv_; ++c) G[c] = eta[layout_->pose_index[c]];
}

void KinematicPrediction::VelocityOf(const Vector6& nu, Eigen::Ref<Eigen::VectorXd> v) const {
  UVTRACK_CHECK(v.size() == nv_, "KinematicPrediction::VelocityOf: wrong size");
  for (int c = 0; c < nv_; ++c) v[c] = nu[layout_->velocity_index[c]];
}

Vector6 KinematicPrediction::ScatterVelocity(const Eigen::Ref<const Eigen::VectorXd>& v) const {
  UVTRACK_CHECK(v.size() == nv_, "KinematicPrediction::ScatterVelocity: wrong size");
  Vector6 nu = Vector6::Zero();
  for (int c = 0; c < nv_; ++c) nu[layout_->velocity_index[c]] = v[c];
  return nu;
}

void KinematicPrediction::AugmentedState(const Vector6& eta, const Vector6& nu_prev, Eigen::Ref<Eigen::VectorXd> X) const {
  UVTRACK_CHECK(X.size() == nx_, "KinematicPrediction::AugmentedState: wrong size");
  PoseOf(eta, X.head(nv_));
  VelocityOf(nu_prev, X.tail(nv_));
}

}  // namespace uvtrack::control::mpc
