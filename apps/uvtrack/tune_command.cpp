// `uvtrack tune` (docs/tuning.md): the command-line face of tune::Tune.
#include "tune_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/common/text_file.hpp"
#include "uvtrack/output/json.hpp"
#include "uvtrack/output/plots.hpp"
#include "uvtrack/output/progress.hpp"
#include "uvtrack/output/staging.hpp"
#include "uvtrack/output/table.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/tune/tuner.hpp"

namespace uvtrack::cli {

namespace fs = std::filesystem;

namespace {

output::Json MetricsJson(const metrics::MetricSet& m) {
  output::Json j = output::Json::Object();
  for (const auto& x : m) j.Set(x.name, x.value);
  return j;
}

output::Json VectorJson(const Eigen::VectorXd& v) {
  output::Json j = output::Json::Array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.Push(v[i]);
  return j;
}

std::string HistoryCsv(const tune::TuneResult& r) {
  std::string s = "iteration,evaluations,objective,best";
  for (const auto& n : r.names) s += ",\"" + n + "\"";
  s += "\n";
  // (appends one piece at a time: GCC 12 warns falsely (-Wrestrict) on "," + std::string temporaries)
  for (const auto& h : r.run.history) {
    s.append(std::to_string(h.iteration)).append(",").append(std::to_string(h.evaluations));
    s.append(",").append(FormatNumber(h.f, 17)).append(",").append(FormatNumber(h.best, 17));
    for (Eigen::Index i = 0; i < h.x.size(); ++i) s.append(",").append(FormatNumber(h.x[i], 17));
    s.append("\n");
  }
  return s;
}

std::string ReportMarkdown(const TuneCommand& c, const tune::TuneResult& r, double wall) {
  std::ostringstream os;
  os << "# Tuning of " << c.controller_name << " in " << c.scenario_file << "\n\n";
  os << "Method " << tune::ToString(c.options.minimize.method) << ", objective " << c.objective_text << " (mean over "
     << c.options.seeds << " realisation(s)), " << r.run.iterations << " iterations, " << r.run.evaluations
     << " evaluations, " << r.threads << " thread(s), " << FormatNumber(wall, 3) << " s. Stop: " << r.run.stop_reason
     << ".\n\n";
  os << "Objective: initial " << FormatNumber(r.initial.objective, 6) << ", tuned " << FormatNumber(r.tuned.objective, 6);
  if (!r.tuned.feasible) os << " (NOT feasible: " << r.tuned.problem << ")";
  os << ".\n\n## Parameters\n\n";
  output::TextTable p({"parameter", "lower", "upper", "initial", "tuned"});
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    p.AddRow({r.names[i], FormatNumber(r.lower[k], 6), FormatNumber(r.upper[k], 6), FormatNumber(r.x0[k], 6),
              FormatNumber(r.x[k], 6)});
  }
  os << p.AlignedMarkdown() << "\n## Metrics of the scenario's own seed\n\n";
  output::TextTable m({"metric", "unit", "initial", "tuned"});
  for (const auto& x : r.initial_metrics) {
    const metrics::Metric* t = r.tuned_metrics.Find(x.name);
    m.AddRow({x.name, x.unit, FormatNumberOr(x.value, 4, "n/a"), t ? FormatNumberOr(t->value, 4, "n/a") : "-"});
  }
  os << m.AlignedMarkdown();
  return os.str();
}

}  // namespace

