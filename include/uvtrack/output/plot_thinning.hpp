// Thinning a streamed log for plotting (a run whose log goes to disk in chunks, sim::LogSink):
// the figures need a fixed number of rows, whatever the duration.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "uvtrack/sim/log.hpp"

namespace uvtrack::output {

/// Receives a log in chunks and keeps at most `max_points` rows (>= 4) out of at most
/// `expected_rows` rows (an upper bound, e.g. Simulator::max_log_rows()):
///  - expected_rows <= max_points: every row is kept, so WritePlots draws exactly what it would
///    draw from the whole log;
///  - otherwise consecutive rows form buckets of b = ceil(expected_rows / floor(max_points / 2)); each
///    bucket gives two rows (one when it holds a single row). The path columns (x y z ref.x
///    ref.y ref.z, drawn as curves in space) take the bucket's first and last rows, so every path
///    point is a real state; every other column takes its minimum and maximum in their order of
///    occurrence, as ThinEnvelope does (chattering and spikes stay visible as a band); t takes the
///    bucket's first and last times. A NaN in a bucket gives NaN for that column.
/// The result has at most max_points rows, so WritePlots (with the same max_points) thins it no
/// further. Memory: O(max_points x columns).
class StreamingPlotThinner {
 public:
  StreamingPlotThinner(std::size_t expected_rows, std::size_t max_points);
  /// Every row of `chunk`; the first chunk fixes the columns.
  void Add(const sim::Log& chunk);
  /// The thinned log (the last, possibly partial, bucket included). Empty columns when no row came.
  sim::Log Finish();
  std::size_t bucket_rows() const { return bucket_; }

 private:
  void Emit();
  std::size_t bucket_ = 1;
  std::size_t max_points_ = 0;
  std::vector<std::string> names_;
  std::vector<bool> path_;  ///< per column: a path column
  std::vector<std::vector<double>> out_;
  // The bucket being filled.
  std::size_t count_ = 0;
  std::vector<double> first_, last_, min_, max_;
  std::vector<std::size_t> imin_, imax_;
  std::vector<bool> nan_;
};

}  // namespace uvtrack::output
