// The standard metric set as a fold over log rows (StandardMetricsAccumulator) and
// ComputeStandardMetrics on top of it. Every sum runs in the same order and with the same
// arithmetic as the individual functions in metrics.cpp, so the results are bit-identical to
// them (tests/unit/metrics_test.cpp, MetricsStandard.* and MetricsStreaming.*); docs/metrics.md
// has the definitions.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/metrics/metrics.hpp"

namespace uvtrack::metrics {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double MaxOf(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return kNaN;
  return std::max(a, b);
}

int RequireIndex(const std::vector<std::string>& names, const std::string& name, std::string_view purpose) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  throw Error("metrics: log has no column '" + name + "' (needed for " + std::string(purpose) + ")");
}

/// NormErrorStatistics as a fold.
struct NormFold {
  int col = -1;
  double max = 0.0, sum_abs = 0.0, sum_sq = 0.0, prev = 0.0;
  void Add(bool first, double dt, double v) {
    const double a = std::abs(v);
    max = first ? a : MaxOf(max, a);
    if (!first) {
      sum_abs += 0.5 * dt * (a + prev);
      sum_sq += 0.5 * dt * (a * a + prev * prev);
    }
    prev = a;
  }
};

/// DofErrorStatistics as a fold (t0: the window's first sample time).
struct DofFold {
  int col = -1;
  double max_abs = 0.0, iae = 0.0, itae = 0.0, sum_sq = 0.0, prev = 0.0;
  void Add(bool first, double t, double t_prev, double t0, double v) {
    const double a = std::abs(v);
    max_abs = first ? a : MaxOf(max_abs, a);
    if (!first) {
      const double dt = t - t_prev, b = prev;
      iae += 0.5 * dt * (a + b);
      itae += 0.5 * dt * ((t - t0) * a + (t_prev - t0) * b);
      sum_sq += 0.5 * dt * (a * a + b * b);
    }
    prev = a;
  }
};

/// SettlingCore as a fold: remembers the last sample outside the band and the one after it.
struct SettlingFold {
  double band = 0.0;
  bool band_nan = false;
  bool any_outside = false, last_inside = false, need_next = false;
  double t_out = 0.0, a_out = 0.0, t_next = 0.0, a_next = 0.0;
  void Add(double t, double v) {
    const double a = std::abs(v);
    if (a <= band) {  // NaN is outside: the comparison is false
      if (need_next) {
        t_next = t;
        a_next = a;
        need_next = false;
      }
      last_inside = true;
    } else {
      any_outside = true;
      t_out = t;
      a_out = a;
      need_next = true;
      last_inside = false;
    }
  }
  std::optional<double> Result(double t0) const {
    if (band_nan || !last_inside) return std::nullopt;
    if (!any_outside) return 0.0;
    double t_cross = t_next;
    if (std::isfinite(a_out) && a_out > a_next) {
      t_cross = t_out + (a_out - band) / (a_out - a_next) * (t_next - t_out);
    }
    return t_cross - t0;
  }
};

/// Overshoot as a fold.
struct OvershootFold {
  int col = -1;
  double e0 = 0.0, sign = 1.0, peak = 0.0;
  void Add(bool first, double v) {
    if (first) {
      e0 = v;
      sign = e0 > 0.0 ? 1.0 : -1.0;
    }
    peak = MaxOf(peak, -sign * v);
  }
  std::optional<double> Result() const {
    if (e0 == 0.0 || !std::isfinite(e0)) return std::nullopt;
    return peak / std::abs(e0);
  }
};

/// ControlEffort and TauTotalVariation of one signal as a fold.
struct TauFold {
  std::array<int, 6> cols{-1, -1, -1, -1, -1, -1};
  double effort = 0.0, prev_sq = 0.0;
  std::array<double, 6> prev{}, tv{};
  void Add(bool first, double dt, const sim::Log& chunk, std::size_t row) {
    double sq = 0.0;
    for (int i = 0; i < 6; ++i) {
      if (cols[i] < 0) continue;
      const double v = chunk.column(cols[i])[row];
      sq += v * v;
      if (!first) tv[i] += std::abs(v - prev[i]);
      prev[i] = v;
    }
    if (!first) effort += 0.5 * dt * (prev_sq + sq);
    prev_sq = sq;
  }
  double TotalVariation() const {
    double total = 0.0;
    for (int i = 0; i < 6; ++i) {
      if (cols[i] >= 0) total += tv[i];
    }
    return total;
  }
};

