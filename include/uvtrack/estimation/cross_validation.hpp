// Cross-validation of identified plant models (seed paper 000, §III-B "Experimental Testing
// Methodology" and §III-D "Two-Step AMBC Parameter Cross-Validation", Fig. 5). docs/estimation.md.
//
// An adaptive controller (control::Se3AdaptiveController) logs its estimate theta_hat(t) as
// telemetry (log columns "tel.theta.<name>", model::ThetaNames). The estimate at a chosen time
// (the paper: 250 s, 1000 s, 5000 s of adaptation) defines a plant model (1). That model is
// forward-simulated OPEN LOOP, from the initial state of a DIFFERENT recorded run, driven by the
// generalized force recorded in that run; the simulated roll, pitch, linear and angular velocity
// are compared with the recorded ones by their mean absolute error (metrics::ModelMatchMae).
// This is meaningful because plants of the form (1) are open-loop stable in nu (drag) and, with a
// CG-CB separation, in roll and pitch (buoyancy moment b), so the replay does not drift in those
// eight states when the model is right.
//
// Everything here is setup or post-processing (not a control step): it allocates, and throws
// uvtrack::Error for misuse (missing columns, times outside a log, bad options). A model that makes
// the replay blow up is an OUTCOME, not misuse: the replay stops, reports `diverged` with a reason
// and keeps the rows it computed.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "uvtrack/metrics/metrics.hpp"
#include "uvtrack/model/se3_rigid_body.hpp"
#include "uvtrack/model/vehicle_model.hpp"
#include "uvtrack/sim/log.hpp"
#include "uvtrack/sim/simulator.hpp"

