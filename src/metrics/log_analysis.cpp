#include "uvtrack/metrics/log_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"

namespace uvtrack::metrics {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

const std::vector<double>& RequireColumn(const sim::Log& log, std::string_view name, std::string_view purpose) {
  const int i = log.index(name);
  if (i < 0) {
    throw Error("metrics: log has no column '" + std::string(name) + "' (needed for " + std::string(purpose) + ")");
  }
  return log.column(i);
}

double ColumnMean(const sim::Log& log, std::string_view column, const TimeWindow& window) {
  const std::vector<double>& x = RequireColumn(log, column, "a column mean");
  const SampleRange r = SelectWindow(log, window);
  if (r.size() < 2) return x[r.begin];
  const auto& t = log.column("t");
  const std::span<const double> ts(t.data() + r.begin, r.size()), xs(x.data() + r.begin, r.size());
  return TrapezoidIntegral(ts, xs) / (ts.back() - ts.front());
}

double ColumnMaxAbs(const sim::Log& log, std::string_view column, const TimeWindow& window) {
  const std::vector<double>& x = RequireColumn(log, column, "a column peak");
  const SampleRange r = SelectWindow(log, window);
  double m = 0.0;
  for (std::size_t k = r.begin; k < r.end; ++k) {
    if (std::isnan(x[k])) return kNaN;
    m = std::max(m, std::abs(x[k]));
  }
  return m;
}

double LargestRebound(const sim::Log& log, std::string_view column) {
  const std::vector<double>& e = RequireColumn(log, column, "the largest rebound");
  if (e.empty() || !(std::abs(e[0]) > 0.0)) return kNaN;
  double running_min = std::abs(e[0]);
  double worst = 0.0;
  for (double v : e) {
    if (!std::isfinite(v)) return kNaN;
    const double a = std::abs(v);
    running_min = std::min(running_min, a);
    worst = std::max(worst, a - running_min);
  }
  return worst / std::abs(e[0]);
}

double MaxRelativeDeviation(const sim::Log& log, std::string_view column, double reference) {
  const std::vector<double>& x = RequireColumn(log, column, "a relative deviation");
  if (!std::isfinite(reference) || reference == 0.0) {
    throw Error("metrics: the reference value of a relative deviation must be finite and non-zero (got " +
                FormatNumber(reference, 9) + ")");
  }
  double m = 0.0;
  for (double v : x) {
    if (!std::isfinite(v)) return std::numeric_limits<double>::infinity();
    m = std::max(m, std::abs(v - reference) / std::abs(reference));
  }
  return m;
}

CommandReversals CommandSignReversals(const sim::Log& log, std::string_view command, std::string_view applied) {
  const std::vector<double>& cmd = RequireColumn(log, command, "command reversals");
  const std::vector<double>& f = RequireColumn(log, applied, "command reversals");
  CommandReversals r;
  int last_sign = 0, not_following = 0;
  for (std::size_t k = 0; k < cmd.size(); ++k) {
    const int s = cmd[k] > 0.0 ? 1 : (cmd[k] < 0.0 ? -1 : 0);
    if (s != 0 && last_sign != 0 && s != last_sign) ++r.reversals;
    if (s != 0) last_sign = s;
    if (cmd[k] != 0.0 && cmd[k] * f[k] <= 0.0) ++not_following;
  }
  r.not_following_fraction = cmd.empty() ? 0.0 : static_cast<double>(not_following) / static_cast<double>(cmd.size());
  return r;
}

sim::Log SliceLog(const sim::Log& log, const std::vector<std::string>& columns, const TimeWindow& window) {
  std::vector<std::string> names = {"t"};
  std::vector<const std::vector<double>*> src = {&RequireColumn(log, "t", "a log slice")};
  for (const auto& c : columns) {
    if (std::find(names.begin(), names.end(), c) != names.end()) {
      throw Error("metrics: a log slice names column '" + c + "' twice (t is always included)");
    }
    names.push_back(c);
    src.push_back(&RequireColumn(log, c, "a log slice"));
  }
  const SampleRange r = SelectWindow(log, window);
  std::vector<std::vector<double>> data;
  data.reserve(src.size());
  for (const auto* s : src) data.emplace_back(s->begin() + static_cast<std::ptrdiff_t>(r.begin), s->begin() + static_cast<std::ptrdiff_t>(r.end));
  return sim::Log::FromColumns(std::move(names), std::move(data));
}

}  // namespace uvtrack::metrics
