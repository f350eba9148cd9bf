#include "study/study_internal.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

#include "uvtrack/common/cancel.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/output/csv.hpp"
#include "uvtrack/output/progress.hpp"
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


void CountRuns(const CaseRuns& c, StudyContent* out) {
  out->runs += c.results.size();
  for (const auto& r : c.results) out->diverged_runs += r.status != sim::RunStatus::kReachedEnd ? 1 : 0;
}

namespace {

/// The study-wide part of a run's progress line: "run 13 of 54 (2 failed so far, 1 min 05 s, 35 % of
/// the simulated time done, ETA 2 min 10 s)". The ETA assumes the remaining simulated seconds go at
/// the rate of those done so far (none before the first run ends: "ETA ?").
std::string StudyProgressText(const StudyProgress& p) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - p.start).count();
  std::string s = "run " + std::to_string(p.runs);
  if (p.planned_runs > 0) s += " of " + std::to_string(p.planned_runs);
  s += " (" + std::to_string(p.failed) + " failed so far, " + output::DurationText(wall);
  if (p.planned_simulated_s > 0.0) {
    const double done = std::min(1.0, p.simulated_s / p.planned_simulated_s);
    s += ", " + std::to_string(static_cast<int>(std::floor(100.0 * done))) + " % of the simulated time done, " +
         output::EtaText(std::max(0.0, p.planned_simulated_s - p.simulated_s),
                         wall > 0.0 && p.simulated_s > 0.0 ? p.simulated_s / wall : 0.0);
  }
  return s + ")";
}

/// One run of a study: the progress line before it ("  STUDY: run 13 of 54 (...): LABEL"), the
/// simulation's own progress when it takes more than 2 s, and the count after it.
sim::RunResult CountedRun(const StudyContext& ctx, const scenario::RunSetup& setup, const std::string& label) {
  std::ostream* os = ctx.options != nullptr ? ctx.options->progress : nullptr;
  StudyProgress* p = ctx.progress;
  const double duration = setup.simulator->config().duration;
  if (p != nullptr) ++p->runs;
  if (os != nullptr) {
    *os << "  " << ctx.study << ": ";
    if (p != nullptr) *os << StudyProgressText(*p) << ": ";
    *os << label << "\n" << std::flush;
  }
  sim::RunResult r =
      setup.simulator->Run(setup.initial_state, setup.seed, output::SimulationProgress(os, label, duration));
  if (p != nullptr) {
    p->simulated_s += duration;
    if (r.status != sim::RunStatus::kReachedEnd) ++p->failed;
  }
  return r;
}

}  // namespace

sim::RunResult SimulateOnly(const StudyContext& ctx, const scenario::Scenario& s, std::size_t i) {
  const scenario::RunSetup setup = s.Build(i);
  return CountedRun(ctx, setup, s.name() + " / " + setup.controller_name);
}

CaseRuns RunCase(const StudyContext& ctx, const std::string& case_name, const scenario::Scenario& s,
                 bool write_logs) {
  CaseRuns c;
  c.name = case_name;
  const fs::path dir = ctx.dir / "runs" / case_name;
  fs::create_directories(dir);
  output::WriteTextFile(dir / "resolved_scenario.yaml", s.ResolvedYaml());
  for (std::size_t i = 0; i < s.num_controllers(); ++i) {
    const scenario::RunSetup setup = s.Build(i);
    sim::RunResult r = CountedRun(ctx, setup, case_name + " / " + setup.controller_name);
    if (CancelRequested()) throw Interrupted(CancelSignal());  // Ctrl-C: no analysis, nothing committed
    scenario::RunSummary sum = scenario::Summarize(s, setup, r, 0.0);
    const fs::path rd = dir / sum.controller;
    fs::create_directories(rd);
    if (write_logs) output::WriteLogCsv(r.log, rd / "log.csv");
    output::WriteTextFile(rd / "metrics.json", scenario::RunSummaryJson(sum).Dump(2) + "\n");
    c.summaries.push_back(std::move(sum));
    c.results.push_back(std::move(r));
  }
  return c;
}