namespace uvtrack::estimation {

// ---------------------------------------------------------------------------------------------
// Parameter estimates from an adaptive run's log.

/// Column prefix of the estimate when an Se3AdaptiveController is the run's controller: the
/// simulator names telemetry "tel.<name>" and the controller names its estimate "theta.<name>".
/// A controller nested in a cascade adds its own prefix (e.g. "tel.inner.theta.").
inline constexpr const char* kThetaColumnPrefix = "tel.theta.";

/// One logged estimate.
struct LoggedEstimate {
  double t = 0.0;          ///< time of the log row used, s (<= the requested time)
  std::size_t row = 0;     ///< its index
  Eigen::VectorXd theta;   ///< size ThetaSize(model), layout of model/se3_rigid_body.hpp, paper signs
};

/// The estimate logged at time t: the last row with t_row <= t (a requested time within
/// 1e-9 max(1, |t|) of a row's time selects that row). Columns prefix + ThetaNames(model).
/// Throws uvtrack::Error when the log has no `t` column or no rows, when a theta column is missing
/// (the message names it and the prefix), when t is not finite or lies outside [t_first, t_last],
/// or when the selected row holds a non-finite estimate.
LoggedEstimate EstimateFromLog(const sim::Log& adaptive_run, double t, model::Se3ParamModel model,
                               const std::string& prefix = kThetaColumnPrefix);

/// The plant model (1) of EstimateFromLog(...): FromTheta16 or FromTheta241. No physical
/// validation (an AMBC estimate may have negative masses, seed 000 Fig. 2; that is what a replay
/// reveals).
model::Se3RigidBodyParams ModelFromLog(const sim::Log& adaptive_run, double t, model::Se3ParamModel model,
                                       const std::string& prefix = kThetaColumnPrefix);

/// The model (16 or 241 parameters) whose columns the log holds completely; 241 when both are.
/// Throws uvtrack::Error when neither set is complete (the message counts what was found).
model::Se3ParamModel DetectParamModel(const sim::Log& adaptive_run, const std::string& prefix = kThetaColumnPrefix);

// ---------------------------------------------------------------------------------------------
// Open-loop replay.

/// How a recorded force sample is held between two log rows t_k < t_k+1.
enum class ForceHold {
  kZeroOrder,  ///< u(t) = u_k on [t_k, t_k+1): what a sampled controller applies
  kLinear,     ///< u(t) = u_k + (t - t_k)/(t_k+1 - t_k) (u_k+1 - u_k): for a continuous signal
};

struct ReplayOptions {
  /// RK4 steps per recorded interval [t_k, t_k+1] (>= 1). Steps never straddle a log row, so the
  /// zero-order-held force is constant within every RK4 step (RK4 keeps its order).
  int substeps = 1;
  /// Hold of the applied generalized force, columns tau.X..N. Zero-order by default: the
  /// simulator (and a digital controller) holds the command over the control period, so with
  /// log period = control period the replay sees exactly the applied force.
  ForceHold control_hold = ForceHold::kZeroOrder;
  /// Hold of the disturbance, columns tau_d.X..N (used when the log has them and
  /// include_disturbance is set). Linear by default: environment disturbances are continuous
  /// functions of time; the linear hold errs by <= max|u''| h^2 / 8, the zero-order one by
  /// ~ max|u'| h / 2 (a delay of h/2). docs/estimation.md §3.
  ForceHold disturbance_hold = ForceHold::kLinear;
  bool include_disturbance = true;
  /// Eq. (1) has no current. A recorded log whose current.n/e/d columns are not all zero is
  /// refused unless this is set (then the replay runs in still water).
  bool ignore_current = false;
  /// Divergence bounds (as sim::SimulationConfig): leaving them stops the replay with `diverged`.
  double max_speed = 50.0;         ///< |(u, v, w)|, m/s
  double max_angular_rate = 50.0;  ///< |(p, q, r)|, rad/s
};

/// Which implementation of the dynamics drove a replay.
enum class ReplayPhysics {
  /// model::VehicleModel::Acceleration, the simulator's own physics (a physical model).
  kCoreVehicleModel,
  /// Eq. (1) evaluated directly: M^-1 (model::Se3RigidBodyForce + u) with a pivoted-LU inverse of M.
  /// Used when the core model refuses the parameters (M not positive definite, a non-dissipative
  /// D_i, W = B + g <= 0): a non-physical estimate is still replayed so its failure is measured.
  kEquation1,
};

struct ReplayResult {
  sim::RunStatus status = sim::RunStatus::kReachedEnd;  ///< kReachedEnd or kDiverged
  std::string reason;          ///< why the replay diverged (empty otherwise)
  double t_end = 0.0;          ///< time of the last logged row, s
  ReplayPhysics physics = ReplayPhysics::kCoreVehicleModel;
  /// Why the core VehicleModel refused the parameters (physics == kEquation1); empty otherwise.
  std::vector<std::string> model_issues;
  /// One row per recorded row up to t_end (the same times): t, x y z phi theta psi, qw qx qy qz,
  /// u v w p q r and tau.X..N = the total generalized force u(t_k) that drove the replay.
  sim::Log log;
  bool diverged() const { return status == sim::RunStatus::kDiverged; }
};

/// Replays model (1) open loop: initial pose (x y z and qw..qz, or phi theta psi when the log has
/// no quaternion) and body velocity (u..r) from the first recorded row, driven by
///   u(t) = tau(t) + tau_d(t)  (columns tau.X..N and, when present, tau_d.X..N),
/// each held between rows as `options` say, RK4 with `substeps` steps per recorded interval, the
/// quaternion re-normalised after each step (as sim::Simulator does). The physics is the core
/// VehicleModel of model::ToVehicleParams(model) when CheckVehicleParams accepts it, else eq. (1)
/// directly (ReplayPhysics). Throws uvtrack::Error for bad input only: missing columns, fewer
/// than two rows, a non-finite or non-increasing time column, non-finite initial state or force
/// samples, a non-zero current without ignore_current, substeps < 1, non-positive bounds, or
/// non-finite parameters. A singular M or a state leaving the bounds gives status kDiverged.
ReplayResult ReplayOpenLoop(const model::Se3RigidBodyParams& model, const sim::Log& recorded,
                            const ReplayOptions& options = {});

/// The same with any core vehicle (e.g. the plant that produced the recording, or a vehicle
/// file): VehicleModel::Acceleration with zero current. Throws uvtrack::Error, besides the cases
/// above, when the vehicle has locked DOFs (the replay integrates the free 6-DOF body of (1)).
ReplayResult ReplayOpenLoop(const model::VehicleModel& vehicle, const sim::Log& recorded,
                            const ReplayOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Cross-validation (§III-B).

struct CrossValidationOptions {
  model::Se3ParamModel model = model::Se3ParamModel::kUncoupled16;
  std::string prefix = kThetaColumnPrefix;  ///< theta column prefix in the adaptive run's log
  ReplayOptions replay;
  /// Rows of the replay the MAE is taken over (default: the whole recording).
  metrics::TimeWindow window;
  bool keep_replays = false;  ///< keep each replay's log in CrossValidationEntry::replay
};

/// The outcome of one model.
struct CrossValidationEntry {
  double t_requested = 0.0;  ///< s; NaN for a model given directly (CrossValidateModel)
  double t_estimate = 0.0;   ///< time of the log row the estimate came from, s; NaN likewise
  Eigen::VectorXd theta;     ///< the parameter vector used (empty for CrossValidateModel)
  model::Se3RigidBodyParams params;
  sim::RunStatus status = sim::RunStatus::kReachedEnd;
  std::string reason;
  double t_end = 0.0;        ///< last replayed time, s
  ReplayPhysics physics = ReplayPhysics::kCoreVehicleModel;
  std::vector<std::string> model_issues;
  /// MAE over `window` (metrics::ModelMatchMae; order StateMae::kStates = phi theta u v w p q r;
  /// rad, m/s, rad/s). All NaN when the replay diverged: a model that cannot reproduce the
  /// whole recording has no MAE comparable with the others (see mae_replayed).
  metrics::StateMae mae;
  /// MAE over the part of `window` the replay covered (equal to `mae` for a complete replay;
  /// up to the divergence otherwise). NaN when fewer than two replayed rows lie in the window.
  metrics::StateMae mae_replayed;
  sim::Log replay;           ///< only with keep_replays
  bool diverged() const { return status == sim::RunStatus::kDiverged; }
};

struct CrossValidationResult {
  std::vector<CrossValidationEntry> entries;  ///< in the order of the requested times
};

/// For each time in `times`: ModelFromLog(adaptive_run, t, options.model, options.prefix),
/// ReplayOpenLoop on `recorded`, MAE against `recorded`. Throws uvtrack::Error when `times` is
/// empty, for the errors of EstimateFromLog / ReplayOpenLoop, and when `window` selects no row of
/// `recorded`; never for a diverging replay.
CrossValidationResult CrossValidate(const sim::Log& adaptive_run, const std::vector<double>& times,
                                    const sim::Log& recorded, const CrossValidationOptions& options = {});

/// One given model (e.g. a nominal or a published parameter set) against `recorded`; the
/// options' model and prefix are unused.
CrossValidationEntry CrossValidateModel(const model::Se3RigidBodyParams& model, const sim::Log& recorded,
                                        const CrossValidationOptions& options = {});

}  // namespace uvtrack::estimation
