#include "uvtrack/sim/simulator.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>

#include "uvtrack/common/cancel.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/sim/plant_state.hpp"

namespace uvtrack::sim {

namespace {

constexpr int kP = kStatePosition, kQ = kStateQuaternion, kNu = kStateVelocity, kAct = kStateActuators;

long StepsPer(double period, double dt, const char* what) {
  const double r = period / dt;
  const long n = std::lround(r);
  if (n < 1 || std::abs(r - static_cast<double>(n)) > 1e-6 * std::max(1.0, r)) {
    throw Error(std::string(what) + " (" + std::to_string(period) + " s) must be a positive integer multiple of "
                "the plant step dt (" + std::to_string(dt) + " s)");
  }
  return n;
}

bool HasLockedRotation(DofMask m) { return m.has(3) || m.has(4) || m.has(5); }

/// True once the plant step t has reached the scheduled time `when` (the sensors' slack for
/// rounding of k dt).
bool Reached(double t, double when) { return t >= when - 1e-9 * std::max(1.0, std::abs(when)); }

/// The reading of a sensor group in a measured state.
Vector3 GroupValue(const control::MeasuredState& m, int group) {
  switch (static_cast<SensorGroup>(group)) {
    case SensorGroup::kPosition: return m.p_N;
    case SensorGroup::kAttitude: return m.rpy;
    case SensorGroup::kAngularRate: return m.nu.tail<3>();
    case SensorGroup::kLinearVelocity: return m.nu.head<3>();
  }
  return Vector3::Zero();
}

void SetGroupValue(control::MeasuredState* m, int group, const Vector3& v) {
  switch (static_cast<SensorGroup>(group)) {
    case SensorGroup::kPosition: m->p_N = v; break;
    case SensorGroup::kAttitude: m->rpy = v; break;
    case SensorGroup::kAngularRate: m->nu.tail<3>() = v; break;
    case SensorGroup::kLinearVelocity: m->nu.head<3>() = v; break;
  }
}

/// MemAvailable of /proc/meminfo in bytes; 0 when it cannot be read (no check then).
std::uint64_t AvailableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::uint64_t kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit) {
    if (key == "MemAvailable:") return kb * 1024;
  }
  return 0;
}

/// An in-memory log (Run, RunInto) is reserved up front: refuse one that cannot fit, before the
/// run starts, instead of dying with bad_alloc part-way (RunStreaming is not limited).
void CheckLogFitsInMemory(std::size_t rows, int columns) {
  const double bytes = static_cast<double>(rows) * static_cast<double>(columns) * sizeof(double);
  if (bytes < 256.0 * (1 << 20)) return;  // small logs (nearly every run) skip reading /proc
  const std::uint64_t available = AvailableMemoryBytes();
  if (available == 0 || bytes <= 0.8 * static_cast<double>(available)) return;
  throw Error("the run's log would need " + FormatNumber(bytes / (1 << 30), 3) + " GiB in memory (" +
              std::to_string(rows) + " rows of " + std::to_string(columns) + " columns) but " +
              FormatNumber(static_cast<double>(available) / (1 << 30), 3) +
              " GiB are available: raise simulation.log_period or shorten simulation.duration (the CLI's run and "
              "compare stream the log to disk and are not limited by this)");
}

}  // namespace

std::string_view ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kReachedEnd: return "reached_end";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kStopped: return "stopped";
    case RunStatus::kBoundReached: return "bound_reached";
  }
  return "unknown";
}

BoundViolation CheckStateBounds(const Eigen::VectorXd& x, const Vector3& p_start, const StateBounds& bounds) {
  if (!x.allFinite() || !(x.segment<4>(kQ).norm() > 0.0)) return BoundViolation::kNotFinite;
  const Vector3 p_N = x.segment<3>(kP);
  const Vector6 nu = x.segment<6>(kNu);
  if ((p_N - p_start).norm() > bounds.max_distance) return BoundViolation::kDistance;
  if (nu.head<3>().norm() > bounds.max_speed) return BoundViolation::kSpeed;
  if (nu.tail<3>().norm() > bounds.max_angular_rate) return BoundViolation::kAngularRate;
  return BoundViolation::kNone;
}

