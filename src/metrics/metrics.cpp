#include "uvtrack/metrics/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/math/se3.hpp"

namespace uvtrack::metrics {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The column `name`, or an Error saying which metric needed it.
const std::vector<double>& RequireColumn(const sim::Log& log, std::string_view name, std::string_view purpose) {
  const int i = log.index(name);
  if (i < 0) {
    throw Error("metrics: log has no column '" + std::string(name) + "' (needed for " + std::string(purpose) + ")");
  }
  return log.column(i);
}

std::span<const double> Slice(const std::vector<double>& c, SampleRange r) {
  return std::span<const double>(c).subspan(r.begin, r.size());
}

/// Window duration t_e - t_b; throws when it is not positive (time averages divide by it).
double RequireDuration(std::span<const double> t, std::string_view purpose) {
  const double T = t.back() - t.front();
  if (!(T > 0.0)) {
    throw Error("metrics: " + std::string(purpose) + " needs a window with at least two samples spanning a "
                "positive time; the selected window has " + std::to_string(t.size()) + " sample(s) at t = " +
                FormatNumber(t.front(), 9) + " s");
  }
  return T;
}

void RequireDof(int dof) {
  if (dof < 0 || dof > 5) throw Error("metrics: DOF index " + std::to_string(dof) + " is outside 0..5");
}

/// max that propagates NaN.
double MaxOf(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return kNaN;
  return std::max(a, b);
}

/// Core of both settling-time variants; band >= 0.
std::optional<double> SettlingCore(std::span<const double> t, std::span<const double> e, double band) {
  const std::size_t n = t.size();
  // Walk back from the end while the signal is inside the band (NaN is outside: the comparison
  // is false).
  std::size_t k = n;
  while (k > 0 && std::abs(e[k - 1]) <= band) --k;
  if (k == n) return std::nullopt;  // the last sample is outside the band
  if (k == 0) return 0.0;           // inside from the first sample
  // e[k-1] outside, e[k] inside: linear interpolation of |e| for the crossing.
  const double a = std::abs(e[k - 1]), b = std::abs(e[k]);
  double t_cross = t[k];
  if (std::isfinite(a) && a > b) t_cross = t[k - 1] + (a - band) / (a - b) * (t[k] - t[k - 1]);
  return t_cross - t[0];
}

}  // namespace

SampleRange SelectWindow(const sim::Log& log, const TimeWindow& window) {
  const std::vector<double>& t = RequireColumn(log, "t", "the time window");
  if (t.empty()) throw Error("metrics: the log has no rows");
  if (std::isnan(window.t_from) || std::isnan(window.t_to)) throw Error("metrics: a time window bound is NaN");
  if (!(window.t_from < window.t_to)) {
    throw Error("metrics: window start t_from = " + FormatNumber(window.t_from, 9) +
                " s must be less than its end t_to = " + FormatNumber(window.t_to, 9) + " s");
  }
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k])) throw Error("metrics: log time t is not finite at row " + std::to_string(k));
    if (k > 0 && t[k] < t[k - 1]) {
      throw Error("metrics: log time t decreases at row " + std::to_string(k) + " (" + FormatNumber(t[k - 1], 9) +
                  " -> " + FormatNumber(t[k], 9) + " s)");
    }
  }
  const auto lo = std::lower_bound(t.begin(), t.end(), window.t_from);
  const auto hi = std::upper_bound(t.begin(), t.end(), window.t_to);
  SampleRange r{static_cast<std::size_t>(lo - t.begin()), static_cast<std::size_t>(hi - t.begin())};
  if (r.end <= r.begin) {
    throw Error("metrics: window [" + FormatNumber(window.t_from, 9) + ", " + FormatNumber(window.t_to, 9) +
                "] s contains no log samples (the log spans [" + FormatNumber(t.front(), 9) + ", " +
                FormatNumber(t.back(), 9) + "] s)");
  }
  return r;
}

double TrapezoidIntegral(std::span<const double> t, std::span<const double> f) {
  if (t.size() != f.size()) throw Error("metrics: TrapezoidIntegral needs t and f of the same length");
  double s = 0.0;
  for (std::size_t k = 1; k < t.size(); ++k) s += 0.5 * (t[k] - t[k - 1]) * (f[k] + f[k - 1]);
  return s;
}