int RunTuneCommand(TuneCommand c, bool quiet, bool plots) {
  const auto t0 = std::chrono::steady_clock::now();
  output::StagedDirectory::CheckDestination(c.out_dir, "tune.json");
  c.options.objective = tune::ParseObjective(c.objective_text);
  c.options.params = tune::ParseParameters(c.params_text);
  const scenario::Scenario s = scenario::Scenario::Load(c.scenario_file, c.sets);
  for (const auto& w : s.warnings()) std::cerr << "warning: " << w << "\n";
  c.options.controller = ControllerIndex(s, c.controller_name, c.scenario_file);
  c.controller_name = s.controller_name(c.options.controller);
  // One line per iteration (rewritten in place on a terminal): the optimiser's budget is
  // --max-iterations objective calls, so the ETA is an upper bound (it may converge sooner).
  auto line = std::make_shared<output::ProgressLine>(quiet ? nullptr : &std::cerr,
                                                     isatty(STDERR_FILENO) == 1, /*plain_period_s=*/0.0);
  if (!quiet) {
    const int budget = c.options.minimize.max_iterations;
    c.options.minimize.on_iteration = [t0, line, budget](const tune::IterationRecord& rec) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = wall > 0.0 ? rec.iteration / wall : 0.0;  // iterations per second
      std::ostringstream os;
      os << "  iteration " << rec.iteration << " of at most " << budget << ": objective " << FormatNumber(rec.f, 6)
         << ", best " << FormatNumber(rec.best, 6) << "; " << rec.evaluations << " evaluations ("
         << rec.infeasible << " infeasible), " << FormatNumber(wall > 0.0 ? rec.evaluations / wall : 0.0, 3)
         << " evaluations/s, " << output::DurationText(wall) << ", ETA at most "
         << (rate > 0.0 ? output::DurationText(std::max(0, budget - rec.iteration) / rate) : std::string("?"));
      line->Show(os.str(), rec.iteration >= budget);
      return true;
    };
    std::cerr << "tuning " << c.controller_name << ": " << c.options.params.size() << " parameter selection(s) (" << c.params_text << "), "
              << tune::ToString(c.options.minimize.method) << ", objective " << c.objective_text << "\n";
  }
  const tune::TuneResult r = tune::Tune(s.spec(), c.options);
  line->Break();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The tuned scenario is validated again from its own text before anything is written.
  const scenario::Scenario tuned = scenario::Scenario::FromSpec(r.tuned_spec);
  const std::string tuned_yaml = tuned.ResolvedYaml();

  output::StagedDirectory stage(c.out_dir, "tune.json");
  output::WriteTextFile(stage.dir() / "tuned_scenario.yaml", tuned_yaml);
  output::WriteTextFile(stage.dir() / "history.csv", HistoryCsv(r));
  output::Json j = output::Json::Object();
  j.Set("scenario", c.scenario_file);
  j.Set("controller", c.controller_name);
  j.Set("method", std::string(tune::ToString(c.options.minimize.method)));
  j.Set("objective", c.objective_text);
  j.Set("seeds", c.options.seeds);
  output::Json names = output::Json::Array();
  for (const auto& n : r.names) names.Push(n);
  j.Set("parameters", names);
  j.Set("lower", VectorJson(r.lower));
  j.Set("upper", VectorJson(r.upper));
  j.Set("initial", VectorJson(r.x0));
  j.Set("tuned", VectorJson(r.x));
  j.Set("objective_initial", r.initial.objective);
  j.Set("objective_tuned", r.tuned.objective);
  j.Set("tuned_feasible", r.tuned.feasible);
  j.Set("iterations", r.run.iterations);
  j.Set("evaluations", r.run.evaluations);
  j.Set("stop_reason", r.run.stop_reason);
  j.Set("metrics_initial", MetricsJson(r.initial_metrics));
  j.Set("metrics_tuned", MetricsJson(r.tuned_metrics));
  output::Json res = output::Json::Object();
  res.Set("wall_s", wall);
  res.Set("threads", static_cast<int>(r.threads));
  j.Set("resources", res);
  output::WriteTextFile(stage.dir() / "tune.json", j.Dump(2) + "\n");
  output::WriteTextFile(stage.dir() / "tune.md", ReportMarkdown(c, r, wall));
  if (plots && output::GnuplotAvailable()) {
    std::vector<std::vector<double>> cols(3);
    for (const auto& h : r.run.history) {
      cols[0].push_back(h.evaluations);
      cols[1].push_back(h.f);
      cols[2].push_back(h.best);
    }
    const sim::Log hist = sim::Log::FromColumns({"t", "objective", "best"}, std::move(cols));
    output::TelemetryPlot tp;
    tp.name = "history";
    tp.title = "objective " + c.objective_text;
    tp.columns = {"objective", "best"};
    tp.y_label = "objective";
    tp.x_label = "objective evaluations";
    output::PlotOptions po;
    po.title = c.controller_name;
    try {
      output::WriteTelemetryPlot({{"tuning", &hist}}, stage.dir(), tp, po);
    } catch (const WriteError&) {
      throw;
    } catch (const Error& e) {
      std::cerr << "warning: the history plot is incomplete: " << e.what() << "\n";
    }
  }
  stage.Commit();
  std::cout << ReportMarkdown(c, r, wall);
  std::cout << "results written to " << c.out_dir << "\n";
  return 0;
}

}  // namespace uvtrack::cli