/// Logarithmic histogram for the streaming percentile: bins of ratio 1.001 over [1, 1e13) ns,
/// with an underflow (< 1) and an overflow (>= 1e13) bin represented by the mean of their values.
class LogHistogram {
 public:
  static constexpr double kRatio = 1.001;
  static constexpr double kLow = 1.0, kHigh = 1e13;
  LogHistogram() : bins_(static_cast<std::size_t>(std::ceil(std::log(kHigh / kLow) / std::log(kRatio))), 0) {}
  void Add(double v) {
    if (std::isnan(v)) {
      nan_ = true;
      return;
    }
    ++n_;
    if (v < kLow) {
      ++under_n_;
      under_sum_ += v;
    } else if (v >= kHigh) {
      ++over_n_;
      over_sum_ += v;
    } else {
      const auto b = static_cast<std::size_t>(std::log(v / kLow) / std::log(kRatio));
      ++bins_[std::min(b, bins_.size() - 1)];
    }
  }
  /// The percentile with the interpolation rule of Percentile(), each order statistic replaced by
  /// the geometric centre of its bin.
  double Percentile(double percent) const {
    if (nan_) return kNaN;
    if (n_ == 0) throw Error("metrics: percentile of an empty set");
    const double h = static_cast<double>(n_ - 1) * percent / 100.0;
    const auto lo = static_cast<std::uint64_t>(std::floor(h));
    const std::uint64_t hi = std::min<std::uint64_t>(lo + 1, n_ - 1);
    const double x_lo = OrderStatistic(lo), x_hi = OrderStatistic(hi);
    return x_lo + (h - static_cast<double>(lo)) * (x_hi - x_lo);
  }

 private:
  double OrderStatistic(std::uint64_t k) const {
    if (k < under_n_) return under_sum_ / static_cast<double>(under_n_);
    std::uint64_t seen = under_n_;
    for (std::size_t b = 0; b < bins_.size(); ++b) {
      seen += bins_[b];
      if (k < seen) return kLow * std::pow(kRatio, static_cast<double>(b) + 0.5);
    }
    return over_sum_ / static_cast<double>(over_n_);
  }
  std::vector<std::uint64_t> bins_;
  std::uint64_t n_ = 0, under_n_ = 0, over_n_ = 0;
  double under_sum_ = 0.0, over_sum_ = 0.0;
  bool nan_ = false;
};

}  // namespace

struct StandardMetricsAccumulator::Impl {
  MetricOptions options;
  std::size_t exact_limit = 0;
  int c_t = -1, c_sat = -1, c_ns = -1;
  NormFold pos, att;
  std::array<DofFold, 6> dof;
  std::array<OvershootFold, 6> over;
  SettlingFold settle, settle_rel;
  TauFold applied, commanded;
  double held = 0.0, prev_sat = 0.0;
  double ns_sum = 0.0, ns_max = 0.0;
  std::vector<double> ns_values;
  std::unique_ptr<LogHistogram> ns_hist;
  std::size_t ns_count = 0;
  // Time bookkeeping.
  std::size_t rows = 0, in_window = 0;
  double t_first_row = 0.0, t_last_row = 0.0;
  double t0 = 0.0, t_prev = 0.0, t_last = 0.0;
  std::size_t num_columns = 0;

  void AddRow(const sim::Log& chunk, std::size_t r);
};

StandardMetricsAccumulator::StandardMetricsAccumulator(const std::vector<std::string>& names,
                                                       const MetricOptions& options,
                                                       std::size_t exact_percentile_limit)
    : impl_(std::make_unique<Impl>()) {
  if (!(options.settling_band > 0.0) || !std::isfinite(options.settling_band)) {
    throw Error("metrics: settling_band must be a positive finite number of metres, got " +
                FormatNumber(options.settling_band, 9));
  }
  if (options.settling_fraction &&
      (!(*options.settling_fraction > 0.0) || !std::isfinite(*options.settling_fraction))) {
    throw Error("metrics: settling_fraction must be a positive finite number, got " +
                FormatNumber(*options.settling_fraction, 9));
  }
  Impl& m = *impl_;
  m.options = options;
  m.exact_limit = exact_percentile_limit;
  m.num_columns = names.size();
  // Looked up in the order ComputeStandardMetrics has always needed them (the first missing
  // column is the one reported).
  m.pos.col = RequireIndex(names, "err.pos", "the error statistics of err.pos");
  m.c_t = RequireIndex(names, "t", "the time window");
  m.att.col = RequireIndex(names, "err.att", "the error statistics of err.att");
  for (int i = 0; i < 6; ++i) {
    if (!options.dofs.has(i)) continue;
    const std::string e = ErrorColumn(i);
    m.dof[i].col = RequireIndex(names, e, "the per-DOF error integrals of " + e);
    if (options.overshoot) m.over[i].col = m.dof[i].col;
  }
  for (int i = 0; i < 6; ++i) {
    if (options.dofs.has(i)) m.applied.cols[i] = RequireIndex(names, TauColumn(TauSignal::kApplied, i), "the control effort");
  }
  for (int i = 0; i < 6; ++i) {
    if (options.dofs.has(i)) {
      m.commanded.cols[i] = RequireIndex(names, TauColumn(TauSignal::kCommanded, i), "the control effort");
    }
  }
  m.c_sat = RequireIndex(names, "saturated", "the saturated fraction");
  if (options.compute_time) m.c_ns = RequireIndex(names, "compute_ns", "the controller compute-time statistics");
  const TimeWindow& w = options.window;
  if (std::isnan(w.t_from) || std::isnan(w.t_to)) throw Error("metrics: a time window bound is NaN");
  if (!(w.t_from < w.t_to)) {
    throw Error("metrics: window start t_from = " + FormatNumber(w.t_from, 9) +
                " s must be less than its end t_to = " + FormatNumber(w.t_to, 9) + " s");
  }
  m.settle.band = options.settling_band;
}

