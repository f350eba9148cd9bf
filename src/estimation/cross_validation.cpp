// Cross-validation of identified plant models (seed paper 000, §III-B, §III-D, Fig. 5).
// Numerical choices and their justification: docs/estimation.md.
#include "uvtrack/estimation/cross_validation.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "uvtrack/actuation/generalized_force.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/environment/environment.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/sim/plant_state.hpp"

namespace uvtrack::estimation {

namespace {

// The plant state of sim::Plant without actuator states: [p_N (3), q_NB w x y z (4), nu (6)].
constexpr int kP = sim::kStatePosition, kQ = sim::kStateQuaternion, kNu = sim::kStateVelocity;
constexpr int kStateSize = sim::kStateActuators;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<double>& Need(const sim::Log& log, const std::string& name, const std::string& who,
                                const std::string& what) {
  const int i = log.index(name);
  if (i < 0) throw Error(who + ": the log has no column '" + name + "' (" + what + ")");
  return log.column(i);
}

// ---------------------------------------------------------------- the recorded run

/// Read-only view of what a replay needs from a recorded log, validated up front so that the
/// integration loop itself cannot fail on input.
struct Recording {
  const std::vector<double>* t = nullptr;
  std::array<const std::vector<double>*, 6> tau{};
  std::array<const std::vector<double>*, 6> tau_d{};  ///< nullptr entries: no disturbance columns
  Vector3 p0 = Vector3::Zero();
  Quaternion q0 = Quaternion::Identity();
  Vector6 nu0 = Vector6::Zero();
  std::size_t rows = 0;
};

Recording ReadRecording(const sim::Log& log, const ReplayOptions& opt) {
  const std::string who = "open-loop replay";
  if (opt.substeps < 1) throw Error(who + ": substeps must be >= 1 (got " + std::to_string(opt.substeps) + ")");
  if (!(opt.max_speed > 0.0) || !(opt.max_angular_rate > 0.0)) {
    throw Error(who + ": max_speed and max_angular_rate must be > 0");
  }
  Recording r;
  r.t = &Need(log, "t", who, "time");
  r.rows = r.t->size();
  if (r.rows < 2) {
    throw Error(who + ": the recorded log needs at least two rows (it has " + std::to_string(r.rows) + ")");
  }
  const auto& t = *r.t;
  for (std::size_t k = 0; k < r.rows; ++k) {
    if (!std::isfinite(t[k])) throw Error(who + ": recorded time t is not finite at row " + std::to_string(k));
    if (k > 0 && !(t[k] > t[k - 1])) {
      throw Error(who + ": recorded time t must be strictly increasing; row " + std::to_string(k) + " has " +
                  FormatNumber(t[k - 1], 6) + " -> " + FormatNumber(t[k], 6) + " s");
    }
  }
  // Force: tau.X..N required, tau_d.X..N optional (all six or none).
  int n_dist = 0;
  for (int i = 0; i < 6; ++i) {
    const std::string name = "tau." + std::string(kTauNames[i]);
    r.tau[i] = &Need(log, name, who, "the applied generalized force that drives the replay");
    const std::string dname = "tau_d." + std::string(kTauNames[i]);
    if (opt.include_disturbance && log.has(dname)) {
      r.tau_d[i] = &log.column(dname);
      ++n_dist;
    }
  }
  if (n_dist != 0 && n_dist != 6) {
    throw Error(who + ": the recorded log has only " + std::to_string(n_dist) +
                " of the six disturbance columns tau_d.X..N");
  }
  for (int i = 0; i < 6; ++i) {
    for (const auto* c : {r.tau[i], r.tau_d[i]}) {
      if (c == nullptr) continue;
      for (std::size_t k = 0; k < r.rows; ++k) {
        if (!std::isfinite((*c)[k])) {
          throw Error(who + ": recorded force " + std::string(c == r.tau[i] ? "tau." : "tau_d.") +
                      std::string(kTauNames[i]) + " is not finite at row " + std::to_string(k) + " (t = " +
                      FormatNumber(t[k], 6) + " s)");
        }
      }
    }
  }
  // Currents: eq. (1) has none.
  if (!opt.ignore_current) {
    for (const char* c : {"current.n", "current.e", "current.d"}) {
      if (!log.has(c)) continue;
      const auto& v = log.column(c);
      for (std::size_t k = 0; k < r.rows; ++k) {
        if (v[k] != 0.0) {
          throw Error(who + ": the recorded run has a current (" + std::string(c) + " = " + FormatNumber(v[k], 6) +
                      " m/s at t = " + FormatNumber(t[k], 6) +
                      " s) but the replayed plant (1) has no current term; set ignore_current to replay in still water");
        }
      }
    }
  }
  // Initial state from row 0.
  for (int i = 0; i < 3; ++i) {
    r.p0[i] = Need(log, std::string(kEtaNames[i]), who, "initial position")[0];
  }
  if (log.has("qw") && log.has("qx") && log.has("qy") && log.has("qz")) {
    r.q0 = Quaternion(log.column("qw")[0], log.column("qx")[0], log.column("qy")[0], log.column("qz")[0]);
    const double n = r.q0.norm();
    if (!std::isfinite(n) || n < 0.5) {
      throw Error(who + ": the recorded initial quaternion (qw qx qy qz) is not a unit quaternion (norm " +
                  FormatNumber(n, 6) + ")");
    }
    r.q0.coeffs() /= n;
  } else {
    Vector3 rpy;
    for (int i = 0; i < 3; ++i) rpy[i] = Need(log, std::string(kEtaNames[3 + i]), who, "initial attitude")[0];
    if (!rpy.allFinite()) throw Error(who + ": the recorded initial attitude (phi theta psi) is not finite");
    r.q0 = math::QuaternionFromEuler(rpy);
  }
  for (int i = 0; i < 6; ++i) {
    r.nu0[i] = Need(log, std::string(kNuNames[i]), who, "initial body velocity")[0];
  }
  if (!r.p0.allFinite() || !r.nu0.allFinite()) {
    throw Error(who + ": the recorded initial position or body velocity is not finite");
  }
  // The compared states must exist in the recording (ModelMatchMae reads them later).
  for (const auto name : metrics::StateMae::kStates) Need(log, std::string(name), who, "a cross-validated state");
  return r;
}

/// The generalized force u(t) on the recorded interval [t_k, t_k+1] (k = rows - 1: the last row).
Vector6 ForceAt(const Recording& r, const ReplayOptions& opt, std::size_t k, double t) {
  const auto& tt = *r.t;
  double w = 0.0;
  if (k + 1 < r.rows) w = std::clamp((t - tt[k]) / (tt[k + 1] - tt[k]), 0.0, 1.0);
  Vector6 u;
  auto held = [&](const std::vector<double>& c, ForceHold hold) {
    if (hold == ForceHold::kZeroOrder || k + 1 >= r.rows) return c[k];
    return c[k] + w * (c[k + 1] - c[k]);
  };
  for (int i = 0; i < 6; ++i) {
    u[i] = held(*r.tau[i], opt.control_hold);
    if (r.tau_d[i] != nullptr) u[i] += held(*r.tau_d[i], opt.disturbance_hold);
  }
  return u;
}

// ---------------------------------------------------------------- the integration loop

/// RK4 (sim::Rk4Step, the simulator's integrator) of the plant state [p_N, q_NB, nu] under
/// `dynamics(t, x, u, xdot)`, u = the recorded force at t, `substeps` steps per recorded interval,
/// the quaternion re-normalised after each step (sim::RenormalizeQuaternion, as the simulator).
/// One log row per recorded row; stops with kDiverged when the state leaves the bounds
/// (sim::CheckStateBounds). `blocked` (non-empty) stops the replay after the initial row with
/// that reason.
template <class Dynamics>
void Integrate(const Dynamics& dynamics, const Recording& r, const ReplayOptions& opt, const std::string& blocked,
               ReplayResult* out) {
  sim::Log& log = out->log;
  const int c_t = log.AddColumn("t");
  const int c_eta = log.AddColumn("x");
  for (int i = 1; i < 6; ++i) log.AddColumn(std::string(kEtaNames[i]));
  const int c_q = log.AddColumn("qw");
  log.AddColumn("qx");
  log.AddColumn("qy");
  log.AddColumn("qz");
  const int c_nu = log.AddColumn("u");
  for (int i = 1; i < 6; ++i) log.AddColumn(std::string(kNuNames[i]));
  const int c_tau = log.AddColumn("tau.X");
  for (int i = 1; i < 6; ++i) log.AddColumn("tau." + std::string(kTauNames[i]));
  log.Reserve(r.rows);

  Eigen::VectorXd x(kStateSize), k1(kStateSize), k2(kStateSize), k3(kStateSize), k4(kStateSize), tmp(kStateSize);
  x.segment<3>(kP) = r.p0;
  x.segment<4>(kQ) << r.q0.w(), r.q0.x(), r.q0.y(), r.q0.z();
  x.segment<6>(kNu) = r.nu0;

  std::size_t k = 0;  // current recorded interval, read by f
  auto f = [&](double t, const Eigen::VectorXd& xs, Eigen::VectorXd* xd) {
    dynamics(t, xs, ForceAt(r, opt, k, t), xd);
  };
  sim::StateBounds bounds;
  bounds.max_speed = opt.max_speed;
  bounds.max_angular_rate = opt.max_angular_rate;

  const auto& tt = *r.t;
  out->status = sim::RunStatus::kReachedEnd;
  out->reason.clear();
  for (k = 0; k < r.rows; ++k) {
    const double t = tt[k];
    // ---- divergence (the row is not logged) ----
    switch (sim::CheckStateBounds(x, r.p0, bounds)) {
      case sim::BoundViolation::kNone:
      case sim::BoundViolation::kDistance:  // no distance bound
        break;
      case sim::BoundViolation::kNotFinite:
        out->status = sim::RunStatus::kDiverged;
        out->reason = "replayed state became NaN/Inf at t = " + FormatNumber(t, 6) + " s";
        break;
      case sim::BoundViolation::kSpeed:
        out->status = sim::RunStatus::kDiverged;
        out->reason = "replayed linear speed exceeded max_speed = " + FormatNumber(opt.max_speed, 6) +
                      " m/s at t = " + FormatNumber(t, 6) + " s";
        break;
      case sim::BoundViolation::kAngularRate:
        out->status = sim::RunStatus::kDiverged;
        out->reason = "replayed angular rate exceeded max_angular_rate = " + FormatNumber(opt.max_angular_rate, 6) +
                      " rad/s at t = " + FormatNumber(t, 6) + " s";
        break;
    }
    if (out->diverged()) break;
    // ---- log ----
    const Quaternion q = Quaternion(x[kQ], x[kQ + 1], x[kQ + 2], x[kQ + 3]).normalized();
    const Vector3 rpy = math::EulerFromRotation(q.toRotationMatrix());
    const Vector6 nu = x.segment<6>(kNu);
    const Vector6 u = ForceAt(r, opt, k, t);
    const std::size_t row = log.AppendRow();
    log.Set(row, c_t, t);
    for (int i = 0; i < 3; ++i) {
      log.Set(row, c_eta + i, x[kP + i]);
      log.Set(row, c_eta + 3 + i, rpy[i]);
    }
    log.Set(row, c_q, q.w());
    log.Set(row, c_q + 1, q.x());
    log.Set(row, c_q + 2, q.y());
    log.Set(row, c_q + 3, q.z());
    for (int i = 0; i < 6; ++i) {
      log.Set(row, c_nu + i, nu[i]);
      log.Set(row, c_tau + i, u[i]);
    }
    out->t_end = t;
    if (!blocked.empty()) {
      out->status = sim::RunStatus::kDiverged;
      out->reason = blocked;
      break;
    }
    if (k + 1 == r.rows) break;
    // ---- integrate [t_k, t_k+1] ----
    const double h = (tt[k + 1] - t) / static_cast<double>(opt.substeps);
    for (int j = 0; j < opt.substeps; ++j) {
      sim::Rk4Step(f, t + static_cast<double>(j) * h, h, &x, &k1, &k2, &k3, &k4, &tmp);
      sim::RenormalizeQuaternion(&x);
    }
  }
}

/// Replays on the simulator's own plant (sim::Plant): `vehicle`, a generalized-force actuation on
/// every DOF without limits and still water without disturbances. The recorded force (applied
/// plus disturbance) is the actuation's command, set at every RK4 stage since it is a function of t.
void ReplayOnPlant(std::shared_ptr<const model::VehicleModel> vehicle, const Recording& rec, const ReplayOptions& opt,
                   ReplayResult* out) {
  actuation::GeneralizedForceParams gp;
  gp.tau_min = Vector6::Constant(-std::numeric_limits<double>::infinity());
  gp.tau_max = Vector6::Constant(std::numeric_limits<double>::infinity());
  const sim::Plant plant(std::move(vehicle), std::make_shared<const actuation::GeneralizedForceActuation>(gp),
                         std::make_shared<const environment::Environment>());
  const std::unique_ptr<actuation::ActuationState> act = plant.actuation().CreateState();
  const environment::EnvironmentState env = plant.environment().CreateState(0);
  auto dynamics = [&](double t, const Eigen::VectorXd& x, const Vector6& u, Eigen::VectorXd* xdot) {
    plant.actuation().SetCommand(t, u, x.segment<6>(sim::kStateVelocity), act.get());
    plant.Derivative(t, x, *act, env, xdot);
  };
  Integrate(dynamics, rec, opt, "", out);
}

void CheckFinite(const model::Se3RigidBodyParams& p) {
  bool ok = p.M.allFinite() && std::isfinite(p.g) && p.b.allFinite();
  for (const auto& D : p.D) ok = ok && D.allFinite();
  if (!ok) throw Error("open-loop replay: the model parameters (M, D_i, g, b) must be finite");
}

}  // namespace

// ---------------------------------------------------------------- estimates from a log

LoggedEstimate EstimateFromLog(const sim::Log& log, double t, model::Se3ParamModel model, const std::string& prefix) {
  const std::string who = "cross-validation: parameter estimate";
  const auto& names = model::ThetaNames(model);
  const int n = model::ThetaSize(model);
  std::vector<const std::vector<double>*> cols(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const std::string name = prefix + names[i];
    const int c = log.index(name);
    if (c < 0) {
      throw Error(who + ": the adaptive run's log has no column '" + name + "' (a " + std::to_string(n) +
                  "-parameter estimate is read from the columns " + prefix + "<name>, names of model::ThetaNames; "
                  "was the run's controller an se3_ambc with this model?)");
    }
    cols[i] = &log.column(c);
  }
  const auto& tc = Need(log, "t", who, "time");
  if (tc.empty()) throw Error(who + ": the adaptive run's log has no rows");
  for (std::size_t k = 1; k < tc.size(); ++k) {
    if (!(tc[k] >= tc[k - 1])) {
      throw Error(who + ": the adaptive run's time column t is not non-decreasing at row " + std::to_string(k));
    }
  }
  if (!std::isfinite(t)) throw Error(who + ": the requested time must be finite");
  const double tol = 1e-9 * std::max(1.0, std::abs(t));
  if (t < tc.front() - tol || t > tc.back() + tol) {
    throw Error(who + ": t = " + FormatNumber(t, 6) + " s is outside the adaptive run's log [" +
                FormatNumber(tc.front(), 6) + ", " + FormatNumber(tc.back(), 6) + "] s");
  }
  // Last row with t_row <= t + tol (the time column of a simulator log is increasing).
  const auto it = std::upper_bound(tc.begin(), tc.end(), t + tol);
  const std::size_t row = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - tc.begin()) - 1));
  LoggedEstimate e;
  e.t = tc[row];
  e.row = row;
  e.theta.resize(n);
  for (int i = 0; i < n; ++i) {
    e.theta[i] = (*cols[i])[row];
    if (!std::isfinite(e.theta[i])) {
      throw Error(who + ": " + prefix + names[i] + " is not finite at t = " + FormatNumber(e.t, 6) + " s (row " +
                  std::to_string(row) + ")");
    }
  }
  return e;
}

