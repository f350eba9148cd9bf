// Goldfarb-Idnani dual active-set method for dense strictly convex QPs (docs/qp_solver.md).
//
// Source: D. Goldfarb, A. Idnani (1983), "A numerically stable dual method for solving strictly
// convex quadratic programs", Mathematical Programming 27:1-33, doi:10.1007/BF02591962.
// Written from the paper's algorithm. "GI step 0 / 1 / 2(a)-(c)" below are the steps of the
// paper's dual algorithm; "GI factorization" is its numerically stable implementation with the
// factorization of L^-1 N and the Givens updates of J and R.
//
// Notation (the paper's "n' x >= b" form). Every constraint is a normal n_i and a right side c_i:
//   equality e      n = a_e,   c = b_e     n' x  = c   (kept in the working set, free multiplier)
//   inequality i    n = -a_i,  c = -b_i    n' x >= c   (a_i' x <= b_i; multiplier u_i >= 0)
// s_i(x) = n_i' x - c_i is the slack (< 0: violated). The working set A has q linearly
// independent normals N = [n_1 .. n_q] (equalities first); the iterate (x, u) satisfies
//   H x + g = N u,   N' x = c_A,   u_i >= 0 for the inequalities of A             (an "S-pair")
// i.e. x minimizes the cost subject to the working set held as equalities and u is dual feasible:
// every iterate is a point of the dual problem, the dual objective grows, and the first x that is
// primal feasible is optimal (the paper's S-pairs).
//
// Factorization (GI factorization): H = L L' (Cholesky), and the QR factorization
//   L^-1 N = Q [R; 0]   (R q x q upper triangular, Q n x n orthogonal),   J = L^-T Q = [J1 J2]
// so that J' H J = I, J' N = [R; 0] and H^-1 = J J'. For a normal n+ and d = J' n+ = [d1; d2]:
//   z = J2 d2                 the primal step direction, z = (H^-1 - H^-1 N (N'H^-1 N)^-1 N'H^-1) n+
//   r = R^-1 d1               the dual step direction, r = (N'H^-1 N)^-1 N'H^-1 n+
//   z' n+ = ||d2||^2          (the curvature of the step)
// z = 0 exactly when n+ is in the span of N (d2 = 0). Adding n+ applies Givens rotations to d2
// (and to the columns of J2) until only its first entry is non-zero; dropping column k of R leaves
// an upper Hessenberg block that Givens rotations on rows k..q-1 (and on the columns of J1)
// restore to triangular form (GI factorization updates). Each update costs O(n (n - q)) or
// O(n (q - k)) flops instead of a new factorization.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "optim/qp_internal.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/optim/qp_solver.hpp"

namespace uvtrack::optim {

namespace {

using Clock = std::chrono::steady_clock;
constexpr const char* kWho = "ActiveSetQpSolver";
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Columns (i, j) of m <- (c col_i + s col_j, -s col_i + c col_j).
void RotateColumns(Eigen::MatrixXd* m, Eigen::Index i, Eigen::Index j, double c, double s) {
  double* a = m->col(i).data();
  double* b = m->col(j).data();
  for (Eigen::Index k = 0; k < m->rows(); ++k) {
    const double ak = a[k], bk = b[k];
    a[k] = c * ak + s * bk;
    b[k] = -s * ak + c * bk;
  }
}

/// J0 = L^-T (upper triangular) from the Cholesky factor in the lower triangle of l.
void InvertTransposedFactor(const Eigen::MatrixXd& l, Eigen::MatrixXd* j0) {
  const Eigen::Index n = l.rows();
  Eigen::MatrixXd& J = *j0;
  J.setZero();
  // Row c of J0 is column c of L^-1: L (J0(c, :))' = e_c, by forward substitution.
  for (Eigen::Index c = 0; c < n; ++c) {
    J(c, c) = 1.0 / l(c, c);
    for (Eigen::Index i = c + 1; i < n; ++i) {
      double v = 0.0;
      for (Eigen::Index j = c; j < i; ++j) v += l(i, j) * J(c, j);
      J(c, i) = -v / l(i, i);
    }
  }
}

bool SameLowerTriangle(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const Eigen::Index n = a.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j; i < n; ++i) {
      if (a(i, j) != b(i, j)) return false;
    }
  }
  return true;
}

}  // namespace

