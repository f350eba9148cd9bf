#include "uvtrack/metrics/actuator_metrics.hpp"

#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/common/types.hpp"
#include "uvtrack/metrics/log_analysis.hpp"

namespace uvtrack::metrics {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void CheckDof(int dof) {
  if (dof < 0 || dof > 5) throw Error("metrics: DOF index " + std::to_string(dof) + " is outside 0..5");
}

/// Window duration t_e - t_b; throws when it is not positive.
double Duration(const std::vector<double>& t, SampleRange r, std::string_view purpose) {
  const double T = t[r.end - 1] - t[r.begin];
  if (!(T > 0.0)) {
    throw Error("metrics: " + std::string(purpose) + " needs a window with at least two samples spanning a "
                "positive time; the selected window has " + std::to_string(r.size()) + " sample(s) at t = " +
                FormatNumber(t[r.begin], 9) + " s");
  }
  return T;
}

/// sqrt((1/T) ∫ f² dt) of f_k = value(k) over the window rows (trapezoidal); |f| of a single row.
template <class F>
double TrapezoidRms(const std::vector<double>& t, SampleRange r, F value) {
  if (r.size() == 1) return std::abs(value(r.begin));
  double integral = 0.0;
  double prev = value(r.begin);
  for (std::size_t k = r.begin + 1; k < r.end; ++k) {
    const double cur = value(k);
    integral += 0.5 * (t[k] - t[k - 1]) * (prev * prev + cur * cur);
    prev = cur;
  }
  const double T = t[r.end - 1] - t[r.begin];
  if (!(T > 0.0)) return std::abs(value(r.end - 1));
  return std::sqrt(integral / T);
}

}  // namespace

std::string ResidualColumn(int dof) {
  CheckDof(dof);
  return "act.residual_" + std::string(kDofNames[dof]);
}

double ColumnRms(const sim::Log& log, std::string_view column, const TimeWindow& window) {
  const std::vector<double>& x = RequireColumn(log, column, "a column RMS");
  const SampleRange r = SelectWindow(log, window);
  return TrapezoidRms(log.column("t"), r, [&](std::size_t k) { return x[k]; });
}

double CommandShortfallRms(const sim::Log& log, int dof, const TimeWindow& window) {
  CheckDof(dof);
  const std::vector<double>& c = RequireColumn(log, TauColumn(TauSignal::kCommanded, dof), "the command shortfall");
  const std::vector<double>& a = RequireColumn(log, TauColumn(TauSignal::kApplied, dof), "the command shortfall");
  const SampleRange r = SelectWindow(log, window);
  return TrapezoidRms(log.column("t"), r, [&](std::size_t k) { return c[k] - a[k]; });
}

double FractionAtLimit(const sim::Log& log, std::string_view column, double limit, double band,
                       const TimeWindow& window) {
  if (!(limit > 0.0) || !std::isfinite(limit)) {
    throw Error("metrics: the limit of " + std::string(column) + " must be a positive finite number, got " +
                FormatNumber(limit, 9));
  }
  if (!(band >= 0.0 && band < 1.0)) {
    throw Error("metrics: the band of " + std::string(column) + " must be in [0, 1), got " + FormatNumber(band, 9));
  }
  const std::vector<double>& x = RequireColumn(log, column, "the fraction of time at a limit");
  const SampleRange r = SelectWindow(log, window);
  const std::vector<double>& t = log.column("t");
  const double T = Duration(t, r, "the fraction of time at a limit");
  const double threshold = (1.0 - band) * limit;
  double held = 0.0;
  for (std::size_t k = r.begin; k + 1 < r.end; ++k) {
    if (std::abs(x[k]) >= threshold) held += t[k + 1] - t[k];  // NaN compares false: not at the limit
  }
  return held / T;
}

UnsaturatedResidual UnsaturatedResidualRatio(const sim::Log& log, int dof, const TimeWindow& window,
                                             std::string_view residual_column) {
  CheckDof(dof);
  const std::string rc = residual_column.empty() ? ResidualColumn(dof) : std::string(residual_column);
  const std::vector<double>& c = RequireColumn(log, TauColumn(TauSignal::kCommanded, dof), "the unsaturated residual ratio");
  const std::vector<double>& res = RequireColumn(log, rc, "the unsaturated residual ratio");
  const std::vector<double>& sat = RequireColumn(log, "saturated", "the unsaturated residual ratio");
  const SampleRange r = SelectWindow(log, window);
  const std::vector<double>& t = log.column("t");
  const double T = Duration(t, r, "the unsaturated residual ratio");
  double w_sum = 0.0, c2 = 0.0, r2 = 0.0;
  for (std::size_t k = r.begin; k + 1 < r.end; ++k) {
    if (sat[k] != 0.0) continue;
    const double w = t[k + 1] - t[k];
    w_sum += w;
    c2 += w * c[k] * c[k];
    r2 += w * res[k] * res[k];
  }
  UnsaturatedResidual out;
  out.unsaturated_fraction = w_sum / T;
  if (!(w_sum > 0.0)) {
    out.command_rms = out.residual_rms = out.ratio = kNaN;
    return out;
  }
  out.command_rms = std::sqrt(c2 / w_sum);
  out.residual_rms = std::sqrt(r2 / w_sum);
  out.ratio = out.command_rms > 0.0 ? out.residual_rms / out.command_rms : kNaN;
  return out;
}

}  // namespace uvtrack::metrics