model::Se3RigidBodyParams ModelFromLog(const sim::Log& log, double t, model::Se3ParamModel model,
                                       const std::string& prefix) {
  const LoggedEstimate e = EstimateFromLog(log, t, model, prefix);
  if (model == model::Se3ParamModel::kUncoupled16) return model::FromTheta16(model::Theta16(e.theta));
  return model::FromTheta241(model::Theta241(e.theta));
}

model::Se3ParamModel DetectParamModel(const sim::Log& log, const std::string& prefix) {
  auto count = [&](model::Se3ParamModel m) {
    int c = 0;
    for (const auto& name : model::ThetaNames(m)) c += log.has(prefix + name) ? 1 : 0;
    return c;
  };
  const int n241 = count(model::Se3ParamModel::kCoupled241);
  if (n241 == model::kTheta241Size) return model::Se3ParamModel::kCoupled241;
  const int n16 = count(model::Se3ParamModel::kUncoupled16);
  if (n16 == model::kTheta16Size) return model::Se3ParamModel::kUncoupled16;
  throw Error("cross-validation: the log holds neither a complete 16-parameter (" + std::to_string(n16) +
              " of 16 columns) nor a complete 241-parameter estimate (" + std::to_string(n241) +
              " of 241 columns) under the prefix '" + prefix + "'");
}