void RenormalizeQuaternion(Eigen::VectorXd* x) { x->segment<4>(kQ).normalize(); }

Plant::Plant(std::shared_ptr<const model::VehicleModel> vehicle, std::shared_ptr<const actuation::Actuation> actuation,
             std::shared_ptr<const environment::Environment> environment)
    : vehicle_(std::move(vehicle)), actuation_(std::move(actuation)), environment_(std::move(environment)) {
  if (!vehicle_ || !actuation_ || !environment_) throw Error("plant needs a vehicle, an actuation and an environment");
}

void Plant::Derivative(double t, const Eigen::VectorXd& x, const actuation::ActuationState& act,
                       const environment::EnvironmentState& env, Eigen::VectorXd* xdot, Vector6* tau_applied,
                       Vector6* tau_disturbance, double* channels) const {
  const Quaternion q = Quaternion(x[kQ], x[kQ + 1], x[kQ + 2], x[kQ + 3]).normalized();
  const Matrix3 R = q.toRotationMatrix();
  const Vector6 nu = x.segment<6>(kNu);
  const Vector3 w = nu.tail<3>();

  // Irrotational current: nu_c = [R^T v_c; 0], d/dt in B: -w x (R^T v_c) + R^T dv_c/dt.
  const auto& current = environment_->current();
  const Vector3 vc_B = R.transpose() * current.VelocityN(t, env);
  Vector6 nu_c = Vector6::Zero(), nu_c_dot = Vector6::Zero();
  nu_c.head<3>() = vc_B;
  nu_c_dot.head<3>() = -w.cross(vc_B) + R.transpose() * current.AccelerationN(t, env);

  Vector6 tau_act;
  const int na = actuation_->num_states();
  actuation_->Evaluate(x.data() + kAct, act, nu - nu_c, xdot->data() + kAct, &tau_act, channels);
  (void)na;
  Vector6 tau_d = Vector6::Zero();
  if (!environment_->disturbances().empty()) {
    tau_d = environment_->DisturbanceForce({t, x.segment<3>(kP), R, nu, nu_c}, env);
  }
  xdot->segment<6>(kNu) = vehicle_->Acceleration(R, nu, nu_c, nu_c_dot, tau_act + tau_d);
  xdot->segment<3>(kP) = R * nu.head<3>();

  Vector3 w_kin = w;
  const DofMask locked = vehicle_->locked();
  if (HasLockedRotation(locked)) {
    // A locked rotational DOF holds its Euler angle: Theta_dot = T(Theta) w with the locked
    // components zeroed, mapped back to the body rate that drives the quaternion.
    const Vector3 rpy = math::EulerFromRotation(R);
    Vector3 rpy_dot = math::EulerRateMatrix(rpy[0], rpy[1]) * w;
    for (int i = 0; i < 3; ++i) {
      if (locked.has(3 + i)) rpy_dot[i] = 0.0;
    }
    w_kin = math::EulerRateMatrixInverse(rpy[0], rpy[1]) * rpy_dot;
  }
  xdot->segment<4>(kQ) = math::QuaternionRate(q, w_kin);
  if (tau_applied) *tau_applied = tau_act;
  if (tau_disturbance) *tau_disturbance = tau_d;
}

Simulator::Simulator(std::shared_ptr<const Plant> plant, std::shared_ptr<const reference::ReferenceGenerator> reference,
                     std::shared_ptr<const control::Controller> controller, SimulationConfig config)
    : plant_(std::move(plant)),
      reference_(std::move(reference)),
      controller_(std::move(controller)),
      config_(config),
      sensors_(config.sensors) {
  if (!plant_ || !reference_ || !controller_) throw Error("simulator needs a plant, a reference and a controller");
  if (!(config_.dt > 0.0) || !std::isfinite(config_.dt)) throw Error("simulation dt must be > 0");
  if (!(config_.duration > 0.0) || !std::isfinite(config_.duration)) throw Error("simulation duration must be > 0");
  control_every_ = StepsPer(config_.control_period, config_.dt, "controller period");
  log_every_ = config_.log_period > 0.0 ? StepsPer(config_.log_period, config_.dt, "log period") : control_every_;
  n_steps_ = std::lround(config_.duration / config_.dt);
  faults_ = FaultSchedule(config_.faults, plant_->actuation(), config_.duration);
  const control::PreviewRequest pr = controller_->preview();
  if (pr.samples < 0 || (pr.samples > 0 && !(std::isfinite(pr.spacing) && pr.spacing > 0.0))) {
    throw Error("controller '" + std::string(controller_->type()) +
                "' requests an invalid reference preview (samples >= 0, spacing > 0 s)");
  }
}

