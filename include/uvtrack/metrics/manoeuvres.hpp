// Standard manoeuvring-test measures (docs/metrics.md "Manoeuvring tests"), pure functions of a
// run's time series. Definitions follow the ITTC recommended procedure 7.5-04-02-01 (Full Scale
// Manoeuvring Trials, 2021) and IMO MSC.137(76) (Standards for Ship Manoeuvrability, 2002), as
// used for AUVs: angles in rad, lengths in m, the vehicle's track in the NED horizontal plane.
#pragma once

#include <vector>

namespace uvtrack::metrics {

/// Turning circle from an execute time t_exec (the rudder command), with the approach course the
/// heading at t_exec.
struct TurningCircle {
  bool reached_90 = false;         ///< heading changed by 90 deg before the end
  bool reached_180 = false;        ///< ... by 180 deg
  double advance = 0.0;            ///< along the approach course from the execute point, at 90 deg
  double transfer = 0.0;           ///< across the approach course (turn side positive), at 90 deg
  double tactical_diameter = 0.0;  ///< across the approach course at 180 deg
  double steady_radius = 0.0;      ///< mean U / |r| over the steady window
  double approach_speed = 0.0;     ///< U at t_exec
  double steady_speed = 0.0;       ///< mean U over the steady window
  double speed_loss = 0.0;         ///< 1 - steady_speed / approach_speed
  double steady_yaw_rate = 0.0;    ///< mean r over the steady window, rad/s
};

/// t, north, east, heading psi (any wrapping; unwrapped inside), body speed U = |(u, v, w)| and
/// yaw rate r, all of one length. The steady window is [t_end - steady_time, t_end]. Angles are
/// measured from the heading at t_exec; the turn side is the sign of the heading change.
/// Throws uvtrack::Error when the series lengths differ or t_exec is outside the series.
TurningCircle MeasureTurningCircle(const std::vector<double>& t, const std::vector<double>& north,
                                   const std::vector<double>& east, const std::vector<double>& psi,
                                   const std::vector<double>& speed, const std::vector<double>& yaw_rate,
                                   double t_exec, double steady_time);

/// Zig-zag test from the switched angle (heading or pitch) and the command sign series (the
/// zigzag controller's telemetry zigzag.sign: 0 before the execute, then +1 / -1).
struct ZigZag {
  int reversals = 0;               ///< command reversals seen
  double first_overshoot = 0.0;    ///< extreme deviation after the 1st reversal beyond the switch angle, rad
  double second_overshoot = 0.0;   ///< ... after the 2nd reversal, rad (NaN when fewer than 3 reversals)
  double time_to_first_switch = 0.0;  ///< from the execute to the 1st reversal, s
  double period = 0.0;             ///< between the 1st and 3rd reversal (one full cycle), s (NaN if < 3)
};

/// `angle` is the deviation from the angle at the execute (rad), e.g. zigzag.deviation.
ZigZag MeasureZigZag(const std::vector<double>& t, const std::vector<double>& deviation,
                     const std::vector<double>& sign, double switch_angle);

/// Response of a signal y to a set-point step from y0 to y1 at t_step (a depth or heading step;
/// for a heading give it unwrapped). With A = y1 - y0 and the normalized response
/// x(t) = (y(t) - y0) / A (so a step down is handled like a step up):
struct StepResponse {
  double rise_time = 0.0;      ///< from the first x >= 0.1 to the first x >= 0.9 (linear interpolation), s; NaN if never
  double overshoot = 0.0;      ///< max(0, max over t >= t_step of (x - 1)) |A|, in y's unit
  double settling_time = 0.0;  ///< from t_step to the last time |y - y1| > band (interpolated), s; NaN if outside at the end
  double final_error = 0.0;    ///< y1 - y at the last sample
};
/// Throws uvtrack::Error when the lengths differ, t_step is outside the series, y0 == y1 or band <= 0.
StepResponse MeasureStepResponse(const std::vector<double>& t, const std::vector<double>& y, double t_step, double y0,
                                 double y1, double band);

}  // namespace uvtrack::metrics