// ---- workspace ----

QpWorkspace::QpWorkspace(Eigen::Index n, Eigen::Index m_eq, Eigen::Index m_in)
    : n_(n),
      m_eq_(m_eq),
      m_in_(m_in),
      H_factored_(Eigen::MatrixXd::Zero(n, n)),
      J0_(Eigen::MatrixXd::Zero(n, n)),
      J_(Eigen::MatrixXd::Zero(n, n)),
      R_(Eigen::MatrixXd::Zero(n, n)),
      x_(Eigen::VectorXd::Zero(n)),
      np_(Eigen::VectorXd::Zero(n)),
      d_(Eigen::VectorXd::Zero(n)),
      z_(Eigen::VectorXd::Zero(n)),
      r_(Eigen::VectorXd::Zero(n)),
      u_(Eigen::VectorXd::Zero(n)),
      s_(Eigen::VectorXd::Zero(m_in)),
      row_norm_(Eigen::VectorXd::Zero(m_in)),
      lambda_eq_(Eigen::VectorXd::Zero(m_eq)),
      lambda_in_(Eigen::VectorXd::Zero(m_in)),
      stationarity_(Eigen::VectorXd::Zero(n)),
      active_(static_cast<std::size_t>(n), -1),
      is_active_in_(static_cast<std::size_t>(m_in), 0),
      dependent_eq_(static_cast<std::size_t>(m_eq), 0),
      active_in_(static_cast<std::size_t>(n), -1) {}

void QpWorkspace::SetWarmStart(std::span<const int> rows) {
  if (static_cast<Eigen::Index>(rows.size()) > n_) {
    throw Error("QpWorkspace::SetWarmStart: " + std::to_string(rows.size()) + " rows, at most n = " +
                std::to_string(n_) + " can be active");
  }
  std::fill(is_active_in_.begin(), is_active_in_.end(), 0);
  for (const int r : rows) {
    if (r < 0 || r >= m_in_) {
      throw Error("QpWorkspace::SetWarmStart: row " + std::to_string(r) + " is not a row of A_in (m_in = " +
                  std::to_string(m_in_) + ")");
    }
    if (is_active_in_[static_cast<std::size_t>(r)] != 0) {
      throw Error("QpWorkspace::SetWarmStart: row " + std::to_string(r) + " is listed twice");
    }
    is_active_in_[static_cast<std::size_t>(r)] = 1;
  }
  std::copy(rows.begin(), rows.end(), active_in_.begin());
  num_warm_ = static_cast<int>(rows.size());
}

void QpWorkspace::ClearWarmStart() {
  num_warm_ = 0;
  factorization_valid_ = false;
}

// ---- the algorithm ----

namespace internal {

/// One solve: references to the problem, the workspace and the settings, and the scalar state.
struct ActiveSetKernel {
  const QpProblem& p;
  QpWorkspace& w;
  const QpSettings& s;
  const Eigen::Index n, m_eq, m_in;
  Clock::time_point start;
  int q = 0;             ///< working-set size (columns of R)
  int q_eq = 0;          ///< equalities in the working set (its first q_eq entries)
  int iterations = 0;
  int pending_row = -1;  ///< inequality being added when the solve stopped early (or -1)
  double pending_u = 0.0;

  double RightSide(int id) const { return id < m_eq ? p.b_eq[id] : -p.b_in[id - m_eq]; }

  /// w.np_ = the normal of constraint `id`.
  void LoadNormal(int id) {
    if (id < m_eq) {
      w.np_ = p.A_eq.row(id).transpose();
    } else {
      w.np_ = -p.A_in.row(id - m_eq).transpose();
    }
  }

  /// d = J' n+ (GI step 2(a)); returns ||d2|| (the part outside the working set) and sets *norm_d.
  double ComputeD(double* norm_d) {
    w.d_.noalias() = w.J_.transpose() * w.np_;
    *norm_d = w.d_.norm();
    return w.d_.tail(n - q).norm();
  }

