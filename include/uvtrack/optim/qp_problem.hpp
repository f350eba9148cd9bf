// A dense convex quadratic program, the data every QP solver in optim/ accepts (docs/qp_solver.md):
//
//   minimize    1/2 x' H x + g' x
//   subject to  A_eq x  = b_eq
//               A_in x <= b_in
//
// with H symmetric positive definite for the active-set solver (strictly convex). An optimizing
// controller (the MPC guidance of seed 001) owns one QpProblem sized at construction and
// overwrites its entries at every sample, so building and solving a QP never allocates.
#pragma once

#include <Eigen/Dense>

namespace uvtrack::optim {

struct QpProblem {
  Eigen::MatrixXd H;     ///< n x n Hessian (only symmetric H is meaningful)
  Eigen::VectorXd g;     ///< n linear cost
  Eigen::MatrixXd A_eq;  ///< m_eq x n equality rows (m_eq may be 0)
  Eigen::VectorXd b_eq;  ///< m_eq
  Eigen::MatrixXd A_in;  ///< m_in x n inequality rows, A_in x <= b_in (m_in may be 0)
  Eigen::VectorXd b_in;  ///< m_in

  QpProblem() = default;
  /// Zero-filled problem with n variables, m_eq equalities and m_in inequalities.
  QpProblem(Eigen::Index n, Eigen::Index m_eq, Eigen::Index m_in)
      : H(Eigen::MatrixXd::Zero(n, n)),
        g(Eigen::VectorXd::Zero(n)),
        A_eq(Eigen::MatrixXd::Zero(m_eq, n)),
        b_eq(Eigen::VectorXd::Zero(m_eq)),
        A_in(Eigen::MatrixXd::Zero(m_in, n)),
        b_in(Eigen::VectorXd::Zero(m_in)) {}

  Eigen::Index num_variables() const { return g.size(); }
  Eigen::Index num_equalities() const { return b_eq.size(); }
  Eigen::Index num_inequalities() const { return b_in.size(); }
  /// The cost 1/2 x' H x + g' x (allocates a temporary: not for a control step).
  double Cost(const Eigen::VectorXd& x) const { return 0.5 * x.dot(H * x) + g.dot(x); }
};

}  // namespace uvtrack::optim
