#include "uvtrack/scenario/runner.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/output/csv.hpp"
#include "uvtrack/output/json.hpp"
#include "uvtrack/output/plots.hpp"
#include "uvtrack/output/staging.hpp"
#include "uvtrack/output/table.hpp"

namespace uvtrack::scenario {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

/// Prints progress only once a run has taken more than 2 s, then about once per second.
sim::ProgressFn MakeProgress(std::ostream* os, const std::string& label) {
  if (!os) return {};
  auto start = std::make_shared<Clock::time_point>(Clock::now());
  auto last = std::make_shared<Clock::time_point>(*start);
  return [os, label, start, last](double fraction) {
    const auto now = Clock::now();
    const double since_start = std::chrono::duration<double>(now - *start).count();
    const double since_last = std::chrono::duration<double>(now - *last).count();
    if (since_start < 2.0 || (since_last < 1.0 && fraction < 1.0)) return;
    *last = now;
    *os << "  " << label << ": " << std::fixed << std::setprecision(0) << fraction * 100.0 << " % ("
        << std::setprecision(1) << since_start << " s)\n"
        << std::flush;
  };
}

void WriteText(const fs::path& p, const std::string& text) { output::WriteTextFile(p, text); }

}  // namespace

output::Json RunSummaryJson(const RunSummary& r) {
  output::Json m = output::Json::Object();
  for (const auto& x : r.metrics) {
    output::Json e = output::Json::Object();
    e.Set("value", x.value);
    e.Set("unit", x.unit);
    e.Set("description", x.description);
    if (!x.deterministic) e.Set("deterministic", false);
    m.Set(x.name, e);
  }
  output::Json j = output::Json::Object();
  j.Set("controller", r.controller);
  j.Set("type", r.controller_type);
  j.Set("status", std::string(sim::ToString(r.status)));
  if (!r.reason.empty()) j.Set("reason", r.reason);
  j.Set("t_end", r.t_end);
  j.Set("steps", static_cast<unsigned long long>(r.steps));
  j.Set("metrics", m);
  return j;
}

namespace {

void MaybePlot(const Scenario& s, const std::vector<output::PlotSeries>& series, const fs::path& dir,
               const std::string& title, const RunOutputOptions& opt) {
  if (!opt.plots) return;
  if (!output::GnuplotAvailable()) {
    if (opt.warnings) *opt.warnings << "warning: gnuplot not found on PATH; plots skipped (run `make deps`)\n";
    return;
  }
  output::PlotOptions po;
  po.title = title;
  // The control-input panels show the actuation's limits; the time series mark the metric window.
  const Vector6 lo = s.plant().actuation().tau_min(), hi = s.plant().actuation().tau_max();
  for (int i = 0; i < 6; ++i) {
    po.tau_min[static_cast<std::size_t>(i)] = lo[i];
    po.tau_max[static_cast<std::size_t>(i)] = hi[i];
  }
  const MetricWindow w = s.metric_window();
  if (w.t_from) po.window_from = *w.t_from;
  if (w.t_to) po.window_to = *w.t_to;
  try {
    output::WritePlots(series, dir, po);
  } catch (const WriteError&) {
    throw;  // the results could not be written: fatal (docs/outputs.md, "Output integrity")
  } catch (const Error& e) {
    // The log and metrics stay valid; a figure gnuplot cannot draw is reported, not fatal.
    if (opt.warnings) *opt.warnings << "warning: plots incomplete: " << e.what() << "\n";
  }
}

}  // namespace

namespace {
sim::RunResult SimulateSetup(const RunSetup& setup, std::ostream* progress) {
  return setup.simulator->Run(setup.initial_state, setup.seed, MakeProgress(progress, setup.controller_name));
}
}  // namespace

sim::RunResult Simulate(const Scenario& s, std::size_t i, std::ostream* progress) {
  return SimulateSetup(s.Build(i), progress);
}

metrics::MetricSet ScenarioMetrics(const Scenario& s, const sim::Log& log) {
  metrics::MetricOptions mo;
  const MetricWindow w = s.metric_window();
  if (w.t_from) mo.window.t_from = *w.t_from;
  if (w.t_to) mo.window.t_to = *w.t_to;
  mo.settling_band = w.settling_band;
  return metrics::ComputeStandardMetrics(log, mo);
}

