// The condensed MPC problem of seed 001's guidance law (Hong et al. 2024, J. Mar. Sci. Eng.
// 12(6):883, doi:10.3390/jmse12060883), eqs. (23)-(30), written as the dense QP every solver in
// optim/ accepts (optim::QpProblem: min 1/2 x'Hx + g'x, A_in x <= b_in), with the recovery of
// the desired velocity, eqs. (26)-(27). Readings of the paper: docs/controllers/state_transform_mpc.md.
//
// Decision variable x = ΔV(k) = [Δv(k|k); ...; Δv(k+Np-1|k)] (n = N_p n_v). Cost (25):
//
//   W(k) = Σ_{l=1..Np} ‖p(k+l|k) - p_d(k+l)‖²_Qx + ‖Δv(k+l-1|k)‖²_Qu,   ‖x‖²_Q = x'Qx
//
// with p(k+l|k) = C X(k+l|k) the predicted pose G (all n_g coordinates, weighted by Q_x) and
// p_d(k+l) the reference pose at k+l, taken from a reference preview (ControlInput::preview,
// sample l-1 for k+l). With Θ = C̄ B̄ (the pose rows of B̄) and E = C̄ Ā X(k) - P_d:
//
//   H = 2 (Θ' Q̄x Θ + Q̄u),   g = 2 Θ' Q̄x E,   W(k) = 1/2 x'Hx + g'x + E' Q̄x E
//
// Inequalities (28)-(30), H_i ΔV <= L_i(k), in this row order:
//
//   ΔV <= U_max;   -ΔV <= -U_min;   B̄ ΔV <= X_max - Ā X(k);   -B̄ ΔV <= -X_min + Ā X(k)
//
// where U_min/U_max repeat the per-step increment box N_p times and X_min/X_max the box on
// X(k+l|k) = [G(k+l|k); v(k+l-1|k)] for l = 1..Np. A row whose limit is infinite is left out
// (it constrains nothing); which rows exist is fixed at construction (constraint_rows()).
//
// Recovery (26)-(27): the first increment is applied, v_d(k) = v(k-1) + Δv*(k|k).
//
// The builder owns per-sample workspace (it is not const in Build): a controller keeps one in its
// ControllerState. Build fills a QpProblem created by MakeProblem() in place, without allocating.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include "uvtrack/common/serialize.hpp"
#include "uvtrack/common/types.hpp"
#include "uvtrack/control/blocks/pitch_guard.hpp"
#include "uvtrack/control/controller.hpp"
#include "uvtrack/control/mpc/kinematic_prediction.hpp"
#include "uvtrack/optim/qp_problem.hpp"
#include "uvtrack/reference/reference.hpp"