  bool Dependent(double norm_d2, double norm_d) const { return !(norm_d2 > s.linear_dependence_tolerance * norm_d); }

  /// Appends constraint `id` with d = J' n (from ComputeD, J unchanged since): rotations zero
  /// d_{n-1} .. d_{q+1} into d_q, applied to the columns of J2, so that J' N gains the column
  /// [d1; d_q; 0] (GI factorization, adding a constraint).
  void Add(int id) {
    for (Eigen::Index i = n - 1; i > q; --i) {
      const double a = w.d_[i - 1], b = w.d_[i];
      if (b == 0.0) continue;
      const double h = std::sqrt(a * a + b * b);
      RotateColumns(&w.J_, i - 1, i, a / h, b / h);
      w.d_[i - 1] = h;
      w.d_[i] = 0.0;
    }
    for (int j = 0; j <= q; ++j) w.R_(j, q) = w.d_[j];
    w.active_[static_cast<std::size_t>(q)] = id;
    if (id >= m_eq) {
      w.is_active_in_[static_cast<std::size_t>(id - m_eq)] = 1;
    } else {
      ++q_eq;
    }
    ++q;
  }

  /// Removes working-set entry k (an inequality): its column of R and its multiplier go, and
  /// rotations on rows (j, j+1), j = k..q-2, restore R to upper triangular form; the same rotations
  /// on columns (j, j+1) of J keep J' N = [R; 0] (GI factorization, dropping a constraint).
  void Drop(int k) {
    const int id = w.active_[static_cast<std::size_t>(k)];
    w.is_active_in_[static_cast<std::size_t>(id - m_eq)] = 0;
    for (int j = k; j < q - 1; ++j) {
      for (int i = 0; i <= j + 1; ++i) w.R_(i, j) = w.R_(i, j + 1);
      w.active_[static_cast<std::size_t>(j)] = w.active_[static_cast<std::size_t>(j + 1)];
      w.u_[j] = w.u_[j + 1];
    }
    for (int j = k; j < q - 1; ++j) {
      const double a = w.R_(j, j), b = w.R_(j + 1, j);
      if (b == 0.0) continue;
      const double h = std::sqrt(a * a + b * b);
      const double c = a / h, sn = b / h;
      w.R_(j, j) = h;
      w.R_(j + 1, j) = 0.0;
      for (int l = j + 1; l < q - 1; ++l) {
        const double ra = w.R_(j, l), rb = w.R_(j + 1, l);
        w.R_(j, l) = c * ra + sn * rb;
        w.R_(j + 1, l) = -sn * ra + c * rb;
      }
      RotateColumns(&w.J_, j, j + 1, c, sn);
    }
    for (int i = 0; i < q; ++i) w.R_(i, q - 1) = 0.0;
    w.u_[q - 1] = 0.0;
    --q;
  }

  /// r = R^-1 v (back substitution on the leading q x q block of R); v and r may alias.
  void BackSolve(const Eigen::VectorXd& v, Eigen::VectorXd* r) const {
    for (int j = q - 1; j >= 0; --j) {
      double t = v[j];
      for (int l = j + 1; l < q; ++l) t -= w.R_(j, l) * (*r)[l];
      (*r)[j] = t / w.R_(j, j);
    }
  }

  /// The S-pair of the current working set from scratch: with x = J y, N' x = c_A reads
  /// R' y1 = c_A and J'(H x + g) = J' N u reads y + J' g = [R; 0] u, so
  ///   y1 = R^-T c_A,  x = J1 y1 - J2 J2' g,  u = R^-1 (y1 + J1' g).
  /// For q = 0 this is the unconstrained minimum x = -H^-1 g (GI step 0).
  void SolveWorkingSet() {
    Eigen::VectorXd& y = w.r_;
    for (int j = 0; j < q; ++j) {
      double t = RightSide(w.active_[static_cast<std::size_t>(j)]);
      for (int i = 0; i < j; ++i) t -= w.R_(i, j) * y[i];
      y[j] = t / w.R_(j, j);
    }
    w.d_.noalias() = w.J_.transpose() * p.g;
    w.x_.setZero();  // (x = -(J2 d2) with noalias() would evaluate into a temporary)
    w.x_.noalias() -= w.J_.rightCols(n - q) * w.d_.tail(n - q);
    if (q > 0) w.x_.noalias() += w.J_.leftCols(q) * y.head(q);
    for (int j = 0; j < q; ++j) y[j] += w.d_[j];
    BackSolve(y, &w.u_);
  }

