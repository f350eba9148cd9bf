#include "uvtrack/scenario/runner.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/metrics/path_metrics.hpp"
#include "uvtrack/output/csv.hpp"
#include "uvtrack/output/html_report.hpp"
#include "uvtrack/output/json.hpp"
#include "uvtrack/output/plot_thinning.hpp"
#include "uvtrack/output/plots.hpp"
#include "uvtrack/output/progress.hpp"
#include "uvtrack/output/staging.hpp"
#include "uvtrack/output/table.hpp"

namespace uvtrack::scenario {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

/// output::SimulationProgress for a run of `setup`: silent for runs shorter than 2 s.
sim::ProgressFn MakeProgress(std::ostream* os, const RunSetup& setup) {
  return output::SimulationProgress(os, setup.controller_name, setup.simulator->config().duration);
}

void WriteText(const fs::path& p, const std::string& text) { output::WriteTextFile(p, text); }

/// events.csv of a run (docs/faults.md §4): one row per fault onset or end.
std::string EventsCsv(const RunSummary& r) {
  std::ostringstream os;
  os.precision(17);
  os << "t,event,fault,type,target,description\n";
  for (const auto& e : r.events) {
    os << e.t << ',' << e.event << ',' << e.fault << ',' << e.type << ',' << e.target << ",\"" << e.description
       << "\"\n";
  }
  return os.str();
}

/// A scenario with faults writes events.csv beside each run's metrics.json (also when the run
/// ended before the first onset: the file then has its header only).
void MaybeWriteEvents(const Scenario& s, const RunSummary& r, const fs::path& dir) {
  if (!s.spec().simulation.faults.empty()) WriteText(dir / "events.csv", EventsCsv(r));
}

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
  if (!r.events.empty()) {
    output::Json ev = output::Json::Array();
    for (const auto& e : r.events) {
      output::Json x = output::Json::Object();
      x.Set("t", e.t);
      x.Set("event", e.event);
      x.Set("fault", static_cast<long long>(e.fault));
      x.Set("type", e.type);
      x.Set("target", e.target);
      x.Set("description", e.description);
      ev.Push(x);
    }
    j.Set("events", ev);
  }
  // Machine- and load-dependent, like the compute_ns metrics.
  output::Json res = output::Json::Object();
  res.Set("wall_s", r.wall_seconds);
  res.Set("peak_rss_mib", r.peak_rss_mib);
  j.Set("resources", res);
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
  // The actuators figure: each input channel's box (u_min, u_max of the constraint export).
  const auto& act = s.plant().actuation();
  const auto& c = act.constraints();
  for (int i = 0; i < c.num_inputs(); ++i) {
    po.channel_limits.push_back({act.channel_names()[static_cast<std::size_t>(i)], c.u_min[i], c.u_max[i]});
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
  return setup.simulator->Run(setup.initial_state, setup.seed, MakeProgress(progress, setup));
}
}  // namespace

sim::RunResult Simulate(const Scenario& s, std::size_t i, std::ostream* progress) {
  return SimulateSetup(s.Build(i), progress);
}

namespace {
metrics::MetricOptions ScenarioMetricOptions(const Scenario& s) {
  metrics::MetricOptions mo;
  const MetricWindow w = s.metric_window();
  if (w.t_from) mo.window.t_from = *w.t_from;
  if (w.t_to) mo.window.t_to = *w.t_to;
  mo.settling_band = w.settling_band;
  return mo;
}

/// The path metrics' options of a guidance scenario (docs/metrics.md "Path-following metrics").
metrics::PathMetricOptions ScenarioPathOptions(const Scenario& s) {
  metrics::PathMetricOptions po;
  po.window = ScenarioMetricOptions(s).window;
  po.speed = s.reference().guidance()->spec().speed;
  return po;
}

/// The standard set followed by the path metrics when the reference is a guidance.
metrics::MetricSet WithPathMetrics(const Scenario& s, metrics::MetricSet m, const metrics::MetricSet& path) {
  if (s.reference().guidance()) m.metrics.insert(m.metrics.end(), path.metrics.begin(), path.metrics.end());
  return m;
}
}  // namespace