double Percentile(std::span<const double> values, double percent) {
  if (values.empty()) throw Error("metrics: percentile of an empty set");
  if (!(percent >= 0.0 && percent <= 100.0)) {
    throw Error("metrics: percentile " + FormatNumber(percent, 9) + " is outside [0, 100]");
  }
  std::vector<double> x(values.begin(), values.end());
  for (double v : x) {
    if (std::isnan(v)) return kNaN;
  }
  std::sort(x.begin(), x.end());
  const double h = static_cast<double>(x.size() - 1) * percent / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, x.size() - 1);
  return x[lo] + (h - static_cast<double>(lo)) * (x[hi] - x[lo]);
}

std::string ErrorColumn(int dof) {
  RequireDof(dof);
  return "err." + std::string(kEtaNames[dof]);
}

std::string TauColumn(TauSignal signal, int dof) {
  RequireDof(dof);
  return std::string(signal == TauSignal::kApplied ? "tau." : "tau_cmd.") + std::string(kTauNames[dof]);
}

NormErrorStats NormErrorStatistics(const sim::Log& log, std::string_view column, const TimeWindow& window) {
  const std::string purpose = "the error statistics of " + std::string(column);
  const auto& ec = RequireColumn(log, column, purpose);
  const SampleRange r = SelectWindow(log, window);
  const auto t = Slice(log.column("t"), r);
  const auto e = Slice(ec, r);
  const double T = RequireDuration(t, purpose);
  NormErrorStats s;
  double sum_abs = 0.0, sum_sq = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double a = std::abs(e[k]);
    s.max = k == 0 ? a : MaxOf(s.max, a);
    if (k > 0) {
      const double dt = t[k] - t[k - 1], b = std::abs(e[k - 1]);
      sum_abs += 0.5 * dt * (a + b);
      sum_sq += 0.5 * dt * (a * a + b * b);
    }
  }
  s.mne = sum_abs / T;
  s.rmse = std::sqrt(sum_sq / T);
  s.final_value = std::abs(e.back());
  return s;
}

NormErrorStats PositionErrorStatistics(const sim::Log& log, const TimeWindow& window) {
  return NormErrorStatistics(log, "err.pos", window);
}

NormErrorStats AttitudeErrorStatistics(const sim::Log& log, const TimeWindow& window) {
  return NormErrorStatistics(log, "err.att", window);
}

DofErrorStats DofErrorStatistics(const sim::Log& log, int dof, const TimeWindow& window) {
  const std::string name = ErrorColumn(dof);
  const std::string purpose = "the per-DOF error integrals of " + name;
  const auto& ec = RequireColumn(log, name, purpose);
  const SampleRange r = SelectWindow(log, window);
  const auto t = Slice(log.column("t"), r);
  const auto e = Slice(ec, r);
  const double T = RequireDuration(t, purpose);
  DofErrorStats s;
  double sum_sq = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double a = std::abs(e[k]);
    s.max_abs = k == 0 ? a : MaxOf(s.max_abs, a);
    if (k > 0) {
      const double dt = t[k] - t[k - 1], b = std::abs(e[k - 1]);
      s.iae += 0.5 * dt * (a + b);
      s.itae += 0.5 * dt * ((t[k] - t[0]) * a + (t[k - 1] - t[0]) * b);
      sum_sq += 0.5 * dt * (a * a + b * b);
    }
  }
  s.rmse = std::sqrt(sum_sq / T);
  return s;
}

std::optional<double> SettlingTime(const sim::Log& log, std::string_view column, double band,
                                   const TimeWindow& window) {
  if (!(band > 0.0) || !std::isfinite(band)) {
    throw Error("metrics: settling band for " + std::string(column) + " must be a positive finite number, got " +
                FormatNumber(band, 9));
  }
  const auto& ec = RequireColumn(log, column, "the settling time");
  const SampleRange r = SelectWindow(log, window);
  return SettlingCore(Slice(log.column("t"), r), Slice(ec, r), band);
}

