// Sensor models: what the controller measures of the true plant state (architecture.md §1,
// "measured state, optionally through sensor models"). Defaults reproduce the JHU ROV
// instrumentation of seed paper 000, §III-A:
//   - PHINS INS: roll, pitch, heading and angular velocity at 10 Hz; standard deviations
//     0.01 deg (roll, pitch), 0.13 deg (heading), 0.01 deg/s (angular velocity);
//   - RDI 1200 kHz Doppler sonar: body linear velocity at 6 Hz, accuracy 0.3 % of the reading,
//     zero bias (the instrument frame is assumed aligned with the body frame);
//   - position (Paroscientific depth sensor; the paper does not say how horizontal position was
//     measured in the tank): exact by default, at 10 Hz (an assumption, docs/simulation.md §4).
// Each group is sampled on its own grid t_j = j / rate (at the first plant step t_k >= t_j) and
// held (zero-order hold) until its next sample; Gaussian noise comes from a per-run generator
// seeded from the run seed, so the same seed gives the same measurements bit for bit. The suite is
// off by default (`enabled = false`): the controller then receives the true state.
//
// The model is immutable; a run owns a SensorState (CreateState). Sample() does not allocate.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "uvtrack/common/types.hpp"
#include "uvtrack/control/controller.hpp"

namespace uvtrack::sensors {

inline constexpr double kDegree = 0.017453292519943295;  ///< rad per degree

/// Attitude (Euler zyx roll, pitch, heading) sensor: PHINS, seed 000 §III-A.
struct AttitudeSensorParams {
  double rate = 10.0;                    ///< Hz; 0 = sample at every plant step
  double sigma_roll = 0.01 * kDegree;    ///< rad
  double sigma_pitch = 0.01 * kDegree;   ///< rad
  double sigma_heading = 0.13 * kDegree; ///< rad
  double latency = 0.0;                  ///< s; a sample reaches the controller this long after it is taken
};

/// Body angular rate (p, q, r): PHINS, seed 000 §III-A.
struct AngularRateSensorParams {
  double rate = 10.0;            ///< Hz; 0 = every plant step
  double sigma = 0.01 * kDegree; ///< rad/s, each axis
  double latency = 0.0;          ///< s
};

/// Body linear velocity (u, v, w): Doppler sonar, seed 000 §III-A.
///   measured_i = true_i (1 + relative_sigma n_i) + bias_i,   n_i ~ N(0, 1)
struct LinearVelocitySensorParams {
  double rate = 6.0;              ///< Hz; 0 = every plant step
  double relative_sigma = 0.003;  ///< 0.3 % of the reading (1 sigma)
  Vector3 bias = Vector3::Zero(); ///< m/s (the paper: zero bias)
  double latency = 0.0;           ///< s
};

/// NED position: depth sensor and horizontal tank positioning (assumed; see header comment).
struct PositionSensorParams {
  double rate = 10.0;             ///< Hz; 0 = every plant step
  double sigma_horizontal = 0.0;  ///< m, north and east (0 = exact)
  double sigma_depth = 0.0;       ///< m (0 = exact)
  double latency = 0.0;           ///< s
};

struct SensorParams {
  bool enabled = false;  ///< false: the controller receives the true state (no sampling, no noise)
  AttitudeSensorParams attitude;
  AngularRateSensorParams angular_rate;
  LinearVelocitySensorParams linear_velocity;
  PositionSensorParams position;
};

/// Samples of one group taken but not yet released (latency > 0): a ring of fixed capacity,
/// allocated when the state is created.
struct PendingSamples {
  struct Sample {
    double release = 0.0;           ///< time at which the controller receives it, s
    Vector3 value = Vector3::Zero();
  };
  std::vector<Sample> ring;
  std::size_t head = 0, size = 0;
};

/// Per-run state: the held samples, the next sample index of each group, the generator.
struct SensorState {
  control::MeasuredState held;  ///< the measured state (zero-order held between samples)
  Vector3 rpy_held = Vector3::Zero();
  std::int64_t next[4] = {0, 0, 0, 0};  ///< next sample index j per group (attitude, rate, velocity, position)
  PendingSamples pending[4];            ///< per group, with latency
  bool started = false;                 ///< the first Sample() call has happened
  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
};

/// The true state handed to the sensors at plant step t_k.
struct TrueState {
  Vector3 p_N = Vector3::Zero();
  Vector3 rpy = Vector3::Zero();
  Vector6 nu = Vector6::Zero();
};

class SensorSuite {
 public:
  /// Validates: rates finite and >= 0; sigmas finite and >= 0; relative_sigma in [0, 1); bias
  /// finite; latencies finite, >= 0 and at most 60 s, and > 0 only with a rate > 0. Throws
  /// uvtrack::Error saying what to change.
  explicit SensorSuite(SensorParams p);
  const SensorParams& params() const { return p_; }
  bool enabled() const { return p_.enabled; }

  /// A fresh state whose generator is std::mt19937_64 seeded with seed ^ kSeedSalt (a stream
  /// different from the environment's, which uses the seed itself).
  std::unique_ptr<SensorState> CreateState(std::uint64_t seed) const;
  static constexpr std::uint64_t kSeedSalt = 0x5e4503a5e4503a5eULL;

  /// Plant step at time t (>= 0, non-decreasing between calls): every group whose next grid
  /// time j / rate is <= t (+1e-9 relative slack for rounding) takes a new sample of `x` and
  /// advances j past t; the others keep their held value. Updates state->held (p_N, rpy, q_NB,
  /// R_NB, nu). Allocation-free; the number of normal draws per sample is fixed (3 per group, also
  /// when a sigma is 0), so changing one sigma does not shift the other groups' noise.
  /// With a group latency L > 0 the sample taken at t_j (noise drawn then) is released to `held`
  /// at the first step t >= t_j + L; the first call (t = 0) also releases its samples at once,
  /// as if the vehicle had rested in its initial state before the run, so `held` is never empty.
  void Sample(double t, const TrueState& x, SensorState* state) const;

 private:
  SensorParams p_;
};

}  // namespace uvtrack::sensors
