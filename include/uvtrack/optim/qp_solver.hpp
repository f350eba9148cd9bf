// The dense strictly convex QP solver of optim/: Goldfarb and Idnani's dual active-set method
// (docs/qp_solver.md), for the small dense QPs of a condensed linear MPC (n = 15..200 variables,
// a few hundred inequality rows, few of them active).
//
//   minimize 1/2 x' H x + g' x   subject to   A_eq x = b_eq,   A_in x <= b_in     (QpProblem)
//
// Source: D. Goldfarb, A. Idnani (1983), "A numerically stable dual method for solving strictly
// convex quadratic programs", Mathematical Programming 27:1-33, doi:10.1007/BF02591962.
//
// Design (the project's convention for components, see control/controller.hpp): the solver is
// immutable after construction and const-callable; everything a solve changes (the factorization,
// the working set, the iterate, the multipliers, the warm-start memory) lives in a QpWorkspace
// that the solver creates, sized once. Solve() never allocates. One solver may serve several
// workspaces (e.g. one per controller state), and a workspace is used by one thread at a time.
//
// Error channels: misuse (a problem or workspace whose sizes differ from the solver's, non-finite
// data, invalid settings) throws uvtrack::Error; outcomes (infeasible, H not positive definite,
// iteration or time limit) are values in QpInfo::status, never exceptions.
#pragma once

#include <Eigen/Dense>
#include <span>
#include <string_view>
#include <vector>

#include "uvtrack/optim/qp_problem.hpp"

namespace uvtrack::optim {

/// How a QP solve ended. Shared by the active-set solver and the baselines (qp_baselines.hpp).
enum class QpStatus : int {
  kUnsolved = 0,           ///< no solver has written this QpInfo yet
  kSolved = 1,             ///< KKT conditions met within the tolerances
  kSolvedInaccurate = 2,   ///< baselines only: stopped at a looser "acceptable" or round-off limited point
  kMaxIterations = 3,      ///< iteration limit hit; x is the last iterate
  kTimeLimit = 4,          ///< time limit hit; x is the last iterate
  kPrimalInfeasible = 5,   ///< the constraints have no common point
  kNonConvex = 6,          ///< H is not (numerically) positive definite
  kNumericalError = 7,     ///< baselines only: the solver failed for another reason (its code in QpInfo)
};

/// "solved", "max_iterations", ... (the snake_case names of the enumerators).
std::string_view ToString(QpStatus status);

/// Settings of ActiveSetQpSolver (docs/qp_solver.md §4). Validate() throws Error::ForKey.
struct QpSettings {
  /// Limit on working-set changes (each constraint added or dropped is one iteration, including
  /// the drops of the warm-start phase; putting the equalities and the warm rows into the initial
  /// working set is not counted). > 0.
  int max_iterations = 1000;
  /// Wall-clock limit of one Solve in seconds; 0 = none. Checked once per iteration. >= 0.
  double time_limit = 0.0;
  /// An inequality row counts as violated when a_i' x - b_i > primal_tolerance (absolute, in the
  /// units of b_in). Equalities are kept active, so they hold to round-off. > 0.
  double primal_tolerance = 1e-9;
  /// A multiplier of an inequality in the warm-start working set counts as negative when it is
  /// below -dual_tolerance (it is then dropped; values in [-dual_tolerance, 0) are set to 0). > 0.
  double dual_tolerance = 1e-9;
  /// A constraint normal counts as linearly dependent on the working set when the part of
  /// L^-1 n outside the working set's span is below this fraction of ||L^-1 n|| (H = L L').
  /// In (0, 1).
  double linear_dependence_tolerance = 1e-10;
  /// H counts as not positive definite when a Cholesky pivot d_k (the k-th diagonal of L squared)
  /// is <= this fraction of max_i H_ii (or when max_i H_ii <= 0). In [0, 1).
  double cholesky_pivot_tolerance = 1e-14;
  /// Start from the previous solve's working set and reuse the previous factorization when H is
  /// unchanged (docs/qp_solver.md §3). false: every solve starts from the unconstrained minimum.
  bool warm_start = true;

  template <class A>
  void Serialize(A* a) {
    a->Visit("max_iterations", &max_iterations);
    a->Visit("time_limit", &time_limit);
    a->Visit("primal_tolerance", &primal_tolerance);
    a->Visit("dual_tolerance", &dual_tolerance);
    a->Visit("linear_dependence_tolerance", &linear_dependence_tolerance);
    a->Visit("cholesky_pivot_tolerance", &cholesky_pivot_tolerance);
    a->Visit("warm_start", &warm_start);
  }

