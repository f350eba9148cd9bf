#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "study/study_internal.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/metrics/metrics.hpp"
#include "uvtrack/output/csv.hpp"
#include "uvtrack/output/staging.hpp"

namespace uvtrack::study::internal {

namespace fs = std::filesystem;

scenario::Scenario LoadStudyScenario(const std::string& study, const std::string& file,
                                     const std::vector<std::string>& sets) {
  std::string tried;
  for (const auto& d : scenario::DataSearchPath()) {
    const fs::path p = d / "scenarios" / "studies" / study / file;
    if (fs::exists(p)) return scenario::Scenario::Load(p, sets);
    tried += (tried.empty() ? "" : ", ") + p.string();
  }
  throw Error("study " + study + ": scenario file " + file + " not found (looked in: " + tried +
              "); set UVTRACK_DATA_DIR to the folder that holds scenarios/");
}

std::size_t CaseRuns::index(const std::string& controller) const {
  for (std::size_t i = 0; i < summaries.size(); ++i) {
    if (summaries[i].controller == controller) return i;
  }
  throw Error("internal: case " + name + " has no controller " + controller);
}

namespace {

output::Json SummaryJson(const scenario::RunSummary& r) {
  output::Json m = output::Json::Object();
  for (const auto& x : r.metrics) {
    output::Json e = output::Json::Object();
    e.Set("value", x.value);
    e.Set("unit", x.unit);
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

}  // namespace

sim::RunResult SimulateOnly(const scenario::Scenario& s, std::size_t i) {
  const scenario::RunSetup setup = s.Build(i);
  return setup.simulator->Run(setup.initial_state, setup.seed);
}

CaseRuns RunCase(const StudyContext& ctx, const std::string& case_name, const scenario::Scenario& s) {
  CaseRuns c;
  c.name = case_name;
  const fs::path dir = ctx.dir / "runs" / case_name;
  fs::create_directories(dir);
  output::WriteTextFile(dir / "resolved_scenario.yaml", s.ResolvedYaml());
  for (std::size_t i = 0; i < s.num_controllers(); ++i) {
    const scenario::RunSetup setup = s.Build(i);
    if (ctx.options->progress) {
      *ctx.options->progress << "  " << ctx.study << ": " << case_name << " / " << setup.controller_name << "\n"
                             << std::flush;
    }
    sim::RunResult r = setup.simulator->Run(setup.initial_state, setup.seed);
    scenario::RunSummary sum;
    sum.controller = setup.controller_name;
    sum.controller_type = setup.controller_type;
    sum.status = r.status;
    sum.reason = r.reason;
    sum.t_end = r.t_end;
    sum.steps = r.steps;
    if (r.log.rows() >= 2) {
      try {
        sum.metrics = scenario::ScenarioMetrics(s, r.log);
      } catch (const Error&) {
        if (r.status == sim::RunStatus::kReachedEnd) throw;
      }
    }
    const fs::path rd = dir / sum.controller;
    fs::create_directories(rd);
    output::WriteLogCsv(r.log, rd / "log.csv");
    output::WriteTextFile(rd / "metrics.json", SummaryJson(sum).Dump(2) + "\n");
    c.summaries.push_back(std::move(sum));
    c.results.push_back(std::move(r));
  }
  return c;
}

std::vector<std::string> CaseFigures(const StudyContext& ctx, const CaseRuns& c, const std::vector<output::Figure>& figures,
                                     const std::vector<output::TelemetryPlot>& telemetry, const std::string& title) {
  std::vector<std::string> pngs;
  if (!ctx.options->plots) return pngs;
  if (!output::GnuplotAvailable()) {
    if (ctx.options->warnings) *ctx.options->warnings << "warning: gnuplot not found on PATH; figures skipped (run `make deps`)\n";
    return pngs;
  }
  std::vector<output::PlotSeries> series;
  for (std::size_t i = 0; i < c.summaries.size(); ++i) series.push_back({c.summaries[i].controller, &c.results[i].log});
  output::PlotOptions po;
  po.title = title;
  po.figures = figures;
  const fs::path dir = ctx.dir / "figures" / c.name;
  std::vector<fs::path> files;
  try {
    if (!figures.empty()) {
      const auto f = output::WritePlots(series, dir, po);
      files.insert(files.end(), f.begin(), f.end());
    }
    for (const auto& t : telemetry) {
      const auto f = output::WriteTelemetryPlot(series, dir, t, po);
      files.insert(files.end(), f.begin(), f.end());
    }
  } catch (const Error& e) {
    if (ctx.options->warnings) *ctx.options->warnings << "warning: figures of " << c.name << " incomplete: " << e.what() << "\n";
  }
  for (const auto& f : files) {
    if (f.extension() == ".png") pngs.push_back(f.lexically_relative(ctx.dir).generic_string());
  }
  return pngs;
}

double LargestRebound(const sim::Log& log, const std::string& column) {
  const auto& e = log.column(column);
  if (e.empty() || !(std::abs(e[0]) > 0.0)) return std::nan("");
  double running_min = std::abs(e[0]);
  double worst = 0.0;
  for (double v : e) {
    if (!std::isfinite(v)) return std::nan("");  // a NaN sample makes the measure undefined
    const double a = std::abs(v);
    running_min = std::min(running_min, a);
    worst = std::max(worst, a - running_min);
  }
  return worst / std::abs(e[0]);
}

double ColumnMean(const sim::Log& log, const std::string& column, double t_from, double t_to) {
  const metrics::SampleRange r = metrics::SelectWindow(log, metrics::TimeWindow::Between(t_from, t_to));
  const auto& t = log.column("t");
  const auto& x = log.column(column);
  if (r.size() < 2) return x[r.begin];
  const std::span<const double> ts(t.data() + r.begin, r.size()), xs(x.data() + r.begin, r.size());
  return metrics::TrapezoidIntegral(ts, xs) / (ts.back() - ts.front());
}

double ColumnMaxAbs(const sim::Log& log, const std::string& column, double t_from, double t_to) {
  const metrics::SampleRange r = metrics::SelectWindow(log, metrics::TimeWindow::Between(t_from, t_to));
  const auto& x = log.column(column);
  double m = 0.0;
  for (std::size_t k = r.begin; k < r.end; ++k) {
    if (std::isnan(x[k])) return std::nan("");
    m = std::max(m, std::abs(x[k]));
  }
  return m;
}

std::string Num(double v, int digits) {
  if (std::isnan(v)) return "n/a";
  std::ostringstream os;
  os << std::setprecision(digits) << v;
  return os.str();
}

std::string FigureLines(const std::vector<std::string>& pngs) {
  std::string s;
  for (const auto& p : pngs) s += "![" + fs::path(p).stem().string() + "](" + p + ")\n";
  return s;
}

}  // namespace uvtrack::study::internal
