// Helpers shared by the QP solvers of src/optim/ (docs/qp_solver.md); not installed.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "uvtrack/optim/qp_problem.hpp"

namespace uvtrack::optim::internal {

/// In-place Cholesky H = L L' of the lower triangle of *a (the strict upper triangle is not read
/// and is left as it was). Returns false when H is not numerically positive definite: a pivot
/// L_kk^2 <= pivot_tolerance * max_i H_ii, or max_i H_ii <= 0. Does not allocate.
bool CholeskyInPlace(Eigen::MatrixXd* a, double pivot_tolerance);

/// Inequality rows with a_i' x - b_i >= -tolerance (the baselines' QpInfo::num_active).
int CountNearActive(const QpProblem& p, const Eigen::VectorXd& x, double tolerance);

/// Throws uvtrack::Error (prefixed with `who`) when the problem's blocks do not have the sizes
/// n, m_eq, m_in or hold a non-finite entry (only H's lower triangle is checked for H).
void ValidateProblem(const QpProblem& p, Eigen::Index n, Eigen::Index m_eq, Eigen::Index m_in, const char* who);

/// Same, with the sizes taken from g, b_eq and b_in.
void ValidateProblem(const QpProblem& p, const char* who);

/// The argument checks of a baseline solve (`who`: the function): the problem (ValidateProblem),
/// a non-null x and, when given, an x0 of n entries. Throws uvtrack::Error.
void ValidateBaselineCall(const QpProblem& p, const Eigen::VectorXd* x0, const Eigen::VectorXd* x, const char* who);

// Settings checks shared by QpSettings, SlsqpSettings and IpoptSettings; each throws
// uvtrack::Error::ForKey(key, "<what is required> (got <value>)").
void RequireCountPositive(const char* key, int v);          ///< > 0
void RequireFinitePositive(const char* key, double v);      ///< finite, > 0
void RequireFiniteNonNegative(const char* key, double v);   ///< finite, >= 0
void RequireTimeLimit(double time_limit);                   ///< key "time_limit": finite, >= 0 s (0 = none)
void RequirePivotTolerance(double cholesky_pivot_tolerance);  ///< key "cholesky_pivot_tolerance": in [0, 1)

}  // namespace uvtrack::optim::internal