control::ControlContext Simulator::context() const {
  control::ControlContext c;
  c.period = config_.control_period;
  c.actuated = plant_->actuation().actuated();
  c.tau_min = plant_->actuation().tau_min();
  c.tau_max = plant_->actuation().tau_max();
  c.constraints = std::shared_ptr<const actuation::ActuationConstraints>(plant_, &plant_->actuation().constraints());
  return c;
}

RunResult Simulator::Run(const InitialState& x0, std::uint64_t seed, const ProgressFn& progress) const {
  RunResult result;
  RunInto(x0, seed, &result, progress);
  return result;
}

void Simulator::RunInto(const InitialState& x0, std::uint64_t seed, RunResult* result_ptr,
                        const ProgressFn& progress) const {
  RunImpl(x0, seed, result_ptr, progress, nullptr, 0);
}

void Simulator::RunStreaming(const InitialState& x0, std::uint64_t seed, LogSink* sink, RunResult* result,
                             const ProgressFn& progress, std::size_t chunk_rows) const {
  UVTRACK_CHECK(sink != nullptr, "RunStreaming needs a log sink");
  UVTRACK_CHECK(chunk_rows > 0, "RunStreaming needs chunk_rows > 0");
  RunImpl(x0, seed, result, progress, sink, chunk_rows);
}

