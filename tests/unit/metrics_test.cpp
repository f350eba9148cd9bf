// Metrics on synthetic logs with closed-form answers. Where a metric is a trapezoidal integral of
// a smooth signal, the threshold is the trapezoid error bound |E| <= (T h^2 / 12) max|f''|.
#include "uvtrack/metrics/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "uvtrack/common/error.hpp"

namespace uvtrack::metrics {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<double> Times(std::size_t n, double h, double t0 = 0.0) {
  std::vector<double> t(n);
  for (std::size_t k = 0; k < n; ++k) t[k] = t0 + static_cast<double>(k) * h;
  return t;
}

std::vector<double> Map(const std::vector<double>& t, const std::function<double(double)>& f) {
  std::vector<double> v(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) v[k] = f(t[k]);
  return v;
}

/// Log with `t` and one more column.
sim::Log OneColumnLog(const std::vector<double>& t, const std::string& name, std::vector<double> v) {
  return sim::Log::FromColumns({"t", name}, {t, std::move(v)});
}

/// Expects `f` to throw uvtrack::Error whose message contains `needle`.
void ExpectErrorContains(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "expected uvtrack::Error containing '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "message: " << e.what();
  }
}

// ---------------------------------------------------------------------------------------------

TEST(MetricsWindow, SelectsClosedIntervalOfSamples) {
  const auto t = Times(11, 1.0);  // 0, 1, ..., 10
  const auto log = OneColumnLog(t, "err.pos", std::vector<double>(t.size(), 0.0));
  const SampleRange all = SelectWindow(log, TimeWindow::All());
  EXPECT_EQ(all.begin, 0u);
  EXPECT_EQ(all.end, 11u);
  const SampleRange after = SelectWindow(log, TimeWindow::After(5.0));
  EXPECT_EQ(after.begin, 5u);  // t = 5 is included
  EXPECT_EQ(after.end, 11u);
  const SampleRange mid = SelectWindow(log, TimeWindow::Between(2.5, 4.0));
  EXPECT_EQ(mid.begin, 3u);
  EXPECT_EQ(mid.end, 5u);  // t = 3, 4
}

TEST(MetricsWindow, BadWindowsAndTimeColumnsThrow) {
  const auto t = Times(11, 1.0);
  const auto log = OneColumnLog(t, "err.pos", std::vector<double>(t.size(), 1.0));
  ExpectErrorContains([&] { SelectWindow(log, TimeWindow::Between(20.0, 30.0)); }, "contains no log samples");
  ExpectErrorContains([&] { SelectWindow(log, TimeWindow::Between(4.0, 4.0)); }, "must be less than");
  ExpectErrorContains([&] { SelectWindow(log, TimeWindow::Between(5.0, 1.0)); }, "must be less than");
  ExpectErrorContains([&] { SelectWindow(log, TimeWindow::Between(std::nan(""), 1.0)); }, "NaN");
  ExpectErrorContains([&] { PositionErrorStatistics(log, TimeWindow::Between(20.0, 30.0)); },
                      "contains no log samples");
  // A single sample is a valid window for the final value but not for a time average.
  ExpectErrorContains([&] { PositionErrorStatistics(log, TimeWindow::Between(3.5, 4.5)); }, "positive time");

  const auto empty = sim::Log::FromColumns({"t", "err.pos"}, {{}, {}});
  ExpectErrorContains([&] { SelectWindow(empty, {}); }, "no rows");
  const auto backwards = OneColumnLog({0.0, 2.0, 1.0}, "err.pos", {1.0, 1.0, 1.0});
  ExpectErrorContains([&] { SelectWindow(backwards, {}); }, "decreases at row 2");
  const auto no_time = sim::Log::FromColumns({"err.pos"}, {{1.0, 2.0}});
  ExpectErrorContains([&] { PositionErrorStatistics(no_time); }, "no column 't'");
}

TEST(MetricsWindow, WindowRestrictsTheSamples) {
  // err.pos = 10 m before t = 5 s, 1 m from t = 5 s on.
  const auto t = Times(1001, 0.01);
  std::vector<double> e(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) e[k] = k < 500 ? 10.0 : 1.0;
  const auto log = OneColumnLog(t, "err.pos", e);
  const NormErrorStats late = PositionErrorStatistics(log, TimeWindow::After(5.0));
  EXPECT_NEAR(late.rmse, 1.0, 1e-12);
  EXPECT_NEAR(late.mne, 1.0, 1e-12);
  EXPECT_EQ(late.max, 1.0);
  const NormErrorStats early = PositionErrorStatistics(log, TimeWindow::Between(0.0, 4.995));
  EXPECT_NEAR(early.rmse, 10.0, 1e-12);
  EXPECT_EQ(early.final_value, 10.0);
  const NormErrorStats whole = PositionErrorStatistics(log);
  EXPECT_EQ(whole.max, 10.0);
  EXPECT_EQ(whole.final_value, 1.0);
  // Trapezoid over the whole log: the 10 -> 1 step sits inside one interval of width h.
  const double h = 0.01, T = 10.0;
  const double mean = (10.0 * 4.99 + 0.5 * h * (10.0 + 1.0) + 1.0 * 5.0) / T;
  EXPECT_NEAR(whole.mne, mean, 1e-12);
}

// ---------------------------------------------------------------------------------------------

TEST(MetricsErrors, ConstantErrorStatistics) {
  const auto t = Times(501, 0.02);
  const auto log = OneColumnLog(t, "err.pos", std::vector<double>(t.size(), 2.5));
  const NormErrorStats s = PositionErrorStatistics(log);
  EXPECT_NEAR(s.rmse, 2.5, 1e-12);
  EXPECT_NEAR(s.mne, 2.5, 1e-12);
  EXPECT_EQ(s.max, 2.5);
  EXPECT_EQ(s.final_value, 2.5);
}

