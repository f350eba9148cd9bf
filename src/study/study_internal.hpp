// Private building blocks of the reproduction studies (src/study/*.cpp).
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "uvtrack/common/format.hpp"
#include "uvtrack/output/json.hpp"
#include "uvtrack/output/plots.hpp"
#include "uvtrack/scenario/runner.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/study/study.hpp"

namespace uvtrack::study::internal {

/// The study's runs so far, for its progress lines (RunCase and SimulateOnly count them).
struct StudyProgress {
  std::size_t runs = 0;             ///< runs started
  std::size_t failed = 0;           ///< finished runs that did not reach their end
  double simulated_s = 0.0;         ///< planned durations of the runs finished so far
  std::size_t planned_runs = 0;     ///< StudyInfo::planned_runs (0: unknown)
  double planned_simulated_s = 0.0;  ///< StudyInfo::planned_simulated_s
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
};

/// Where a study writes (the staging folder) and how.
struct StudyContext {
  std::filesystem::path dir;
  const StudyOptions* options = nullptr;
  std::string study;
  StudyProgress* progress = nullptr;  ///< null: not counted (quiet or not a reproduction)
};

/// What a study returns to the report writer.
struct StudyContent {
  std::string paper;              ///< citation
  std::string summary_md;         ///< a paragraph: what the paper reports and what we ran
  std::vector<Check> checks;
  std::string body_md;            ///< per-case results, figures, deviations (markdown)
  output::Json details = output::Json::Object();  ///< extra machine-readable results
  std::size_t runs = 0;
  std::size_t diverged_runs = 0;
};

/// Loads scenarios/studies/<study>/<file> from the data search path, with `--set`-style overrides.
scenario::Scenario LoadStudyScenario(const std::string& study, const std::string& file,
                                     const std::vector<std::string>& sets = {});

/// Every controller of a scenario, simulated on identical conditions.
struct CaseRuns {
  std::string name;                          ///< case name, folder runs/<name>
  std::vector<scenario::RunSummary> summaries;
  std::vector<sim::RunResult> results;
  std::size_t index(const std::string& controller) const;  ///< throws when absent
  const sim::Log& log(const std::string& controller) const { return results[index(controller)].log; }
};

/// Adds a case's runs (and how many diverged) to the study's totals.
void CountRuns(const CaseRuns& c, StudyContent* out);

/// Simulates every controller of `s`; writes runs/<case>/resolved_scenario.yaml and
/// runs/<case>/<controller>/{log.csv, metrics.json} (without log.csv when `write_logs` is false:
/// a reading's re-run, whose logs would only repeat the default's size; the logs stay in memory).
CaseRuns RunCase(const StudyContext& ctx, const std::string& case_name, const scenario::Scenario& s,
                 bool write_logs = true);

/// Simulates controller i without writing anything (sweeps).
sim::RunResult SimulateOnly(const StudyContext& ctx, const scenario::Scenario& s, std::size_t i);

/// Figures of any labelled logs into figures/<folder>/: the standard figures selected and the
/// telemetry plots (no-op without plots or gnuplot; a figure gnuplot cannot draw is a warning).
/// Returns the PNG paths relative to the study folder.
std::vector<std::string> SeriesFigures(const StudyContext& ctx, const std::string& folder,
                                       const std::vector<output::PlotSeries>& series,
                                       const std::vector<output::Figure>& figures,
                                       const std::vector<output::TelemetryPlot>& telemetry, const std::string& title);

/// Standard figures of a case into figures/<case>/ (no-op without plots or gnuplot). Returns the
/// PNG paths relative to the study folder (for report.md).
std::vector<std::string> CaseFigures(const StudyContext& ctx, const CaseRuns& c, const std::vector<output::Figure>& figures,
                                     const std::vector<output::TelemetryPlot>& telemetry, const std::string& title);

/// One reading of a paper's text (issue 13): what it sets, in words, and every check evaluated
/// under it. The first reading of a list is the default (the one the checks table reports).
struct ReadingResult {
  std::string name;
  std::vector<std::pair<std::string, std::string>> values;  ///< (what, value), e.g. ("window", "[30, 50) s")
  std::vector<Check> checks;
};
/// report.json `readings: [{name, values: {what: value}, checks: [{name, ours, pass, note}]}]`.
output::Json ReadingsJson(const std::vector<ReadingResult>& readings);
/// A markdown table (one row per reading: its values, then each check's value and outcome) and a
/// list of the checks whose outcome differs from the default reading's ("No check outcome depends
/// on the reading." when none). Every reading must have the default's checks in the same order.
std::string ReadingsMarkdown(const std::vector<ReadingResult>& readings);

/// Number formatting for reports (FormatNumber): `digits` significant digits, "n/a" for NaN.
inline std::string Num(double v, int digits = 4) { return FormatNumberOr(v, digits, "n/a"); }
/// A markdown image line for each figure path.
std::string FigureLines(const std::vector<std::string>& pngs);

}  // namespace uvtrack::study::internal