StandardMetricsAccumulator::~StandardMetricsAccumulator() = default;
StandardMetricsAccumulator::StandardMetricsAccumulator(StandardMetricsAccumulator&&) noexcept = default;
StandardMetricsAccumulator& StandardMetricsAccumulator::operator=(StandardMetricsAccumulator&&) noexcept = default;

std::size_t StandardMetricsAccumulator::rows_seen() const { return impl_->rows; }

void StandardMetricsAccumulator::Impl::AddRow(const sim::Log& chunk, std::size_t r) {
  const double t = chunk.column(c_t)[r];
  if (!std::isfinite(t)) throw Error("metrics: log time t is not finite at row " + std::to_string(rows));
  if (rows > 0 && t < t_last_row) {
    throw Error("metrics: log time t decreases at row " + std::to_string(rows) + " (" + FormatNumber(t_last_row, 9) +
                " -> " + FormatNumber(t, 9) + " s)");
  }
  if (rows == 0) t_first_row = t;
  t_last_row = t;
  ++rows;
  if (t < options.window.t_from || t > options.window.t_to) return;

  const bool first = in_window == 0;
  if (first) t0 = t;
  const double dt = first ? 0.0 : t - t_prev;
  pos.Add(first, dt, chunk.column(pos.col)[r]);
  att.Add(first, dt, chunk.column(att.col)[r]);
  const double e_pos = chunk.column(pos.col)[r];
  settle.Add(t, e_pos);
  if (options.settling_fraction) {
    if (first) {
      settle_rel.band = *options.settling_fraction * std::abs(e_pos);
      settle_rel.band_nan = std::isnan(settle_rel.band);
    }
    settle_rel.Add(t, e_pos);
  }
  for (int i = 0; i < 6; ++i) {
    if (dof[i].col < 0) continue;
    const double e = chunk.column(dof[i].col)[r];
    dof[i].Add(first, t, t_prev, t0, e);
    if (over[i].col >= 0) over[i].Add(first, e);
  }
  applied.Add(first, dt, chunk, r);
  commanded.Add(first, dt, chunk, r);
  const double sat = chunk.column(c_sat)[r];
  if (!first) held += prev_sat * dt;
  prev_sat = sat;
  if (c_ns >= 0) {
    const double c = chunk.column(c_ns)[r];
    ns_sum += c;
    ns_max = first ? c : MaxOf(ns_max, c);
    ++ns_count;
    if (ns_hist) {
      ns_hist->Add(c);
    } else {
      ns_values.push_back(c);
      if (ns_values.size() > exact_limit) {
        ns_hist = std::make_unique<LogHistogram>();
        for (double v : ns_values) ns_hist->Add(v);
        std::vector<double>().swap(ns_values);
      }
    }
  }
  t_prev = t;
  t_last = t;
  ++in_window;
}

void StandardMetricsAccumulator::Add(const sim::Log& chunk) {
  UVTRACK_CHECK(static_cast<std::size_t>(chunk.num_columns()) == impl_->num_columns,
                "StandardMetricsAccumulator: the chunk's columns differ from the layout it was built with");
  for (std::size_t r = 0; r < chunk.rows(); ++r) impl_->AddRow(chunk, r);
}

