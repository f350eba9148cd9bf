// Reference trajectories with exact derivatives.
//
// A Trajectory gives NED position with derivatives up to order 4 and, optionally, Euler zyx
// attitude with derivatives up to order 2. The higher position derivatives let the reference
// layer derive an attitude from the velocity direction (seed 001 eq. 10) with exact first and
// second derivatives. ReferenceGenerator (reference.hpp) turns this into a ReferenceSample.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <string_view>

#include "uvtrack/common/types.hpp"

namespace uvtrack::reference {

struct TrajectoryPoint {
  /// p[k] = k-th time derivative of the NED position, k = 0..4.
  std::array<Vector3, 5> p = {Vector3::Zero(), Vector3::Zero(), Vector3::Zero(), Vector3::Zero(), Vector3::Zero()};
  /// att[k] = k-th derivative of (phi, theta, psi), k = 0..2; meaningful when has_attitude.
  std::array<Vector3, 3> att = {Vector3::Zero(), Vector3::Zero(), Vector3::Zero()};
  bool has_attitude = false;
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual std::string_view type() const = 0;
  /// Fills `out` at time t. Pure and allocation free.
  virtual void Evaluate(double t, TrajectoryPoint* out) const = 0;
  /// Time up to which Evaluate() is the trajectory itself; beyond it a trajectory computed on a
  /// finite horizon (e.g. the integrated virtual vehicle) only extrapolates. Infinite for the
  /// closed-form trajectories. Scenarios reject runs longer than a stage's horizon.
  virtual double horizon() const { return std::numeric_limits<double>::infinity(); }
};

}  // namespace uvtrack::reference
