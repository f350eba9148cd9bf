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

}  // namespace uvtrack::optim::internal