std::optional<double> SettlingTimeRelative(const sim::Log& log, std::string_view column, double fraction,
                                           const TimeWindow& window) {
  if (!(fraction > 0.0) || !std::isfinite(fraction)) {
    throw Error("metrics: relative settling band for " + std::string(column) +
                " must be a positive finite fraction of the initial value, got " + FormatNumber(fraction, 9));
  }
  const auto& ec = RequireColumn(log, column, "the relative settling time");
  const SampleRange r = SelectWindow(log, window);
  const auto e = Slice(ec, r);
  const double band = fraction * std::abs(e.front());
  if (std::isnan(band)) return std::nullopt;
  return SettlingCore(Slice(log.column("t"), r), e, band);
}

std::optional<double> Overshoot(const sim::Log& log, std::string_view column, const TimeWindow& window) {
  const auto& ec = RequireColumn(log, column, "the overshoot");
  const SampleRange r = SelectWindow(log, window);
  const auto e = Slice(ec, r);
  const double e0 = e.front();
  if (e0 == 0.0 || !std::isfinite(e0)) return std::nullopt;
  const double sign = e0 > 0.0 ? 1.0 : -1.0;
  double peak = 0.0;  // largest opposite-sign excursion, >= 0
  for (double v : e) peak = MaxOf(peak, -sign * v);
  return peak / std::abs(e0);
}

double ControlEffort(const sim::Log& log, TauSignal signal, DofMask dofs, const TimeWindow& window) {
  std::array<const std::vector<double>*, 6> cols{};
  for (int i = 0; i < 6; ++i) {
    if (dofs.has(i)) cols[i] = &RequireColumn(log, TauColumn(signal, i), "the control effort");
  }
  const SampleRange r = SelectWindow(log, window);
  const auto t = Slice(log.column("t"), r);
  auto sq = [&](std::size_t k) {
    double s = 0.0;
    for (int i = 0; i < 6; ++i) {
      if (cols[i]) s += (*cols[i])[k] * (*cols[i])[k];
    }
    return s;
  };
  double effort = 0.0;
  double prev = sq(r.begin);
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double cur = sq(r.begin + k);
    effort += 0.5 * (t[k] - t[k - 1]) * (prev + cur);
    prev = cur;
  }
  return effort;
}

TauVariation TauTotalVariation(const sim::Log& log, TauSignal signal, DofMask dofs, const TimeWindow& window) {
  std::array<const std::vector<double>*, 6> cols{};
  for (int i = 0; i < 6; ++i) {
    if (dofs.has(i)) cols[i] = &RequireColumn(log, TauColumn(signal, i), "the total variation of tau");
  }
  const SampleRange r = SelectWindow(log, window);
  const auto t = Slice(log.column("t"), r);
  const double T = RequireDuration(t, "the total variation of tau per second");
  TauVariation tv;
  for (int i = 0; i < 6; ++i) {
    if (!cols[i]) continue;
    const auto f = Slice(*cols[i], r);
    double s = 0.0;
    for (std::size_t k = 1; k < f.size(); ++k) s += std::abs(f[k] - f[k - 1]);
    tv.per_dof[i] = s;
    tv.total += s;
  }
  tv.per_second = tv.total / T;
  return tv;
}

double SaturatedFraction(const sim::Log& log, const TimeWindow& window) {
  const auto& sc = RequireColumn(log, "saturated", "the saturated fraction");
  const SampleRange r = SelectWindow(log, window);
  const auto t = Slice(log.column("t"), r);
  const auto s = Slice(sc, r);
  const double T = RequireDuration(t, "the saturated fraction");
  double held = 0.0;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) held += s[k] * (t[k + 1] - t[k]);
  return held / T;
}

ComputeTimeStats ComputeTimeStatistics(const sim::Log& log, const TimeWindow& window) {
  const auto& cc = RequireColumn(log, "compute_ns", "the controller compute-time statistics");
  const SampleRange r = SelectWindow(log, window);
  const auto c = Slice(cc, r);
  ComputeTimeStats s;
  double sum = 0.0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    sum += c[k];
    s.max_ns = k == 0 ? c[k] : MaxOf(s.max_ns, c[k]);
  }
  s.mean_ns = sum / static_cast<double>(c.size());
  s.p99_ns = Percentile(c, 99.0);
  return s;
}

