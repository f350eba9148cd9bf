// The SLSQP baseline: a QpProblem solved by NLopt's NLOPT_LD_SLSQP through NLopt's C API
// (docs/qp_solver.md §6). Offline reference only: it allocates.
#include <nlopt.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "optim/qp_internal.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/optim/qp_baselines.hpp"

namespace uvtrack::optim {

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Callbacks {
  const QpProblem* p = nullptr;
  Eigen::VectorXd hx;
  int evaluations = 0;
};

double Objective(unsigned n, const double* x, double* grad, void* data) {
  auto& cb = *static_cast<Callbacks*>(data);
  ++cb.evaluations;
  const Eigen::Map<const Eigen::VectorXd> xv(x, n);
  cb.hx.noalias() = cb.p->H.selfadjointView<Eigen::Lower>() * xv;
  if (grad != nullptr) Eigen::Map<Eigen::VectorXd>(grad, n) = cb.hx + cb.p->g;
  return 0.5 * xv.dot(cb.hx) + cb.p->g.dot(xv);
}

// NLopt's vector constraints are c(x) <= 0 (inequalities) and c(x) = 0 (equalities), with the
// Jacobian stored row-major as grad[i * n + j] = dc_i / dx_j.
void Inequalities(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const auto& cb = *static_cast<const Callbacks*>(data);
  const Eigen::Map<const Eigen::VectorXd> xv(x, n);
  Eigen::Map<Eigen::VectorXd>(result, m) = cb.p->A_in * xv - cb.p->b_in;
  if (grad != nullptr) Eigen::Map<RowMajor>(grad, m, n) = cb.p->A_in;
}

void Equalities(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const auto& cb = *static_cast<const Callbacks*>(data);
  const Eigen::Map<const Eigen::VectorXd> xv(x, n);
  Eigen::Map<Eigen::VectorXd>(result, m) = cb.p->A_eq * xv - cb.p->b_eq;
  if (grad != nullptr) Eigen::Map<RowMajor>(grad, m, n) = cb.p->A_eq;
}

/// Owns an nlopt_opt.
struct Optimizer {
  nlopt_opt opt;
  explicit Optimizer(unsigned n) : opt(nlopt_create(NLOPT_LD_SLSQP, n)) {}
  ~Optimizer() {
    if (opt != nullptr) nlopt_destroy(opt);
  }
  Optimizer(const Optimizer&) = delete;
  Optimizer& operator=(const Optimizer&) = delete;
};

void Check(nlopt_result r, const char* what) {
  if (r < 0) throw Error(std::string("SolveQpWithSlsqp: nlopt ").append(what).append(" failed (code ").append(std::to_string(r)).append(")"));
}

/// Least-squares multipliers at x: min || H x + g + A_eq' l_eq + A_act' l_act || over the
/// equalities and the inequality rows within active_tolerance of their bound.
void EstimateMultipliers(const QpProblem& p, const Eigen::VectorXd& x, double active_tolerance,
                         Eigen::VectorXd* lambda_eq, Eigen::VectorXd* lambda_in) {
  const Eigen::Index n = p.num_variables(), m_eq = p.num_equalities(), m_in = p.num_inequalities();
  std::vector<Eigen::Index> rows;
  for (Eigen::Index i = 0; i < m_in; ++i) {
    if (p.A_in.row(i).dot(x) - p.b_in[i] >= -active_tolerance) rows.push_back(i);
  }
  const Eigen::Index k = m_eq + static_cast<Eigen::Index>(rows.size());
  lambda_eq->setZero(m_eq);
  lambda_in->setZero(m_in);
  if (k == 0) return;
  Eigen::MatrixXd m(n, k);
  if (m_eq > 0) m.leftCols(m_eq) = p.A_eq.transpose();
  for (std::size_t j = 0; j < rows.size(); ++j) m.col(m_eq + static_cast<Eigen::Index>(j)) = p.A_in.row(rows[j]).transpose();
  const Eigen::VectorXd rhs = -(p.H.selfadjointView<Eigen::Lower>() * x + p.g);
  const Eigen::VectorXd l = m.completeOrthogonalDecomposition().solve(rhs);
  if (m_eq > 0) *lambda_eq = l.head(m_eq);
  for (std::size_t j = 0; j < rows.size(); ++j) (*lambda_in)[rows[j]] = l[m_eq + static_cast<Eigen::Index>(j)];
}

}  // namespace

void SlsqpSettings::Validate() const {
  internal::RequireCountPositive("max_evaluations", max_evaluations);
  internal::RequireTimeLimit(time_limit);
  internal::RequireFiniteNonNegative("ftol_rel", ftol_rel);
  internal::RequireFiniteNonNegative("xtol_rel", xtol_rel);
  internal::RequireFinitePositive("constraint_tolerance", constraint_tolerance);
  internal::RequireFinitePositive("active_tolerance", active_tolerance);
  internal::RequirePivotTolerance(cholesky_pivot_tolerance);
}