metrics::MetricSet ScenarioMetrics(const Scenario& s, const sim::Log& log) {
  metrics::MetricSet m = metrics::ComputeStandardMetrics(log, ScenarioMetricOptions(s));
  if (const reference::Guidance* g = s.reference().guidance()) {
    m = WithPathMetrics(s, std::move(m), metrics::ComputePathMetrics(log, g->waypoints(), ScenarioPathOptions(s)));
  }
  return m;
}

namespace {

/// Everything of a summary but the metrics.
RunSummary SummaryOf(const RunSetup& setup, const sim::RunResult& r, double wall) {
  RunSummary sum;
  sum.controller = setup.controller_name;
  sum.controller_type = setup.controller_type;
  sum.status = r.status;
  sum.reason = r.reason;
  sum.t_end = r.t_end;
  sum.steps = r.steps;
  sum.wall_seconds = wall;
  const auto& faults = setup.simulator->faults().faults();
  for (const sim::FaultEvent& e : r.events) {
    const sim::Fault& f = faults.at(static_cast<std::size_t>(e.fault));
    sum.events.push_back({e.t, e.onset ? "onset" : "end", e.fault, std::string(EnumName(f.type)), f.target_name,
                          f.Describe()});
  }
  return sum;
}

/// compute()'s metrics; a run that did not reach its end may stop before the metric window
/// starts, so its metric errors mean "no metrics" (those of a complete run are rethrown).
template <class F>
metrics::MetricSet MetricsOfRun(sim::RunStatus status, const F& compute) {
  try {
    return compute();
  } catch (const Error&) {
    if (status == sim::RunStatus::kReachedEnd) throw;
    return {};
  }
}

}  // namespace

RunSummary Summarize(const Scenario& s, const RunSetup& setup, const sim::RunResult& r, double wall) {
  RunSummary sum = SummaryOf(setup, r, wall);
  if (r.log.rows() >= 2) sum.metrics = MetricsOfRun(r.status, [&] { return ScenarioMetrics(s, r.log); });
  return sum;
}