// ---------------------------------------------------------------- replay

ReplayResult ReplayOpenLoop(const model::Se3RigidBodyParams& p, const sim::Log& recorded, const ReplayOptions& opt) {
  CheckFinite(p);
  const Recording rec = ReadRecording(recorded, opt);
  ReplayResult out;
  // Prefer the simulator's own physics; fall back to eq. (1) itself for parameters the core model
  // refuses (docs/estimation.md §3).
  std::shared_ptr<const model::VehicleModel> core;
  try {
    const model::VehicleParams vp = model::ToVehicleParams(p);
    const auto issues = model::CheckVehicleParams(vp);
    if (issues.empty()) {
      core = std::make_shared<const model::VehicleModel>(vp);
    } else {
      for (const auto& i : issues) out.model_issues.push_back(i.key + ": " + i.message);
    }
  } catch (const Error& e) {
    out.model_issues.emplace_back(e.what());
  }
  if (core) {
    out.physics = ReplayPhysics::kCoreVehicleModel;
    ReplayOnPlant(std::move(core), rec, opt, &out);
    return out;
  }
  out.physics = ReplayPhysics::kEquation1;
  const Eigen::FullPivLU<Matrix6> lu(p.M);
  std::string blocked;
  Matrix6 M_inv = Matrix6::Zero();
  if (lu.isInvertible()) {
    M_inv = lu.inverse();
  } else {
    blocked = "the mass matrix M is singular (rank " + std::to_string(lu.rank()) +
              " of 6): eq. (1) defines no acceleration";
  }
  // Eq. (1) itself, with the kinematics of sim::Plant::Derivative (no locked DOFs).
  auto dynamics = [&](double, const Eigen::VectorXd& x, const Vector6& u, Eigen::VectorXd* xdot) {
    const Quaternion q = Quaternion(x[kQ], x[kQ + 1], x[kQ + 2], x[kQ + 3]).normalized();
    const Matrix3 R = q.toRotationMatrix();
    const Vector6 nu = x.segment<6>(kNu);
    xdot->segment<3>(kP) = R * nu.head<3>();
    xdot->segment<4>(kQ) = math::QuaternionRate(q, nu.tail<3>());
    xdot->segment<6>(kNu) = M_inv * (model::Se3RigidBodyForce(p, R, nu) + u);
  };
  Integrate(dynamics, rec, opt, blocked, &out);
  return out;
}

