// Reference solvers for the QPs of optim/ (docs/qp_solver.md §6): general nonlinear-programming
// codes run on the same QpProblem, for cross-checking ActiveSetQpSolver and for benchmarks. They
// are offline tools: they allocate, they are slower, and they are not meant for a control loop.
//
//   SolveQpWithSlsqp   NLopt's SLSQP (NLOPT_LD_SLSQP): sequential least squares QP, D. Kraft
//                      (1988), "A software package for sequential quadratic programming",
//                      Tech. Rep. DFVLR-FB 88-28, DLR Oberpfaffenhofen; NLopt by S. G. Johnson,
//                      "The NLopt nonlinear-optimization package", https://github.com/stevengj/nlopt
//   SolveQpWithIpopt   Ipopt's primal-dual interior point method: A. Waechter, L. T. Biegler
//                      (2006), "On the implementation of an interior-point filter line-search
//                      algorithm for large-scale nonlinear programming", Mathematical Programming
//                      106:25-57, doi:10.1007/s10107-004-0559-y
//
// Both return the QpInfo/QpStatus of qp_solver.hpp, with residuals computed by the same
// EvaluateKkt. Misuse (sizes, non-finite data, invalid settings) throws uvtrack::Error; outcomes
// are statuses. H is checked for positive definiteness with the active-set solver's Cholesky test
// first (status kNonConvex), so all three solvers answer the same question.
#pragma once

#include <Eigen/Dense>

#include "uvtrack/optim/qp_problem.hpp"
#include "uvtrack/optim/qp_solver.hpp"

namespace uvtrack::optim {

/// Settings of the SLSQP baseline (the NLopt stopping criteria; docs/qp_solver.md §6).
struct SlsqpSettings {
  int max_evaluations = 2000;          ///< NLopt maxeval (objective evaluations), > 0
  double time_limit = 0.0;             ///< NLopt maxtime in s, 0 = none
  double ftol_rel = 1e-14;             ///< relative change of the cost that stops SLSQP, >= 0
  double xtol_rel = 1e-12;             ///< relative change of x that stops SLSQP, >= 0
  double constraint_tolerance = 1e-9;  ///< NLopt constraint tolerance, and the feasibility test of kSolved
  /// Rows with a_i' x - b_i >= -active_tolerance enter the least-squares multiplier estimate
  /// (SLSQP's multipliers are not returned by NLopt's API). > 0.
  double active_tolerance = 1e-7;  // also the QpInfo::num_active count
  double cholesky_pivot_tolerance = 1e-14;  ///< the kNonConvex test, as QpSettings

  void Validate() const;
};

/// Settings of the Ipopt baseline (Ipopt options of the same names; docs/qp_solver.md §6).
struct IpoptSettings {
  int max_iterations = 3000;           ///< max_iter, > 0
  double time_limit = 0.0;             ///< max_cpu_time in CPU seconds, 0 = none
  double tol = 1e-10;                  ///< tol (scaled overall NLP error), > 0
  double constr_viol_tol = 1e-9;       ///< constr_viol_tol, > 0
  double dual_inf_tol = 1e-9;          ///< dual_inf_tol, > 0
  double compl_inf_tol = 1e-9;         ///< compl_inf_tol, > 0
  int print_level = 0;                 ///< print_level 0..12
  /// Rows with a_i' x - b_i >= -active_tolerance are counted in QpInfo::num_active. > 0.
  double active_tolerance = 1e-6;
  double cholesky_pivot_tolerance = 1e-14;

  void Validate() const;
};

/// Solves with NLopt SLSQP from x0 (zero when x0 is null). Status: kSolved when NLopt reports
/// convergence at a point within constraint_tolerance of feasibility; kSolvedInaccurate for
/// NLOPT_ROUNDOFF_LIMITED at such a point; kMaxIterations / kTimeLimit for its limits;
/// kNumericalError otherwise (SLSQP does not certify infeasibility). The multipliers written to
/// lambda_eq / lambda_in (optional) are a least-squares estimate at the returned x, and the
/// QpInfo's dual residual, dual infeasibility and complementarity are those of this estimate.
/// iterations = objective evaluations; solver_code = the nlopt_result.
QpInfo SolveQpWithSlsqp(const QpProblem& problem, const SlsqpSettings& settings, const Eigen::VectorXd* x0,
                        Eigen::VectorXd* x, Eigen::VectorXd* lambda_eq = nullptr, Eigen::VectorXd* lambda_in = nullptr);

/// Solves with Ipopt (MUMPS, exact constant Hessian and Jacobians) from x0 (zero when null).
/// Status from Ipopt's ApplicationReturnStatus: Solve_Succeeded -> kSolved,
/// Solved_To_Acceptable_Level -> kSolvedInaccurate, Infeasible_Problem_Detected ->
/// kPrimalInfeasible, Maximum_Iterations_Exceeded -> kMaxIterations, Maximum_CpuTime_Exceeded ->
/// kTimeLimit, anything else -> kNumericalError. The multipliers are Ipopt's (same sign
/// convention as QpInfo). iterations = Ipopt iterations; solver_code = the ApplicationReturnStatus.
QpInfo SolveQpWithIpopt(const QpProblem& problem, const IpoptSettings& settings, const Eigen::VectorXd* x0,
                        Eigen::VectorXd* x, Eigen::VectorXd* lambda_eq = nullptr, Eigen::VectorXd* lambda_in = nullptr);

}  // namespace uvtrack::optim
