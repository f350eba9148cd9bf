// The Ipopt baseline: a QpProblem solved by Ipopt through its C++ TNLP interface, with the exact
// (constant) Hessian and Jacobians, dense (docs/qp_solver.md §6). Offline reference only.
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

#include "optim/qp_internal.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/optim/qp_baselines.hpp"

namespace uvtrack::optim {

namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt's default nlp_lower_bound_inf / nlp_upper_bound_inf: bounds beyond them are absent.
constexpr Number kNoBound = 1e19;

/// The QP as an Ipopt NLP: variables x (no bounds), constraints g(x) = [A_eq; A_in] x with
/// b_eq <= A_eq x <= b_eq and -inf < A_in x <= b_in.
class QpTnlp final : public Ipopt::TNLP {
 public:
  QpTnlp(const QpProblem& p, const Eigen::VectorXd* x0)
      : p_(p), x0_(x0), n_(static_cast<Index>(p.num_variables())),
        m_eq_(static_cast<Index>(p.num_equalities())), m_in_(static_cast<Index>(p.num_inequalities())) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = n_;
    m = m_eq_ + m_in_;
    nnz_jac_g = m * n_;
    nnz_h_lag = n_ * (n_ + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    for (Index j = 0; j < n; ++j) {
      x_l[j] = -kNoBound;
      x_u[j] = kNoBound;
    }
    for (Index i = 0; i < m_eq_; ++i) g_l[i] = g_u[i] = p_.b_eq[i];
    for (Index i = 0; i < m_in_; ++i) {
      g_l[m_eq_ + i] = -kNoBound;
      g_u[m_eq_ + i] = p_.b_in[i];
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    if (init_z || init_lambda) return false;  // only a primal starting point is provided
    if (init_x) {
      for (Index j = 0; j < n; ++j) x[j] = x0_ != nullptr ? (*x0_)[j] : 0.0;
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    obj_value = 0.5 * xv.dot(p_.H.selfadjointView<Eigen::Lower>() * xv) + p_.g.dot(xv);
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd>(grad_f, n) = p_.H.selfadjointView<Eigen::Lower>() * xv + p_.g;
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd> gv(g, m);
    if (m_eq_ > 0) gv.head(m_eq_) = p_.A_eq * xv;
    if (m_in_ > 0) gv.tail(m_in_) = p_.A_in * xv;
    return true;
  }

  // Dense Jacobian, row by row: entry k = i * n + j is dg_i / dx_j.
  bool eval_jac_g(Index n, const Number*, bool, Index m, Index, Index* iRow, Index* jCol, Number* values) override {
    Index k = 0;
    for (Index i = 0; i < m; ++i) {
      for (Index j = 0; j < n; ++j, ++k) {
        if (values == nullptr) {
          iRow[k] = i;
          jCol[k] = j;
        } else {
          values[k] = i < m_eq_ ? p_.A_eq(i, j) : p_.A_in(i - m_eq_, j);
        }
      }
    }
    return true;
  }

  // The Lagrangian's Hessian is obj_factor * H (the constraints are linear); lower triangle.
  bool eval_h(Index n, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index, Index* iRow,
              Index* jCol, Number* values) override {
    Index k = 0;
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j <= i; ++j, ++k) {
        if (values == nullptr) {
          iRow[k] = i;
          jCol[k] = j;
        } else {
          values[k] = obj_factor * p_.H(i, j);
        }
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index m,
                         const Number*, const Number* lambda, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    finalized_ = true;
  }

  bool finalized() const { return finalized_; }
  const Eigen::VectorXd& x() const { return x_; }
  const Eigen::VectorXd& lambda() const { return lambda_; }

 private:
  const QpProblem& p_;
  const Eigen::VectorXd* x0_;
  Index n_, m_eq_, m_in_;
  Eigen::VectorXd x_, lambda_;
  bool finalized_ = false;
};

QpStatus MapStatus(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return QpStatus::kSolved;
    case Ipopt::Solved_To_Acceptable_Level: return QpStatus::kSolvedInaccurate;
    case Ipopt::Infeasible_Problem_Detected: return QpStatus::kPrimalInfeasible;
    case Ipopt::Maximum_Iterations_Exceeded: return QpStatus::kMaxIterations;
    case Ipopt::Maximum_CpuTime_Exceeded: return QpStatus::kTimeLimit;
    default: return QpStatus::kNumericalError;
  }
}

}  // namespace

void IpoptSettings::Validate() const {
  internal::RequireCountPositive("max_iterations", max_iterations);
  internal::RequireTimeLimit(time_limit);
  internal::RequireFinitePositive("tol", tol);
  internal::RequireFinitePositive("constr_viol_tol", constr_viol_tol);
  internal::RequireFinitePositive("dual_inf_tol", dual_inf_tol);
  internal::RequireFinitePositive("compl_inf_tol", compl_inf_tol);
  internal::RequireFinitePositive("active_tolerance", active_tolerance);
  if (print_level < 0 || print_level > 12) {
    throw Error::ForKey("print_level", "must be in 0..12 (got " + std::to_string(print_level) + ")");
  }
  internal::RequirePivotTolerance(cholesky_pivot_tolerance);
}

QpInfo SolveQpWithIpopt(const QpProblem& problem, const IpoptSettings& settings, const Eigen::VectorXd* x0,
                        Eigen::VectorXd* x, Eigen::VectorXd* lambda_eq, Eigen::VectorXd* lambda_in) {
  const auto start = std::chrono::steady_clock::now();
  settings.Validate();
  internal::ValidateBaselineCall(problem, x0, x, "SolveQpWithIpopt");
  const Eigen::Index n = problem.num_variables(), m_eq = problem.num_equalities(), m_in = problem.num_inequalities();
  QpInfo info;
  Eigen::VectorXd l_eq = Eigen::VectorXd::Zero(m_eq), l_in = Eigen::VectorXd::Zero(m_in);
  Eigen::MatrixXd chol = problem.H;
  if (!internal::CholeskyInPlace(&chol, settings.cholesky_pivot_tolerance)) {
    info.status = QpStatus::kNonConvex;
    x->setZero(n);
  } else {
    Ipopt::SmartPtr<QpTnlp> nlp = new QpTnlp(problem, x0);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    Ipopt::SmartPtr<Ipopt::OptionsList> opt = app->Options();
    opt->SetIntegerValue("print_level", settings.print_level);
    opt->SetStringValue("sb", "yes");
    opt->SetIntegerValue("max_iter", settings.max_iterations);
    if (settings.time_limit > 0.0) opt->SetNumericValue("max_cpu_time", settings.time_limit);
    opt->SetNumericValue("tol", settings.tol);
    opt->SetNumericValue("constr_viol_tol", settings.constr_viol_tol);
    opt->SetNumericValue("dual_inf_tol", settings.dual_inf_tol);
    opt->SetNumericValue("compl_inf_tol", settings.compl_inf_tol);
    opt->SetStringValue("hessian_constant", "yes");
    opt->SetStringValue("jac_c_constant", "yes");
    opt->SetStringValue("jac_d_constant", "yes");
    // Options come only from here: an empty stream instead of a file named ipopt.opt in the
    // working directory.
    std::istringstream no_option_file;
    if (app->Initialize(no_option_file) != Ipopt::Solve_Succeeded) throw Error("SolveQpWithIpopt: Ipopt failed to initialise");
    const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(Ipopt::GetRawPtr(nlp));
    info.solver_code = static_cast<int>(s);
    info.status = MapStatus(s);
    if (Ipopt::IsValid(app->Statistics())) info.iterations = app->Statistics()->IterationCount();
    if (nlp->finalized()) {
      *x = nlp->x();
      if (m_eq > 0) l_eq = nlp->lambda().head(m_eq);
      if (m_in > 0) l_in = nlp->lambda().tail(m_in);
    } else {
      // Ipopt stopped before it had an iterate (e.g. invalid numbers): report the start point.
      *x = x0 != nullptr ? *x0 : Eigen::VectorXd::Zero(n);
      if (info.status == QpStatus::kSolved) info.status = QpStatus::kNumericalError;
    }
  }
  Eigen::VectorXd scratch(n);
  EvaluateKkt(problem, *x, l_eq, l_in, &scratch, &info);
  info.num_active = internal::CountNearActive(problem, *x, settings.active_tolerance);
  if (lambda_eq != nullptr) *lambda_eq = l_eq;
  if (lambda_in != nullptr) *lambda_in = l_in;
  info.solve_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return info;
}

}  // namespace uvtrack::optim