ReplayResult ReplayOpenLoop(const model::VehicleModel& vehicle, const sim::Log& recorded, const ReplayOptions& opt) {
  if (vehicle.locked().count() > 0) {
    throw Error("open-loop replay: vehicle '" + vehicle.params().name +
                "' has locked DOFs; the replay integrates the free 6-DOF body of eq. (1)");
  }
  const Recording rec = ReadRecording(recorded, opt);
  ReplayResult out;
  out.physics = ReplayPhysics::kCoreVehicleModel;
  ReplayOnPlant(std::make_shared<const model::VehicleModel>(vehicle), rec, opt, &out);
  return out;
}

// ---------------------------------------------------------------- cross-validation

namespace {

metrics::StateMae NaNMae() {
  metrics::StateMae m;
  m.mae.fill(kNaN);
  return m;
}

void Score(const ReplayResult& rep, const sim::Log& recorded, const CrossValidationOptions& opt,
           CrossValidationEntry* e) {
  e->status = rep.status;
  e->reason = rep.reason;
  e->t_end = rep.t_end;
  e->physics = rep.physics;
  e->model_issues = rep.model_issues;
  e->mae = NaNMae();
  e->mae_replayed = NaNMae();
  // Part of the window the replay covered.
  const auto& t = rep.log.column("t");
  const double from = opt.window.t_from, to = std::min(opt.window.t_to, rep.t_end);
  std::size_t inside = 0;
  for (double tk : t) inside += (tk >= from && tk <= to) ? 1 : 0;
  if (inside >= 2) {
    e->mae_replayed = metrics::ModelMatchMae(rep.log, recorded, metrics::TimeWindow::Between(std::max(from, t.front()), to));
  }
  if (!rep.diverged()) e->mae = e->mae_replayed;
}

}  // namespace