double PeakRssMib() {
  struct rusage u {};
  if (getrusage(RUSAGE_SELF, &u) != 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

namespace {

/// Where a streamed run's rows go (docs/outputs.md, "Long runs"): log.csv, the streaming
/// metrics, the thinned plot log. The rows are never all in memory.
class RunOutputSink final : public sim::LogSink {
 public:
  RunOutputSink(const Scenario& s, fs::path csv, fs::path out_dir, std::size_t max_rows, double log_period,
                std::size_t plot_points)
      : scenario_(s),
        options_(ScenarioMetricOptions(s)),
        csv_path_(std::move(csv)),
        out_dir_(std::move(out_dir)),
        max_rows_(max_rows),
        log_period_(log_period),
        thinner_(max_rows, plot_points) {}

  bool Consume(const sim::Log& rows) override {
    try {
      if (!csv_) {
        csv_ = std::make_unique<output::LogCsvWriter>(rows, csv_path_);
        try {
          metrics_ = std::make_unique<metrics::StandardMetricsAccumulator>(rows.names(), options_, kExactPercentile);
          if (const reference::Guidance* g = scenario_.reference().guidance()) {
            path_ = std::make_unique<metrics::PathMetricsAccumulator>(rows.names(), g->waypoints(),
                                                                       ScenarioPathOptions(scenario_));
          }
        } catch (const Error&) {
          metrics_error_ = std::current_exception();
        }
      }
      csv_->Append(rows);
      if (first_chunk_) {
        first_chunk_ = false;
        CheckDiskSpace(rows.rows());
      }
      thinner_.Add(rows);
      if (metrics_ && !metrics_error_) {
        try {
          metrics_->Add(rows);
          if (path_) path_->Add(rows);
        } catch (const Error&) {
          metrics_error_ = std::current_exception();
        }
      }
      return true;
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
  }

  /// After the run: rethrows a write error, completes log.csv (a run that logged no row still
  /// gets the header) and returns the metrics (absent when a run that did not reach its end
  /// stopped before the metric window).
  metrics::MetricSet Finish(const sim::RunResult& r) {
    if (error_) std::rethrow_exception(error_);
    if (!csv_) csv_ = std::make_unique<output::LogCsvWriter>(r.log, csv_path_);
    csv_->Close();
    return MetricsOfRun(r.status, [&]() -> metrics::MetricSet {
      if (metrics_error_) std::rethrow_exception(metrics_error_);
      if (!metrics_ || metrics_->rows_seen() < 2) return {};
      return WithPathMetrics(scenario_, metrics_->Finish(), path_ ? path_->Finish() : metrics::MetricSet{});
    });
  }
  sim::Log TakePlotLog() { return thinner_.Finish(); }

 private:
  // Exact compute_ns percentile up to 2^20 samples (8 MiB), a histogram beyond.
  static constexpr std::size_t kExactPercentile = std::size_t{1} << 20;

  /// The first chunk's bytes per row times the rows still to come, against the free space.
  void CheckDiskSpace(std::size_t rows) {
    if (rows == 0 || max_rows_ <= rows) return;
    std::error_code ec;
    const fs::space_info sp = fs::space(csv_path_.parent_path(), ec);
    if (ec) return;
    const double per_row = static_cast<double>(csv_->bytes_buffered()) / static_cast<double>(rows);
    const double need = per_row * static_cast<double>(max_rows_ - rows);
    if (need <= static_cast<double>(sp.available)) return;
    throw Error("log.csv would need about " + FormatNumber(need / 1e9, 3) + " GB more (" +
                std::to_string(max_rows_) + " rows of about " + std::to_string(std::lround(per_row)) + " bytes) but " +
                FormatNumber(static_cast<double>(sp.available) / 1e9, 3) + " GB are free where --out " +
                out_dir_.string() + " is: raise simulation.log_period (now " +
                (log_period_ > 0.0 ? FormatNumber(log_period_, 6) + " s" : std::string("every control step")) +
                ") or shorten simulation.duration, or write the results to a larger disk");
  }

  const Scenario& scenario_;
  metrics::MetricOptions options_;
  fs::path csv_path_;
  fs::path out_dir_;
  std::size_t max_rows_;
  double log_period_;
  output::StreamingPlotThinner thinner_;
  std::unique_ptr<output::LogCsvWriter> csv_;
  std::unique_ptr<metrics::StandardMetricsAccumulator> metrics_;
  std::unique_ptr<metrics::PathMetricsAccumulator> path_;
  std::exception_ptr error_, metrics_error_;
  bool first_chunk_ = true;
};

/// Runs controller i streaming its log into `dir`/log.csv; *plot_log receives the thinned log.
RunSummary RunOne(const Scenario& s, std::size_t i, const RunOutputOptions& opt, const fs::path& dir,
                  const fs::path& out_dir, sim::Log* plot_log) {
  const RunSetup setup = s.Build(i);
  const sim::Simulator& sim = *setup.simulator;
  RunOutputSink sink(s, dir / "log.csv", out_dir, sim.max_log_rows(), sim.config().log_period, output::PlotOptions{}.max_points);
  sim::RunResult result;
  const auto t0 = Clock::now();
  sim.RunStreaming(setup.initial_state, setup.seed, &sink, &result, MakeProgress(opt.progress, setup));
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  RunSummary sum = SummaryOf(setup, result, wall);
  sum.metrics = sink.Finish(result);
  sum.peak_rss_mib = PeakRssMib();
  *plot_log = sink.TakePlotLog();
  return sum;
}

/// compare's report.html (docs/reports.md): metrics.md's table with the status row coloured, a
/// line per run, the figures of plots/ inlined. Written into the staging folder before it is committed.
void WriteCompareHtml(const Scenario& s, const std::vector<RunSummary>& sums, const fs::path& dir,
                      const std::string& metrics_table, bool plots) {
  std::ostringstream md;
  md << "# Compare `" << s.name() << "`\n\n"
     << "`uvtrack compare`: " << sums.size() << " controllers on identical conditions (the same plant, reference, "
     << "environment and seed); `resolved_scenario.yaml` is the scenario as run. The status row is green for a run "
     << "that reached its end, red otherwise.\n\n"
     << metrics_table << "\n## Runs\n\n";
  for (const auto& r : sums) {
    md << "- [" << r.controller << "](" << r.controller << "/) (`" << r.controller_type << "`): "
       << sim::ToString(r.status);
    if (!r.reason.empty()) md << " — " << r.reason;
    md << ", t_end " << FormatNumber(r.t_end, 6) << " s, [log.csv](" << r.controller << "/log.csv), [metrics.json]("
       << r.controller << "/metrics.json)\n";
  }
  output::HtmlReportOptions html;
  html.title = "uvtrack compare " + s.name();
  html.render.base_dir = dir;
  html.render.cell_class = [](const output::HtmlCell& c) {
    if (c.row != "status" || c.column == "metric" || c.column == "unit") return std::string();
    return std::string(c.text == "reached_end" ? "pass" : "fail");
  };
  html.figure_dirs = {"plots"};
  html.plots = plots;
  html.source_name = "metrics.md";
  output::WriteHtmlReport(dir / "report.html", md.str(), html);
}

}  // namespace

RunSummary RunAndWrite(const Scenario& s, std::size_t i, const fs::path& out_dir, const RunOutputOptions& opt) {
  output::StagedDirectory stage(out_dir, "resolved_scenario.yaml");
  if (opt.plots) output::PrefetchGnuplotCheck();  // answered while the run simulates
  sim::Log plot_log;
  RunSummary sum = RunOne(s, i, opt, stage.dir(), out_dir, &plot_log);
  WriteText(stage.dir() / "metrics.json", RunSummaryJson(sum).Dump(2) + "\n");
  MaybeWriteEvents(s, sum, stage.dir());
  WriteText(stage.dir() / "resolved_scenario.yaml", s.ResolvedYaml());
  MaybePlot(s, {{sum.controller, &plot_log}}, stage.dir() / "plots", s.name() + " / " + sum.controller, opt);
  stage.Commit();
  return sum;
}

std::vector<RunSummary> CompareAndWrite(const Scenario& s, const fs::path& out_dir, const RunOutputOptions& opt) {
  output::StagedDirectory stage(out_dir, "resolved_scenario.yaml");
  if (opt.plots) output::PrefetchGnuplotCheck();  // answered while the runs simulate
  std::vector<sim::Log> plot_logs(s.num_controllers());
  std::vector<RunSummary> sums;
  for (std::size_t i = 0; i < s.num_controllers(); ++i) {
    const fs::path d = stage.dir() / s.controller_name(i);
    fs::create_directories(d);
    sums.push_back(RunOne(s, i, opt, d, out_dir, &plot_logs[i]));
    WriteText(d / "metrics.json", RunSummaryJson(sums.back()).Dump(2) + "\n");
    MaybeWriteEvents(s, sums.back(), d);
  }
  output::Json all = output::Json::Object();
  all.Set("scenario", s.name());
  output::Json runs = output::Json::Array();
  for (const auto& r : sums) runs.Push(RunSummaryJson(r));
  all.Set("runs", runs);
  WriteText(stage.dir() / "metrics.json", all.Dump(2) + "\n");
  const std::string metrics_table = MetricsTable(sums, true);
  WriteText(stage.dir() / "metrics.md", "# " + s.name() + "\n\n" + metrics_table);
  WriteText(stage.dir() / "resolved_scenario.yaml", s.ResolvedYaml());
  std::vector<output::PlotSeries> series;
  for (std::size_t i = 0; i < sums.size(); ++i) series.push_back({sums[i].controller, &plot_logs[i]});
  MaybePlot(s, series, stage.dir() / "plots", s.name(), opt);
  WriteCompareHtml(s, sums, stage.dir(), metrics_table, opt.plots);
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
