// What every QP solver of optim/ shares: status names, settings validation, problem validation,
// the Cholesky test for strict convexity and the KKT report (docs/qp_solver.md).
#include <algorithm>
#include <cmath>
#include <string>

#include "optim/qp_internal.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/optim/qp_solver.hpp"

namespace uvtrack::optim {

std::string_view ToString(QpStatus status) {
  switch (status) {
    case QpStatus::kUnsolved: return "unsolved";
    case QpStatus::kSolved: return "solved";
    case QpStatus::kSolvedInaccurate: return "solved_inaccurate";
    case QpStatus::kMaxIterations: return "max_iterations";
    case QpStatus::kTimeLimit: return "time_limit";
    case QpStatus::kPrimalInfeasible: return "primal_infeasible";
    case QpStatus::kNonConvex: return "non_convex";
    case QpStatus::kNumericalError: return "numerical_error";
  }
  return "unknown";
}

void QpSettings::Validate() const {
  internal::RequireCountPositive("max_iterations", max_iterations);
  internal::RequireTimeLimit(time_limit);
  internal::RequireFinitePositive("primal_tolerance", primal_tolerance);
  internal::RequireFinitePositive("dual_tolerance", dual_tolerance);
  if (!(linear_dependence_tolerance > 0.0 && linear_dependence_tolerance < 1.0)) {
    throw Error::ForKey("linear_dependence_tolerance",
                        "must be in (0, 1) (got " + FormatNumber(linear_dependence_tolerance, 6) + ")");
  }
  internal::RequirePivotTolerance(cholesky_pivot_tolerance);
}

void EvaluateKkt(const QpProblem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda_eq,
                 const Eigen::VectorXd& lambda_in, Eigen::VectorXd* scratch, QpInfo* info) {
  const Eigen::Index m_eq = p.num_equalities();
  const Eigen::Index m_in = p.num_inequalities();
  Eigen::VectorXd& w = *scratch;
  w.resize(p.num_variables());
  // w = H x (lower triangle), objective, then w = H x + g + A' lambda.
  w.noalias() = p.H.selfadjointView<Eigen::Lower>() * x;
  info->objective = 0.5 * x.dot(w) + p.g.dot(x);
  w += p.g;
  if (m_eq > 0) w.noalias() += p.A_eq.transpose() * lambda_eq;
  if (m_in > 0) w.noalias() += p.A_in.transpose() * lambda_in;
  info->dual_residual = w.size() > 0 ? w.cwiseAbs().maxCoeff() : 0.0;

  double eq = 0.0;
  for (Eigen::Index i = 0; i < m_eq; ++i) eq = std::max(eq, std::abs(p.A_eq.row(i).dot(x) - p.b_eq[i]));
  double viol = 0.0, compl_max = 0.0, dual_inf = 0.0;
  int active = 0;
  for (Eigen::Index i = 0; i < m_in; ++i) {
    const double c = p.A_in.row(i).dot(x) - p.b_in[i];
    viol = std::max(viol, c);
    compl_max = std::max(compl_max, std::abs(lambda_in[i] * c));
    dual_inf = std::max(dual_inf, -lambda_in[i]);
    if (lambda_in[i] > 0.0) ++active;
  }
  info->primal_residual_eq = eq;
  info->primal_residual_in = viol;
  info->complementarity = compl_max;
  info->dual_infeasibility = dual_inf;
  info->num_active = active;
}

namespace internal {

bool CholeskyInPlace(Eigen::MatrixXd* a, double pivot_tolerance) {
  Eigen::MatrixXd& L = *a;
  const Eigen::Index n = L.rows();
  double max_diag = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) max_diag = std::max(max_diag, L(k, k));
  if (!(max_diag > 0.0)) return false;
  const double min_pivot = pivot_tolerance * max_diag;
  // Column-oriented (left-looking) Cholesky: column k of L from the columns before it.
  for (Eigen::Index k = 0; k < n; ++k) {
    double pivot = L(k, k);
    for (Eigen::Index j = 0; j < k; ++j) pivot -= L(k, j) * L(k, j);
    if (!(pivot > min_pivot)) return false;
    const double lkk = std::sqrt(pivot);
    L(k, k) = lkk;
    for (Eigen::Index i = k + 1; i < n; ++i) {
      double v = L(i, k);
      for (Eigen::Index j = 0; j < k; ++j) v -= L(i, j) * L(k, j);
      L(i, k) = v / lkk;
    }
  }
  return true;
}

int CountNearActive(const QpProblem& p, const Eigen::VectorXd& x, double tolerance) {
  int count = 0;
  for (Eigen::Index i = 0; i < p.num_inequalities(); ++i) {
    if (p.A_in.row(i).dot(x) - p.b_in[i] >= -tolerance) ++count;
  }
  return count;
}

namespace {

std::string Shape(Eigen::Index rows, Eigen::Index cols) {
  std::string s = std::to_string(rows);
  s.append("x").append(std::to_string(cols));
  return s;
}

void CheckShape(const char* who, const char* name, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows,
                Eigen::Index want_cols) {
  if (rows == want_rows && cols == want_cols) return;
  std::string msg(who);
  msg.append(": QpProblem::").append(name).append(" is ").append(Shape(rows, cols));
  msg.append(", expected ").append(Shape(want_rows, want_cols));
  throw Error(msg);
}

template <typename Derived>
void CheckFinite(const char* who, const char* name, const Eigen::MatrixBase<Derived>& m) {
  if (m.allFinite()) return;
  std::string msg(who);
  msg.append(": QpProblem::").append(name).append(" has a non-finite entry");
  throw Error(msg);
}

}  // namespace

void ValidateProblem(const QpProblem& p, Eigen::Index n, Eigen::Index m_eq, Eigen::Index m_in, const char* who) {
  CheckShape(who, "H", p.H.rows(), p.H.cols(), n, n);
  CheckShape(who, "g", p.g.rows(), p.g.cols(), n, 1);
  CheckShape(who, "A_eq", p.A_eq.rows(), p.A_eq.cols(), m_eq, n);
  CheckShape(who, "b_eq", p.b_eq.rows(), p.b_eq.cols(), m_eq, 1);
  CheckShape(who, "A_in", p.A_in.rows(), p.A_in.cols(), m_in, n);
  CheckShape(who, "b_in", p.b_in.rows(), p.b_in.cols(), m_in, 1);
  for (Eigen::Index j = 0; j < n; ++j) CheckFinite(who, "H", p.H.col(j).tail(n - j));
  CheckFinite(who, "g", p.g);
  CheckFinite(who, "A_eq", p.A_eq);
  CheckFinite(who, "b_eq", p.b_eq);
  CheckFinite(who, "A_in", p.A_in);
  CheckFinite(who, "b_in", p.b_in);
}

void ValidateProblem(const QpProblem& p, const char* who) {
  if (p.num_variables() == 0) {
    std::string msg(who);
    msg.append(": QpProblem has no variables");
    throw Error(msg);
  }
  ValidateProblem(p, p.num_variables(), p.num_equalities(), p.num_inequalities(), who);
}

void ValidateBaselineCall(const QpProblem& p, const Eigen::VectorXd* x0, const Eigen::VectorXd* x, const char* who) {
  ValidateProblem(p, who);
  if (x == nullptr) throw Error(std::string(who).append(": null x"));
  if (x0 != nullptr && x0->size() != p.num_variables()) {
    throw Error(std::string(who).append(": x0 has ").append(std::to_string(x0->size()))
                    .append(" entries, expected n = ").append(std::to_string(p.num_variables())));
  }
}

void RequireCountPositive(const char* key, int v) {
  if (v <= 0) throw Error::ForKey(key, "must be > 0 (got " + std::to_string(v) + ")");
}
void RequireFinitePositive(const char* key, double v) {
  if (!(std::isfinite(v) && v > 0.0)) throw Error::ForKey(key, "must be finite and > 0 (got " + FormatNumber(v, 6) + ")");
}
void RequireFiniteNonNegative(const char* key, double v) {
  if (!(std::isfinite(v) && v >= 0.0)) {
    throw Error::ForKey(key, "must be finite and >= 0 (got " + FormatNumber(v, 6) + ")");
  }
}
void RequireTimeLimit(double time_limit) {
  if (!(std::isfinite(time_limit) && time_limit >= 0.0)) {
    throw Error::ForKey("time_limit", "must be finite and >= 0 s, 0 = none (got " + FormatNumber(time_limit, 6) + ")");
  }
}
void RequirePivotTolerance(double v) {
  if (!(v >= 0.0 && v < 1.0)) {
    throw Error::ForKey("cholesky_pivot_tolerance", "must be in [0, 1) (got " + FormatNumber(v, 6) + ")");
  }
}

}  // namespace internal
}  // namespace uvtrack::optim