CrossValidationEntry CrossValidateModel(const model::Se3RigidBodyParams& model, const sim::Log& recorded,
                                        const CrossValidationOptions& opt) {
  (void)metrics::SelectWindow(recorded, opt.window);  // throws for a window that selects nothing
  CrossValidationEntry e;
  e.t_requested = kNaN;
  e.t_estimate = kNaN;
  e.params = model;
  ReplayResult rep = ReplayOpenLoop(model, recorded, opt.replay);
  Score(rep, recorded, opt, &e);
  if (opt.keep_replays) e.replay = std::move(rep.log);
  return e;
}

CrossValidationResult CrossValidate(const sim::Log& adaptive_run, const std::vector<double>& times,
                                    const sim::Log& recorded, const CrossValidationOptions& opt) {
  if (times.empty()) throw Error("cross-validation: give at least one estimate time");
  (void)metrics::SelectWindow(recorded, opt.window);
  // Read every estimate first, so that a bad time fails before any replay runs.
  std::vector<LoggedEstimate> estimates;
  estimates.reserve(times.size());
  for (double t : times) estimates.push_back(EstimateFromLog(adaptive_run, t, opt.model, opt.prefix));
  CrossValidationResult out;
  out.entries.reserve(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    CrossValidationEntry e;
    e.t_requested = times[i];
    e.t_estimate = estimates[i].t;
    e.theta = estimates[i].theta;
    e.params = opt.model == model::Se3ParamModel::kUncoupled16
                   ? model::FromTheta16(model::Theta16(e.theta))
                   : model::FromTheta241(model::Theta241(e.theta));
    ReplayResult rep = ReplayOpenLoop(e.params, recorded, opt.replay);
    Score(rep, recorded, opt, &e);
    if (opt.keep_replays) e.replay = std::move(rep.log);
    out.entries.push_back(std::move(e));
  }
  return out;
}

}  // namespace uvtrack::estimation
