// Bound-constrained minimisation with NLopt (C API: nothing may throw through its frames, so the
// callback catches, forces a stop and the exception is rethrown after nlopt_optimize).
#include <nlopt.h>

#include <cmath>
#include <exception>
#include <limits>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/tune/tuner.hpp"

namespace uvtrack::tune {

std::string_view ToString(Method m) {
  switch (m) {
    case Method::kSlsqp: return "slsqp";
    case Method::kCobyla: return "cobyla";
    case Method::kBobyqa: return "bobyqa";
  }
  return "unknown";
}

Method ParseMethod(std::string_view name) {
  for (Method m : {Method::kSlsqp, Method::kCobyla, Method::kBobyqa}) {
    if (ToString(m) == name) return m;
  }
  throw Error("unknown tuning method '" + std::string(name) + "' (valid: slsqp, cobyla, bobyqa)");
}

namespace {

std::string Describe(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS: return "success";
    case NLOPT_STOPVAL_REACHED: return "objective reached stopval";
    case NLOPT_FTOL_REACHED: return "relative objective change below ftol_rel";
    case NLOPT_XTOL_REACHED: return "relative step below xtol_rel";
    case NLOPT_MAXEVAL_REACHED: return "iteration limit reached";
    case NLOPT_MAXTIME_REACHED: return "time limit reached";
    case NLOPT_FORCED_STOP: return "stopped by the caller";
    case NLOPT_ROUNDOFF_LIMITED: return "roundoff limited (the objective is flat at the scale of the steps)";
    case NLOPT_OUT_OF_MEMORY: return "out of memory";
    case NLOPT_INVALID_ARGS: return "invalid arguments";
    default: return "failure (NLopt code " + std::to_string(static_cast<int>(r)) + ")";
  }
}

struct Context {
  const BatchObjective* f;
  const MinimizeOptions* options;
  Eigen::VectorXd lower, range;
  nlopt_opt opt = nullptr;
  MinimizeResult* result;
  std::exception_ptr error;
  double best = std::numeric_limits<double>::infinity();

  Eigen::VectorXd ToX(const double* z, unsigned n) const {
    Eigen::VectorXd x(n);
    for (unsigned i = 0; i < n; ++i) x[i] = lower[i] + range[i] * z[i];
    return x;
  }
};

double Callback(unsigned n, const double* z, double* grad, void* data) {
  auto& c = *static_cast<Context*>(data);
  try {
    std::vector<Eigen::VectorXd> points{c.ToX(z, n)};
    std::vector<double> steps;
    if (grad) {
      const double h = c.options->fd_step;
      std::vector<double> zz(z, z + n);
      for (unsigned i = 0; i < n; ++i) {
        const double s = zz[i] + h <= 1.0 ? h : -h;
        zz[i] += s;
        points.push_back(c.ToX(zz.data(), n));
        zz[i] = z[i];
        steps.push_back(s);
      }
    }
    const std::vector<double> fs = (*c.f)(points);
    UVTRACK_CHECK(fs.size() == points.size(), "Minimize: the batch objective returned a wrong number of values");
    c.result->evaluations += static_cast<int>(points.size());
    const double f0 = fs[0];
    if (grad) {
      for (unsigned i = 0; i < n; ++i) grad[i] = (fs[i + 1] - f0) / steps[i];
    }
    ++c.result->iterations;
    if (f0 < c.best || c.result->iterations == 1) {
      c.best = f0;
      c.result->x = points[0];
      c.result->f = f0;
    }
    IterationRecord rec{c.result->iterations, c.result->evaluations, f0, c.best, points[0], 0};
    c.result->history.push_back(rec);
    if (c.options->on_iteration && !c.options->on_iteration(rec)) {
      c.result->stopped = true;
      nlopt_force_stop(c.opt);
    }
    return f0;
  } catch (...) {
    c.error = std::current_exception();
    nlopt_force_stop(c.opt);
    return std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace

MinimizeResult Minimize(const BatchObjective& f, const Eigen::VectorXd& x0, const Eigen::VectorXd& lower,
                        const Eigen::VectorXd& upper, const MinimizeOptions& options) {
  const Eigen::Index n = x0.size();
  if (n == 0) throw Error("tune: no parameters to tune");
  if (lower.size() != n || upper.size() != n) throw Error("tune: bounds and start point differ in size");
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || !(lower[i] < upper[i])) {
      throw Error("tune: parameter " + std::to_string(i) + " needs finite bounds lower < upper, got [" +
                  FormatNumber(lower[i], 9) + ", " + FormatNumber(upper[i], 9) + "]");
    }
    if (!(x0[i] >= lower[i] && x0[i] <= upper[i])) {
      throw Error("tune: parameter " + std::to_string(i) + " starts at " + FormatNumber(x0[i], 9) +
                  ", outside its bounds [" + FormatNumber(lower[i], 9) + ", " + FormatNumber(upper[i], 9) + "]");
    }
  }
  if (options.max_iterations < 1) throw Error("tune: max_iterations must be >= 1");
  if (!(options.fd_step > 0.0 && options.fd_step < 0.5)) throw Error("tune: fd_step must be in (0, 0.5)");

  const nlopt_algorithm alg = options.method == Method::kSlsqp    ? NLOPT_LD_SLSQP
                              : options.method == Method::kCobyla ? NLOPT_LN_COBYLA
                                                                  : NLOPT_LN_BOBYQA;
  MinimizeResult result;
  Context c{&f, &options, lower, upper - lower, nullptr, &result, nullptr};
  c.opt = nlopt_create(alg, static_cast<unsigned>(n));
  if (!c.opt) throw Error("tune: nlopt_create failed");
  struct Destroy {
    nlopt_opt o;
    ~Destroy() { nlopt_destroy(o); }
  } destroy{c.opt};
  const std::vector<double> lo(static_cast<std::size_t>(n), 0.0), hi(static_cast<std::size_t>(n), 1.0);
  std::vector<double> z(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) z[static_cast<std::size_t>(i)] = (x0[i] - lower[i]) / c.range[i];
  bool ok = nlopt_set_lower_bounds(c.opt, lo.data()) > 0 && nlopt_set_upper_bounds(c.opt, hi.data()) > 0 &&
            nlopt_set_min_objective(c.opt, Callback, &c) > 0 &&
            nlopt_set_maxeval(c.opt, options.max_iterations) > 0 && nlopt_set_ftol_rel(c.opt, options.ftol_rel) > 0 &&
            nlopt_set_xtol_rel(c.opt, options.xtol_rel) > 0;
  if (alg != NLOPT_LD_SLSQP) ok = ok && nlopt_set_initial_step1(c.opt, 0.1) > 0;
  if (!ok) throw Error("tune: NLopt refused the options");
  double fz = 0.0;
  const nlopt_result r = nlopt_optimize(c.opt, z.data(), &fz);
  if (c.error) std::rethrow_exception(c.error);
  if (result.iterations == 0) throw Error("tune: NLopt stopped before evaluating the objective: " + Describe(r));
  result.stop_reason = result.stopped ? "stopped by the caller" : Describe(r);
  return result;
}

}  // namespace uvtrack::tune