  bool OutOfTime() const {
    return s.time_limit > 0.0 && std::chrono::duration<double>(Clock::now() - start).count() > s.time_limit;
  }

  /// Factorization and initial working set; returns kUnsolved to go on, or the final status.
  QpStatus Start() {
    const bool reuse = s.warm_start && w.factorization_valid_ && SameLowerTriangle(p.H, w.H_factored_);
    if (!reuse) {
      w.factorization_valid_ = false;
      w.J_ = p.H;
      if (!CholeskyInPlace(&w.J_, s.cholesky_pivot_tolerance)) return QpStatus::kNonConvex;
      InvertTransposedFactor(w.J_, &w.J0_);
      w.H_factored_ = p.H;
      w.factorization_valid_ = true;
    }
    w.J_ = w.J0_;
    w.R_.setZero();
    w.u_.setZero();
    std::fill(w.is_active_in_.begin(), w.is_active_in_.end(), 0);
    std::fill(w.dependent_eq_.begin(), w.dependent_eq_.end(), 0);
    for (Eigen::Index i = 0; i < m_in; ++i) {
      const double norm = p.A_in.row(i).norm();
      w.row_norm_[i] = norm > 0.0 ? norm : 1.0;
    }

    // Equalities enter the working set first and never leave it: a constraint that is never
    // dropped and whose multiplier is not sign constrained. A row that
    // depends on earlier ones is left out; it is then either implied or inconsistent (below).
    double norm_d = 0.0;
    for (int e = 0; e < m_eq; ++e) {
      LoadNormal(e);
      const double norm_d2 = ComputeD(&norm_d);
      if (Dependent(norm_d2, norm_d)) {
        w.dependent_eq_[static_cast<std::size_t>(e)] = 1;
      } else {
        Add(e);
      }
    }
    // Warm start: the previous working set's independent rows (docs/qp_solver.md §3).
    if (s.warm_start) {
      for (int k = 0; k < w.num_warm_; ++k) {
        const int id = static_cast<int>(m_eq) + w.active_in_[static_cast<std::size_t>(k)];
        LoadNormal(id);
        const double norm_d2 = ComputeD(&norm_d);
        if (!Dependent(norm_d2, norm_d)) Add(id);
      }
    }
    SolveWorkingSet();

    // A dependent equality row is a combination of independent ones, so its residual is the same
    // at every x that satisfies them: not ~0 means the equalities are inconsistent.
    for (Eigen::Index e = 0; e < m_eq; ++e) {
      if (w.dependent_eq_[static_cast<std::size_t>(e)] != 0 &&
          std::abs(p.A_eq.row(e).dot(w.x_) - p.b_eq[e]) > s.primal_tolerance) {
        return QpStatus::kPrimalInfeasible;
      }
    }
    // The warm rows' multipliers need not be >= 0: drop the most negative one and re-solve until
    // the pair is dual feasible (at worst only the equalities remain: the cold start).
    for (;;) {
      int k_min = -1;
      double u_min = -s.dual_tolerance;
      for (int j = q_eq; j < q; ++j) {
        if (w.u_[j] < u_min) {
          u_min = w.u_[j];
          k_min = j;
        }
      }
      if (k_min < 0) break;
      if (iterations >= s.max_iterations) return QpStatus::kMaxIterations;
      Drop(k_min);
      ++iterations;
      SolveWorkingSet();
    }
    for (int j = q_eq; j < q; ++j) w.u_[j] = std::max(w.u_[j], 0.0);
    return QpStatus::kUnsolved;
  }

