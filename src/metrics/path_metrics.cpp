// Path-following metrics (path_metrics.hpp, docs/metrics.md "Path-following metrics").
#include "uvtrack/metrics/path_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/reference/guidance.hpp"

namespace uvtrack::metrics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMinCourseSpeed = 0.05;  // m/s

int Require(const std::vector<std::string>& names, const char* name) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  throw Error(std::string("metrics: log has no column '") + name + "' (needed for the path metrics)");
}

double MaxOf(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return kNaN;
  return std::max(a, b);
}

}  // namespace

PathMetricsAccumulator::PathMetricsAccumulator(const std::vector<std::string>& names, std::vector<Vector3> waypoints,
                                               const PathMetricOptions& options)
    : wp_(std::move(waypoints)), opt_(options) {
  if (wp_.size() < 2) throw Error("metrics: the path needs at least two waypoints");
  cum_.assign(wp_.size(), 0.0);
  for (std::size_t i = 1; i < wp_.size(); ++i) {
    const double L = (wp_[i] - wp_[i - 1]).norm();
    if (!(L > 1e-6)) throw Error("metrics: waypoint " + std::to_string(i) + " repeats waypoint " + std::to_string(i - 1));
    cum_[i] = cum_[i - 1] + L;
  }
  if (!(opt_.reverse_speed > 0.0) || !std::isfinite(opt_.reverse_speed)) {
    throw Error("metrics: reverse_speed must be a finite number > 0 m/s");
  }
  if (!(opt_.reverse_time > 0.0) || !std::isfinite(opt_.reverse_time)) {
    throw Error("metrics: reverse_time must be a finite number > 0 s");
  }
  if (std::isnan(opt_.window.t_from) || std::isnan(opt_.window.t_to)) throw Error("metrics: a time window bound is NaN");
  if (!(opt_.window.t_from < opt_.window.t_to)) throw Error("metrics: window start t_from must be less than its end t_to");
  c_t_ = Require(names, "t");
  c_x_ = Require(names, "x");
  c_y_ = Require(names, "y");
  c_z_ = Require(names, "z");
  c_u_ = Require(names, "u");
  c_stage_ = Require(names, "stage");
}

void PathMetricsAccumulator::Add(const sim::Log& chunk) {
  const auto& T = chunk.column(c_t_);
  const auto& X = chunk.column(c_x_);
  const auto& Y = chunk.column(c_y_);
  const auto& Z = chunk.column(c_z_);
  const auto& U = chunk.column(c_u_);
  const auto& S = chunk.column(c_stage_);
  const int legs = static_cast<int>(wp_.size()) - 1;
  for (std::size_t k = 0; k < T.size(); ++k, ++rows_) {
    const double t = T[k];
    if (!std::isfinite(t)) throw Error("metrics: log time t is not finite at row " + std::to_string(rows_));
    if (rows_ > 0 && t < t_last_) throw Error("metrics: log time t decreases at row " + std::to_string(rows_));
    t_last_ = t;
    if (t < opt_.window.t_from || t > opt_.window.t_to) continue;
    const double sv = S[k];
    const int leg = static_cast<int>(std::lround(sv));
    if (!(sv == static_cast<double>(leg)) || leg < 0 || leg >= legs) {
      throw Error("metrics: stage " + FormatNumber(sv, 9) + " at row " + std::to_string(rows_) + " is not a leg of the " +
                  std::to_string(legs) + "-leg path (the path metrics need a guidance reference's log)");
    }
    const std::size_t i = static_cast<std::size_t>(leg);
    const Vector3 p(X[k], Y[k], Z[k]);
    const reference::LegErrors e = reference::LegErrorsOf(wp_[i], wp_[i + 1], p);
    const double L = cum_[i + 1] - cum_[i];
    progress_ = cum_[i] + std::clamp(e.x_e, 0.0, L);
    const double ay = std::abs(e.y_e), az = std::abs(e.z_e);
    const double eu = U[k] - opt_.speed;
    if (!any_) {
      any_ = true;
      t_first_ = t;
      max_y_ = ay;
      max_z_ = az;
    } else {
      const double dt = t - t_prev_;
      sum_y2_ += 0.5 * dt * (ay * ay + y_prev_ * y_prev_);
      sum_z2_ += 0.5 * dt * (az * az + z_prev_ * z_prev_);
      sum_eu2_ += 0.5 * dt * (eu * eu + eu_prev_ * eu_prev_);
      max_y_ = MaxOf(max_y_, ay);
      max_z_ = MaxOf(max_z_, az);
      if (dt > 0.0) {
        const Vector3 v = (p - p_prev_) / dt;
        const Vector3 tangent = (wp_[i + 1] - wp_[i]) / L;
        if (v.head<2>().norm() >= kMinCourseSpeed) {
          const double c = math::WrapAngle(std::atan2(v.y(), v.x()) - e.pi_h);
          course_sq_ += dt * c * c;
          course_time_ += dt;
          course_max_ = MaxOf(course_max_, std::abs(c));
        }
        const bool reversed = v.dot(tangent) < -opt_.reverse_speed || 0.5 * (U[k] + u_prev_) < -opt_.reverse_speed;
        rev_run_ = reversed ? rev_run_ + dt : 0.0;
        rev_max_ = std::max(rev_max_, rev_run_);
      }
    }
    t_prev_ = t;
    p_prev_ = p;
    y_prev_ = ay;
    z_prev_ = az;
    eu_prev_ = eu;
    u_prev_ = U[k];
  }
}

