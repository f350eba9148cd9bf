// Generic analysis of single log columns: time means, peaks, rebounds, deviations from a value,
// sign reversals of a command, and row/column selections of a log. Pure functions of a sim::Log
// under the rules of metrics.hpp (TimeWindow: closed, no interpolation; trapezoidal integrals; a
// NaN sample makes a result NaN unless stated otherwise; misuse throws uvtrack::Error: a missing
// column, an empty window, t_from >= t_to, a non-monotone time column). Used by the studies
// (study/); definitions in docs/metrics.md ("Column analysis").
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "uvtrack/metrics/metrics.hpp"
#include "uvtrack/sim/log.hpp"

namespace uvtrack::metrics {

/// The column `name` of the log; throws uvtrack::Error naming the column and `purpose` (what needed
/// it, e.g. "a column mean") when the log has none. For the metric functions built on a log.
const std::vector<double>& RequireColumn(const sim::Log& log, std::string_view name, std::string_view purpose);

/// Time-weighted mean of a column over the window, (1/T) ∫ x dt (trapezoidal rule); with a single
/// sample in the window, that sample.
double ColumnMean(const sim::Log& log, std::string_view column, const TimeWindow& window = {});

/// max |x_k| over the window; NaN when a sample in it is NaN.
double ColumnMaxAbs(const sim::Log& log, std::string_view column, const TimeWindow& window = {});

/// Largest rise of |x| above its running minimum over the whole log, as a fraction of |x_0|:
///   max_k ( |x_k| - min_{j<=k} |x_j| ) / |x_0|.
/// 0 for a monotonically decreasing error norm ("no overshoot"); NaN when x_0 = 0 or the log has
/// no rows (nothing to refer to) or a sample is not finite.
double LargestRebound(const sim::Log& log, std::string_view column);

/// Largest relative deviation from a value over the whole log, max_k |x_k - reference| / |reference|
/// (e.g. an estimate's distance from the true parameter); +inf when a sample is not finite (an
/// estimate that blew up counts as unbounded). Throws when `reference` is 0 or not finite.
double MaxRelativeDeviation(const sim::Log& log, std::string_view column, double reference);

/// Sign reversals of a command and how often the applied value does not follow its sign.
struct CommandReversals {
  /// Sign changes of the command, counted on the logged rows: a zero sample neither starts nor
  /// ends a sign, so +, 0, - counts one reversal.
  int reversals = 0;
  /// Fraction of the logged rows with a non-zero command c and c * applied <= 0 (e.g. a thruster
  /// stuck after a reversal, or still turning the old way through its lag). 0 for an empty log.
  double not_following_fraction = 0.0;
};
/// Reads the columns `command` and `applied` (e.g. "act.<thruster>.cmd" and "act.<thruster>").
CommandReversals CommandSignReversals(const sim::Log& log, std::string_view command, std::string_view applied);

/// The rows of `log` inside the window, with the column t followed by `columns` in the given
/// order (e.g. a zoomed excerpt for a figure). Throws when a column is missing, is "t" or is
/// named twice.
sim::Log SliceLog(const sim::Log& log, const std::vector<std::string>& columns, const TimeWindow& window);

}  // namespace uvtrack::metrics
