// Zig-zag manoeuvre (zigzag.hpp, docs/controllers/zigzag.md).
#include "uvtrack/control/zigzag.hpp"

#include <cmath>

#include "uvtrack/common/error.hpp"
#include "uvtrack/math/rotations.hpp"

namespace uvtrack::control {
namespace {

struct ZigZagState final : ControllerState {
  bool started = false;
  double angle0 = 0.0;
  double sign = 0.0;
};

}  // namespace

ZigZagController::ZigZagController(ZigZagParams p, ControlContext ctx) : p_(p), ctx_(ctx) {
  ValidateControlContext(ctx_, "zigzag");
  if (p_.dof != Dof::kYaw && p_.dof != Dof::kPitch) {
    throw Error::ForKey("dof", "a zig-zag switches yaw (horizontal) or pitch (vertical); got " +
                                   std::string(EnumName(p_.dof)));
  }
  if (!ctx_.actuated.has(static_cast<int>(p_.dof))) {
    throw Error::ForKey("dof", std::string(EnumName(p_.dof)) + " is not actuated (or is locked)");
  }
  if (!(std::isfinite(p_.command) && p_.command > 0.0)) {
    throw Error::ForKey("command", "must be a finite moment > 0 N m (a value beyond the actuation limit is full rudder)");
  }
  if (!(std::isfinite(p_.switch_angle) && p_.switch_angle > 0.0 && p_.switch_angle < 1.5)) {
    throw Error::ForKey("switch_angle", "must be in (0, 1.5) rad (e.g. 0.349066 for 20 deg)");
  }
  if (!(std::isfinite(p_.t_start) && p_.t_start >= 0.0)) throw Error::ForKey("t_start", "must be finite and >= 0 s");
  if (!std::isfinite(p_.surge_force)) throw Error::ForKey("surge_force", "must be finite");
  if (p_.surge_force != 0.0 && !ctx_.actuated.has(0)) {
    throw Error::ForKey("surge_force", "surge is not actuated; set surge_force: 0");
  }
  names_ = {"zigzag.sign", "zigzag.deviation"};
}

std::unique_ptr<ControllerState> ZigZagController::CreateState() const { return std::make_unique<ZigZagState>(); }

void ZigZagController::Compute(const ControlInput& in, ControllerState* state, ControlOutput* out) const {
  auto& s = static_cast<ZigZagState&>(*state);
  const bool yaw = p_.dof == Dof::kYaw;
  const double angle = yaw ? in.x->rpy[2] : in.x->rpy[1];
  out->tau.setZero();
  out->tau[0] = p_.surge_force;
  double deviation = 0.0;
  if (in.t >= p_.t_start) {
    if (!s.started) {
      s.started = true;
      s.angle0 = angle;
      s.sign = 1.0;
    }
    deviation = yaw ? math::WrapAngle(angle - s.angle0) : angle - s.angle0;
    if (s.sign > 0.0 && deviation >= p_.switch_angle) s.sign = -1.0;
    if (s.sign < 0.0 && deviation <= -p_.switch_angle) s.sign = 1.0;
    out->tau[static_cast<int>(p_.dof)] = s.sign * p_.command;
  }
  if (out->telemetry.size() >= 2) {
    out->telemetry[0] = s.sign;
    out->telemetry[1] = deviation;
  }
}

}  // namespace uvtrack::control
