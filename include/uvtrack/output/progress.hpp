// Progress of long commands on stderr (docs/outputs.md "Progress"): one line rewritten in place
// on a terminal, plain lines at a steady period otherwise (a log file, CI), nothing when the
// stream is null (`-q`). Used by `run`/`compare` (one line per run longer than 2 s), `reproduce`
// (the study's runs), `tune` (its iterations) and `campaign` (its runs).
#pragma once

#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>

#include "uvtrack/sim/simulator.hpp"

namespace uvtrack::output {

/// A duration for people: "42 s", "3 min 05 s", "2 h 07 min"; "?" when negative, NaN or
/// above 10^7 s.
std::string DurationText(double seconds);

/// "ETA 3 min 05 s" for `remaining` units at `rate` units per second, "ETA ?" without a rate.
std::string EtaText(double remaining, double rate);

/// One progress line. On a terminal (`terminal` true) Show rewrites the line in place (\r, padded
/// over the previous text) at most every 0.2 s; otherwise it prints a new line at most every
/// `plain_period_s`. A `last` line is always printed, and ends the terminal line.
class ProgressLine {
 public:
  ProgressLine(std::ostream* os, bool terminal, double plain_period_s = 5.0);
  /// A line on std::cerr, a terminal when stderr is one (isatty).
  static ProgressLine ForStderr(std::ostream* os, double plain_period_s = 5.0);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  void Show(const std::string& text, bool last = false);
  /// Ends a pending terminal line (before other output on the same stream).
  void Break();
  bool enabled() const { return os_ != nullptr; }

 private:
  std::ostream* os_;
  bool terminal_;
  double period_s_;
  bool printed_ = false;
  bool pending_ = false;  ///< a \r line without its newline yet
  std::size_t width_ = 0;
  std::chrono::steady_clock::time_point last_;
};

/// The progress of one simulation, for Simulator::Run: silent for its first `quiet_s` of wall
/// time, then "  LABEL: 43 % (860 of 2000 s simulated), 95x real time, ETA 12 s" through a
/// ProgressLine (plain lines every 5 s when stderr is not a terminal), and a last line at 100 %
/// ("..., 26 s": the wall time) when it printed anything before. Null `os`: no callback.
sim::ProgressFn SimulationProgress(std::ostream* os, const std::string& label, double duration_s,
                                   double quiet_s = 2.0);

}  // namespace uvtrack::output
