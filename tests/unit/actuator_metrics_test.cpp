// Actuator metrics of metrics/actuator_metrics.hpp on synthetic logs with closed-form answers.
#include "uvtrack/metrics/actuator_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "uvtrack/common/error.hpp"

namespace uvtrack::metrics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(ActuatorMetrics, ResidualColumnNames) {
  EXPECT_EQ(ResidualColumn(0), "act.residual_surge");
  EXPECT_EQ(ResidualColumn(1), "act.residual_sway");
  EXPECT_EQ(ResidualColumn(5), "act.residual_yaw");
  EXPECT_THROW(ResidualColumn(6), Error);
  EXPECT_THROW(ResidualColumn(-1), Error);
}

TEST(ActuatorMetrics, ColumnRmsIsTheTrapezoidTimeRms) {
  // x = 2 constant: RMS 2; x = (0, 2) over 1 s: (1/1) * 0.5 * (0 + 4) = 2 -> sqrt(2).
  const auto c = sim::Log::FromColumns({"t", "x"}, {{0, 1, 2}, {2.0, -2.0, 2.0}});
  EXPECT_DOUBLE_EQ(ColumnRms(c, "x"), 2.0);
  const auto ramp = sim::Log::FromColumns({"t", "x"}, {{0, 1}, {0.0, 2.0}});
  EXPECT_DOUBLE_EQ(ColumnRms(ramp, "x"), std::sqrt(2.0));
  // Window and a single sample.
  const auto log = sim::Log::FromColumns({"t", "x"}, {{0, 1, 2, 3}, {0.0, 0.0, 3.0, 3.0}});
  EXPECT_DOUBLE_EQ(ColumnRms(log, "x", TimeWindow::After(2.0)), 3.0);
  EXPECT_DOUBLE_EQ(ColumnRms(log, "x", TimeWindow::Between(2.5, 3.5)), 3.0);
  EXPECT_TRUE(std::isnan(ColumnRms(sim::Log::FromColumns({"t", "x"}, {{0, 1}, {1.0, kNaN}}), "x")));
  EXPECT_THROW(ColumnRms(log, "y"), Error);
}

TEST(ActuatorMetrics, CommandShortfallIsCommandMinusApplied) {
  // Yaw command 5, applied 4 (clipped): shortfall 1 throughout. Sway commanded 3, applied 0.
  const auto log = sim::Log::FromColumns({"t", "tau_cmd.N", "tau.N", "tau_cmd.Y", "tau.Y"},
                                         {{0, 1, 2}, {5, 5, 5}, {4, 4, 4}, {3, 3, 3}, {0, 0, 0}});
  EXPECT_DOUBLE_EQ(CommandShortfallRms(log, 5), 1.0);
  EXPECT_DOUBLE_EQ(CommandShortfallRms(log, 1), 3.0);
  EXPECT_THROW(CommandShortfallRms(log, 0), Error);  // no surge columns
  EXPECT_THROW(CommandShortfallRms(log, 7), Error);
}

TEST(ActuatorMetrics, FractionAtLimitUsesTheZeroOrderHold) {
  // Limit 15, band 1 %: threshold 14.85. Samples at t = 0, 1, 2, 4 with |x| = 15, 14, -14.9, 15:
  // rows 0 (1 s) and 2 (2 s) count, the last row has no weight: 3 of 4 s.
  const auto log = sim::Log::FromColumns({"t", "a"}, {{0, 1, 2, 4}, {15.0, 14.0, -14.9, 15.0}});
  EXPECT_DOUBLE_EQ(FractionAtLimit(log, "a", 15.0), 0.75);
  EXPECT_DOUBLE_EQ(FractionAtLimit(log, "a", 15.0, 0.0), 0.25);  // exactly at 15 only
  EXPECT_DOUBLE_EQ(FractionAtLimit(log, "a", 15.0, 0.01, TimeWindow::After(1.0)), 2.0 / 3.0);
  const auto nan = sim::Log::FromColumns({"t", "a"}, {{0, 1, 2}, {kNaN, 15.0, 0.0}});
  EXPECT_DOUBLE_EQ(FractionAtLimit(nan, "a", 15.0), 0.5);
  EXPECT_THROW(FractionAtLimit(log, "a", 0.0), Error);
  EXPECT_THROW(FractionAtLimit(log, "a", 15.0, 1.0), Error);
  EXPECT_THROW(FractionAtLimit(log, "a", 15.0, 0.01, TimeWindow::Between(4.0, 5.0)), Error);  // one sample
}

TEST(ActuatorMetrics, UnsaturatedResidualRatioMasksSaturatedSamples) {
  // t = 0..4 (1 s steps). Pitch command 2, 2, 10, 2, 2; residual 0.1, 0.1, 8, 0.1, 0; the sample
  // at t = 2 is saturated and is left out; the last sample has no weight.
  const auto log = sim::Log::FromColumns({"t", "tau_cmd.M", "act.residual_pitch", "saturated"},
                                         {{0, 1, 2, 3, 4}, {2, 2, 10, 2, 2}, {0.1, 0.1, 8, 0.1, 0}, {0, 0, 1, 0, 0}});
  const UnsaturatedResidual u = UnsaturatedResidualRatio(log, 4);
  EXPECT_DOUBLE_EQ(u.command_rms, 2.0);
  EXPECT_NEAR(u.residual_rms, 0.1, 1e-15);
  EXPECT_NEAR(u.ratio, 0.05, 1e-15);
  EXPECT_DOUBLE_EQ(u.unsaturated_fraction, 0.75);
  // Another residual column; all saturated gives NaN; a zero command gives NaN.
  const auto all_sat = sim::Log::FromColumns({"t", "tau_cmd.M", "r", "saturated"}, {{0, 1}, {1, 1}, {1, 1}, {1, 1}});
  const UnsaturatedResidual s = UnsaturatedResidualRatio(all_sat, 4, {}, "r");
  EXPECT_TRUE(std::isnan(s.ratio));
  EXPECT_DOUBLE_EQ(s.unsaturated_fraction, 0.0);
  const auto zero = sim::Log::FromColumns({"t", "tau_cmd.M", "r", "saturated"}, {{0, 1}, {0, 0}, {1, 1}, {0, 0}});
  EXPECT_TRUE(std::isnan(UnsaturatedResidualRatio(zero, 4, {}, "r").ratio));
  EXPECT_THROW(UnsaturatedResidualRatio(log, 5), Error);  // no yaw columns
}

}  // namespace
}  // namespace uvtrack::metrics
