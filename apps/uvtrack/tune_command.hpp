// `uvtrack tune SCENARIO --params ... --out DIR` (docs/tuning.md).
#pragma once

#include <string>
#include <vector>

#include "uvtrack/tune/tuner.hpp"

namespace uvtrack::cli {

struct TuneCommand {
  std::string scenario_file;
  std::vector<std::string> sets;
  std::string out_dir;
  std::string controller_name;  ///< empty: the first controller
  std::string params_text;      ///< --params
  std::string objective_text = "pos_rmse=1";
  tune::TuneOptions options;    ///< method, seeds, threads, iteration limit, fd step (the rest is parsed)
};

/// Parses, tunes and writes DIR/{tuned_scenario.yaml, history.csv, history.png/svg, tune.json,
/// tune.md}; the report on stdout, progress on stderr unless quiet. Throws uvtrack::Error (exit 2)
/// before writing anything on bad input.
int RunTuneCommand(TuneCommand c, bool quiet, bool plots);

}  // namespace uvtrack::cli