RunSummary Summarize(const Scenario& s, const RunSetup& setup, const sim::RunResult& r, double wall) {
  RunSummary sum;
  sum.controller = setup.controller_name;
  sum.controller_type = setup.controller_type;
  sum.status = r.status;
  sum.reason = r.reason;
  sum.t_end = r.t_end;
  sum.steps = r.steps;
  sum.wall_seconds = wall;
  if (r.log.rows() >= 2) {
    try {
      sum.metrics = ScenarioMetrics(s, r.log);
    } catch (const Error&) {
      // A diverged run may end before the metric window starts: metrics are then absent.
      if (r.status == sim::RunStatus::kReachedEnd) throw;
    }
  }
  return sum;
}

namespace {

RunSummary RunOne(const Scenario& s, std::size_t i, const RunOutputOptions& opt, sim::RunResult* result) {
  const RunSetup setup = s.Build(i);
  const auto t0 = Clock::now();
  *result = SimulateSetup(setup, opt.progress);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  return Summarize(s, setup, *result, wall);
}

}  // namespace

RunSummary RunAndWrite(const Scenario& s, std::size_t i, const fs::path& out_dir, const RunOutputOptions& opt) {
  output::StagedDirectory stage(out_dir, "resolved_scenario.yaml");
  sim::RunResult result;
  RunSummary sum = RunOne(s, i, opt, &result);
  output::WriteLogCsv(result.log, stage.dir() / "log.csv");
  WriteText(stage.dir() / "metrics.json", RunSummaryJson(sum).Dump(2) + "\n");
  WriteText(stage.dir() / "resolved_scenario.yaml", s.ResolvedYaml());
  MaybePlot(s, {{sum.controller, &result.log}}, stage.dir() / "plots", s.name() + " / " + sum.controller, opt);
  stage.Commit();
  return sum;
}

std::vector<RunSummary> CompareAndWrite(const Scenario& s, const fs::path& out_dir, const RunOutputOptions& opt) {
  output::StagedDirectory stage(out_dir, "resolved_scenario.yaml");
  std::vector<sim::RunResult> results(s.num_controllers());
  std::vector<RunSummary> sums;
  for (std::size_t i = 0; i < s.num_controllers(); ++i) {
    sums.push_back(RunOne(s, i, opt, &results[i]));
    const fs::path d = stage.dir() / sums.back().controller;
    fs::create_directories(d);
    output::WriteLogCsv(results[i].log, d / "log.csv");
    WriteText(d / "metrics.json", RunSummaryJson(sums.back()).Dump(2) + "\n");
  }
  output::Json all = output::Json::Object();
  all.Set("scenario", s.name());
  output::Json runs = output::Json::Array();
  for (const auto& r : sums) runs.Push(RunSummaryJson(r));
  all.Set("runs", runs);
  WriteText(stage.dir() / "metrics.json", all.Dump(2) + "\n");
  WriteText(stage.dir() / "metrics.md", "# " + s.name() + "\n\n" + MetricsTable(sums, true));
  WriteText(stage.dir() / "resolved_scenario.yaml", s.ResolvedYaml());
  std::vector<output::PlotSeries> series;
  for (std::size_t i = 0; i < sums.size(); ++i) series.push_back({sums[i].controller, &results[i].log});
  MaybePlot(s, series, stage.dir() / "plots", s.name(), opt);
  stage.Commit();
  return sums;
}

std::string MetricsTable(const std::vector<RunSummary>& runs, bool markdown) {
  // Rows: status then every metric name seen (in first-seen order).
  std::vector<std::string> names;
  std::vector<std::string> units;
  for (const auto& r : runs) {
    for (const auto& m : r.metrics) {
      if (std::find(names.begin(), names.end(), m.name) == names.end()) {
        names.push_back(m.name);
        units.push_back(m.unit);
      }
    }
  }
  std::vector<std::string> header = {"metric", "unit"};
  for (const auto& r : runs) header.push_back(r.controller);
  output::TextTable table(header);
  std::vector<std::string> status = {"status", ""};
  for (const auto& r : runs) status.push_back(std::string(sim::ToString(r.status)));
  table.AddRow(status);
  for (std::size_t k = 0; k < names.size(); ++k) {
    std::vector<std::string> row = {names[k], units[k]};
    for (const auto& r : runs) {
      const metrics::Metric* m = r.metrics.Find(names[k]);
      row.push_back(m ? FormatNumberOr(m->value, 4, "n/a") : "-");
    }
    table.AddRow(row);
  }
  return markdown ? table.AlignedMarkdown() : table.Text();
}

}  // namespace uvtrack::scenario