const Metric* MetricSet::Find(std::string_view name) const {
  for (const auto& m : metrics) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

double MetricSet::Value(std::string_view name) const {
  const Metric* m = Find(name);
  if (!m) throw Error("metrics: the metric set has no metric '" + std::string(name) + "'");
  return m->value;
}

// ComputeStandardMetrics: standard_metrics.cpp (a fold over the rows, also used for streamed logs).

// ---------------------------------------------------------------------------------------------
// Seed 000: exponential-coordinate MNE and model-match MAE.

Se3ErrorSeries Se3TrackingErrorSeries(const sim::Log& log, const TimeWindow& window) {
  const char* purpose = "the exponential-coordinate errors (seed 000 eqs. (2)-(4))";
  const SampleRange r = SelectWindow(log, window);
  const bool has_q = log.has("qw") && log.has("qx") && log.has("qy") && log.has("qz");
  auto col = [&](const std::string& name) -> const std::vector<double>& { return RequireColumn(log, name, purpose); };
  std::array<const std::vector<double>*, 6> eta{}, ref_eta{}, nu{}, ref_nu{};
  for (int i = 0; i < 6; ++i) {
    if (i < 3 || !has_q) eta[i] = &col(std::string(kEtaNames[i]));
    ref_eta[i] = &col("ref." + std::string(kEtaNames[i]));
    nu[i] = &col(std::string(kNuNames[i]));
    ref_nu[i] = &col("ref." + std::string(kNuNames[i]));
  }
  std::array<const std::vector<double>*, 4> q{};
  if (has_q) {
    q = {&col("qw"), &col("qx"), &col("qy"), &col("qz")};
  }
  const auto& t = log.column("t");
  Se3ErrorSeries out;
  out.t.reserve(r.size());
  out.position.reserve(r.size());
  out.velocity.reserve(r.size());
  for (std::size_t k = r.begin; k < r.end; ++k) {
    Matrix3 R_a;
    if (has_q) {
      R_a = Quaternion((*q[0])[k], (*q[1])[k], (*q[2])[k], (*q[3])[k]).normalized().toRotationMatrix();
    } else {
      R_a = math::RotationFromEuler((*eta[3])[k], (*eta[4])[k], (*eta[5])[k]);
    }
    const Vector3 p_a((*eta[0])[k], (*eta[1])[k], (*eta[2])[k]);
    const Matrix3 R_d = math::RotationFromEuler((*ref_eta[3])[k], (*ref_eta[4])[k], (*ref_eta[5])[k]);
    const Vector3 p_d((*ref_eta[0])[k], (*ref_eta[1])[k], (*ref_eta[2])[k]);
    Vector6 v_a, v_d;
    for (int i = 0; i < 6; ++i) {
      v_a[i] = (*nu[i])[k];
      v_d[i] = (*ref_nu[i])[k];
    }
    const math::Se3ErrorCoordinates e =
        math::ComputeSe3Error(math::Se3FromRp(R_a, p_a), v_a, math::Se3FromRp(R_d, p_d), v_d);
    out.t.push_back(t[k]);
    // A NaN pose or velocity propagates (Eigen's norm of a NaN vector is NaN).
    out.position.push_back(e.delta_psi.norm());
    out.velocity.push_back(e.delta_v.norm());
  }
  return out;
}

Se3TrackingMne Se3TrackingMneOf(const sim::Log& log, const TimeWindow& window) {
  const Se3ErrorSeries s = Se3TrackingErrorSeries(log, window);
  const double T = RequireDuration(s.t, "the exponential-coordinate MNE");
  Se3TrackingMne m;
  m.t_from = s.t.front();
  m.t_to = s.t.back();
  m.position_mne = TrapezoidIntegral(s.t, s.position) / T;
  m.velocity_mne = TrapezoidIntegral(s.t, s.velocity) / T;
  return m;
}

std::vector<Se3TrackingMne> Se3TrackingMneWindows(const sim::Log& log, double window_length, const TimeWindow& span) {
  if (!(window_length > 0.0) || !std::isfinite(window_length)) {
    throw Error("metrics: the MNE window length must be a positive finite number of seconds (got " +
                FormatNumber(window_length, 9) + "; the paper uses 900 s)");
  }
  const SampleRange r = SelectWindow(log, span);
  const auto& t = log.column("t");
  const double t0 = t[r.begin], t_last = t[r.end - 1];
  std::vector<Se3TrackingMne> out;
  for (long j = 0;; ++j) {
    const double a = t0 + static_cast<double>(j) * window_length;
    const double b = t0 + static_cast<double>(j + 1) * window_length;
    if (b > t_last + 1e-9 * window_length) break;
    // Closed window [a, b], widened by the same slack so that a boundary sample is not lost to rounding.
    const double slack = 1e-9 * window_length;
    out.push_back(Se3TrackingMneOf(log, TimeWindow::Between(a - (j == 0 ? 0.0 : slack), b + slack)));
  }
  if (out.empty()) {
    throw Error("metrics: no complete MNE window of " + FormatNumber(window_length, 9) +
                " s fits into the selected samples [" + FormatNumber(t0, 9) + ", " + FormatNumber(t_last, 9) + "] s");
  }
  return out;
}

double StateMae::Of(std::string_view state) const {
  for (std::size_t i = 0; i < kStates.size(); ++i) {
    if (kStates[i] == state) return mae[i];
  }
  throw Error("metrics: unknown model-match state '" + std::string(state) + "'; use phi theta u v w p q r");
}

StateMae ModelMatchMae(const sim::Log& simulated, const sim::Log& actual, const TimeWindow& window) {
  const char* purpose = "the model-match MAE (seed 000 Sec. III-B)";
  const SampleRange r = SelectWindow(simulated, window);
  const auto& ts = simulated.column("t");
  const auto& ta = RequireColumn(actual, "t", purpose);
  if (ta.size() < 2) throw Error("metrics: the actual log needs at least two samples to be interpolated");
  for (std::size_t k = 0; k < ta.size(); ++k) {
    if (!std::isfinite(ta[k])) throw Error("metrics: actual log time t is not finite at row " + std::to_string(k));
    if (k > 0 && !(ta[k] > ta[k - 1])) {
      throw Error("metrics: actual log time t is not increasing at row " + std::to_string(k) + " (" +
                  FormatNumber(ta[k - 1], 9) + " -> " + FormatNumber(ta[k], 9) + " s)");
    }
  }
  const double tol = 1e-9 * std::max(1.0, std::abs(ta.back()));
  if (ts[r.begin] < ta.front() - tol || ts[r.end - 1] > ta.back() + tol) {
    throw Error("metrics: the actual log spans [" + FormatNumber(ta.front(), 9) + ", " + FormatNumber(ta.back(), 9) +
                "] s but the simulated samples to compare span [" + FormatNumber(ts[r.begin], 9) + ", " +
                FormatNumber(ts[r.end - 1], 9) + "] s");
  }
  const auto t = Slice(ts, r);
  const double T = RequireDuration(t, purpose);
  StateMae out;
  std::vector<double> err(r.size());
  for (std::size_t i = 0; i < StateMae::kStates.size(); ++i) {
    const std::string name(StateMae::kStates[i]);
    const auto& s = RequireColumn(simulated, name, purpose);
    const auto& a = RequireColumn(actual, name, purpose);
    const bool angle = i < 2;
    std::size_t j = 0;  // actual interval [ta[j], ta[j+1]] containing the sample (t is non-decreasing)
    for (std::size_t k = 0; k < r.size(); ++k) {
      const double tk = t[k];
      while (j + 2 < ta.size() && ta[j + 1] < tk) ++j;
      const double w = std::clamp((tk - ta[j]) / (ta[j + 1] - ta[j]), 0.0, 1.0);
      // Angles: interpolate along the wrapped difference so that a +-pi crossing is not smeared.
      const double a_k = angle ? a[j] + w * math::WrapAngle(a[j + 1] - a[j]) : a[j] + w * (a[j + 1] - a[j]);
      const double d = s[r.begin + k] - a_k;
      err[k] = std::abs(angle ? math::WrapAngle(d) : d);
    }
    out.mae[i] = TrapezoidIntegral(t, err) / T;
  }
  return out;
}

}  // namespace uvtrack::metrics
