// Running a scenario and writing its outputs (used by the CLI; usable from any program).
//
// Outputs are staged in a sibling folder and moved into place only when complete, so a failed
// run never leaves a half-written result folder. A diverged run is a result: its log up to the
// divergence, its status and metrics are written.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "uvtrack/metrics/metrics.hpp"
#include "uvtrack/output/json.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::scenario {

struct RunOutputOptions {
  bool plots = true;               ///< write PNG/SVG plots (skipped with a warning if gnuplot is missing)
  std::ostream* progress = nullptr;  ///< progress lines for runs that take more than ~2 s (null: quiet)
  std::ostream* warnings = nullptr;  ///< warnings (e.g. gnuplot missing)
};

struct RunSummary {
  std::string controller;
  std::string controller_type;
  sim::RunStatus status = sim::RunStatus::kReachedEnd;
  std::string reason;
  double t_end = 0.0;
  std::size_t steps = 0;
  double wall_seconds = 0.0;
  double peak_rss_mib = 0.0;  ///< peak resident memory of the process after the run (run, compare)
  metrics::MetricSet metrics;
  /// The scheduled faults' onsets and ends (docs/faults.md), in time order.
  struct Event {
    double t = 0.0;
    std::string event;   ///< "onset" or "end"
    int fault = 0;       ///< index in the scenario's `faults` list
    std::string type;    ///< the fault's type (stuck, effectiveness, ...)
    std::string target;  ///< actuator or sensor group
    std::string description;
  };
  std::vector<Event> events;
};

/// Peak resident memory of this process so far (getrusage), MiB; NaN when unavailable.
double PeakRssMib();

/// Simulates controller i of the scenario (no files written).
sim::RunResult Simulate(const Scenario& s, std::size_t i, std::ostream* progress = nullptr);

/// Standard metrics of a run with the scenario's metric window.
metrics::MetricSet ScenarioMetrics(const Scenario& s, const sim::Log& log);

/// Summary of a finished run of `setup`: status, steps, and the scenario's metrics (absent when a
/// diverged run ended before the metric window).
RunSummary Summarize(const Scenario& s, const RunSetup& setup, const sim::RunResult& r, double wall_seconds);

/// A run's metrics.json document (controller, type, status, reason, t_end, steps, metrics, and
/// `events` when the scenario schedules faults).
output::Json RunSummaryJson(const RunSummary& r);

/// `uvtrack run`: one controller; writes out_dir/{log.csv, metrics.json, resolved_scenario.yaml, plots/}.
/// The log is streamed to log.csv while the run goes (memory bounded whatever the duration;
/// docs/outputs.md, "Long runs"), as in CompareAndWrite.
RunSummary RunAndWrite(const Scenario& s, std::size_t i, const std::filesystem::path& out_dir,
                       const RunOutputOptions& opt);

/// `uvtrack compare`: every controller on identical conditions; writes out_dir/{resolved_scenario.yaml,
/// metrics.json, metrics.md, <controller>/log.csv, <controller>/metrics.json, plots/ (overlays)}.
std::vector<RunSummary> CompareAndWrite(const Scenario& s, const std::filesystem::path& out_dir,
                                        const RunOutputOptions& opt);

/// The metrics table of a comparison as aligned text (rows = metrics, columns = controllers).
std::string MetricsTable(const std::vector<RunSummary>& runs, bool markdown);

}  // namespace uvtrack::scenario