MetricSet StandardMetricsAccumulator::Finish() const {
  const Impl& m = *impl_;
  const MetricOptions& options = m.options;
  if (m.rows == 0) throw Error("metrics: the log has no rows");
  if (m.in_window == 0) {
    throw Error("metrics: window [" + FormatNumber(options.window.t_from, 9) + ", " +
                FormatNumber(options.window.t_to, 9) + "] s contains no log samples (the log spans [" +
                FormatNumber(m.t_first_row, 9) + ", " + FormatNumber(m.t_last_row, 9) + "] s)");
  }
  const double T = m.t_last - m.t0;
  if (!(T > 0.0)) {
    throw Error("metrics: the error statistics of err.pos needs a window with at least two samples spanning a "
                "positive time; the selected window has " + std::to_string(m.in_window) + " sample(s) at t = " +
                FormatNumber(m.t0, 9) + " s");
  }
  MetricSet set;
  auto add = [&](std::string name, double value, std::string unit, std::string description, bool det = true) {
    set.metrics.push_back(Metric{std::move(name), value, std::move(unit), std::move(description), det});
  };
  auto or_nan = [](std::optional<double> v) { return v ? *v : kNaN; };

  add("pos_rmse", std::sqrt(m.pos.sum_sq / T), "m", "RMS of the position error norm err.pos over the window");
  add("pos_mne", m.pos.sum_abs / T, "m", "time mean of the position error norm err.pos");
  add("pos_max", m.pos.max, "m", "maximum of err.pos");
  add("pos_final", m.pos.prev, "m", "err.pos at the last sample of the window");
  add("att_rmse", std::sqrt(m.att.sum_sq / T), "rad", "RMS of the attitude error angle err.att");
  add("att_mne", m.att.sum_abs / T, "rad", "time mean of err.att");
  add("att_max", m.att.max, "rad", "maximum of err.att");
  add("att_final", m.att.prev, "rad", "err.att at the last sample of the window");
  add("settling_time_pos", or_nan(m.settle.Result(m.t0)), "s",
      "time from the window start after which err.pos stays within " + FormatNumber(options.settling_band, 9) +
          " m (NaN: never settles)");
  if (options.settling_fraction) {
    add("settling_time_pos_rel", or_nan(m.settle_rel.Result(m.t0)), "s",
        "time from the window start after which err.pos stays within " + FormatNumber(*options.settling_fraction, 9) +
            " of its initial value (NaN: never settles)");
  }
  for (int i = 0; i < 6; ++i) {
    if (!options.dofs.has(i)) continue;
    const std::string eta(kEtaNames[i]);
    const std::string u = i >= 3 ? "rad" : "m";
    const DofFold& d = m.dof[i];
    add(eta + "_rmse", std::sqrt(d.sum_sq / T), u, "RMS of err." + eta);
    add(eta + "_iae", d.iae, u + " s", "integral of |err." + eta + "| dt");
    add(eta + "_itae", d.itae, u + " s^2", "integral of (t - t_b) |err." + eta + "| dt");
    add(eta + "_max", d.max_abs, u, "maximum of |err." + eta + "|");
  }
  if (options.overshoot) {
    for (int i = 0; i < 6; ++i) {
      if (!options.dofs.has(i)) continue;
      const std::string eta(kEtaNames[i]);
      add(eta + "_overshoot", or_nan(m.over[i].Result()), "1",
          "largest excursion of err." + eta + " opposite to its initial sign, / |initial error| (NaN: zero "
          "initial error)");
    }
  }
  add("effort", m.applied.effort, "N^2 s", "integral of |tau|^2 dt, applied tau (moments contribute (N m)^2 s)");
  add("effort_cmd", m.commanded.effort, "N^2 s", "integral of |tau_cmd|^2 dt, commanded tau");
  const double tv = m.applied.TotalVariation(), tvc = m.commanded.TotalVariation();
  add("tv_tau", tv, "N", "total variation sum_k |tau_k - tau_k-1| of applied tau, summed over DOFs");
  add("tv_tau_per_s", tv / T, "N/s", "tv_tau divided by the window duration");
  add("tv_tau_cmd", tvc, "N", "total variation of commanded tau, summed over DOFs");
  add("tv_tau_cmd_per_s", tvc / T, "N/s", "tv_tau_cmd divided by the window duration");
  add("saturated_fraction", m.held / T, "1", "fraction of the window time with saturated = 1");
  if (options.compute_time) {
    add("compute_ns_mean", m.ns_sum / static_cast<double>(m.ns_count), "ns",
        "mean controller compute time per logged sample (wall clock)", false);
    if (m.ns_hist) {
      add("compute_ns_p99", m.ns_hist->Percentile(99.0), "ns",
          "99th percentile of the controller compute time (wall clock; estimated from a histogram of 0.1 % bins "
          "over " + std::to_string(m.ns_count) + " samples)",
          false);
    } else {
      add("compute_ns_p99", Percentile(m.ns_values, 99.0), "ns",
          "99th percentile of the controller compute time (wall clock)", false);
    }
    add("compute_ns_max", m.ns_max, "ns", "maximum controller compute time (wall clock)", false);
  }
  return set;
}

MetricSet ComputeStandardMetrics(const sim::Log& log, const MetricOptions& options) {
  StandardMetricsAccumulator acc(log.names(), options);
  acc.Add(log);
  return acc.Finish();
}

}  // namespace uvtrack::metrics