TEST(MetricsErrors, SineOverWholePeriodsHasRmsAOverSqrt2) {
  // Over whole periods the trapezoidal mean of sin^2 on a uniform grid with >= 3 samples per
  // period is exactly 1/2 (discrete orthogonality), so RMSE = a / sqrt(2) to rounding.
  const double a = 0.7, P = 4.0, h = P / 200.0;
  const auto t = Times(601, h);  // three periods
  const auto e = Map(t, [&](double s) { return a * std::sin(2.0 * kPi * s / P); });
  const auto log = OneColumnLog(t, "err.y", e);
  const DofErrorStats d = DofErrorStatistics(log, 1);
  EXPECT_NEAR(d.rmse, a / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(d.max_abs, a, 1e-12);
  // IAE = 3 periods * 2 a P / pi; |sin| is smooth between the sampled zeros, so the trapezoid
  // error is bounded by T h^2 / 12 * a (2 pi / P)^2.
  const double T = 3.0 * P;
  const double bound = T * h * h / 12.0 * a * std::pow(2.0 * kPi / P, 2);
  EXPECT_NEAR(d.iae, 3.0 * 2.0 * a * P / kPi, bound);
}

TEST(MetricsErrors, ExponentialIaeAndItaeMatchClosedForms) {
  const double e0 = 2.0, tau = 3.0, h = 0.01, T = 20.0;
  const auto t = Times(2001, h);
  const auto e = Map(t, [&](double s) { return e0 * std::exp(-s / tau); });
  const auto log = OneColumnLog(t, "err.psi", e);
  const DofErrorStats d = DofErrorStatistics(log, 5);

  // IAE = e0 tau (1 - exp(-T/tau)); f'' = e0/tau^2 exp(-t/tau) <= e0/tau^2, and f is convex so the
  // trapezoid overestimates.
  const double iae = e0 * tau * (1.0 - std::exp(-T / tau));
  const double iae_bound = T * h * h / 12.0 * e0 / (tau * tau);
  EXPECT_GE(d.iae, iae - 1e-12);
  EXPECT_LE(d.iae - iae, iae_bound);
  // ITAE = e0 tau^2 (1 - exp(-T/tau) (1 + T/tau)); f = e0 t exp(-t/tau),
  // f'' = e0 exp(-t/tau) (t/tau^2 - 2/tau), |f''| <= 2 e0 / tau (at t = 0).
  const double itae = e0 * tau * tau * (1.0 - std::exp(-T / tau) * (1.0 + T / tau));
  const double itae_bound = T * h * h / 12.0 * 2.0 * e0 / tau;
  EXPECT_NEAR(d.itae, itae, itae_bound);
  // RMSE^2 T = e0^2 tau/2 (1 - exp(-2T/tau)); bound on the integral of f = e^2: 4 e0^2/tau^2.
  const double ms = e0 * e0 * tau / 2.0 * (1.0 - std::exp(-2.0 * T / tau)) / T;
  EXPECT_NEAR(d.rmse * d.rmse, ms, h * h / 12.0 * 4.0 * e0 * e0 / (tau * tau));
  EXPECT_EQ(d.max_abs, e0);
}

TEST(MetricsErrors, ItaeTimeIsMeasuredFromTheWindowStart) {
  const double e0 = 2.0, tau = 3.0, h = 0.01, T = 20.0, tb = 5.0;
  const auto t = Times(2001, h);
  const auto e = Map(t, [&](double s) { return -e0 * std::exp(-s / tau); });  // sign must not matter
  const auto log = OneColumnLog(t, "err.x", e);
  const DofErrorStats d = DofErrorStatistics(log, 0, TimeWindow::After(tb - 1e-9));
  // ∫_tb^T (t - tb) e0 exp(-t/tau) dt = e0 exp(-tb/tau) tau^2 (1 - exp(-L/tau)(1 + L/tau)), L = T - tb.
  const double L = T - tb;
  const double itae = e0 * std::exp(-tb / tau) * tau * tau * (1.0 - std::exp(-L / tau) * (1.0 + L / tau));
  const double bound = L * h * h / 12.0 * 2.0 * e0 / tau;
  EXPECT_NEAR(d.itae, itae, bound);
  // Measured from t = 0 instead, the answer would be larger by tb * IAE, far outside the bound.
  EXPECT_GT(tb * d.iae, 1000.0 * bound);
}

TEST(MetricsErrors, NanSamplePropagates) {
  const auto t = Times(11, 0.1);
  std::vector<double> e(t.size(), 1.0);
  e[4] = std::nan("");
  const auto log = OneColumnLog(t, "err.att", e);
  const NormErrorStats s = AttitudeErrorStatistics(log);
  EXPECT_TRUE(std::isnan(s.rmse));
  EXPECT_TRUE(std::isnan(s.mne));
  EXPECT_TRUE(std::isnan(s.max));
  EXPECT_EQ(s.final_value, 1.0);
  // Outside the NaN the window is clean.
  EXPECT_EQ(AttitudeErrorStatistics(log, TimeWindow::After(0.5)).max, 1.0);
}

TEST(MetricsErrors, MissingColumnsNameTheColumn) {
  const auto t = Times(11, 0.1);
  const auto log = OneColumnLog(t, "err.pos", std::vector<double>(t.size(), 1.0));
  ExpectErrorContains([&] { AttitudeErrorStatistics(log); }, "no column 'err.att'");
  ExpectErrorContains([&] { DofErrorStatistics(log, 4); }, "no column 'err.theta'");
  ExpectErrorContains([&] { DofErrorStatistics(log, 6); }, "outside 0..5");
  ExpectErrorContains([&] { ControlEffort(log, TauSignal::kCommanded); }, "no column 'tau_cmd.X'");
  ExpectErrorContains([&] { TauTotalVariation(log, TauSignal::kApplied); }, "no column 'tau.X'");
  ExpectErrorContains([&] { SaturatedFraction(log); }, "no column 'saturated'");
  ExpectErrorContains([&] { ComputeTimeStatistics(log); }, "no column 'compute_ns'");
  ExpectErrorContains([&] { Overshoot(log, "err.z"); }, "no column 'err.z'");
  ExpectErrorContains([&] { SettlingTime(log, "err.foo", 0.1); }, "no column 'err.foo'");
}

// ---------------------------------------------------------------------------------------------

TEST(MetricsSettling, ExponentialSettlesAtTauLnE0OverBand) {
  const double e0 = 2.0, tau = 1.5, h = 0.01, band = 0.05;
  const auto t = Times(2001, h);
  const auto log = OneColumnLog(t, "err.pos", Map(t, [&](double s) { return e0 * std::exp(-s / tau); }));
  const double exact = tau * std::log(e0 / band);
  // Linear interpolation of a convex decreasing signal crosses the band late (the chord lies
  // above the curve), by at most -tau ln(1 - h^2/(8 tau^2) e^{h/tau}) ~ h^2/(8 tau).
  const double bound = -tau * std::log1p(-h * h / (8.0 * tau * tau) * std::exp(h / tau));
  const auto ts = SettlingTime(log, "err.pos", band);
  ASSERT_TRUE(ts.has_value());
  EXPECT_GE(*ts, exact - 1e-12);
  EXPECT_LE(*ts - exact, bound + 1e-12);

  const double fraction = 0.02;  // 2 % settling time: tau ln 50
  const auto tr = SettlingTimeRelative(log, "err.pos", fraction);
  ASSERT_TRUE(tr.has_value());
  EXPECT_GE(*tr, tau * std::log(1.0 / fraction) - 1e-12);
  EXPECT_LE(*tr - tau * std::log(1.0 / fraction), bound + 1e-12);
}

TEST(MetricsSettling, MeasuredFromTheWindowStart) {
  const double e0 = 2.0, tau = 1.5, h = 0.01, band = 0.05, tb = 1.0;
  const auto t = Times(2001, h);
  const auto log = OneColumnLog(t, "err.pos", Map(t, [&](double s) { return e0 * std::exp(-s / tau); }));
  const auto ts = SettlingTime(log, "err.pos", band, TimeWindow::After(tb - 1e-9));
  ASSERT_TRUE(ts.has_value());
  const double exact = tau * std::log(e0 / band) - tb;
  EXPECT_NEAR(*ts, exact, h);
}

TEST(MetricsSettling, LeavingTheBandRestartsAndEndingOutsideNeverSettles) {
  const double e0 = 2.0, tau = 1.5, h = 0.01, band = 0.05;
  const auto t = Times(2001, h);
  auto e = Map(t, [&](double s) { return e0 * std::exp(-s / tau); });
  for (std::size_t k = 1000; k <= 1050; ++k) e[k] = 0.2;  // excursion on t in [10, 10.5]
  const auto bumped = OneColumnLog(t, "err.pos", e);
  const auto ts = SettlingTime(bumped, "err.pos", band);
  ASSERT_TRUE(ts.has_value());
  EXPECT_GT(*ts, 10.5);
  EXPECT_LE(*ts, 10.51 + 1e-12);

  e.back() = 0.06;  // outside the band at the end
  EXPECT_FALSE(SettlingTime(OneColumnLog(t, "err.pos", e), "err.pos", band).has_value());

  const auto inside = OneColumnLog(t, "err.pos", std::vector<double>(t.size(), 0.01));
  EXPECT_EQ(SettlingTime(inside, "err.pos", band).value_or(-1.0), 0.0);

  ExpectErrorContains([&] { SettlingTime(inside, "err.pos", 0.0); }, "positive finite");
  ExpectErrorContains([&] { SettlingTime(inside, "err.pos", -1.0); }, "positive finite");
  ExpectErrorContains([&] { SettlingTimeRelative(inside, "err.pos", 0.0); }, "positive finite");
}

// ---------------------------------------------------------------------------------------------

/// Error of an underdamped second-order step response: e = e0 exp(-zeta w t)(cos wd t +
/// zeta/sqrt(1-zeta^2) sin wd t) = e0 (1 - y) for y'' + 2 zeta w y' + w^2 y = w^2, y(0) = y'(0) = 0.
std::vector<double> SecondOrderError(const std::vector<double>& t, double e0, double zeta, double w) {
  const double s = std::sqrt(1.0 - zeta * zeta), wd = w * s;
  return Map(t, [&](double x) {
    return e0 * std::exp(-zeta * w * x) * (std::cos(wd * x) + zeta / s * std::sin(wd * x));
  });
}

TEST(MetricsOvershoot, SecondOrderStepMatchesTheClassicalFormula) {
  const double zeta = 0.3, w = 2.0, h = 0.01;
  const auto t = Times(2001, h);
  const double s = std::sqrt(1.0 - zeta * zeta);
  const double expected = std::exp(-kPi * zeta / s);  // Mp = exp(-pi zeta / sqrt(1 - zeta^2))
  // The nearest sample is within h/2 of the peak where e' = 0, so the sampled peak is low by at
  // most h^2/8 max|e''|, with |e''| <= 2 zeta w |e'| + w^2 |e| <= (2 zeta + 1) w^2 |e0| / s.
  const double bound = h * h / 8.0 * (2.0 * zeta + 1.0) * w * w / s;
  for (double e0 : {1.5, -0.8}) {
    const auto log = OneColumnLog(t, "err.z", SecondOrderError(t, e0, zeta, w));
    const auto os = Overshoot(log, "err.z");
    ASSERT_TRUE(os.has_value());
    EXPECT_LE(*os, expected + 1e-12) << "e0 = " << e0;
    EXPECT_GE(*os, expected - bound) << "e0 = " << e0;
  }
}

TEST(MetricsOvershoot, MonotoneIsZeroAndZeroInitialErrorIsUndefined) {
  const auto t = Times(101, 0.1);
  const auto mono = OneColumnLog(t, "err.x", Map(t, [](double s) { return 3.0 * std::exp(-s); }));
  EXPECT_EQ(Overshoot(mono, "err.x").value_or(-1.0), 0.0);
  const auto zero = OneColumnLog(t, "err.x", Map(t, [](double s) { return std::sin(s); }));
  EXPECT_FALSE(Overshoot(zero, "err.x").has_value());
  // A window starting after the first zero refers to the error there instead.
  EXPECT_TRUE(Overshoot(zero, "err.x", TimeWindow::After(0.05)).has_value());
}

// ---------------------------------------------------------------------------------------------

/// Log with t and tau.*/tau_cmd.* columns from the given values (missing DOFs are zero).
sim::Log TauLog(const std::vector<double>& t, const std::vector<std::vector<double>>& applied,
                const std::vector<std::vector<double>>& commanded) {
  std::vector<std::string> names{"t"};
  std::vector<std::vector<double>> cols{t};
  for (int i = 0; i < 6; ++i) {
    names.push_back(TauColumn(TauSignal::kApplied, i));
    cols.push_back(i < static_cast<int>(applied.size()) ? applied[i] : std::vector<double>(t.size(), 0.0));
  }
  for (int i = 0; i < 6; ++i) {
    names.push_back(TauColumn(TauSignal::kCommanded, i));
    cols.push_back(i < static_cast<int>(commanded.size()) ? commanded[i] : std::vector<double>(t.size(), 0.0));
  }
  return sim::Log::FromColumns(std::move(names), std::move(cols));
}

/// Square wave +-A switching every `half` samples.
std::vector<double> Square(std::size_t n, std::size_t half, double A) {
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = (k / half) % 2 == 0 ? A : -A;
  return v;
}

TEST(MetricsControl, TotalVariationOfSquareWaves) {
  const std::size_t n = 1001;  // t = 0 .. 10 s
  const auto t = Times(n, 0.01);
  const std::vector<double> zeros(n, 0.0);
  // tau.X: +-10 switching every 100 samples -> 10 jumps of 20 N. tau.Y constant. tau.N: +-1
  // switching every 250 samples -> 4 jumps of 2 N m.
  const auto log = TauLog(t, {Square(n, 100, 10.0), std::vector<double>(n, 3.0), zeros, zeros, zeros,
                              Square(n, 250, 1.0)},
                          {Square(n, 500, 4.0)});
  const TauVariation tv = TauTotalVariation(log, TauSignal::kApplied);
  EXPECT_NEAR(tv.per_dof[0], 200.0, 1e-12);
  EXPECT_EQ(tv.per_dof[1], 0.0);
  EXPECT_NEAR(tv.per_dof[5], 8.0, 1e-12);
  EXPECT_NEAR(tv.total, 208.0, 1e-12);
  EXPECT_NEAR(tv.per_second, 20.8, 1e-9);

  DofMask no_yaw = DofMask::All();
  no_yaw.bits &= ~(1u << 5);
  const TauVariation tv5 = TauTotalVariation(log, TauSignal::kApplied, no_yaw);
  EXPECT_EQ(tv5.per_dof[5], 0.0);
  EXPECT_NEAR(tv5.total, 200.0, 1e-12);

  const TauVariation cmd = TauTotalVariation(log, TauSignal::kCommanded);  // jumps at k = 500, 1000
  EXPECT_NEAR(cmd.total, 16.0, 1e-12);
  // Window [2.5, 7.5]: tau_cmd jumps once (k = 500).
  EXPECT_NEAR(TauTotalVariation(log, TauSignal::kCommanded, DofMask::All(), TimeWindow::Between(2.5, 7.5)).total,
              8.0, 1e-12);
}

TEST(MetricsControl, EffortOfConstantAndSinusoidalTau) {
  const std::size_t n = 1001;
  const auto t = Times(n, 0.01);  // T = 10 s
  const std::vector<double> zeros(n, 0.0);
  const double a = 5.0, P = 2.5;  // four whole periods, 250 samples each
  const auto sine = Map(t, [&](double s) { return a * std::sin(2.0 * kPi * s / P); });
  const auto log = TauLog(t, {std::vector<double>(n, 3.0), zeros, zeros, zeros, std::vector<double>(n, 4.0)},
                          {sine});
  EXPECT_NEAR(ControlEffort(log, TauSignal::kApplied), 25.0 * 10.0, 1e-9);  // (3^2 + 4^2) T
  DofMask surge_only = DofMask::None();
  surge_only.set(0);
  EXPECT_NEAR(ControlEffort(log, TauSignal::kApplied, surge_only), 9.0 * 10.0, 1e-9);
  // ∫ a^2 sin^2 over whole periods = a^2 T / 2, exact for the trapezoid on a uniform grid.
  EXPECT_NEAR(ControlEffort(log, TauSignal::kCommanded), a * a * 10.0 / 2.0, 1e-9);
  EXPECT_NEAR(ControlEffort(log, TauSignal::kApplied, DofMask::All(), TimeWindow::After(6.0 - 1e-9)),
              25.0 * 4.0, 1e-9);
}

TEST(MetricsControl, SaturatedFractionIsTimeWeightedWithHold) {
  const std::size_t n = 1001;
  const auto t = Times(n, 0.01);
  std::vector<double> s(n, 0.0);
  for (std::size_t k = 0; k < 300; ++k) s[k] = 1.0;  // saturated on [0, 3) s
  const auto log = OneColumnLog(t, "saturated", s);
  EXPECT_NEAR(SaturatedFraction(log), 0.3, 1e-12);
  EXPECT_NEAR(SaturatedFraction(log, TimeWindow::After(2.0 - 1e-9)), 1.0 / 8.0, 1e-12);
  EXPECT_NEAR(SaturatedFraction(log, TimeWindow::After(3.0 - 1e-9)), 0.0, 1e-12);
  EXPECT_NEAR(SaturatedFraction(log, TimeWindow::Between(0.0, 2.0 + 1e-9)), 1.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------

TEST(MetricsCompute, PercentileDefinition7) {
  const std::vector<double> three{3.0, 1.0, 2.0};
  EXPECT_EQ(Percentile(three, 50.0), 2.0);
  EXPECT_EQ(Percentile(three, 0.0), 1.0);
  EXPECT_EQ(Percentile(three, 100.0), 3.0);
  EXPECT_DOUBLE_EQ(Percentile(three, 25.0), 1.5);
  const std::vector<double> one{7.0};
  EXPECT_EQ(Percentile(one, 99.0), 7.0);
  EXPECT_TRUE(std::isnan(Percentile(std::vector<double>{1.0, std::nan(""), 2.0}, 50.0)));
  ExpectErrorContains([&] { Percentile(std::vector<double>{}, 50.0); }, "empty");
  ExpectErrorContains([&] { Percentile(three, 101.0); }, "outside [0, 100]");
}

TEST(MetricsCompute, StatisticsOfAPermutationOfOneToThousand) {
  const std::size_t n = 1000;
  std::vector<double> c(n);
  for (std::size_t k = 0; k < n; ++k) c[k] = static_cast<double>((k * 7) % n + 1);  // 7 coprime to 1000
  const auto log = OneColumnLog(Times(n, 0.01), "compute_ns", c);
  const ComputeTimeStats s = ComputeTimeStatistics(log);
  EXPECT_DOUBLE_EQ(s.mean_ns, 500.5);
  EXPECT_EQ(s.max_ns, 1000.0);
  // h = 999 * 0.99 = 989.01: x(989) + 0.01 (x(990) - x(989)) = 990 + 0.01.
  EXPECT_NEAR(s.p99_ns, 990.01, 1e-9);
}

// ---------------------------------------------------------------------------------------------

/// A full synthetic run log with every column the standard set reads.
sim::Log FullLog(bool with_compute_ns = true) {
  const std::size_t n = 1001;
  const auto t = Times(n, 0.01);
  std::vector<std::string> names{"t", "err.pos", "err.att"};
  std::vector<std::vector<double>> cols{t, Map(t, [](double s) { return 2.0 * std::exp(-s); }),
                                        std::vector<double>(n, 0.1)};
  for (int i = 0; i < 6; ++i) {
    names.push_back(ErrorColumn(i));
    // err.y = 0.2 sin t starts at zero (overshoot undefined); the others decay from (i+1)/10.
    cols.push_back(Map(t, [i](double s) { return i == 1 ? 0.2 * std::sin(s) : (i + 1) * 0.1 * std::exp(-s); }));
  }
  for (TauSignal sig : {TauSignal::kApplied, TauSignal::kCommanded}) {
    for (int i = 0; i < 6; ++i) {
      names.push_back(TauColumn(sig, i));
      cols.push_back(Square(n, 100, sig == TauSignal::kApplied ? 1.0 : 2.0));
    }
  }
  names.push_back("saturated");
  cols.push_back(std::vector<double>(n, 0.0));
  if (with_compute_ns) {
    names.push_back("compute_ns");
    cols.push_back(std::vector<double>(n, 1500.0));
  }
  return sim::Log::FromColumns(std::move(names), std::move(cols));
}

std::vector<std::string> Names(const MetricSet& set) {
  std::vector<std::string> v;
  for (const auto& m : set) v.push_back(m.name);
  return v;
}

TEST(MetricsStandard, NamesAreStableAndOrdered) {
  DofMask dofs = DofMask::None();
  dofs.set(0);
  dofs.set(5);
  MetricOptions opt;
  opt.dofs = dofs;
  const MetricSet set = ComputeStandardMetrics(FullLog(), opt);
  const std::vector<std::string> expected{
      "pos_rmse", "pos_mne", "pos_max", "pos_final", "att_rmse", "att_mne", "att_max", "att_final",
      "settling_time_pos", "x_rmse", "x_iae", "x_itae", "x_max", "psi_rmse", "psi_iae", "psi_itae", "psi_max",
      "effort", "effort_cmd", "tv_tau", "tv_tau_per_s", "tv_tau_cmd", "tv_tau_cmd_per_s", "saturated_fraction",
      "compute_ns_mean", "compute_ns_p99", "compute_ns_max"};
  EXPECT_EQ(Names(set), expected);
  for (const auto& m : set) {
    EXPECT_FALSE(m.unit.empty()) << m.name;
    EXPECT_FALSE(m.description.empty()) << m.name;
    EXPECT_EQ(m.deterministic, m.name.rfind("compute_ns", 0) != 0) << m.name;
  }
  EXPECT_EQ(set.Find("pos_rmse")->unit, "m");
  EXPECT_EQ(set.Find("psi_itae")->unit, "rad s^2");
  EXPECT_EQ(set.Find("compute_ns_p99")->unit, "ns");
  EXPECT_EQ(set.Find("y_rmse"), nullptr);
  ExpectErrorContains([&] { set.Value("y_rmse"); }, "no metric 'y_rmse'");
}

TEST(MetricsStandard, ValuesEqualTheIndividualFunctions) {
  const sim::Log log = FullLog();
  MetricOptions opt;
  opt.window = TimeWindow::After(1.0);
  opt.settling_band = 0.1;
  opt.settling_fraction = 0.5;
  opt.overshoot = true;
  const MetricSet set = ComputeStandardMetrics(log, opt);
  const NormErrorStats pos = PositionErrorStatistics(log, opt.window);
  EXPECT_EQ(set.Value("pos_rmse"), pos.rmse);
  EXPECT_EQ(set.Value("pos_final"), pos.final_value);
  EXPECT_EQ(set.Value("att_max"), 0.1);
  EXPECT_EQ(set.Value("settling_time_pos"), *SettlingTime(log, "err.pos", 0.1, opt.window));
  // err.pos(1) = 2/e; half of it is reached ln 2 s later.
  EXPECT_NEAR(set.Value("settling_time_pos_rel"), std::log(2.0), 0.01);
  EXPECT_EQ(set.Value("theta_itae"), DofErrorStatistics(log, 4, opt.window).itae);
  EXPECT_EQ(set.Value("z_overshoot"), 0.0);
  EXPECT_EQ(set.Value("effort"), ControlEffort(log, TauSignal::kApplied, DofMask::All(), opt.window));
  EXPECT_EQ(set.Value("tv_tau_cmd"),
            TauTotalVariation(log, TauSignal::kCommanded, DofMask::All(), opt.window).total);
  EXPECT_EQ(set.Value("saturated_fraction"), 0.0);
  EXPECT_EQ(set.Value("compute_ns_p99"), 1500.0);
  // Nine 2 N jumps per DOF after t = 1 s (k = 200, 300, ..., 1000; the jump at k = 100 enters
  // the window as its first sample and has no predecessor inside it).
  EXPECT_NEAR(set.Value("tv_tau"), 6.0 * 9.0 * 2.0, 1e-12);
}

TEST(MetricsStandard, UndefinedResultsAreNaN) {
  MetricOptions opt;
  opt.settling_band = 1e-6;  // err.pos = 2 e^{-t} is 0.013 m at the window end t = 5 s: never inside
  opt.overshoot = true;
  opt.window = TimeWindow::Between(0.0, 5.0);
  const MetricSet set = ComputeStandardMetrics(FullLog(), opt);
  EXPECT_TRUE(std::isnan(set.Value("settling_time_pos")));
  EXPECT_EQ(set.Value("x_overshoot"), 0.0);            // monotone decay
  EXPECT_TRUE(std::isnan(set.Value("y_overshoot")));  // err.y starts at 0: no step to refer to
}

TEST(MetricsStandard, OptionErrorsAndMissingColumns) {
  MetricOptions bad;
  bad.settling_band = 0.0;
  ExpectErrorContains([&] { ComputeStandardMetrics(FullLog(), bad); }, "settling_band");
  MetricOptions bad_fraction;
  bad_fraction.settling_fraction = -0.1;
  ExpectErrorContains([&] { ComputeStandardMetrics(FullLog(), bad_fraction); }, "settling_fraction");
  MetricOptions bad_window;
  bad_window.window = TimeWindow::Between(3.0, 2.0);
  ExpectErrorContains([&] { ComputeStandardMetrics(FullLog(), bad_window); }, "must be less than");

  // A log reloaded from log.csv has no compute_ns (it is non-deterministic).
  const sim::Log no_ns = FullLog(false);
  ExpectErrorContains([&] { ComputeStandardMetrics(no_ns); }, "no column 'compute_ns'");
  MetricOptions no_compute;
  no_compute.compute_time = false;
  const MetricSet set = ComputeStandardMetrics(no_ns, no_compute);
  EXPECT_EQ(set.Find("compute_ns_mean"), nullptr);
  EXPECT_EQ(set.metrics.back().name, "saturated_fraction");

  const auto t = Times(11, 0.1);
  const auto only_pos = OneColumnLog(t, "err.pos", std::vector<double>(t.size(), 1.0));
  ExpectErrorContains([&] { ComputeStandardMetrics(only_pos); }, "no column 'err.att'");
}

// ---------------------------------------------------------------------------------------------
// Seed 000: exponential-coordinate MNE (eqs. (2)-(4)) and model-match MAE (Sec. III-B).

/// A pose/velocity log for the SE(3) metrics: every column constant except those given by `set`.
sim::Log PoseLog(const std::vector<double>& t, const std::function<void(std::size_t, std::vector<std::vector<double>>*,
                                                                        const std::vector<std::string>&)>& set,
                 bool with_quaternion) {
  std::vector<std::string> names = {"t"};
  for (const char* n : {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"}) {
    names.push_back(n);
    names.push_back(std::string("ref.") + n);
  }
  std::vector<std::vector<double>> cols(names.size(), std::vector<double>(t.size(), 0.0));
  cols[0] = t;
  for (std::size_t k = 0; k < t.size(); ++k) set(k, &cols, names);
  if (with_quaternion) {
    auto col = [&](const std::string& n) -> std::vector<double>& {
      return cols[std::find(names.begin(), names.end(), n) - names.begin()];
    };
    std::vector<double> qw(t.size()), qx(t.size()), qy(t.size()), qz(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) {
      // Hamilton quaternion of Euler zyx angles (phi, theta, psi).
      const double cr = std::cos(col("phi")[k] / 2), sr = std::sin(col("phi")[k] / 2);
      const double cp = std::cos(col("theta")[k] / 2), sp = std::sin(col("theta")[k] / 2);
      const double cy = std::cos(col("psi")[k] / 2), sy = std::sin(col("psi")[k] / 2);
      qw[k] = cr * cp * cy + sr * sp * sy;
      qx[k] = sr * cp * cy - cr * sp * sy;
      qy[k] = cr * sp * cy + sr * cp * sy;
      qz[k] = cr * cp * sy - sr * sp * cy;
    }
    names.insert(names.end(), {"qw", "qx", "qy", "qz"});
    cols.push_back(qw);
    cols.push_back(qx);
    cols.push_back(qy);
    cols.push_back(qz);
  }
  return sim::Log::FromColumns(names, cols);
}

void SetCol(std::vector<std::vector<double>>* cols, const std::vector<std::string>& names, const std::string& n,
            std::size_t k, double v) {
  (*cols)[std::find(names.begin(), names.end(), n) - names.begin()][k] = v;
}

TEST(Se3Metrics, PositionErrorOfPureTranslationAndPureRotation) {
  const auto t = Times(11, 0.5);
  for (bool quat : {false, true}) {
    // Translation only (R_a = R_d = I): dpsi = [p_a - p_d; 0], |dpsi| = |(0.3, 0.4, 0)| = 0.5.
    const auto a = PoseLog(t, [](std::size_t k, auto* c, const auto& n) {
      SetCol(c, n, "x", k, 1.3);
      SetCol(c, n, "ref.x", k, 1.0);
      SetCol(c, n, "y", k, -0.6);
      SetCol(c, n, "ref.y", k, -1.0);
    }, quat);
    EXPECT_NEAR(Se3TrackingMneOf(a).position_mne, 0.5, 1e-12);
    EXPECT_NEAR(Se3TrackingMneOf(a).velocity_mne, 0.0, 1e-15);
    // Rotation about z by alpha plus a translation d along z (p parallel to w, so
    // J_l^-1(w) p = p): dpsi = (0, 0, d, 0, 0, alpha), |dpsi| = sqrt(d^2 + alpha^2).
    const double d = 0.3, alpha = 0.4;
    const auto b = PoseLog(t, [&](std::size_t k, auto* c, const auto& n) {
      SetCol(c, n, "z", k, 2.0 + d);
      SetCol(c, n, "ref.z", k, 2.0);
      SetCol(c, n, "psi", k, 1.0 + alpha);
      SetCol(c, n, "ref.psi", k, 1.0);
    }, quat);
    EXPECT_NEAR(Se3TrackingMneOf(b).position_mne, std::hypot(d, alpha), 1e-12) << "quaternion " << quat;
  }
}

TEST(Se3Metrics, VelocityErrorComparesInTheActualFrame) {
  // Actual yawed by alpha w.r.t. the desired pose: ^a v_d = Ad_{dH^-1} ^d v_d = R_z(alpha)^T v_d
  // for dH = [R_z(alpha) 0; 0 1]. An actual velocity equal to that has dv = 0; a surge excess of
  // 0.2 m/s on top of it gives |dv| = 0.2.
  const double alpha = 0.5;
  const auto t = Times(5, 1.0);
  for (double extra : {0.0, 0.2}) {
    const auto log = PoseLog(t, [&](std::size_t k, auto* c, const auto& n) {
      SetCol(c, n, "psi", k, alpha);
      SetCol(c, n, "ref.u", k, 1.0);
      SetCol(c, n, "ref.r", k, 0.1);
      SetCol(c, n, "u", k, std::cos(alpha) + extra);
      SetCol(c, n, "v", k, -std::sin(alpha));
      SetCol(c, n, "r", k, 0.1);
    }, true);
    EXPECT_NEAR(Se3TrackingMneOf(log).velocity_mne, extra, 1e-12);
    EXPECT_NEAR(Se3TrackingMneOf(log).position_mne, alpha, 1e-12);
  }
}

TEST(Se3Metrics, MneIsATimeAverageAndConsecutiveWindowsSplitTheLog) {
  // |dpsi(t)| = t (x error) and |dv(t)| = 2 t on [0, 10] s, h = 0.5 s: the trapezoid is exact for
  // linear signals, so the MNE over [a, b] is (a + b) / 2 and (a + b).
  const auto t = Times(21, 0.5);
  const auto log = PoseLog(t, [&](std::size_t k, auto* c, const auto& n) {
    SetCol(c, n, "x", k, t[k]);
    SetCol(c, n, "u", k, 2.0 * t[k]);
  }, false);
  const Se3TrackingMne all = Se3TrackingMneOf(log);
  EXPECT_NEAR(all.position_mne, 5.0, 1e-12);
  EXPECT_NEAR(all.velocity_mne, 10.0, 1e-12);
  const auto w = Se3TrackingMneWindows(log, 4.0);
  ASSERT_EQ(w.size(), 2u);  // [0, 4], [4, 8]; [8, 12] is incomplete
  EXPECT_EQ(w[0].t_from, 0.0);
  EXPECT_EQ(w[0].t_to, 4.0);
  EXPECT_EQ(w[1].t_from, 4.0);
  EXPECT_EQ(w[1].t_to, 8.0);
  EXPECT_NEAR(w[0].position_mne, 2.0, 1e-12);
  EXPECT_NEAR(w[1].position_mne, 6.0, 1e-12);
  EXPECT_NEAR(w[1].velocity_mne, 12.0, 1e-12);
  // A span restricts where the windows start; 5 s windows fit exactly twice into [0, 10].
  EXPECT_EQ(Se3TrackingMneWindows(log, 5.0).size(), 2u);
  const auto w2 = Se3TrackingMneWindows(log, 3.0, TimeWindow::After(1.0));
  ASSERT_EQ(w2.size(), 3u);
  EXPECT_NEAR(w2[2].position_mne, 8.5, 1e-12);  // [7, 10]
  ExpectErrorContains([&] { Se3TrackingMneWindows(log, 20.0); }, "no complete MNE window of 20 s");
  ExpectErrorContains([&] { Se3TrackingMneWindows(log, 0.0); }, "window length must be a positive");
  ExpectErrorContains([&] { Se3TrackingMneOf(OneColumnLog(t, "x", t)); }, "no column 'ref.x'");
}

TEST(ModelMatchMae, MeanAbsoluteErrorPerStateWithInterpolationAndWrappedAngles) {
  // Simulated on a 0.1 s grid, "actual" on a 0.25 s grid; all signals linear in t, so linear
  // interpolation is exact and each MAE equals the constant offset.
  const auto ts = Times(101, 0.1);   // [0, 10]
  const auto ta = Times(41, 0.25);   // [0, 10]
  const std::vector<std::string> names = {"t", "phi", "theta", "u", "v", "w", "p", "q", "r"};
  const double offset[8] = {0.1, 0.02, 0.03, 0.04, 0.05, 0.006, 0.007, 0.008};
  auto make = [&](const std::vector<double>& t, bool actual) {
    std::vector<std::vector<double>> cols = {t};
    for (int i = 0; i < 8; ++i) {
      cols.push_back(Map(t, [&](double tt) {
        // Roll near +-pi: the simulated phi is pi - 0.05 (constant), the actual crosses the
        // wrap: -pi + 0.05 ... the wrapped difference is 0.1 in magnitude.
        if (i == 0) return actual ? -kPi + 0.05 : kPi - 0.05;
        return 0.1 * (i + 1) * tt + (actual ? offset[i] : 0.0);
      }));
    }
    return sim::Log::FromColumns(names, cols);
  };
  const StateMae m = ModelMatchMae(make(ts, false), make(ta, true));
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(m.mae[i], offset[i], 1e-12) << StateMae::kStates[i];
  EXPECT_EQ(m.Of("theta"), m.mae[1]);
  ExpectErrorContains([&] { (void)m.Of("psi"); }, "unknown model-match state 'psi'");
  // A window inside the actual span is fine; samples outside it are an error.
  EXPECT_NEAR(ModelMatchMae(make(ts, false), make(ta, true), TimeWindow::Between(2.0, 3.0)).mae[2], 0.03, 1e-12);
  const auto short_actual = make(Times(11, 0.25), true);  // [0, 2.5]
  ExpectErrorContains([&] { ModelMatchMae(make(ts, false), short_actual); }, "the actual log spans [0, 2.5] s");
  EXPECT_NEAR(ModelMatchMae(make(ts, false), short_actual, TimeWindow::Between(0.0, 2.5)).mae[3], 0.04, 1e-12);
}


// ---------------------------------------------------------------------------------------------
// Streaming: StandardMetricsAccumulator fed in chunks (logs streamed to disk, issue 14 item 5).

/// Rows [begin, end) of a log as a log of their own.
sim::Log Rows(const sim::Log& log, std::size_t begin, std::size_t end) {
  std::vector<std::vector<double>> cols;
  for (int c = 0; c < log.num_columns(); ++c) {
    const auto& v = log.column(c);
    cols.emplace_back(v.begin() + static_cast<std::ptrdiff_t>(begin), v.begin() + static_cast<std::ptrdiff_t>(end));
  }
  return sim::Log::FromColumns(log.names(), std::move(cols));
}

/// FullLog with every column varying: saturation toggling, chattering tau, compute_ns spread.
sim::Log RichLog() {
  sim::Log base = FullLog();
  std::vector<std::vector<double>> cols;
  for (int c = 0; c < base.num_columns(); ++c) cols.push_back(base.column(c));
  const auto& t = base.column("t");
  for (int c = 0; c < base.num_columns(); ++c) {
    const std::string& n = base.names()[static_cast<std::size_t>(c)];
    auto& v = cols[static_cast<std::size_t>(c)];
    for (std::size_t k = 0; k < v.size(); ++k) {
      const double s = t[k];
      if (n == "saturated") v[k] = (k / 37) % 2 == 0 ? 1.0 : 0.0;
      if (n == "compute_ns") v[k] = 800.0 + 700.0 * std::sin(0.37 * static_cast<double>(k)) + (k % 97 == 0 ? 9e4 : 0.0);
      if (n.rfind("tau", 0) == 0) v[k] += 3.0 * std::sin(50.0 * s + static_cast<double>(c));
      if (n == "err.pos") v[k] = std::abs(2.0 * std::exp(-s) * std::cos(3.0 * s));
    }
  }
  return sim::Log::FromColumns(base.names(), std::move(cols));
}

void ExpectSameMetrics(const MetricSet& a, const MetricSet& b) {
  ASSERT_EQ(Names(a), Names(b));
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double x = a.metrics[i].value, y = b.metrics[i].value;
    if (std::isnan(x) || std::isnan(y)) {
      EXPECT_TRUE(std::isnan(x) && std::isnan(y)) << a.metrics[i].name;
    } else {
      EXPECT_EQ(x, y) << a.metrics[i].name;
    }
  }
}

TEST(MetricsStreaming, ChunksGiveTheSameMetricsBitForBit) {
  const sim::Log log = RichLog();
  MetricOptions opt;
  opt.window = TimeWindow::Between(0.5, 9.0);
  opt.settling_band = 0.05;
  opt.settling_fraction = 0.2;
  opt.overshoot = true;
  const MetricSet whole = ComputeStandardMetrics(log, opt);
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{2}, std::size_t{37}, std::size_t{1000}}) {
    StandardMetricsAccumulator acc(log.names(), opt);
    for (std::size_t b = 0; b < log.rows(); b += chunk) acc.Add(Rows(log, b, std::min(b + chunk, log.rows())));
    EXPECT_EQ(acc.rows_seen(), log.rows());
    ExpectSameMetrics(acc.Finish(), whole);
  }
  // The fold against the individual functions (separate implementations in metrics.cpp).
  EXPECT_EQ(whole.Value("pos_rmse"), PositionErrorStatistics(log, opt.window).rmse);
  EXPECT_EQ(whole.Value("pos_mne"), PositionErrorStatistics(log, opt.window).mne);
  EXPECT_EQ(whole.Value("settling_time_pos"), *SettlingTime(log, "err.pos", 0.05, opt.window));
  EXPECT_EQ(whole.Value("settling_time_pos_rel"), *SettlingTimeRelative(log, "err.pos", 0.2, opt.window));
  for (int i = 0; i < 6; ++i) {
    const DofErrorStats d = DofErrorStatistics(log, i, opt.window);
    const std::string eta(kEtaNames[i]);
    EXPECT_EQ(whole.Value(eta + "_rmse"), d.rmse) << eta;
    EXPECT_EQ(whole.Value(eta + "_iae"), d.iae) << eta;
    EXPECT_EQ(whole.Value(eta + "_itae"), d.itae) << eta;
    EXPECT_EQ(whole.Value(eta + "_max"), d.max_abs) << eta;
    const auto o = Overshoot(log, ErrorColumn(i), opt.window);
    if (o) {
      EXPECT_EQ(whole.Value(eta + "_overshoot"), *o) << eta;
    }
  }
  EXPECT_EQ(whole.Value("effort"), ControlEffort(log, TauSignal::kApplied, DofMask::All(), opt.window));
  EXPECT_EQ(whole.Value("effort_cmd"), ControlEffort(log, TauSignal::kCommanded, DofMask::All(), opt.window));
  const TauVariation tv = TauTotalVariation(log, TauSignal::kApplied, DofMask::All(), opt.window);
  EXPECT_EQ(whole.Value("tv_tau"), tv.total);
  EXPECT_EQ(whole.Value("tv_tau_per_s"), tv.per_second);
  EXPECT_EQ(whole.Value("saturated_fraction"), SaturatedFraction(log, opt.window));
  EXPECT_GT(whole.Value("saturated_fraction"), 0.3);
  const ComputeTimeStats c = ComputeTimeStatistics(log, opt.window);
  EXPECT_EQ(whole.Value("compute_ns_mean"), c.mean_ns);
  EXPECT_EQ(whole.Value("compute_ns_p99"), c.p99_ns);
  EXPECT_EQ(whole.Value("compute_ns_max"), c.max_ns);
}

TEST(MetricsStreaming, PercentileFromTheHistogramBeyondTheExactLimit) {
  const sim::Log log = RichLog();
  MetricOptions opt;
  StandardMetricsAccumulator acc(log.names(), opt, /*exact_percentile_limit=*/100);
  for (std::size_t b = 0; b < log.rows(); b += 64) acc.Add(Rows(log, b, std::min(b + 64, log.rows())));
  const MetricSet streamed = acc.Finish();
  const double exact = ComputeTimeStatistics(log).p99_ns;
  EXPECT_NE(streamed.Value("compute_ns_p99"), exact);  // estimated...
  EXPECT_NEAR(streamed.Value("compute_ns_p99"), exact, 5e-4 * exact);  // ...to 0.05 %
  EXPECT_NE(streamed.Find("compute_ns_p99")->description.find("histogram"), std::string::npos);
  EXPECT_EQ(streamed.Value("compute_ns_mean"), ComputeStandardMetrics(log).Value("compute_ns_mean"));
  EXPECT_EQ(streamed.Value("pos_rmse"), ComputeStandardMetrics(log).Value("pos_rmse"));
}

TEST(MetricsStreaming, ErrorsNameTheGlobalRowAndTheWindow) {
  const sim::Log log = RichLog();
  {
    StandardMetricsAccumulator acc(log.names(), {});
    acc.Add(Rows(log, 500, 600));
    ExpectErrorContains([&] { acc.Add(Rows(log, 0, 10)); }, "t decreases at row 100");
  }
  {
    MetricOptions late;
    late.window = TimeWindow::After(50.0);
    StandardMetricsAccumulator acc(log.names(), late);
    acc.Add(log);
    ExpectErrorContains([&] { (void)acc.Finish(); }, "contains no log samples (the log spans [0, 10] s)");
  }
  {
    StandardMetricsAccumulator acc(log.names(), {});
    ExpectErrorContains([&] { (void)acc.Finish(); }, "the log has no rows");
    acc.Add(Rows(log, 0, 1));
    ExpectErrorContains([&] { (void)acc.Finish(); }, "at least two samples");
  }
  ExpectErrorContains([&] { StandardMetricsAccumulator({"t", "err.pos"}, {}); }, "no column 'err.att'");
}

}  // namespace
}  // namespace uvtrack::metrics