namespace uvtrack::control::mpc {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Parameters of one MPC guidance law (the paper's 5-DOF or 3-DOF MPC). Per-coordinate vectors are
/// indexed like the 6-DOF vectors of the project: `pose_*` by η = (x, y, z, φ, θ, ψ), the others
/// by ν = (u, v, w, p, q, r); entries of coordinates the model does not have (φ and p always; y, ψ,
/// v, r for three_dof) are neither read nor validated. Defaults: the paper's Tables 1-2 (5-DOF);
/// ThreeDofPaper() gives Table 3. The readings of the garbled exponents and π fractions are on
/// the docs page.
struct MpcGuidanceParams {
  MpcModel model = MpcModel::kFiveDof;
  int horizon = 5;           ///< N_p (prediction = control horizon), Table 1
  double sample_time = 0.1;  ///< T, s, Table 1
  /// Q_x diagonal on the pose error p - p_d (>= 0, finite): Table 2 diag(10^5 x 5), 1/m², 1/rad².
  Vector6 pose_weight = (Vector6() << 1e5, 1e5, 1e5, 0.0, 1e5, 1e5).finished();
  /// Q_u diagonal on the increments Δv (> 0, finite; H must be positive definite): Table 2
  /// diag(10^-4 x 5), s²/m², s²/rad².
  Vector6 increment_weight = Vector6::Constant(1e-4);
  /// U_min, U_max: box on each Δv(k+j|k), m/s and rad/s per sample (±0.8, Table 2).
  Vector6 increment_min = Vector6::Constant(-0.8);
  Vector6 increment_max = Vector6::Constant(0.8);
  /// X_min, X_max on the pose part G(k+l|k): ±200 m (x, y, z), ±2π rad (θ, ψ), Table 2.
  Vector6 pose_min = (Vector6() << -200.0, -200.0, -200.0, -kInf, -2.0 * std::numbers::pi,
                      -2.0 * std::numbers::pi).finished();
  Vector6 pose_max = (Vector6() << 200.0, 200.0, 200.0, kInf, 2.0 * std::numbers::pi,
                      2.0 * std::numbers::pi).finished();
  /// X_min, X_max on the velocity part v(k+l-1|k): ±10 m/s (u, v, w), ±π/20 (q), ±π/25 (r)
  /// rad/s, Table 2 (Table 3: q ±π/25).
  Vector6 velocity_min = (Vector6() << -10.0, -10.0, -10.0, -kInf, -std::numbers::pi / 20.0,
                          -std::numbers::pi / 25.0).finished();
  Vector6 velocity_max = (Vector6() << 10.0, 10.0, 10.0, kInf, std::numbers::pi / 20.0,
                          std::numbers::pi / 25.0).finished();
  /// five_dof: J(k) is evaluated at θ clamped to ±theta_max (its ψ row has 1/cos θ), rad,
  /// 0 < theta_max < π/2 (validated for both models, read by five_dof only). Not in the paper.
  double theta_max = 1.4;

  template <class A>
  void Serialize(A* a) {
    a->Visit("model", &model);
    a->Visit("horizon", &horizon);
    a->Visit("sample_time", &sample_time);
    a->Visit("pose_weight", &pose_weight);
    a->Visit("increment_weight", &increment_weight);
    a->Visit("increment_min", &increment_min);
    a->Visit("increment_max", &increment_max);
    a->Visit("pose_min", &pose_min);
    a->Visit("pose_max", &pose_max);
    a->Visit("velocity_min", &velocity_min);
    a->Visit("velocity_max", &velocity_max);
    a->Visit("theta_max", &theta_max);
  }

  /// Tables 1-2: the 5-DOF (searching stage) MPC. Same as the defaults.
  static MpcGuidanceParams FiveDofPaper() { return {}; }
  /// Tables 1 and 3: the 3-DOF (diving stage) MPC: Q_x diag(10^5 x 3), Q_u diag(10^-4 x 3),
  /// X_max = (200, 200, 2π, 10, 10, π/25) on (x, z, θ, u, w, q), X_min = -X_max, U = ±0.8.
  static MpcGuidanceParams ThreeDofPaper() {
    MpcGuidanceParams p;
    p.model = MpcModel::kThreeDof;
    p.velocity_min[4] = -std::numbers::pi / 25.0;
    p.velocity_max[4] = std::numbers::pi / 25.0;
    return p;
  }
};

/// Throws uvtrack::Error::ForKey with the key of the first invalid field (e.g. "horizon",
/// "pose_weight.theta", "increment_max.pitch", "velocity_min.surge"): horizon >= 1; sample_time
/// finite > 0; pose_weight finite >= 0; increment_weight finite > 0; limits not NaN with
/// min <= max (±inf allowed: no limit); theta_max in (0, π/2). Of the per-coordinate vectors
/// only the model's coordinates are checked.
void ValidateMpcGuidanceParams(const MpcGuidanceParams& p);

/// What one row of A_in x <= b_in constrains.
enum class MpcRowKind {
  kIncrementMax,  ///< Δv_c(k+step|k) <= U_max,c
  kIncrementMin,  ///< -Δv_c(k+step|k) <= -U_min,c
  kStateMax,      ///< X_c(k+step|k) <= X_max,c
  kStateMin,      ///< -X_c(k+step|k) <= -X_min,c
};
struct MpcConstraintRow {
  MpcRowKind kind;
  int step;       ///< increments: j = 0..Np-1 (Δv(k+j|k)); states: l = 1..Np (X(k+l|k))
  int component;  ///< increments: index into v (0..n_v-1); states: index into X = [G; v] (0..n_x-1)
  double limit;   ///< the limit (U_max,c, U_min,c, X_max,c or X_min,c), finite
};

/// Outcome of one Build.
struct MpcBuildReport {
  bool pitch_guard_acted = false;  ///< five_dof: θ was clamped to ±theta_max (or was NaN) for J(k)
};

class MpcProblemBuilder {
 public:
  /// Validates `p` (ValidateMpcGuidanceParams) and allocates every matrix.
  explicit MpcProblemBuilder(MpcGuidanceParams p);

  const MpcGuidanceParams& params() const { return p_; }
  const KinematicPrediction& prediction() const { return prediction_; }
  int num_variables() const { return prediction_.num_inputs(); }                     ///< n = N_p n_v
  int num_inequalities() const { return static_cast<int>(rows_.size()); }            ///< m_in
  std::span<const MpcConstraintRow> constraint_rows() const { return rows_; }
  /// The reference preview the builder reads: N_p samples spaced T.
  PreviewRequest preview_request() const { return {p_.horizon, p_.sample_time}; }

  /// A QpProblem of the right sizes (n variables, no equalities, m_in inequalities). Allocates.
  optim::QpProblem MakeProblem() const;

  /// Linearizes at the measured attitude, condenses (eqs. 13-21) and fills `qp` (eqs. 23-30) for
  /// the measured pose `eta` (η = (x, y, z, φ, θ, ψ)), the previous velocity v(k-1) (`nu_prev`,
  /// 6-DOF body-velocity layout; only the model's entries are read) and the reference preview
  /// (at least N_p samples; sample l-1 is p_d(k+l)). The reference's angles are unwrapped along
  /// the horizon to within π of the measured angle, then of the previous sample. `qp` must have
  /// MakeProblem()'s sizes. Allocation free.
  MpcBuildReport Build(const Vector6& eta, const Vector6& nu_prev, std::span<const reference::ReferenceSample> preview,
                       optim::QpProblem* qp);

  /// E' Q̄x E of the last Build: W(k) = qp.Cost(ΔV) + cost_constant().
  double cost_constant() const { return cost_constant_; }
  /// P_d of the last Build: [p_d(k+1); ...; p_d(k+Np)] (size N_p n_g, angles unwrapped).
  const Eigen::VectorXd& reference_poses() const { return P_d_; }
  /// X(k|k) of the last Build (size n_x).
  const Eigen::VectorXd& initial_state() const { return X0_; }
  /// Ā X(k|k) of the last Build: the free response (size N_p n_x).
  const Eigen::VectorXd& free_response() const { return X_free_; }

  /// Eqs. (26)-(27): v_d(k) = v(k-1) + Δv*(k|k), the first n_v entries of the solution, as a 6-DOF
  /// body velocity (zero on the DOFs the model does not have). Allocation free.
  Vector6 DesiredVelocity(const Vector6& nu_prev, const Eigen::Ref<const Eigen::VectorXd>& delta_V) const;

 private:
  MpcGuidanceParams p_;
  KinematicPrediction prediction_;
  blocks::PitchGuard pitch_guard_;
  int nv_ = 0;
  int nx_ = 0;
  Eigen::VectorXd qx_;          ///< Q_x diagonal (n_g)
  Eigen::VectorXd qu_;          ///< Q_u diagonal (n_v)
  Eigen::VectorXd angle_mask_;  ///< 1 on the angular pose coordinates
  Eigen::MatrixXd S_;           ///< N_p x N_p, S_ab = Σ_{l>max(a,b)} (l-a)(l-b): H = 2T² S⊗(J'QxJ) + 2 I⊗Qu
  std::vector<MpcConstraintRow> rows_;
  Eigen::MatrixXd M_;           ///< J' Q_x J (n_v x n_v)
  Eigen::MatrixXd W_;           ///< columns w_l = J' Q_x E_l (n_v x N_p)
  Eigen::VectorXd X0_;
  Eigen::VectorXd X_free_;
  Eigen::VectorXd P_d_;
  Eigen::VectorXd E_;
  Eigen::VectorXd G_ref_;       ///< one reference pose (n_g)
  double cost_constant_ = 0.0;
};

}  // namespace uvtrack::control::mpc