QpInfo SolveQpWithSlsqp(const QpProblem& problem, const SlsqpSettings& settings, const Eigen::VectorXd* x0,
                        Eigen::VectorXd* x, Eigen::VectorXd* lambda_eq, Eigen::VectorXd* lambda_in) {
  const auto start = std::chrono::steady_clock::now();
  settings.Validate();
  internal::ValidateBaselineCall(problem, x0, x, "SolveQpWithSlsqp");
  const Eigen::Index n = problem.num_variables();
  QpInfo info;
  Eigen::VectorXd l_eq, l_in;
  Eigen::MatrixXd chol = problem.H;
  if (!internal::CholeskyInPlace(&chol, settings.cholesky_pivot_tolerance)) {
    info.status = QpStatus::kNonConvex;
    x->setZero(n);
    l_eq.setZero(problem.num_equalities());
    l_in.setZero(problem.num_inequalities());
  } else {
    Callbacks cb;
    cb.p = &problem;
    cb.hx.resize(n);
    Optimizer o(static_cast<unsigned>(n));
    if (o.opt == nullptr) throw Error("SolveQpWithSlsqp: nlopt_create failed");
    Check(nlopt_set_min_objective(o.opt, Objective, &cb), "set_min_objective");
    if (problem.num_inequalities() > 0) {
      const std::vector<double> tol(static_cast<std::size_t>(problem.num_inequalities()), settings.constraint_tolerance);
      Check(nlopt_add_inequality_mconstraint(o.opt, static_cast<unsigned>(problem.num_inequalities()), Inequalities, &cb,
                                             tol.data()),
            "add_inequality_mconstraint");
    }
    if (problem.num_equalities() > 0) {
      const std::vector<double> tol(static_cast<std::size_t>(problem.num_equalities()), settings.constraint_tolerance);
      Check(nlopt_add_equality_mconstraint(o.opt, static_cast<unsigned>(problem.num_equalities()), Equalities, &cb,
                                           tol.data()),
            "add_equality_mconstraint");
    }
    Check(nlopt_set_ftol_rel(o.opt, settings.ftol_rel), "set_ftol_rel");
    Check(nlopt_set_xtol_rel(o.opt, settings.xtol_rel), "set_xtol_rel");
    Check(nlopt_set_maxeval(o.opt, settings.max_evaluations), "set_maxeval");
    if (settings.time_limit > 0.0) Check(nlopt_set_maxtime(o.opt, settings.time_limit), "set_maxtime");

    Eigen::VectorXd xs = x0 != nullptr ? *x0 : Eigen::VectorXd::Zero(n);
    double f = 0.0;
    const nlopt_result r = nlopt_optimize(o.opt, xs.data(), &f);
    info.solver_code = static_cast<int>(r);
    info.iterations = cb.evaluations;
    *x = xs;
    EstimateMultipliers(problem, xs, settings.active_tolerance, &l_eq, &l_in);
    Eigen::VectorXd scratch(n);
    EvaluateKkt(problem, xs, l_eq, l_in, &scratch, &info);
    const bool feasible = info.primal_residual_eq <= settings.constraint_tolerance &&
                          info.primal_residual_in <= settings.constraint_tolerance;
    switch (r) {
      case NLOPT_SUCCESS:
      case NLOPT_STOPVAL_REACHED:
      case NLOPT_FTOL_REACHED:
      case NLOPT_XTOL_REACHED:
        info.status = feasible ? QpStatus::kSolved : QpStatus::kNumericalError;
        break;
      case NLOPT_ROUNDOFF_LIMITED:
        info.status = feasible ? QpStatus::kSolvedInaccurate : QpStatus::kNumericalError;
        break;
      case NLOPT_MAXEVAL_REACHED: info.status = QpStatus::kMaxIterations; break;
      case NLOPT_MAXTIME_REACHED: info.status = QpStatus::kTimeLimit; break;
      default: info.status = QpStatus::kNumericalError; break;
    }
  }
  if (info.status == QpStatus::kNonConvex) {
    Eigen::VectorXd scratch(n);
    EvaluateKkt(problem, *x, l_eq, l_in, &scratch, &info);
  }
  info.num_active = internal::CountNearActive(problem, *x, settings.active_tolerance);
  if (lambda_eq != nullptr) *lambda_eq = l_eq;
  if (lambda_in != nullptr) *lambda_in = l_in;
  info.solve_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return info;
}

}  // namespace uvtrack::optim
