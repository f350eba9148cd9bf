// Reproduction studies: `uvtrack reproduce <study> --out DIR` (docs/studies/README.md).
//
// A study re-runs a paper's experiments in simulation from shipped scenario files
// (scenarios/studies/<study>/), computes named checks that compare our numbers with the paper's,
// and writes, into DIR (staged: complete or not at all):
//   report.json   {"study", "paper", "checks": [{"name", "paper", "ours", "tolerance", "pass", ...}], ...}
//   report.md     readable report: setup, checks table, per-case results, figures, deviations
//   figures/      PNG + SVG (gnuplot; skipped with a warning when gnuplot is missing)
//   runs/<case>/  resolved_scenario.yaml and <controller>/log.csv of every simulated run
// A check's criterion ("tolerance") is fixed in the study's code and documented before it is
// evaluated; a failing check is a result, reported as such.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace uvtrack::study {

/// One named comparison of our result with the paper's.
struct Check {
  std::string name;
  std::string description;            ///< what is measured, in words
  std::optional<double> paper_value;  ///< the paper's number, when it gives one
  std::string paper_text;             ///< the paper's statement (always set; quotes or paraphrase)
  double ours = 0.0;                  ///< our measured value (NaN when undefined, e.g. never converged)
  std::string unit;
  std::string tolerance;              ///< the pass criterion in words, e.g. "|ours - 35| <= 10 s"
  bool pass = false;
  std::string note;                   ///< why ours differs, what it depends on
};

struct StudyInfo {
  std::string name;         ///< e.g. "underactuated-ntsmc"
  std::string paper;        ///< citation of the seed paper
  std::string description;  ///< one line
  /// The simulations the study starts (every case, reading and sweep run; the tuner's evaluations
  /// are not among them) and their simulated seconds, summed over the scenarios' durations: the
  /// study-wide total and ETA of `reproduce`'s progress lines. Each study's integration test checks
  /// both against a real run (StudyOutcome::simulations, simulated_seconds).
  std::size_t planned_runs = 0;
  double planned_simulated_s = 0.0;
};

struct StudyOptions {
  bool plots = true;
  std::ostream* progress = nullptr;  ///< progress lines (null: quiet)
  std::ostream* warnings = nullptr;  ///< warnings such as a missing gnuplot (null: quiet)
};

struct StudyOutcome {
  std::string study;
  std::vector<Check> checks;
  std::size_t runs = 0;            ///< simulated runs
  std::size_t diverged_runs = 0;   ///< runs that stopped with status diverged
  double wall_seconds = 0.0;
  std::size_t simulations = 0;     ///< simulations started (the progress count; >= runs of the cases)
  double simulated_seconds = 0.0;  ///< their planned durations, summed
  std::size_t passed() const;
  /// The check called `name`, or nullptr.
  const Check* Find(const std::string& name) const;
};

/// Every study `uvtrack reproduce` knows.
std::vector<StudyInfo> ListStudies();

/// Runs study `name` and writes its report into out_dir (replaced when complete; an existing
/// folder is replaced only when it holds an earlier report.json). Throws uvtrack::Error for an
/// unknown study (listing the known ones), a bad --out, or a broken shipped scenario.
StudyOutcome Reproduce(const std::string& name, const std::filesystem::path& out_dir, const StudyOptions& options);

}  // namespace uvtrack::study
