// Scheduled faults (docs/faults.md): actuator and sensor faults that start (and optionally end) at
// given times of a run, applied by the simulator between plant steps and logged as events.
//
//   stuck           an actuator with a position state (a fin, a propeller) stops moving: at its
//                   position of the onset, or at `value` (fins: rad, propeller: rpm) from the onset
//   effectiveness   an actuator keeps the fraction `factor` (in [0, 1)) of the force it would make
//                   (a damaged fin: lift and drag; a fouled propeller: thrust and torque; a
//                   thruster: thrust; a generalized-force DOF: its force)
//   failed          the same with factor 0 (a thruster that stops)
//   sensor_dropout  a sensor group (position, attitude, angular_rate, linear_velocity) delivers
//                   no new reading: the controller keeps the one of the onset
//   sensor_bias     a sensor group's reading is offset by `bias` (m, rad, rad/s or m/s)
//
// The controllers and the allocation are not told: a fault is something the vehicle discovers
// through its motion. FaultSchedule is immutable (validated once against the actuation and the
// run's duration); the per-run part lives in the simulator's run.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "uvtrack/actuation/actuation.hpp"
#include "uvtrack/common/serialize.hpp"
#include "uvtrack/common/types.hpp"

namespace uvtrack::sim {

/// One entry of a scenario's `faults:` list (docs/faults.md §1).
struct FaultSpec {
  enum class Type { kStuck, kEffectiveness, kFailed, kSensorDropout, kSensorBias };
  Type type = Type::kFailed;
  std::optional<std::string> actuator;  ///< actuator faults: a name of Actuation::actuator_names()
  std::optional<std::string> sensor;    ///< sensor faults: position, attitude, angular_rate, linear_velocity
  double at = 0.0;                      ///< onset, s: the first plant step t_k >= at
  std::optional<double> until;          ///< end, s (> at): the first plant step t_k >= until; unset: to the end
  std::optional<double> value;          ///< stuck: the position (fin rad, propeller rpm); unset: where it is
  std::optional<double> factor;         ///< effectiveness: the fraction of the force that remains, [0, 1)
  std::optional<Vector3> bias;          ///< sensor_bias: added to the group's reading

  template <class A>
  void Serialize(A* a) {
    a->Visit("type", &type, kRequired);
    a->Visit("actuator", &actuator);
    a->Visit("sensor", &sensor);
    a->Visit("at", &at, kRequired);
    a->Visit("until", &until);
    a->Visit("value", &value);
    a->Visit("factor", &factor);
    a->Visit("bias", &bias);
  }
};

constexpr std::array<NamedValue<FaultSpec::Type>, 5> NameTable(FaultSpec::Type) {
  return {{{FaultSpec::Type::kStuck, "stuck"},
           {FaultSpec::Type::kEffectiveness, "effectiveness"},
           {FaultSpec::Type::kFailed, "failed"},
           {FaultSpec::Type::kSensorDropout, "sensor_dropout"},
           {FaultSpec::Type::kSensorBias, "sensor_bias"}}};
}
constexpr std::string_view EnumNoun(FaultSpec::Type) { return "fault type"; }

/// The sensor groups a sensor fault can target (the groups of the `sensors` section).
enum class SensorGroup { kPosition, kAttitude, kAngularRate, kLinearVelocity };
inline constexpr std::array<std::string_view, 4> kSensorGroupNames = {"position", "attitude", "angular_rate",
                                                                      "linear_velocity"};

/// A validated fault, resolved against an actuation.
struct Fault {
  FaultSpec::Type type = FaultSpec::Type::kFailed;
  bool actuator_fault = true;
  int target = 0;       ///< actuator index (Actuation::actuator_names()) or SensorGroup
  std::string target_name;
  double at = 0.0;
  double until = std::numeric_limits<double>::infinity();
  std::optional<double> value;  ///< stuck
  double factor = 1.0;          ///< effectiveness (0 for failed)
  Vector3 bias = Vector3::Zero();
  /// "fin_upper stuck at 0.1 rad", "propeller effectiveness 0.5", "position dropout", ...
  std::string Describe() const;
};

/// What the log's event list holds: fault `fault` (index into the schedule) started or ended at t.
struct FaultEvent {
  double t = 0.0;
  int fault = 0;
  bool onset = true;  ///< false: the fault ended (its `until`)
};

class FaultSchedule {
 public:
  FaultSchedule() = default;
  /// Validates every entry against the actuation's actuators and the run's duration. Throws
  /// uvtrack::Error::ForKey with the key path "faults[i].<key>" and what to change: an unknown
  /// type, actuator or sensor group; `actuator` on a sensor fault or `sensor` on an actuator
  /// fault; a key the type does not use (`factor` on stuck, ...); `at` outside [0, duration);
  /// `until` not in (at, duration]; factor outside [0, 1); a non-finite value or bias; a stuck
  /// fault on an actuator without a position state, or a stuck value outside its limits.
  FaultSchedule(const std::vector<FaultSpec>& specs, const actuation::Actuation& actuation, double duration);

  bool empty() const { return faults_.empty(); }
  const std::vector<Fault>& faults() const { return faults_; }
  bool has_actuator_faults() const { return has_actuator_; }
  bool has_sensor_faults() const { return has_sensor_; }
  /// Onsets plus ends: the most events a run can log.
  std::size_t max_events() const { return max_events_; }
  int num_actuators() const { return num_actuators_; }

 private:
  std::vector<Fault> faults_;
  bool has_actuator_ = false, has_sensor_ = false;
  std::size_t max_events_ = 0;
  int num_actuators_ = 0;
};

}  // namespace uvtrack::sim