  /// GI steps 1 and 2 until no row is violated.
  QpStatus Iterate() {
    for (;;) {
      // Step 1: choose a violated constraint p (the largest violation relative to ||a_p||). If
      // there is none, x is feasible and (x, u) is optimal. The limits are checked after this
      // test, so a solve that ends with its last allowed step is reported solved.
      w.s_.noalias() = p.A_in * w.x_;
      w.s_ -= p.b_in;
      int row = -1;
      double best = 0.0;
      for (Eigen::Index i = 0; i < m_in; ++i) {
        if (w.is_active_in_[static_cast<std::size_t>(i)] != 0 || !(w.s_[i] > s.primal_tolerance)) continue;
        const double score = w.s_[i] / w.row_norm_[i];
        if (score > best) {
          best = score;
          row = static_cast<int>(i);
        }
      }
      if (row < 0) return QpStatus::kSolved;
      if (iterations >= s.max_iterations) return QpStatus::kMaxIterations;
      if (OutOfTime()) return QpStatus::kTimeLimit;
      const int id = static_cast<int>(m_eq) + row;
      LoadNormal(id);
      double u_plus = 0.0;  // the multiplier of p, grown from 0 (GI: u^+_{q+1})
      pending_row = row;

      // Step 2: move (x, u) along (z, [-r; 1]) until p is satisfied (a full step: p joins the
      // working set) or a multiplier of the working set reaches 0 (a partial step: that
      // constraint leaves, and step 2 repeats with the same p).
      for (;;) {
        double norm_d = 0.0;
        const double norm_d2 = ComputeD(&norm_d);
        const bool dependent = Dependent(norm_d2, norm_d);
        if (!dependent) w.z_.noalias() = w.J_.rightCols(n - q) * w.d_.tail(n - q);
        BackSolve(w.d_, &w.r_);  // r = R^-1 d1 (only the first q entries of d are read)
        // Step 2(b)(i): the partial step length t1 = min u_j / r_j over the working set's
        // inequalities with r_j > 0 (equalities have free multipliers and never limit the step).
        double t1 = kInf;
        int k = -1;
        for (int j = q_eq; j < q; ++j) {
          if (w.r_[j] > 0.0) {
            const double ratio = w.u_[j] / w.r_[j];
            if (ratio < t1) {
              t1 = ratio;
              k = j;
            }
          }
        }
        t1 = std::max(t1, 0.0);
        if (dependent) {
          // z = 0: n+ is a combination of the working set. With no r_j > 0 the dual is unbounded
          // along [-r; 1], i.e. the primal is infeasible (GI step 2(c)(i)). Otherwise a pure dual
          // step of length t1 makes room for p by removing constraint k (step 2(c)(ii)).
          if (k < 0) {
            pending_u = u_plus;
            return QpStatus::kPrimalInfeasible;
          }
          for (int j = 0; j < q; ++j) w.u_[j] -= t1 * w.r_[j];
          u_plus += t1;
          Drop(k);
        } else {
          // Step 2(b)(ii): the full step t2 = -s_p(x) / (z' n+) makes p active; z' n+ = ||d2||^2.
          const double slack = w.np_.dot(w.x_) - RightSide(id);
          const double t2 = std::max(-slack, 0.0) / (norm_d2 * norm_d2);
          const double t = std::min(t1, t2);
          w.x_ += t * w.z_;
          for (int j = 0; j < q; ++j) w.u_[j] -= t * w.r_[j];
          u_plus += t;
          if (t2 <= t1) {
            // Full step (step 2(c)(iii)): p joins with multiplier u_plus; d is still J' n+.
            w.u_[q] = u_plus;
            Add(id);
            ++iterations;
            pending_row = -1;
            break;
          }
          Drop(k);  // partial step: constraint k leaves, p is still violated
        }
        ++iterations;  // a drop: p is still violated, so a limit reached here stops the solve
        if (iterations >= s.max_iterations || OutOfTime()) {
          pending_u = u_plus;
          return iterations >= s.max_iterations ? QpStatus::kMaxIterations : QpStatus::kTimeLimit;
        }
      }
    }
  }

