// The simulator owns the loop (architecture.md §3): fixed-step RK4 on the plant (rigid body +
// actuator states), the controller sampled at its own period with zero-order hold, stage
// switching of the reference, stochastic environment processes advanced once per step, and a
// columnar log. A run returns a status value; nothing throws inside the loop.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "uvtrack/actuation/actuation.hpp"
#include "uvtrack/common/serialize.hpp"
#include "uvtrack/control/controller.hpp"
#include "uvtrack/environment/environment.hpp"
#include "uvtrack/model/vehicle_model.hpp"
#include "uvtrack/reference/reference.hpp"
#include "uvtrack/sensors/sensors.hpp"
#include "uvtrack/sim/faults.hpp"
#include "uvtrack/sim/log.hpp"

namespace uvtrack::sim {

struct SimulationConfig {
  double dt = 0.01;              ///< plant (RK4) step, s
  double control_period = 0.01;  ///< controller period, an integer multiple of dt, s
  double duration = 10.0;        ///< s
  double log_period = 0.0;       ///< 0: log at every controller sample; else an integer multiple of dt
  // Divergence bounds: leaving them stops the run with status `diverged`.
  double max_distance = 1e4;       ///< |p_N - p_N(0)|, m
  double max_speed = 50.0;         ///< |(u, v, w)|, m/s
  double max_angular_rate = 50.0;  ///< |(p, q, r)|, rad/s
  /// Sensor models between the plant and the controller (off by default: the controller sees the
  /// true state). When enabled, the controller and the reference's stage switching receive the
  /// sampled, held, noisy state; the log keeps the true state and adds meas.<eta>, meas.<nu>.
  sensors::SensorParams sensors{};
  /// Scheduled actuator and sensor faults (the scenario's `faults` list, docs/faults.md); the
  /// Simulator validates them against its actuation and the duration.
  std::vector<FaultSpec> faults{};

  /// The scenario's `simulation` section (the sensors are a section of their own).
  template <class A>
  void Serialize(A* a) {
    a->Visit("dt", &dt);
    a->Visit("control_period", &control_period);
    a->Visit("duration", &duration, kRequired);
    a->Visit("log_period", &log_period);
    a->Visit("max_distance", &max_distance);
    a->Visit("max_speed", &max_speed);
    a->Visit("max_angular_rate", &max_angular_rate);
  }
};

/// Initial plant state.
struct InitialState {
  Vector3 p_N = Vector3::Zero();  ///< NED position, m
  Vector3 rpy = Vector3::Zero();  ///< Euler zyx (phi, theta, psi), rad
  Vector6 nu = Vector6::Zero();   ///< body velocity (u v w p q r)
  template <class A>
  void Serialize(A* a) {
    a->Visit("position", &p_N);
    a->Visit("attitude", &rpy);
    a->Visit("velocity", &nu);
  }
};

/// How a run ended: reached its duration; diverged (non-finite state or controller output, the
/// Euler singularity of a locked-rotation model); stopped at one of the configured bounds
/// (simulation.max_distance, max_speed, max_angular_rate: the reason names the key); stopped by a caller.
enum class RunStatus { kReachedEnd, kDiverged, kStopped, kBoundReached };
std::string_view ToString(RunStatus s);

struct RunResult {
  RunStatus status = RunStatus::kReachedEnd;
  std::string reason;   ///< why a run diverged or stopped
  double t_end = 0.0;
  std::size_t steps = 0;
  Log log;
  /// The scheduled faults' onsets and ends, in time order (Simulator::faults() describes them).
  std::vector<FaultEvent> events;
};

/// Plant = vehicle model + actuation + environment; evaluates the state derivative.
/// State layout: [p_N (3), q_NB (w x y z) (4), nu (6), actuator states].
class Plant {
 public:
  Plant(std::shared_ptr<const model::VehicleModel> vehicle, std::shared_ptr<const actuation::Actuation> actuation,
        std::shared_ptr<const environment::Environment> environment);
  int num_states() const { return 13 + actuation_->num_states(); }
  const model::VehicleModel& vehicle() const { return *vehicle_; }
  const actuation::Actuation& actuation() const { return *actuation_; }
  const environment::Environment& environment() const { return *environment_; }

  /// xdot = f(t, x). `tau_applied` / `channels` (nullable) receive the actuation output.
  void Derivative(double t, const Eigen::VectorXd& x, const actuation::ActuationState& act,
                  const environment::EnvironmentState& env, Eigen::VectorXd* xdot, Vector6* tau_applied = nullptr,
                  Vector6* tau_disturbance = nullptr, double* channels = nullptr) const;

