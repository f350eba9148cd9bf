// Set-point filter: the third-order reference model of Fossen (2021, §12.1.1) on depth, heading
// and surge speed (docs/guidance.md, "Set-point filter").
//
// Each channel x (depth z, heading psi, surge speed U) follows a low-pass filter in cascade with a
// mass-damper-spring,
//   x''' + (2 zeta + 1) w_n x'' + (2 zeta + 1) w_n^2 x' + w_n^3 x = w_n^3 r            (F1)
// driven by a piecewise-constant set point r(t) (the schedule), written as the state (x, v, a):
//   x' = v,  v' = a,  a' = w_n^3 (r - x) - (2 zeta + 1) w_n^2 v - (2 zeta + 1) w_n a   (F2)
// with the heading error r - x taken as the smallest signed angle (so a set point of 3.1 rad
// reached from -3.1 rad turns through pi), and with the saturation of MSS GNC/refModel.m
// extended to the acceleration: |v| <= max_rate and |a| <= max_accel, v' = 0 while v sits at its
// limit and a pushes outwards, a' = 0 likewise                                          (F3)
// The horizontal position is dead-reckoned at the filtered speed along the filtered heading:
//   n' = U cos psi,  e' = U sin psi                                                     (F4)
//
// The filter is integrated ONCE at construction over the horizon `duration` (classical RK4 on a
// uniform grid of step dt, steps split at set-point times, the saturation applied after each
// step), so Evaluate(t) is pure in t; between grid nodes every signal (n, e, z, psi) is the
// septic Hermite polynomial through its value and first three derivatives (from F2-F4) at the
// two nodes, and Evaluate returns that polynomial's derivatives 0..2 (position_order 2: its third
// derivative carries the integrator's local error amplified by 1/dt^3, so p[3] = p[4] = 0;
// SignalAt gives derivatives 0..3 of the interpolant). Attitude:
// (0, 0, psi) with its first two derivatives (psi continuous, not wrapped). Outside [0, duration]
// the end state is extrapolated with its rates.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "uvtrack/common/serialize.hpp"
#include "uvtrack/common/types.hpp"
#include "uvtrack/reference/trajectory.hpp"

namespace uvtrack::reference {

/// One filter channel's tuning.
struct SetpointChannel {
  double omega = 0.2;  ///< w_n, rad/s, > 0
  double zeta = 1.0;   ///< relative damping, > 0
  std::optional<double> max_rate;   ///< |x'| limit, > 0 (m/s, rad/s, m/s^2)
  std::optional<double> max_accel;  ///< |x''| limit, > 0

  template <class A>
  void Serialize(A* a) {
    a->Visit("omega", &omega);
    a->Visit("zeta", &zeta);
    a->Visit("max_rate", &max_rate);
    a->Visit("max_accel", &max_accel);
  }
};

/// A set point from `time` (s) on; a channel not given keeps the previous set point.
struct Setpoint {
  double time = 0.0;
  std::optional<double> depth;    ///< m (NED z)
  std::optional<double> heading;  ///< rad
  std::optional<double> speed;    ///< m/s

  template <class A>
  void Serialize(A* a) {
    a->Visit("time", &time, kRequired);
    a->Visit("depth", &depth);
    a->Visit("heading", &heading);
    a->Visit("speed", &speed);
  }
};

/// Registered as `setpoint_filter` (registry.hpp).
struct SetpointFilterParams {
  static constexpr std::string_view kType = "setpoint_filter";
  double north = 0.0;  ///< initial north position, m (the depth starts at the first set point's)
  double east = 0.0;   ///< initial east position, m
  /// The schedule: the first at time 0 with depth and heading (speed defaults to 0), times
  /// strictly increasing. The filter starts at rest on the first set point.
  std::vector<Setpoint> setpoints;
  SetpointChannel depth{0.2, 1.0, std::nullopt, std::nullopt};
  SetpointChannel heading{0.3, 1.0, std::nullopt, std::nullopt};
  SetpointChannel speed{0.5, 1.0, std::nullopt, std::nullopt};
  double duration = 0.0;  ///< horizon, s, > 0
  double dt = 0.01;       ///< integration step, s, 0 < dt <= 0.05

  template <class A>
  void Serialize(A* a) {
    a->Visit("north", &north);
    a->Visit("east", &east);
    a->Visit("setpoints", &setpoints, kRequired);
    a->Visit("depth", &depth);
    a->Visit("heading", &heading);
    a->Visit("speed", &speed);
    a->Visit("duration", &duration, kRequired);
    a->Visit("dt", &dt);
  }
};

class SetpointFilter final : public Trajectory {
 public:
  /// Channel order of the stored signals.
  enum Signal { kNorth = 0, kEast = 1, kDepth = 2, kHeading = 3, kSpeed = 4, kNumSignals = 5 };

  /// Validates and integrates. Throws uvtrack::Error::ForKey (key relative to the params, e.g.
  /// "setpoints[1].time", "depth.omega").
  explicit SetpointFilter(SetpointFilterParams params);
  std::string_view type() const override { return SetpointFilterParams::kType; }
  void Evaluate(double t, TrajectoryPoint* out) const override;
  double horizon() const override { return params_.duration; }
  const SetpointFilterParams& params() const { return params_; }

  /// Derivatives 0..3 of signal `sig` at t (the interpolant; t clamped/extrapolated as Evaluate).
  std::array<double, 4> SignalAt(int sig, double t) const;

 private:
  SetpointFilterParams params_;
  std::vector<double> t_;  ///< node times
  /// Per node and signal: value, derivatives 1 and 2, the third derivative before and after the
  /// node (they differ at a set-point time).
  std::vector<std::array<std::array<double, 5>, kNumSignals>> node_;
};

}  // namespace uvtrack::reference
