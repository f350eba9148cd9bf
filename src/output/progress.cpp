// Progress lines (output/progress.hpp).
#include "uvtrack/output/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "uvtrack/common/format.hpp"

namespace uvtrack::output {

using Clock = std::chrono::steady_clock;

std::string DurationText(double s) {
  if (!(s >= 0.0) || s > 1e7) return "?";
  const long t = std::lround(s);
  char buf[64];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld h %02ld min", t / 3600, (t % 3600) / 60);
  } else if (t >= 60) {
    std::snprintf(buf, sizeof buf, "%ld min %02ld s", t / 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld s", t);
  }
  return buf;
}

std::string EtaText(double remaining, double rate) {
  if (!(rate > 0.0) || !(remaining >= 0.0)) return "ETA ?";
  return "ETA " + DurationText(remaining / rate);
}

ProgressLine::ProgressLine(std::ostream* os, bool terminal, double plain_period_s)
    : os_(os), terminal_(terminal), period_s_(plain_period_s), last_(Clock::now()) {}

ProgressLine ProgressLine::ForStderr(std::ostream* os, double plain_period_s) {
  return ProgressLine(os, os == &std::cerr && isatty(STDERR_FILENO) == 1, plain_period_s);
}

ProgressLine::~ProgressLine() {
  try {
    Break();
  } catch (...) {
  }
}

void ProgressLine::Show(const std::string& text, bool last) {
  if (os_ == nullptr) return;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (printed_ && !last && since < (terminal_ ? 0.2 : period_s_)) return;
  last_ = now;
  printed_ = true;
  if (terminal_) {
    std::string line = text;
    if (line.size() < width_) line.append(width_ - line.size(), ' ');
    width_ = text.size();
    *os_ << "\r" << line << (last ? "\n" : "") << std::flush;
    pending_ = !last;
  } else {
    *os_ << text << "\n" << std::flush;
  }
}

void ProgressLine::Break() {
  if (os_ != nullptr && pending_) *os_ << "\n" << std::flush;
  pending_ = false;
}

namespace {

/// 3 significant digits below 1000, whole numbers above ("28000", "1530", "4.25").
std::string Readable(double x) {
  if (std::abs(x) >= 1000.0 && std::abs(x) < 1e15) return std::to_string(std::llround(x));
  return FormatNumber(x, 3);
}

}  // namespace

sim::ProgressFn SimulationProgress(std::ostream* os, const std::string& label, double duration_s, double quiet_s) {
  if (os == nullptr) return {};
  struct State {
    explicit State(std::ostream* o) : line(ProgressLine::ForStderr(o)) {}
    ProgressLine line;
    Clock::time_point start = Clock::now();
    bool shown = false;
  };
  auto st = std::make_shared<State>(os);
  return [st, label, duration_s, quiet_s](double fraction) {
    const double wall = std::chrono::duration<double>(Clock::now() - st->start).count();
    const bool last = fraction >= 1.0;
    if (wall < quiet_s && !st->shown) return;
    if (last && !st->shown) return;
    const double simulated = fraction * duration_s;
    const double rate = wall > 0.0 ? simulated / wall : 0.0;  // simulated seconds per wall second
    std::string text = "  " + label + ": " + FormatNumber(std::floor(fraction * 100.0), 3) + " % (" +
                       Readable(simulated) + " of " + Readable(duration_s) + " s simulated), " + Readable(rate) +
                       "x real time";
    text += last ? ", " + DurationText(wall) : ", " + EtaText(duration_s - simulated, rate);
    st->line.Show(text, last);
    st->shown = true;
  };
}

}  // namespace uvtrack::output