  void Validate() const;
};

/// The outcome of one solve. Residuals are evaluated at the returned x with the returned
/// multipliers (lambda >= 0 for inequalities; the Lagrangian is f + lambda_eq'(A_eq x - b_eq) +
/// lambda_in'(A_in x - b_in)).
struct QpInfo {
  QpStatus status = QpStatus::kUnsolved;
  int iterations = 0;                  ///< active set: working-set changes; baselines: their own count
  double primal_residual_eq = 0.0;     ///< ||A_eq x - b_eq||_inf
  double primal_residual_in = 0.0;     ///< max(0, max_i (A_in x - b_in)_i), the largest violation
  double dual_residual = 0.0;          ///< ||H x + g + A_eq' lambda_eq + A_in' lambda_in||_inf
  double dual_infeasibility = 0.0;     ///< max(0, -min_i lambda_in_i) (0 for the active-set solver)
  double complementarity = 0.0;        ///< max_i |lambda_in_i (A_in x - b_in)_i|
  double objective = 0.0;              ///< 1/2 x'Hx + g'x at the returned x
  double solve_time = 0.0;             ///< wall-clock seconds of the solve
  int num_active = 0;                  ///< inequality rows in the final working set (equalities not counted)
  int solver_code = 0;                 ///< baselines: the library's own return code; active set: 0
};

class ActiveSetQpSolver;
namespace internal {
struct ActiveSetKernel;
}  // namespace internal

/// Everything one solve of ActiveSetQpSolver changes, sized at creation (by
/// ActiveSetQpSolver::CreateWorkspace). After a solve it holds the multipliers and the working set;
/// the next solve with QpSettings::warm_start starts from that working set.
class QpWorkspace {
 public:
  /// Multipliers of the last solve (lambda_eq free, lambda_in >= 0, zero for inactive rows).
  const Eigen::VectorXd& multipliers_eq() const { return lambda_eq_; }
  const Eigen::VectorXd& multipliers_in() const { return lambda_in_; }
  /// The inequality rows of the final working set of the last solve, in the order they entered.
  /// This is the warm-start set of the next solve.
  std::span<const int> active_set() const { return {active_in_.data(), static_cast<std::size_t>(num_warm_)}; }
  /// Replaces the warm-start set (e.g. a guess from a shifted MPC solution). Every index must be a
  /// row of A_in, without repeats (throws uvtrack::Error otherwise); at most n rows. Does not
  /// allocate. A set that is dependent or not dual feasible is repaired by the next solve.
  void SetWarmStart(std::span<const int> rows);
  /// Forgets the warm-start set and the stored factorization (the next solve starts cold).
  void ClearWarmStart();

 private:
  friend class ActiveSetQpSolver;
  friend struct internal::ActiveSetKernel;
  QpWorkspace(Eigen::Index n, Eigen::Index m_eq, Eigen::Index m_in);

  Eigen::Index n_ = 0, m_eq_ = 0, m_in_ = 0;
  // Factorization of H: J0 = L^-T (upper triangular) and the H it belongs to (for reuse).
  Eigen::MatrixXd H_factored_, J0_;
  bool factorization_valid_ = false;
  // Current factorization of the working set N (n x q normals): L^-1 N = Q [R; 0], J = L^-T Q.
  Eigen::MatrixXd J_, R_;
  Eigen::VectorXd x_, np_, d_, z_, r_, u_, s_, row_norm_;
  Eigen::VectorXd lambda_eq_, lambda_in_, stationarity_;
  // Working set: constraint ids (0..m_eq-1 equalities, m_eq + i inequality row i), in R's column
  // order; equalities first.
  std::vector<int> active_;
  std::vector<char> is_active_in_;  ///< per inequality row: in the working set
  std::vector<char> dependent_eq_;  ///< per equality row: left out as dependent on earlier ones
  std::vector<int> active_in_;      ///< warm-start set (inequality rows)
  int num_warm_ = 0;
};

/// Goldfarb-Idnani dual active-set solver for strictly convex dense QPs of fixed sizes.
class ActiveSetQpSolver {
 public:
  /// Sizes of every problem this solver accepts. Throws uvtrack::Error for negative sizes,
  /// n = 0, or invalid settings (Error::ForKey with the settings key).
  ActiveSetQpSolver(Eigen::Index n, Eigen::Index m_eq, Eigen::Index m_in, QpSettings settings = {});

  Eigen::Index num_variables() const { return n_; }
  Eigen::Index num_equalities() const { return m_eq_; }
  Eigen::Index num_inequalities() const { return m_in_; }
  const QpSettings& settings() const { return settings_; }

  /// A workspace for this solver's sizes (allocates; do it once, outside the control loop).
  QpWorkspace CreateWorkspace() const;

  /// Solves `problem` into *x (resized to n if needed; no allocation when it already has size n)
  /// and returns the outcome; the multipliers and working set are left in *workspace. Throws
  /// uvtrack::Error when the problem's or the workspace's sizes differ from the solver's or the
  /// data are not finite. Only the lower triangle of H is read (H is taken as symmetric).
  QpInfo Solve(const QpProblem& problem, QpWorkspace* workspace, Eigen::VectorXd* x) const;

 private:
  Eigen::Index n_, m_eq_, m_in_;
  QpSettings settings_;
};

/// The KKT residuals of (x, lambda_eq, lambda_in) for `problem` (fills every residual field of
/// QpInfo, its objective and num_active = rows with lambda_in > 0; status, iterations, time and
/// solver_code are left as they are). Does not allocate when `scratch` has size n. Used by every
/// solver of optim/ so that their reports are comparable.
void EvaluateKkt(const QpProblem& problem, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda_eq,
                 const Eigen::VectorXd& lambda_in, Eigen::VectorXd* scratch, QpInfo* info);

}  // namespace uvtrack::optim