void Simulator::RunImpl(const InitialState& x0, std::uint64_t seed, RunResult* result_ptr, const ProgressFn& progress,
                        LogSink* sink, std::size_t chunk_rows) const {
  const Plant& plant = *plant_;
  const auto& act_model = plant.actuation();
  const DofMask locked = plant.vehicle().locked();
  const int n = plant.num_states();
  const int na = act_model.num_states();

  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), k1(n), k2(n), k3(n), k4(n), tmp(n);
  x.segment<3>(kP) = x0.p_N;
  const Quaternion q0 = math::QuaternionFromEuler(x0.rpy);
  x.segment<4>(kQ) << q0.w(), q0.x(), q0.y(), q0.z();
  x.segment<6>(kNu) = x0.nu;
  for (int i = 0; i < 6; ++i) {
    if (locked.has(i)) x[kNu + i] = 0.0;
  }
  if (na > 0) act_model.InitialStates(x.data() + kAct);
  const Vector3 locked_rpy = x0.rpy;

  auto act_state = act_model.CreateState();
  auto env_state = plant.environment().CreateState(seed);
  auto ref_state = reference_->CreateState();
  auto ctrl_state = controller_->CreateState();
  const bool sensing = sensors_.enabled();
  std::unique_ptr<sensors::SensorState> sensor_state = sensing ? sensors_.CreateState(seed) : nullptr;

  // ---- scheduled faults (docs/faults.md): per-run flags, the held readings of dropouts ----
  const std::vector<Fault>& faults = faults_.faults();
  const bool faulting = !faults.empty();
  std::vector<char> fault_active(faults.size(), 0), fault_ended(faults.size(), 0), fault_capture(faults.size(), 0);
  std::vector<Vector3> fault_held(faults.size(), Vector3::Zero());
  act_state->faults.assign(faults_.has_actuator_faults() ? static_cast<std::size_t>(faults_.num_actuators()) : 0,
                           actuation::ActuatorFault{});
  result_ptr->events.clear();
  result_ptr->events.reserve(faults_.max_events());
  int faults_active = 0, sensor_faults_active = 0;
  control::MeasuredState faulty;  // what the controller receives under sensor faults

  // ---- log columns ----
  // Columns are laid out on a fresh log; a reused result with the same columns keeps its memory.
  Log fresh;
  const int c_t = fresh.AddColumn("t");
  int c_eta = 0, c_q = 0, c_nu = 0, c_ref = 0, c_refnu = 0, c_err = 0, c_cmd = 0, c_tau = 0, c_dist = 0, c_cur = 0;
  for (int i = 0; i < 6; ++i) {
    const int c = fresh.AddColumn(std::string(kEtaNames[i]));
    if (i == 0) c_eta = c;
  }
  c_q = fresh.AddColumn("qw");
  fresh.AddColumn("qx");
  fresh.AddColumn("qy");
  fresh.AddColumn("qz");
  for (int i = 0; i < 6; ++i) {
    const int c = fresh.AddColumn(std::string(kNuNames[i]));
    if (i == 0) c_nu = c;
  }
  for (int i = 0; i < 6; ++i) {
    const int c = fresh.AddColumn("ref." + std::string(kEtaNames[i]));
    if (i == 0) c_ref = c;
  }
  for (int i = 0; i < 6; ++i) {
    const int c = fresh.AddColumn("ref." + std::string(kNuNames[i]));
    if (i == 0) c_refnu = c;
  }
  for (int i = 0; i < 6; ++i) {
    const int c = fresh.AddColumn("err." + std::string(kEtaNames[i]));
    if (i == 0) c_err = c;
  }
  const int c_epos = fresh.AddColumn("err.pos");
  const int c_eatt = fresh.AddColumn("err.att");
  for (int i = 0; i < 6; ++i) {
    const int c = fresh.AddColumn("tau_cmd." + std::string(kTauNames[i]));
    if (i == 0) c_cmd = c;
  }
  for (int i = 0; i < 6; ++i) {
    const int c = fresh.AddColumn("tau." + std::string(kTauNames[i]));
    if (i == 0) c_tau = c;
  }
  for (int i = 0; i < 6; ++i) {
    const int c = fresh.AddColumn("tau_d." + std::string(kTauNames[i]));
    if (i == 0) c_dist = c;
  }
  c_cur = fresh.AddColumn("current.n");
  fresh.AddColumn("current.e");
  fresh.AddColumn("current.d");
  const auto& channel_names = act_model.channel_names();
  const int c_ch = fresh.num_columns();
  for (const auto& name : channel_names) fresh.AddColumn("act." + name);
  const int c_sat = fresh.AddColumn("saturated");
  const int c_stage = fresh.AddColumn("stage");
  const auto& tel_names = controller_->telemetry_names();
  const int c_tel = fresh.num_columns();
  for (const auto& name : tel_names) fresh.AddColumn("tel." + name);
  const int c_status = controller_->reports_status() ? fresh.AddColumn("control_status") : -1;
  const int c_faults = faulting ? fresh.AddColumn("faults_active") : -1;
  int c_meas = -1;
  const bool log_meas = sensing || faults_.has_sensor_faults();
  if (log_meas) {
    for (int i = 0; i < 6; ++i) {
      const int c = fresh.AddColumn("meas." + std::string(kEtaNames[i]));
      if (i == 0) c_meas = c;
    }
    for (int i = 0; i < 6; ++i) fresh.AddColumn("meas." + std::string(kNuNames[i]));
  }
  const int c_ns = fresh.AddColumn("compute_ns", /*deterministic=*/false);
  if (result_ptr->log.names() == fresh.names()) {
    result_ptr->log.ClearRows();
  } else {
    result_ptr->log = std::move(fresh);
  }
  RunResult& result = *result_ptr;
  result.reason.clear();
  Log& log = result.log;
  if (sink) {
    log.Reserve(std::min(max_log_rows(), chunk_rows));
  } else {
    CheckLogFitsInMemory(max_log_rows(), log.num_columns());
    log.Reserve(max_log_rows());
  }

  std::vector<double> telemetry(tel_names.size(), 0.0);
  std::vector<double> channels(channel_names.size(), 0.0);
  control::ControlOutput out;
  out.telemetry = std::span<double>(telemetry);
  control::MeasuredState meas;
  reference::ReferenceSample ref, ref_log;
  const control::PreviewRequest preview = controller_->preview();
  std::vector<reference::ReferenceSample> preview_samples(static_cast<std::size_t>(std::max(0, preview.samples)));
  double compute_ns = 0.0;
  const Vector3 p_start = x0.p_N;
  const StateBounds bounds{config_.max_distance, config_.max_speed, config_.max_angular_rate};

  auto f = [&](double t, const Eigen::VectorXd& xs, Eigen::VectorXd* xd) {
    plant.Derivative(t, xs, *act_state, env_state, xd);
  };

  const long progress_every = std::max<long>(1, n_steps_ / 100);
  result.status = RunStatus::kReachedEnd;
  long k = 0;
  for (;; ++k) {
    const double t = static_cast<double>(k) * config_.dt;
    const bool control_due = k % control_every_ == 0;
    const bool log_due = k % log_every_ == 0;
    // ---- measure ----
    const BoundViolation bound = CheckStateBounds(x, p_start, bounds);
    Quaternion q(x[kQ], x[kQ + 1], x[kQ + 2], x[kQ + 3]);
    if (bound != BoundViolation::kNotFinite) {
      q.coeffs() /= q.norm();
      meas.p_N = x.segment<3>(kP);
      meas.q_NB = q;
      meas.R_NB = q.toRotationMatrix();
      // Euler angles only where they are read: controller, log, or the locked-rotation guard.
      if (control_due || log_due || sensing || faults_.has_sensor_faults() || HasLockedRotation(locked)) {
        meas.rpy = math::EulerFromRotation(meas.R_NB);
      }
      meas.nu = x.segment<6>(kNu);
    }
    // ---- divergence ----
    if (bound == BoundViolation::kNotFinite) {
      result.status = RunStatus::kDiverged;
      result.reason = "state became NaN/Inf at t = " + std::to_string(t) + " s";
    } else if (bound == BoundViolation::kDistance) {
      result.status = RunStatus::kBoundReached;
      result.reason = "the vehicle went farther than simulation.max_distance = " + FormatNumber(config_.max_distance, 6) +
                      " m from its initial position at t = " + FormatNumber(t, 6) +
                      " s; raise simulation.max_distance if the mission goes that far";
    } else if (bound == BoundViolation::kSpeed) {
      result.status = RunStatus::kBoundReached;
      result.reason = "the linear speed |(u, v, w)| exceeded simulation.max_speed = " +
                      FormatNumber(config_.max_speed, 6) + " m/s at t = " + FormatNumber(t, 6) +
                      " s; raise simulation.max_speed if the vehicle may go that fast";
    } else if (bound == BoundViolation::kAngularRate) {
      result.status = RunStatus::kBoundReached;
      result.reason = "the angular rate |(p, q, r)| exceeded simulation.max_angular_rate = " +
                      FormatNumber(config_.max_angular_rate, 6) + " rad/s at t = " + FormatNumber(t, 6) +
                      " s; raise simulation.max_angular_rate if the vehicle may turn that fast";
    } else if (HasLockedRotation(locked) && math::PitchIsSingular(meas.rpy[1], 1e-2)) {
      result.status = RunStatus::kDiverged;
      result.reason = "pitch reached the Euler singularity (|theta| -> 90 deg) of a model with locked rotational "
                      "DOFs at t = " + std::to_string(t) + " s";
    }
    if (result.status == RunStatus::kReachedEnd && CancelRequested()) {
      result.status = RunStatus::kStopped;
      result.reason = "interrupted (signal " + std::to_string(CancelSignal()) + ") at t = " + FormatNumber(t, 6) + " s";
    }
    if (result.status != RunStatus::kReachedEnd) break;

    // ---- faults: onsets and ends due at this step (between plant steps) ----
    if (faulting) {
      bool actuators_changed = false;
      for (std::size_t j = 0; j < faults.size(); ++j) {
        const Fault& fl = faults[j];
        if (!fault_active[j] && !fault_ended[j] && Reached(t, fl.at)) {
          fault_active[j] = 1;
          ++faults_active;
          result.events.push_back({t, static_cast<int>(j), true});
          if (fl.actuator_fault) {
            actuators_changed = true;
            if (fl.type == FaultSpec::Type::kStuck && fl.value) {
              act_model.SetActuatorPosition(fl.target, *fl.value, x.data() + kAct);
            }
          } else {
            ++sensor_faults_active;
            fault_capture[j] = 1;  // a dropout holds the reading of this step
          }
        }
        if (fault_active[j] && Reached(t, fl.until)) {
          fault_active[j] = 0;
          fault_ended[j] = 1;
          --faults_active;
          result.events.push_back({t, static_cast<int>(j), false});
          if (fl.actuator_fault) {
            actuators_changed = true;
          } else {
            --sensor_faults_active;
          }
        }
      }
      if (actuators_changed) {
        for (auto& af : act_state->faults) af = actuation::ActuatorFault{};
        for (std::size_t j = 0; j < faults.size(); ++j) {
          if (!fault_active[j] || !faults[j].actuator_fault) continue;
          auto& af = act_state->faults[static_cast<std::size_t>(faults[j].target)];
          if (faults[j].type == FaultSpec::Type::kStuck) {
            af.stuck = true;
          } else {
            af.effectiveness *= faults[j].factor;
          }
        }
      }
    }

    // ---- sensors: sample the true state on each group's grid, hold in between ----
    if (sensing) sensors_.Sample(t, sensors::TrueState{meas.p_N, meas.rpy, meas.nu}, sensor_state.get());
    const control::MeasuredState* sensed_ptr = sensing ? &sensor_state->held : &meas;
    if (sensor_faults_active > 0) {
      // Sensor faults act on the reading, in the order the faults are listed.
      faulty = *sensed_ptr;
      bool attitude_changed = false;
      for (std::size_t j = 0; j < faults.size(); ++j) {
        const Fault& fl = faults[j];
        if (!fault_active[j] || fl.actuator_fault) continue;
        if (fl.type == FaultSpec::Type::kSensorDropout) {
          if (fault_capture[j]) fault_held[j] = GroupValue(faulty, fl.target);
          SetGroupValue(&faulty, fl.target, fault_held[j]);
        } else {
          SetGroupValue(&faulty, fl.target, GroupValue(faulty, fl.target) + fl.bias);
        }
        fault_capture[j] = 0;
        attitude_changed = attitude_changed || fl.target == static_cast<int>(SensorGroup::kAttitude);
      }
      if (attitude_changed) {
        faulty.q_NB = math::QuaternionFromEuler(faulty.rpy);
        faulty.R_NB = faulty.q_NB.toRotationMatrix();
      }
      sensed_ptr = &faulty;
    }
    const control::MeasuredState& sensed = *sensed_ptr;

    // ---- control (zero-order hold) ----
    if (control_due) {
      reference_->Update(t, sensed.p_N, &ref_state);
      reference_->Sample(t, ref_state, &ref);
      for (std::size_t j = 0; j < preview_samples.size(); ++j) {
        reference_->Sample(t + static_cast<double>(j + 1) * preview.spacing, ref_state, &preview_samples[j]);
      }
      const control::ControlInput in{t, &sensed, &ref, preview_samples};
      out.tau.setZero();  // a controller that skips unactuated entries cannot leave stale values
      out.status = control::ControlStatus::kOk;
      const auto t0 = std::chrono::steady_clock::now();
      controller_->Compute(in, ctrl_state.get(), &out);
      const auto t1 = std::chrono::steady_clock::now();
      compute_ns = static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
      if (!out.tau.allFinite()) {
        result.status = RunStatus::kDiverged;
        result.reason = "controller output became NaN/Inf at t = " + std::to_string(t) + " s";
        break;
      }
      act_model.SetCommand(t, out.tau, sensed.nu, act_state.get());  // what the vehicle knows
    }

    // ---- log ----
    if (log_due) {
      // The reference is pure in t: when logging is faster than control, log the reference at t
      // (not the one the controller last saw), so err.* compares state and reference at one time.
      if (!control_due) reference_->Sample(t, ref_state, &ref_log);
      const reference::ReferenceSample& ref_row = control_due ? ref : ref_log;
      // This evaluation at (t, x) with the held command is exactly RK4's k1 below (it is reused).
      Vector6 tau_applied, tau_dist;
      plant.Derivative(t, x, *act_state, env_state, &k1, &tau_applied, &tau_dist, channels.data());
      const std::size_t row = log.AppendRow();
      log.Set(row, c_t, t);
      const Vector6 eta = meas.eta();
      for (int i = 0; i < 6; ++i) {
        log.Set(row, c_eta + i, eta[i]);
        log.Set(row, c_nu + i, meas.nu[i]);
        log.Set(row, c_ref + i, ref_row.eta[i]);
        log.Set(row, c_refnu + i, ref_row.nu[i]);
        const double e = ref_row.eta[i] - eta[i];
        log.Set(row, c_err + i, i < 3 ? e : math::WrapAngle(e));
        log.Set(row, c_cmd + i, out.tau[i]);
        log.Set(row, c_tau + i, tau_applied[i]);
        log.Set(row, c_dist + i, tau_dist[i]);
      }
      log.Set(row, c_q, q.w());
      log.Set(row, c_q + 1, q.x());
      log.Set(row, c_q + 2, q.y());
      log.Set(row, c_q + 3, q.z());
      log.Set(row, c_epos, (ref_row.eta.head<3>() - eta.head<3>()).norm());
      log.Set(row, c_eatt, math::AttitudeErrorB(q, ref_row.q_ND).norm());
      const Vector3 vc = plant.environment().current().VelocityN(t, env_state);
      for (int i = 0; i < 3; ++i) log.Set(row, c_cur + i, vc[i]);
      for (std::size_t i = 0; i < channels.size(); ++i) log.Set(row, c_ch + static_cast<int>(i), channels[i]);
      log.Set(row, c_sat, act_state->saturated ? 1.0 : 0.0);
      log.Set(row, c_stage, ref_row.stage);
      for (std::size_t i = 0; i < telemetry.size(); ++i) log.Set(row, c_tel + static_cast<int>(i), telemetry[i]);
      if (c_status >= 0) log.Set(row, c_status, static_cast<double>(static_cast<int>(out.status)));
      if (c_faults >= 0) log.Set(row, c_faults, static_cast<double>(faults_active));
      if (log_meas) {
        const Vector6 eta_m = sensed.eta();
        for (int i = 0; i < 6; ++i) {
          log.Set(row, c_meas + i, eta_m[i]);
          log.Set(row, c_meas + 6 + i, sensed.nu[i]);
        }
      }
      log.Set(row, c_ns, compute_ns);
      if (sink && log.rows() >= chunk_rows) {
        const bool go_on = sink->Consume(log);
        log.ClearRows();
        if (!go_on) {
          result.status = RunStatus::kStopped;
          result.reason = "the log output failed at t = " + FormatNumber(t, 6) + " s";
          break;
        }
      }
    }
    if (k >= n_steps_) break;
    if (progress && k % progress_every == 0) progress(static_cast<double>(k) / static_cast<double>(n_steps_));

    // ---- integrate ----
    // The stochastic current and disturbances are held over [t_k, t_k+1] at the values logged at
    // t_k, then advanced.
    Rk4Step(f, t, config_.dt, &x, &k1, &k2, &k3, &k4, &tmp, /*k1_given=*/log_due);
    plant.environment().Advance(config_.dt, &env_state);
    // Re-normalise the quaternion; locked DOFs are re-imposed exactly.
    RenormalizeQuaternion(&x);
    for (int i = 0; i < 6; ++i) {
      if (locked.has(i)) x[kNu + i] = 0.0;
    }
    if (HasLockedRotation(locked) && x.allFinite()) {
      const Quaternion qq(x[kQ], x[kQ + 1], x[kQ + 2], x[kQ + 3]);
      Vector3 rpy = math::EulerFromQuaternion(qq);
      for (int i = 0; i < 3; ++i) {
        if (locked.has(3 + i)) rpy[i] = locked_rpy[i];
      }
      const Quaternion qf = math::QuaternionFromEuler(rpy);
      x.segment<4>(kQ) << qf.w(), qf.x(), qf.y(), qf.z();
    }
  }
  if (sink && log.rows() > 0) {
    const bool go_on = sink->Consume(log);
    log.ClearRows();
    if (!go_on && result.status == RunStatus::kReachedEnd) {
      result.status = RunStatus::kStopped;
      result.reason = "the log output failed at the end of the run";
    }
  }
  if (progress) progress(1.0);
  result.steps = static_cast<std::size_t>(k);
  result.t_end = static_cast<double>(k) * config_.dt;
}

}  // namespace uvtrack::sim