 private:
  std::shared_ptr<const model::VehicleModel> vehicle_;
  std::shared_ptr<const actuation::Actuation> actuation_;
  std::shared_ptr<const environment::Environment> environment_;
};

/// Progress callback: fraction done in [0, 1]. Called at most ~100 times per run.
using ProgressFn = std::function<void(double)>;

/// Receives a streamed run's log in chunks (Simulator::RunStreaming): after every `chunk_rows`
/// rows and once at the end with the rest, the simulator passes its log holding just those rows,
/// then clears them. Consume must not throw: it returns false to stop the run (status
/// kStopped), keeping whatever went wrong for its owner to report.
class LogSink {
 public:
  virtual ~LogSink() = default;
  virtual bool Consume(const Log& rows) = 0;
};

class Simulator {
 public:
  /// Throws uvtrack::Error on inconsistent configuration (periods not multiples of dt, ...; a
  /// fault that does not fit the actuation or the run: Error::ForKey at "faults[i].<key>").
  Simulator(std::shared_ptr<const Plant> plant, std::shared_ptr<const reference::ReferenceGenerator> reference,
            std::shared_ptr<const control::Controller> controller, SimulationConfig config);

  RunResult Run(const InitialState& x0, std::uint64_t seed, const ProgressFn& progress = {}) const;
  /// Same as Run, into an existing result: when its log already has this simulator's columns, their
  /// memory is reused (no fresh allocation or page faults for Monte Carlo sweeps); the outcome is
  /// identical to Run's.
  void RunInto(const InitialState& x0, std::uint64_t seed, RunResult* result, const ProgressFn& progress = {}) const;
  /// Same as Run, with the log streamed to `sink` in chunks of `chunk_rows` rows instead of kept:
  /// memory stays bounded whatever the duration. On return result->log has the columns and no
  /// rows; every row went to the sink, in order. The rows are identical to Run's.
  void RunStreaming(const InitialState& x0, std::uint64_t seed, LogSink* sink, RunResult* result,
                    const ProgressFn& progress = {}, std::size_t chunk_rows = 4096) const;
  /// Upper bound of the rows a run logs (the duration's samples plus the final one).
  std::size_t max_log_rows() const { return static_cast<std::size_t>(n_steps_ / log_every_ + 2); }

  const SimulationConfig& config() const { return config_; }
  const sensors::SensorSuite& sensors() const { return sensors_; }
  const FaultSchedule& faults() const { return faults_; }
  const Plant& plant() const { return *plant_; }
  const control::Controller& controller() const { return *controller_; }
  const reference::ReferenceGenerator& reference() const { return *reference_; }
  /// The shared parts, to build another simulator on the same plant and reference (e.g. with a
  /// controller written in Python, docs/python.md).
  const std::shared_ptr<const Plant>& shared_plant() const { return plant_; }
  const std::shared_ptr<const reference::ReferenceGenerator>& shared_reference() const { return reference_; }
  control::ControlContext context() const;

 private:
  void RunImpl(const InitialState& x0, std::uint64_t seed, RunResult* result, const ProgressFn& progress,
               LogSink* sink, std::size_t chunk_rows) const;
  std::shared_ptr<const Plant> plant_;
  std::shared_ptr<const reference::ReferenceGenerator> reference_;
  std::shared_ptr<const control::Controller> controller_;
  SimulationConfig config_;
  sensors::SensorSuite sensors_;
  FaultSchedule faults_;
  long control_every_ = 1;
  long log_every_ = 1;
  long n_steps_ = 0;
};

/// One classic RK4 step of xdot = f(x) (exposed for tests and benchmarks). With `k1_given`,
/// *k1 already holds f(t, x) (the simulator's log row evaluated it) and is not recomputed.
template <class F>
void Rk4Step(const F& f, double t, double h, Eigen::VectorXd* x, Eigen::VectorXd* k1, Eigen::VectorXd* k2,
             Eigen::VectorXd* k3, Eigen::VectorXd* k4, Eigen::VectorXd* tmp, bool k1_given = false) {
  if (!k1_given) f(t, *x, k1);
  *tmp = *x + (0.5 * h) * *k1;
  f(t + 0.5 * h, *tmp, k2);
  *tmp = *x + (0.5 * h) * *k2;
  f(t + 0.5 * h, *tmp, k3);
  *tmp = *x + h * *k3;
  f(t + h, *tmp, k4);
  *x += (h / 6.0) * (*k1 + 2.0 * *k2 + 2.0 * *k3 + *k4);
}

}  // namespace uvtrack::sim