  /// Multipliers in the problem's convention (H x + g + A_eq' lambda_eq + A_in' lambda_in = 0):
  /// H x + g = N u gives lambda_e = -u for an equality (n = a_e) and lambda_i = u for an
  /// inequality (n = -a_i). The row being added when the solve stopped carries u_plus.
  void WriteMultipliers() {
    w.lambda_eq_.setZero();
    w.lambda_in_.setZero();
    for (int j = 0; j < q; ++j) {
      const int id = w.active_[static_cast<std::size_t>(j)];
      if (id < m_eq) {
        w.lambda_eq_[id] = -w.u_[j];
      } else {
        w.lambda_in_[id - m_eq] = w.u_[j];
      }
    }
    if (pending_row >= 0) w.lambda_in_[pending_row] = pending_u;
    // The next warm start: this working set's inequalities, in order.
    w.num_warm_ = 0;
    for (int j = q_eq; j < q; ++j) w.active_in_[static_cast<std::size_t>(w.num_warm_++)] = w.active_[static_cast<std::size_t>(j)] - static_cast<int>(m_eq);
  }
};

}  // namespace internal

// ---- the solver ----

ActiveSetQpSolver::ActiveSetQpSolver(Eigen::Index n, Eigen::Index m_eq, Eigen::Index m_in, QpSettings settings)
    : n_(n), m_eq_(m_eq), m_in_(m_in), settings_(settings) {
  if (n <= 0 || m_eq < 0 || m_in < 0) {
    throw Error(std::string(kWho) + ": sizes must be n > 0, m_eq >= 0, m_in >= 0 (got n = " + std::to_string(n) +
                ", m_eq = " + std::to_string(m_eq) + ", m_in = " + std::to_string(m_in) + ")");
  }
  settings_.Validate();
}

QpWorkspace ActiveSetQpSolver::CreateWorkspace() const { return QpWorkspace(n_, m_eq_, m_in_); }

QpInfo ActiveSetQpSolver::Solve(const QpProblem& problem, QpWorkspace* workspace, Eigen::VectorXd* x) const {
  const Clock::time_point start = Clock::now();
  if (workspace == nullptr || x == nullptr) throw Error(std::string(kWho) + "::Solve: null workspace or x");
  QpWorkspace& w = *workspace;
  if (w.n_ != n_ || w.m_eq_ != m_eq_ || w.m_in_ != m_in_) {
    throw Error(std::string(kWho) + "::Solve: the workspace was created for n = " + std::to_string(w.n_) +
                ", m_eq = " + std::to_string(w.m_eq_) + ", m_in = " + std::to_string(w.m_in_) +
                ", this solver has n = " + std::to_string(n_) + ", m_eq = " + std::to_string(m_eq_) +
                ", m_in = " + std::to_string(m_in_));
  }
  internal::ValidateProblem(problem, n_, m_eq_, m_in_, kWho);

  internal::ActiveSetKernel k{problem, w, settings_, n_, m_eq_, m_in_, start};
  QpInfo info;
  info.status = k.Start();
  if (info.status == QpStatus::kNonConvex) {
    // No iterate exists; report x = 0 with zero multipliers and keep the warm-start set.
    w.x_.setZero();
    w.lambda_eq_.setZero();
    w.lambda_in_.setZero();
  } else {
    if (info.status == QpStatus::kUnsolved) info.status = k.Iterate();
    // A last solve of the final working set removes the round-off the updates accumulated.
    if (info.status == QpStatus::kSolved) {
      k.SolveWorkingSet();
      for (int j = k.q_eq; j < k.q; ++j) w.u_[j] = std::max(w.u_[j], 0.0);
    }
    k.WriteMultipliers();
  }
  *x = w.x_;
  EvaluateKkt(problem, w.x_, w.lambda_eq_, w.lambda_in_, &w.stationarity_, &info);
  info.iterations = k.iterations;
  info.num_active = k.q - k.q_eq;
  info.solve_time = std::chrono::duration<double>(Clock::now() - start).count();
  return info;
}

}  // namespace uvtrack::optim
