// Progress lines (output/progress.hpp): durations for people, the ETA, the terminal and plain
// forms of ProgressLine, and the simulation progress callback's silence for short runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "uvtrack/output/progress.hpp"

namespace uvtrack::output {
namespace {

TEST(ProgressTest, DurationsAndEta) {
  EXPECT_EQ(DurationText(0.4), "0 s");
  EXPECT_EQ(DurationText(42.0), "42 s");
  EXPECT_EQ(DurationText(185.0), "3 min 05 s");
  EXPECT_EQ(DurationText(7620.0), "2 h 07 min");
  EXPECT_EQ(DurationText(-1.0), "?");
  EXPECT_EQ(DurationText(std::nan("")), "?");
  EXPECT_EQ(DurationText(2e7), "?");
  EXPECT_EQ(EtaText(30.0, 2.0), "ETA 15 s");
  EXPECT_EQ(EtaText(30.0, 0.0), "ETA ?");
}

TEST(ProgressTest, PlainLinesAreThrottledButTheLastIsAlwaysPrinted) {
  std::ostringstream os;
  ProgressLine line(&os, /*terminal=*/false, /*plain_period_s=*/3600.0);
  line.Show("a");
  line.Show("b");  // within the period: dropped
  line.Show("c", /*last=*/true);
  EXPECT_EQ(os.str(), "a\nc\n");
}

TEST(ProgressTest, TerminalLinesAreRewrittenInPlaceAndEnded) {
  std::ostringstream os;
  {
    ProgressLine line(&os, /*terminal=*/true);
    line.Show("longer text");
    line.Break();
    line.Show("x", /*last=*/true);
  }
  EXPECT_EQ(os.str(), "\rlonger text\n\rx          \n");
  std::ostringstream pending;
  {
    ProgressLine line(&pending, /*terminal=*/true);
    line.Show("half");
  }  // the destructor ends the line
  EXPECT_EQ(pending.str(), "\rhalf\n");
}

TEST(ProgressTest, NullStreamIsQuietAndShortSimulationsPrintNothing) {
  ProgressLine quiet(nullptr, true);
  quiet.Show("nothing", true);
  EXPECT_FALSE(quiet.enabled());
  EXPECT_FALSE(static_cast<bool>(SimulationProgress(nullptr, "x", 10.0)));
  std::ostringstream os;
  const sim::ProgressFn f = SimulationProgress(&os, "pid", 10.0);
  for (double x : {0.25, 0.5, 1.0}) f(x);  // well within 2 s of wall time
  EXPECT_EQ(os.str(), "");
}

TEST(ProgressTest, SimulationProgressAfterTheQuietTimeEndsWithTheWallTime) {
  std::ostringstream os;
  const sim::ProgressFn f = SimulationProgress(&os, "pid", 2000.0, /*quiet_s=*/0.0);
  f(0.43);
  f(0.5);  // within the plain period of 5 s: dropped
  f(1.0);
  const std::string out = os.str();
  EXPECT_EQ(out.find("  pid: 43 % (860 of 2000 s simulated), "), 0u) << out;
  EXPECT_NE(out.find("x real time, ETA "), std::string::npos) << out;
  EXPECT_EQ(out.find("50 %"), std::string::npos) << out;
  EXPECT_NE(out.find("\n  pid: 100 % (2000 of 2000 s simulated), "), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 2) << out;
}

}  // namespace
}  // namespace uvtrack::output
