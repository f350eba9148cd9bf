// Condensed MPC problem of seed 001, eqs. (23)-(30), and the recovery (26)-(27)
// (include/uvtrack/control/mpc/mpc_problem.hpp, docs/controllers/state_transform_mpc.md).
#include "uvtrack/control/mpc/mpc_problem.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/math/rotations.hpp"

namespace uvtrack::control::mpc {

namespace {

constexpr std::string_view kWho = "mpc_guidance";

std::string Got(double v) {
  std::string s = " (got ";
  s.append(FormatNumber(v, 6)).append(")");
  return s;
}

std::string EntryKey(std::string_view field, std::string_view coordinate) {
  std::string k(field);
  k.append(".").append(coordinate);
  return k;
}

/// Checks the model's entries of a per-coordinate vector: `names` are the coordinate names
/// (kEtaNames or kDofNames), `index` the model's indices into the 6-vector.
template <class Pred>
void CheckEntries(const Vector6& v, std::string_view field, const std::array<std::string_view, 6>& names,
                  const std::array<int, kMaxModelVelocities>& index, int n, Pred ok, std::string_view requirement) {
  for (int c = 0; c < n; ++c) {
    const int i = index[c];
    if (!ok(v[i])) throw Error::ForKey(EntryKey(field, names[i]), std::string(requirement) + Got(v[i]));
  }
}

void CheckLimits(const Vector6& lo, const Vector6& hi, std::string_view lo_field, std::string_view hi_field,
                 const std::array<std::string_view, 6>& names, const std::array<int, kMaxModelVelocities>& index,
                 int n) {
  for (int c = 0; c < n; ++c) {
    const int i = index[c];
    if (std::isnan(lo[i])) throw Error::ForKey(EntryKey(lo_field, names[i]), "must be a number (use -.inf for no limit)");
    if (std::isnan(hi[i])) throw Error::ForKey(EntryKey(hi_field, names[i]), "must be a number (use .inf for no limit)");
    if (!(lo[i] <= hi[i])) {
      std::string msg = "must be >= ";
      msg.append(lo_field).append(".").append(names[i]).append(" = ").append(FormatNumber(lo[i], 6)).append(Got(hi[i]));
      throw Error::ForKey(EntryKey(hi_field, names[i]), msg);
    }
  }
}

MpcGuidanceParams Validated(MpcGuidanceParams p) {
  ValidateMpcGuidanceParams(p);
  return p;
}

}  // namespace

void ValidateMpcGuidanceParams(const MpcGuidanceParams& p) {
  if (p.model != MpcModel::kFiveDof && p.model != MpcModel::kThreeDof) {
    throw Error::ForKey("model", "unknown prediction model; use five_dof or three_dof");
  }
  if (p.horizon < 1) {
    throw Error::ForKey("horizon", "the prediction horizon N_p must be >= 1 (got " + std::to_string(p.horizon) + ")");
  }
  if (!(std::isfinite(p.sample_time) && p.sample_time > 0.0)) {
    throw Error::ForKey("sample_time", "the sample time T must be finite and > 0 s" + Got(p.sample_time));
  }
  const ModelLayout& L = LayoutOf(p.model);
  CheckEntries(p.pose_weight, "pose_weight", kEtaNames, L.pose_index, L.n,
               [](double v) { return std::isfinite(v) && v >= 0.0; }, "the weight Q_x must be finite and >= 0");
  CheckEntries(p.increment_weight, "increment_weight", kDofNames, L.velocity_index, L.n,
               [](double v) { return std::isfinite(v) && v > 0.0; },
               "the weight Q_u must be finite and > 0 (keeps the QP Hessian positive definite)");
  CheckLimits(p.increment_min, p.increment_max, "increment_min", "increment_max", kDofNames, L.velocity_index, L.n);
  CheckLimits(p.pose_min, p.pose_max, "pose_min", "pose_max", kEtaNames, L.pose_index, L.n);
  CheckLimits(p.velocity_min, p.velocity_max, "velocity_min", "velocity_max", kDofNames, L.velocity_index, L.n);
  if (!(p.theta_max > 0.0 && p.theta_max < 0.5 * std::numbers::pi)) {
    throw Error::ForKey("theta_max",
                        "must lie in (0, pi/2) rad (J(k) has 1/cos(theta) in its yaw row)" + Got(p.theta_max));
  }
}

MpcProblemBuilder::MpcProblemBuilder(MpcGuidanceParams p)
    : p_(Validated(std::move(p))),
      prediction_(p_.model, p_.horizon, p_.sample_time),
      pitch_guard_(p_.theta_max, kWho, "theta_max") {
  const ModelLayout& L = prediction_.layout();
  const int Np = p_.horizon;
  nv_ = prediction_.num_velocities();
  nx_ = prediction_.num_states();
  qx_.resize(nv_);
  qu_.resize(nv_);
  angle_mask_.resize(nv_);
  for (int c = 0; c < nv_; ++c) {
    qx_[c] = p_.pose_weight[L.pose_index[c]];
    qu_[c] = p_.increment_weight[L.velocity_index[c]];
    angle_mask_[c] = c >= L.num_positions ? 1.0 : 0.0;
  }
  // Θ block (l, j) = (l - j) T J for j < l, so (Θ' Q̄x Θ) block (a, b) = T² S_ab J' Qx J.
  S_.resize(Np, Np);
  for (int a = 0; a < Np; ++a) {
    for (int b = 0; b < Np; ++b) {
      double s = 0.0;
      for (int l = std::max(a, b) + 1; l <= Np; ++l) s += static_cast<double>((l - a) * (l - b));
      S_(a, b) = s;
    }
  }
  // Rows of (30), in its order, without the rows whose limit is infinite.
  auto add_increment_rows = [&](MpcRowKind kind, const Vector6& limit) {
    for (int j = 0; j < Np; ++j) {
      for (int c = 0; c < nv_; ++c) {
        const double v = limit[L.velocity_index[c]];
        if (std::isfinite(v)) rows_.push_back({kind, j, c, v});
      }
    }
  };
  auto add_state_rows = [&](MpcRowKind kind, const Vector6& pose_limit, const Vector6& velocity_limit) {
    for (int l = 1; l <= Np; ++l) {
      for (int c = 0; c < nx_; ++c) {
        const double v = c < nv_ ? pose_limit[L.pose_index[c]] : velocity_limit[L.velocity_index[c - nv_]];
        if (std::isfinite(v)) rows_.push_back({kind, l, c, v});
      }
    }
  };
  add_increment_rows(MpcRowKind::kIncrementMax, p_.increment_max);
  add_increment_rows(MpcRowKind::kIncrementMin, p_.increment_min);
  add_state_rows(MpcRowKind::kStateMax, p_.pose_max, p_.velocity_max);
  add_state_rows(MpcRowKind::kStateMin, p_.pose_min, p_.velocity_min);

  M_ = Eigen::MatrixXd::Zero(nv_, nv_);
  W_ = Eigen::MatrixXd::Zero(nv_, Np);
  X0_ = Eigen::VectorXd::Zero(nx_);
  X_free_ = Eigen::VectorXd::Zero(Np * nx_);
  P_d_ = Eigen::VectorXd::Zero(Np * nv_);
  E_ = Eigen::VectorXd::Zero(Np * nv_);
  G_ref_ = Eigen::VectorXd::Zero(nv_);
}

optim::QpProblem MpcProblemBuilder::MakeProblem() const {
  return optim::QpProblem(num_variables(), 0, num_inequalities());
}

MpcBuildReport MpcProblemBuilder::Build(const Vector6& eta, const Vector6& nu_prev,
                                        std::span<const reference::ReferenceSample> preview, optim::QpProblem* qp) {
  const int Np = p_.horizon;
  const int n = num_variables();
  const int m = num_inequalities();
  UVTRACK_CHECK(qp != nullptr && qp->H.rows() == n && qp->H.cols() == n && qp->g.size() == n &&
                    qp->A_eq.rows() == 0 && qp->A_eq.cols() == n && qp->b_eq.size() == 0 &&
                    qp->A_in.rows() == m && qp->A_in.cols() == n && qp->b_in.size() == m,
                "MpcProblemBuilder::Build: the QpProblem does not have MakeProblem()'s sizes");
  UVTRACK_CHECK(static_cast<int>(preview.size()) >= Np,
                "MpcProblemBuilder::Build: the reference preview has fewer than N_p samples (see preview_request())");
  MpcBuildReport report;

  // X(k|k) = [G(k); v(k-1)] (eq. 16) and J(k) at the measured attitude, frozen over the horizon.
  prediction_.AugmentedState(eta, nu_prev, X0_);
  double theta = eta[4];
  if (p_.model == MpcModel::kFiveDof) {
    const blocks::PitchGuard::Guarded g = pitch_guard_.Apply(theta);
    theta = g.theta;
    report.pitch_guard_acted = g.acted;
  }
  prediction_.Linearize(theta, eta[5]);
  prediction_.Condense();
  const Eigen::MatrixXd& A_bar = prediction_.A_bar();
  const Eigen::MatrixXd& B_bar = prediction_.B_bar();
  const JacobianMatrix& J = prediction_.J();
  const double T = p_.sample_time;

  // Free response Ā X(k|k), the reference P_d (angles unwrapped along the horizon) and
  // E = C̄ Ā X(k|k) - P_d.
  for (int l = 1; l <= Np; ++l) X_free_.segment((l - 1) * nx_, nx_).noalias() = A_bar.block((l - 1) * nx_, 0, nx_, nx_) * X0_;
  cost_constant_ = 0.0;
  for (int l = 1; l <= Np; ++l) {
    prediction_.PoseOf(preview[static_cast<std::size_t>(l - 1)].eta, G_ref_);
    for (int c = 0; c < nv_; ++c) {
      if (angle_mask_[c] != 0.0) {
        const double previous = l == 1 ? X0_[c] : P_d_[(l - 2) * nv_ + c];
        G_ref_[c] = previous + math::WrapAngle(G_ref_[c] - previous);
      }
    }
    P_d_.segment((l - 1) * nv_, nv_) = G_ref_;
    auto E_l = E_.segment((l - 1) * nv_, nv_);
    E_l = X_free_.segment((l - 1) * nx_, nv_) - G_ref_;
    cost_constant_ += E_l.dot(qx_.cwiseProduct(E_l));
    for (int c = 0; c < nv_; ++c) {  // w_l = J' Qx E_l
      double w = 0.0;
      for (int i = 0; i < nv_; ++i) w += J(i, c) * qx_[i] * E_l[i];
      W_(c, l - 1) = w;
    }
  }

  // H = 2 (Θ' Q̄x Θ + Q̄u) = 2 T² S ⊗ (J' Qx J) + 2 I ⊗ Qu (exactly symmetric).
  for (int r = 0; r < nv_; ++r) {
    for (int c = 0; c <= r; ++c) {
      double s = 0.0;
      for (int i = 0; i < nv_; ++i) s += J(i, r) * qx_[i] * J(i, c);
      M_(r, c) = s;
      M_(c, r) = s;
    }
  }
  for (int a = 0; a < Np; ++a) {
    for (int b = 0; b < Np; ++b) qp->H.block(a * nv_, b * nv_, nv_, nv_) = (2.0 * T * T * S_(a, b)) * M_;
    qp->H.block(a * nv_, a * nv_, nv_, nv_).diagonal() += 2.0 * qu_;
  }
  // g = 2 Θ' Q̄x E: g_a = 2 T Σ_{l=a+1..Np} (l - a) w_l.
  for (int a = 0; a < Np; ++a) {
    auto g_a = qp->g.segment(a * nv_, nv_);
    g_a.setZero();
    for (int l = a + 1; l <= Np; ++l) g_a += (2.0 * T * static_cast<double>(l - a)) * W_.col(l - 1);
  }

  // Inequalities (30): [I; -I; B̄; -B̄] ΔV <= [U_max; -U_min; X_max - Ā X; -X_min + Ā X].
  qp->A_in.setZero();
  for (int r = 0; r < m; ++r) {
    const MpcConstraintRow& row = rows_[static_cast<std::size_t>(r)];
    switch (row.kind) {
      case MpcRowKind::kIncrementMax:
        qp->A_in(r, row.step * nv_ + row.component) = 1.0;
        qp->b_in[r] = row.limit;
        break;
      case MpcRowKind::kIncrementMin:
        qp->A_in(r, row.step * nv_ + row.component) = -1.0;
        qp->b_in[r] = -row.limit;
        break;
      case MpcRowKind::kStateMax: {
        const int br = (row.step - 1) * nx_ + row.component;
        qp->A_in.row(r).head(row.step * nv_) = B_bar.row(br).head(row.step * nv_);  // zero beyond Δv(k+l-1)
        qp->b_in[r] = row.limit - X_free_[br];
        break;
      }
      case MpcRowKind::kStateMin: {
        const int br = (row.step - 1) * nx_ + row.component;
        qp->A_in.row(r).head(row.step * nv_) = -B_bar.row(br).head(row.step * nv_);
        qp->b_in[r] = -row.limit + X_free_[br];
        break;
      }
    }
  }
  return report;
}

Vector6 MpcProblemBuilder::DesiredVelocity(const Vector6& nu_prev, const Eigen::Ref<const Eigen::VectorXd>& delta_V) const {
  UVTRACK_CHECK(delta_V.size() == num_variables(), "MpcProblemBuilder::DesiredVelocity: wrong size");
  const ModelLayout& L = prediction_.layout();
  Vector6 nu_d = Vector6::Zero();
  for (int c = 0; c < nv_; ++c) nu_d[L.velocity_index[c]] = nu_prev[L.velocity_index[c]] + delta_V[c];  // eq. (27)
  return nu_d;
}

}  // namespace uvtrack::control::mpc
