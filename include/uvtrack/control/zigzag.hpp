// Zig-zag manoeuvre (docs/controllers/zigzag.md): the standard Kempf zig-zag test as a switching
// law on one angle, for the manoeuvring studies (horizontal: yaw moment on the heading; vertical:
// pitch moment on the pitch angle).
//
//   before t_start:  tau = surge_force e_surge
//   after:           tau = surge_force e_surge + s * command e_dof,  s in {+1, -1}, s(t_start) = +1
//                    s -> -1 when (angle - angle_0) >= +switch_angle,  s -> +1 when <= -switch_angle
//
// angle_0 is the angle at the first sample at or after t_start (heading wrapped to (-pi, pi]). A
// command beyond the actuation's limit is "full rudder": the actuation clips it (generalized
// force) or saturates the fins (fin-and-propeller allocation).
#pragma once

#include <string>
#include <vector>

#include "uvtrack/common/serialize.hpp"
#include "uvtrack/control/controller.hpp"

namespace uvtrack::control {

struct ZigZagParams {
  static constexpr std::string_view kType = "zigzag";
  Dof dof = Dof::kYaw;        ///< yaw (horizontal zig-zag) or pitch (vertical zig-zag)
  double command = 0.0;       ///< N m, magnitude of the switched moment (> 0)
  double switch_angle = 0.0;  ///< rad, deviation from angle_0 at which the command reverses (> 0)
  double t_start = 0.0;       ///< s, execute time of the first command
  double surge_force = 0.0;   ///< N, constant surge command throughout (0 when surge is not actuated)
  template <class A>
  void Serialize(A* a) {
    a->Visit("dof", &dof);
    a->Visit("command", &command, kRequired);
    a->Visit("switch_angle", &switch_angle, kRequired);
    a->Visit("t_start", &t_start);
    a->Visit("surge_force", &surge_force);
  }
};

/// Telemetry: zigzag.sign (0 before t_start, then +1 / -1), zigzag.deviation (angle - angle_0, rad).
class ZigZagController final : public Controller {
 public:
  /// Throws uvtrack::Error (key() = the field) when dof is not yaw or pitch or not actuated,
  /// command or switch_angle is not finite and > 0, t_start is not finite and >= 0, or surge_force
  /// is non-zero on an unactuated surge.
  ZigZagController(ZigZagParams p, ControlContext ctx);
  std::string_view type() const override { return ZigZagParams::kType; }
  const std::vector<std::string>& telemetry_names() const override { return names_; }
  std::unique_ptr<ControllerState> CreateState() const override;
  void Compute(const ControlInput& in, ControllerState* state, ControlOutput* out) const override;
  const ZigZagParams& params() const { return p_; }

 private:
  ZigZagParams p_;
  ControlContext ctx_;
  std::vector<std::string> names_;
};

}  // namespace uvtrack::control
