// ReferenceGenerator: trajectory (or piecewise stages) + attitude rule -> ReferenceSample.
#pragma once

#include <algorithm>
#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "uvtrack/common/serialize.hpp"
#include "uvtrack/reference/guidance.hpp"
#include "uvtrack/reference/trajectory.hpp"

namespace uvtrack::reference {

/// What the controller sees of the reference at one instant.
struct ReferenceSample {
  Vector6 eta = Vector6::Zero();       ///< (x, y, z, phi, theta, psi), NED, Euler zyx
  Vector6 eta_dot = Vector6::Zero();
  Vector6 eta_ddot = Vector6::Zero();
  Quaternion q_ND = Quaternion::Identity();
  /// Desired body velocity nu_d = J(eta_d)^{-1} eta_d_dot and its derivative
  /// nu_d_dot = J^{-1}(eta_d_ddot - J_dot nu_d) (body frame of the desired pose).
  Vector6 nu = Vector6::Zero();
  Vector6 nu_dot = Vector6::Zero();
  /// Position derivatives of order 3 and 4 (for controllers that need them).
  Vector3 p_dddot = Vector3::Zero();
  Vector3 p_ddddot = Vector3::Zero();
  int stage = 0;
};

/// How the desired attitude is formed.
enum class AttitudeMode {
  kTrajectory,    ///< from the trajectory (it must provide one; else zero attitude)
  kFixed,         ///< constant (phi, theta, psi) given in the config
  kFromVelocity,  ///< psi_d = atan2(y', x'), theta_d = -atan2(z', sqrt(x'^2 + y'^2)), phi_d = 0
                  ///< (seed 001 eq. 10 / line-of-sight form), with exact derivatives
  kHeadingFromVelocity,  ///< psi_d as kFromVelocity, phi_d = theta_d = 0 (ROVs that stay level)
};
/// The scenario names of the modes (`attitude:`).
constexpr std::array<NamedValue<AttitudeMode>, 4> NameTable(AttitudeMode) {
  return {{{AttitudeMode::kTrajectory, "trajectory"},
           {AttitudeMode::kFixed, "fixed"},
           {AttitudeMode::kFromVelocity, "from_velocity"},
           {AttitudeMode::kHeadingFromVelocity, "heading_from_velocity"}}};
}

/// A stage of a piecewise reference. The stage's trajectory is evaluated at local time
/// t - t_start(stage). A stage ends at `end_time` (local) or, when `end_radius` > 0, when the
/// vehicle is within end_radius of the stage's position at local time `end_time`, or, when
/// `end_depth` > 0, when the measured depth (NED z) reaches end_depth (or at end_time, whichever
/// comes first). A `relative` stage's trajectory is an offset from the reference position at the
/// moment the stage starts (the previous stage's position at its end), so the path continues
/// where the previous one stopped (docs/references.md §4).
struct Stage {
  std::shared_ptr<const Trajectory> trajectory;
  double end_time = 1e300;
  double end_radius = 0.0;
  double end_depth = 0.0;
  bool relative = false;
};

/// Per-run state of the reference (active stage).
struct ReferenceState {
  int stage = 0;
  double stage_start = 0.0;
  Vector3 offset = Vector3::Zero();  ///< added to the active stage's position (relative stages)
  GuidanceState guidance;            ///< the guidance's state (a guidance reference only)
};

class ReferenceGenerator {
 public:
  ReferenceGenerator(std::vector<Stage> stages, AttitudeMode mode, Vector3 fixed_attitude = Vector3::Zero());
  explicit ReferenceGenerator(std::shared_ptr<const Trajectory> single, AttitudeMode mode = AttitudeMode::kTrajectory,
                              Vector3 fixed_attitude = Vector3::Zero());

  /// A closed-loop guidance reference (guidance.hpp): Update advances the guidance with the
  /// measured position, Sample gives its commands; `stage` is the active leg.
  explicit ReferenceGenerator(std::shared_ptr<const Guidance> guidance);

  ReferenceState CreateState() const { return {}; }
  /// Advances stage switching given the measured position (called by the simulator each step).
  void Update(double t, const Vector3& p_N, ReferenceState* s) const;
  /// Samples the reference at t for the state's active stage. Allocation free.
  void Sample(double t, const ReferenceState& s, ReferenceSample* out) const;

  /// The stages, or a guidance's legs.
  int num_stages() const { return guidance_ ? guidance_->num_legs() : static_cast<int>(stages_.size()); }
  /// The guidance of a guidance reference, else null.
  const Guidance* guidance() const { return guidance_.get(); }
  /// Smallest Trajectory::horizon() over the stages (in each stage's local time, which never
  /// exceeds the run time): a run no longer than this never leaves any stage's horizon.
  double horizon() const {
    double h = std::numeric_limits<double>::infinity();
    for (const auto& s : stages_) h = std::min(h, s.trajectory->horizon());
    return h;
  }

 private:
  std::vector<Stage> stages_;
  std::shared_ptr<const Guidance> guidance_;
  AttitudeMode mode_;
  Vector3 fixed_attitude_;
};

/// Desired attitude from the velocity direction with exact derivatives (AttitudeMode::kFromVelocity).
/// p holds the position derivatives 0..4; returns (phi, theta, psi) and their first two derivatives.
void AttitudeFromVelocity(const std::array<Vector3, 5>& p, std::array<Vector3, 3>* att);

/// Fills eta/eta_dot/eta_ddot -> nu, nu_dot, q of a sample (shared helper).
void CompleteSample(ReferenceSample* s);

}  // namespace uvtrack::reference