std::vector<std::string> SeriesFigures(const StudyContext& ctx, const std::string& folder,
                                       const std::vector<output::PlotSeries>& series,
                                       const std::vector<output::Figure>& figures,
                                       const std::vector<output::TelemetryPlot>& telemetry, const std::string& title) {
  std::vector<std::string> pngs;
  if (!ctx.options->plots) return pngs;
  if (!output::GnuplotAvailable()) {
    if (ctx.options->warnings) *ctx.options->warnings << "warning: gnuplot not found on PATH; figures skipped (run `make deps`)\n";
    return pngs;
  }
  output::PlotOptions po;
  po.title = title;
  po.figures = figures;
  const fs::path dir = ctx.dir / "figures" / folder;
  // The logs and numbers stay valid when gnuplot cannot draw one figure: warn and go on.
  const auto keep = [&](const std::vector<fs::path>& files) {
    for (const auto& f : files) {
      if (f.extension() == ".png") pngs.push_back(f.lexically_relative(ctx.dir).generic_string());
    }
  };
  const auto warn = [&](const std::string& what, const Error& e) {
    if (ctx.options->warnings) *ctx.options->warnings << "warning: figure " << folder << "/" << what << ": " << e.what() << "\n";
  };
  if (!figures.empty()) {
    try {
      keep(output::WritePlots(series, dir, po));
    } catch (const WriteError&) {
      throw;  // the results could not be written: fatal
    } catch (const Error& e) {
      warn("standard figures", e);
    }
  }
  for (const auto& t : telemetry) {
    try {
      keep(output::WriteTelemetryPlot(series, dir, t, po));
    } catch (const WriteError&) {
      throw;
    } catch (const Error& e) {
      warn(t.name, e);
    }
  }
  return pngs;
}

std::vector<std::string> CaseFigures(const StudyContext& ctx, const CaseRuns& c, const std::vector<output::Figure>& figures,
                                     const std::vector<output::TelemetryPlot>& telemetry, const std::string& title) {
  std::vector<output::PlotSeries> series;
  for (std::size_t i = 0; i < c.summaries.size(); ++i) series.push_back({c.summaries[i].controller, &c.results[i].log});
  return SeriesFigures(ctx, c.name, series, figures, telemetry, title);
}

output::Json ReadingsJson(const std::vector<ReadingResult>& readings) {
  output::Json a = output::Json::Array();
  for (const auto& r : readings) {
    output::Json j = output::Json::Object();
    j.Set("name", r.name);
    output::Json v = output::Json::Object();
    for (const auto& [what, value] : r.values) v.Set(what, value);
    j.Set("values", v);
    output::Json cs = output::Json::Array();
    for (const auto& c : r.checks) {
      output::Json x = output::Json::Object();
      x.Set("name", c.name);
      x.Set("ours", c.ours);
      x.Set("pass", c.pass);
      if (!c.note.empty()) x.Set("note", c.note);
      cs.Push(x);
    }
    j.Set("checks", cs);
    a.Push(j);
  }
  return a;
}

std::string ReadingsMarkdown(const std::vector<ReadingResult>& readings) {
  if (readings.empty()) return "";
  const ReadingResult& def = readings.front();
  for (const auto& r : readings) {
    if (r.checks.size() != def.checks.size() || r.values.size() != def.values.size()) {
      throw Error("internal: reading " + r.name + " has other checks or values than " + def.name);
    }
    for (std::size_t k = 0; k < r.checks.size(); ++k) {
      if (r.checks[k].name != def.checks[k].name) throw Error("internal: reading " + r.name + ": check order differs");
    }
  }
  std::ostringstream md;
  md << "| reading |";
  for (const auto& v : def.values) md << " " << v.first << " |";
  for (const auto& c : def.checks) md << " `" << c.name << "` |";
  md << "\n|---|";
  for (std::size_t k = 0; k < def.values.size() + def.checks.size(); ++k) md << "---|";
  md << "\n";
  for (const auto& r : readings) {
    md << "| `" << r.name << "` |";
    for (const auto& v : r.values) md << " " << v.second << " |";
    for (const auto& c : r.checks) md << " " << Num(c.ours, 3) << " " << (c.pass ? "pass" : "**FAIL**") << " |";
    md << "\n";
  }
  md << "\n";
  bool any = false;
  for (std::size_t k = 0; k < def.checks.size(); ++k) {
    std::string differ;
    for (std::size_t i = 1; i < readings.size(); ++i) {
      if (readings[i].checks[k].pass != def.checks[k].pass) differ += (differ.empty() ? "`" : ", `") + readings[i].name + "`";
    }
    if (differ.empty()) continue;
    any = true;
    md << "- `" << def.checks[k].name << "` " << (def.checks[k].pass ? "passes" : "fails") << " under `" << def.name
       << "` and " << (def.checks[k].pass ? "fails" : "passes") << " under " << differ << ".\n";
  }
  if (!any) md << "No check outcome depends on the reading.\n";
  return md.str();
}

std::string FigureLines(const std::vector<std::string>& pngs) {
  std::string s;
  for (const auto& p : pngs) s += "![" + fs::path(p).stem().string() + "](" + p + ")\n";
  return s;
}

}  // namespace uvtrack::study::internal