MetricSet PathMetricsAccumulator::Finish() const {
  if (!any_) throw Error("metrics: the window contains no log samples (path metrics)");
  const double T = t_prev_ - t_first_;
  if (!(T > 0.0)) throw Error("metrics: the window is too short for the path metrics (one sample)");
  MetricSet m;
  const auto add = [&](const char* name, double v, const char* unit, const char* d) {
    m.metrics.push_back(Metric{name, v, unit, d, true});
  };
  add("path_cross_track_rmse", std::sqrt(sum_y2_ / T), "m", "RMS cross-track error to the active leg");
  add("path_cross_track_max", max_y_, "m", "largest |cross-track error| to the active leg");
  add("path_vertical_track_rmse", std::sqrt(sum_z2_ / T), "m", "RMS vertical-track error to the active leg");
  add("path_vertical_track_max", max_z_, "m", "largest |vertical-track error| to the active leg");
  add("path_progress", progress_, "m", "path length completed at the window's last sample (projection on the leg)");
  add("path_progress_fraction", progress_ / cum_.back(), "1", "path_progress / total path length");
  add("path_course_error_rmse", course_time_ > 0.0 ? std::sqrt(course_sq_ / course_time_) : kNaN, "rad",
      "RMS of ground course minus leg azimuth (intervals with ground speed >= 0.05 m/s)");
  add("path_course_error_max", course_time_ > 0.0 ? course_max_ : kNaN, "rad", "largest |course error|");
  if (std::isfinite(opt_.speed)) {
    add("path_speed_error_rmse", std::sqrt(sum_eu2_ / T), "m/s", "RMS of surge speed u minus the commanded speed");
  }
  add("path_reverse_time_max", rev_max_, "s",
      "longest time moving backwards (along-track velocity or surge below -reverse_speed)");
  add("path_reversed", rev_max_ >= opt_.reverse_time ? 1.0 : 0.0, "1",
      "1 when the vehicle moved backwards along a leg for at least reverse_time");
  return m;
}

MetricSet ComputePathMetrics(const sim::Log& log, std::span<const Vector3> waypoints, const PathMetricOptions& options) {
  PathMetricsAccumulator acc(log.names(), std::vector<Vector3>(waypoints.begin(), waypoints.end()), options);
  acc.Add(log);
  return acc.Finish();
}

}  // namespace uvtrack::metrics
