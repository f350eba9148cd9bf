// Path-following metrics: pure functions of a run log and the path it followed (docs/metrics.md,
// "Path-following metrics"; docs/guidance.md).
//
// The path is the waypoint polyline of the guidance reference (reference::Guidance::waypoints(),
// taken from the reference spec, not from the log); the active leg of each row is the log's
// `stage` column, which a guidance reference sets to the leg it steers on. Columns read: t, x, y,
// z, u, stage. Per row k with leg i_k from waypoint i to i + 1 (errors G1, G2 of docs/guidance.md):
//   y_e, z_e   cross- and vertical-track errors w.r.t. leg i_k
//   s_k        path progress: the length of the legs before i_k plus x_e clamped to [0, L_i]
// Per interval (t_{k-1}, t_k] with the ground velocity v_k = (p_k - p_{k-1}) / (t_k - t_{k-1}):
//   course error  wrap(atan2(v_k.y, v_k.x) - pi_h(i_k)), over intervals whose horizontal ground
//                 speed is at least 0.05 m/s (the course of a vehicle at rest is undefined)
//   along-track velocity  v_k . (unit tangent of leg i_k)
//   reversed   along-track velocity < -reverse_speed or the mean surge (u_{k-1} + u_k) / 2 <
//              -reverse_speed
// Integrals: trapezoidal over the window's samples for y_e, z_e and the surge-speed error
// u - speed; interval sums for the interval quantities.
#pragma once

#include <limits>
#include <span>
#include <string>
#include <vector>

#include "uvtrack/common/types.hpp"
#include "uvtrack/metrics/metrics.hpp"
#include "uvtrack/sim/log.hpp"

namespace uvtrack::metrics {

struct PathMetricOptions {
  TimeWindow window;
  /// Commanded surge speed, m/s: path_speed_error_rmse is reported when it is finite.
  double speed = std::numeric_limits<double>::quiet_NaN();
  double reverse_speed = 0.1;  ///< m/s, > 0: the reversal threshold
  double reverse_time = 5.0;   ///< s, > 0: a reversal lasting this long sets path_reversed
};

/// The path metrics, in this order:
///   path_cross_track_rmse path_cross_track_max path_vertical_track_rmse path_vertical_track_max
///   path_progress path_progress_fraction path_course_error_rmse path_course_error_max
///   [path_speed_error_rmse] path_reverse_time_max path_reversed
/// Throws uvtrack::Error for fewer than two waypoints, repeated consecutive waypoints, a missing
/// column, a stage that is not a leg of the path, and the window errors of SelectWindow.
MetricSet ComputePathMetrics(const sim::Log& log, std::span<const Vector3> waypoints,
                             const PathMetricOptions& options = {});

/// The same as a fold over chunks of rows in time order (a streamed run's log), bit-identical
/// to ComputePathMetrics of the concatenated chunks.
class PathMetricsAccumulator {
 public:
  PathMetricsAccumulator(const std::vector<std::string>& column_names, std::vector<Vector3> waypoints,
                         const PathMetricOptions& options);
  void Add(const sim::Log& chunk);
  MetricSet Finish() const;
  std::size_t rows_seen() const { return rows_; }

 private:
  std::vector<Vector3> wp_;
  std::vector<double> cum_;  ///< path length before each leg
  PathMetricOptions opt_;
  int c_t_ = -1, c_x_ = -1, c_y_ = -1, c_z_ = -1, c_u_ = -1, c_stage_ = -1;
  std::size_t rows_ = 0;
  // fold state
  bool any_ = false;
  double t_first_ = 0.0, t_prev_ = 0.0, t_last_ = 0.0;
  Vector3 p_prev_ = Vector3::Zero();
  double y_prev_ = 0.0, z_prev_ = 0.0, eu_prev_ = 0.0, u_prev_ = 0.0;
  double sum_y2_ = 0.0, sum_z2_ = 0.0, sum_eu2_ = 0.0, max_y_ = 0.0, max_z_ = 0.0;
  double course_sq_ = 0.0, course_time_ = 0.0, course_max_ = 0.0;
  double rev_run_ = 0.0, rev_max_ = 0.0;
  double progress_ = 0.0;
};

}  // namespace uvtrack::metrics
