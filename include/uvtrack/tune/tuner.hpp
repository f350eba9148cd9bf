// Gain tuning (`uvtrack tune`, docs/tuning.md): numeric scenario fields — any controller's gains,
// or anything else a VectorArchive selects — chosen to minimise an objective built from the
// standard metrics, by NLopt's SLSQP (gradients by finite differences, evaluated in parallel) or
// its derivative-free COBYLA / BOBYQA. Seed paper 002 (Tabatabaee-Nasab & Moosavian, "Tracking
// Control of Underwater Vehicles Based on Adaptive Nonlinear Robust Inner/Outer Loop Approach",
// AUT J. Mech. Eng. 8(1) (2024) 53-66, doi:10.22060/ajme.2024.22757.6072) tunes its outer PID by SQP
// this way; the tool is general.
//
// Two layers:
//   Minimize  bound-constrained minimisation of a batch objective (several points per call, so
//             the finite-difference points of a gradient run at once); the parameters are scaled
//             to [0, 1] inside their bounds for the optimiser;
//   Tune      the objective of a scenario: the spec with the parameters written in (VectorArchive),
//             validated and run for `seeds` realisations, metrics over the scenario's metric
//             window, J = mean over realisations of sum_k w_k metric_k.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "uvtrack/common/types.hpp"
#include "uvtrack/metrics/metrics.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/scenario/vector_archive.hpp"

namespace uvtrack::tune {

enum class Method {
  kSlsqp,   ///< NLOPT_LD_SLSQP, forward-difference gradients
  kCobyla,  ///< NLOPT_LN_COBYLA
  kBobyqa,  ///< NLOPT_LN_BOBYQA
};
std::string_view ToString(Method m);
/// "slsqp", "cobyla", "bobyqa"; throws uvtrack::Error listing them otherwise.
Method ParseMethod(std::string_view name);

/// f at every point of the batch, in order. Must not throw for a bad point: return a penalty.
using BatchObjective = std::function<std::vector<double>(const std::vector<Eigen::VectorXd>& points)>;

/// One call of the optimiser's objective (SLSQP: value and gradient; the others: value).
struct IterationRecord {
  int iteration = 0;      ///< 1, 2, ...
  int evaluations = 0;    ///< objective evaluations so far (finite-difference points included)
  double f = 0.0;         ///< objective at x
  double best = 0.0;      ///< lowest f so far
  Eigen::VectorXd x;      ///< the point, in the parameters' own units
  /// Evaluations so far whose objective was a penalty (a realisation not valid, diverged or with
  /// a non-finite term). Counted by tune::Tune, in the records it passes on and in its history;
  /// Minimize alone, which cannot tell a penalty from a value, leaves it 0.
  int infeasible = 0;
};

struct MinimizeOptions {
  Method method = Method::kSlsqp;
  int max_iterations = 50;   ///< optimiser objective calls (NLopt maxeval)
  double ftol_rel = 1e-5;    ///< NLopt ftol_rel
  double xtol_rel = 1e-5;    ///< NLopt xtol_rel, on the scaled parameters
  /// Forward-difference step on the scaled parameters (a fraction of each bound range); a point
  /// at its upper bound steps backwards.
  double fd_step = 1e-4;
  /// Called after every iteration; returning false stops the optimisation.
  std::function<bool(const IterationRecord&)> on_iteration;
};

struct MinimizeResult {
  Eigen::VectorXd x;      ///< the best point found
  double f = 0.0;
  int iterations = 0;
  int evaluations = 0;
  std::string stop_reason;  ///< NLopt's return code in words, or "stopped by the caller"
  bool stopped = false;     ///< on_iteration returned false
  std::vector<IterationRecord> history;
};

/// Minimises f over lower <= x <= upper (finite, lower < upper) from x0 (inside the bounds).
/// Throws uvtrack::Error for bad bounds or x0, or when NLopt fails to start.
MinimizeResult Minimize(const BatchObjective& f, const Eigen::VectorXd& x0, const Eigen::VectorXd& lower,
                        const Eigen::VectorXd& upper, const MinimizeOptions& options);

// ---------------------------------------------------------------------------------------------
// Scenario tuning.

struct ObjectiveTerm {
  std::string metric;   ///< a standard metric name (docs/metrics.md), e.g. pos_rmse, x_itae, effort
  double weight = 1.0;  ///< finite, != 0
};
/// "pos_rmse=1,effort=1e-6" -> terms; a term without "=w" has weight 1. Throws uvtrack::Error.
std::vector<ObjectiveTerm> ParseObjective(std::string_view text);
/// "controllers[0].kp=0:200,controllers[0].kd[2]=1:50" -> fields with bounds (required). Throws.
std::vector<scenario::VectorArchive::Field> ParseParameters(std::string_view text);

struct TuneOptions {
  std::size_t controller = 0;                          ///< index into the scenario's controllers
  std::vector<scenario::VectorArchive::Field> params;  ///< with finite bounds
  std::vector<ObjectiveTerm> objective = {{"pos_rmse", 1.0}};
  int seeds = 1;         ///< realisations per evaluation: run seeds spec.seed + 0 .. seeds - 1
  unsigned threads = 0;  ///< worker threads for a batch; 0: std::thread::hardware_concurrency()
  MinimizeOptions minimize;
};

/// One evaluation of the scenario objective.
struct Evaluation {
  double objective = 0.0;  ///< J, or the penalty when not feasible
  bool feasible = true;    ///< every realisation valid, reached its end, every term finite
  std::string problem;     ///< why not feasible
};

struct TuneResult {
  std::vector<std::string> names;  ///< the selected fields' key paths
  Eigen::VectorXd lower, upper, x0, x;
  Evaluation initial, tuned;
  MinimizeResult run;
  scenario::ScenarioSpec tuned_spec;    ///< the input spec with the tuned values
  metrics::MetricSet initial_metrics;   ///< standard metrics of the scenario's own seed, initial values
  metrics::MetricSet tuned_metrics;     ///< the same with the tuned values
  double penalty = 0.0;                 ///< the penalty scale used for infeasible points
  unsigned threads = 1;
};

/// Evaluates the objective of `spec` with the given values written into the selected fields.
Evaluation EvaluateScenario(const scenario::ScenarioSpec& spec, const scenario::VectorArchive& archive,
                            const Eigen::VectorXd& x, const TuneOptions& options, double penalty);

/// Tunes. Throws uvtrack::Error (the CLI's exit 2) for bad options — unknown or non-numeric
/// parameter paths, missing or bad bounds, an initial value outside its bounds, an unknown metric
/// — and when the initial point itself is not feasible (a run that does not reach its end);
/// throws uvtrack::Interrupted when cancellation was requested (common/cancel.hpp).
TuneResult Tune(const scenario::ScenarioSpec& spec, const TuneOptions& options);

}  // namespace uvtrack::tune
