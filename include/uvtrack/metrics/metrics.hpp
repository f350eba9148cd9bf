// Tracking-performance metrics: pure functions of a run log (architecture.md §3, "metrics are
// pure functions of the log"). No global state, no printing; every function reads only the
// columns it names and the time column `t`. Definitions, equations and units: docs/metrics.md.
//
// Common rules
//  - A TimeWindow selects the log rows with t_from <= t <= t_to (closed, no interpolation at the
//    edges). The window's own time origin is its first selected sample t_b: settling times and
//    the ITAE weight are measured from t_b.
//  - Integrals use the trapezoidal rule over the selected samples; time averages divide such an
//    integral by the window duration t_e - t_b (RMSE, MNE, saturated fraction, TV per second).
//  - A NaN sample inside the window makes every metric that reads it NaN (max included).
//  - Misuse throws uvtrack::Error: a missing column, an empty window, t_from >= t_to, a
//    non-monotone time column, a non-positive band, a window too short for a time average.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "uvtrack/common/types.hpp"
#include "uvtrack/sim/log.hpp"

namespace uvtrack::metrics {

/// Closed time interval [t_from, t_to] in seconds of log time. The default selects the whole log.
struct TimeWindow {
  double t_from = -std::numeric_limits<double>::infinity();
  double t_to = std::numeric_limits<double>::infinity();

  static TimeWindow All() { return {}; }
  /// Samples with t >= t_from (e.g. "after the transient, t >= 100 s").
  static TimeWindow After(double t_from) { return {t_from, std::numeric_limits<double>::infinity()}; }
  static TimeWindow Between(double t_from, double t_to) { return {t_from, t_to}; }
};

/// Half-open row range [begin, end) of a log selected by a TimeWindow.
struct SampleRange {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t size() const { return end - begin; }
};

/// Rows of `log` inside `window`. Throws uvtrack::Error when the log has no `t` column or no
/// rows, when `t` is not finite and non-decreasing, when a window bound is NaN, when
/// t_from >= t_to, or when no sample falls inside the window.
SampleRange SelectWindow(const sim::Log& log, const TimeWindow& window);

// ---------------------------------------------------------------------------------------------
// Numeric building blocks (also used by the log-level functions below).

/// Trapezoidal rule  sum_k (t_{k+1} - t_k) (f_k + f_{k+1}) / 2  over the given samples.
/// `t` and `f` must have the same length; fewer than two samples integrate to 0.
double TrapezoidIntegral(std::span<const double> t, std::span<const double> f);

/// Percentile `percent` in [0, 100] with linear interpolation between order statistics
/// (Hyndman & Fan 1996, definition 7; the default of R's quantile() and NumPy's percentile()):
/// with the sorted values x_(0..n-1), h = (n - 1) p / 100, result x_(floor h) +
/// (h - floor h) (x_(floor h + 1) - x_(floor h)). NaN when any value is NaN. Throws on an empty
/// input or a percent outside [0, 100].
double Percentile(std::span<const double> values, double percent);

// ---------------------------------------------------------------------------------------------
// Column names.

/// "err.<eta>" for dof 0..5: err.x err.y err.z err.phi err.theta err.psi.
std::string ErrorColumn(int dof);

/// Which generalized force a τ metric reads.
enum class TauSignal {
  kApplied,    ///< columns tau.X .. tau.N (actuation output after limits/dynamics)
  kCommanded,  ///< columns tau_cmd.X .. tau_cmd.N (controller output, zero-order held)
};
/// "tau.<X..N>" or "tau_cmd.<X..N>" for dof 0..5.
std::string TauColumn(TauSignal signal, int dof);

// ---------------------------------------------------------------------------------------------
// Error metrics.

/// Statistics of a non-negative error norm e(t) (err.pos in m, err.att in rad).
struct NormErrorStats {
  double rmse = 0.0;   ///< sqrt( (1/T) ∫ e² dt )
  double mne = 0.0;    ///< mean normed error (1/T) ∫ e dt (Sarkar et al., seed 000: "MNE")
  double max = 0.0;    ///< max_k e_k
  double final_value = 0.0;  ///< e at the last sample of the window
};
/// Statistics of a norm column (|value| is used, so a signed column also works).
NormErrorStats NormErrorStatistics(const sim::Log& log, std::string_view column, const TimeWindow& window = {});
/// Column err.pos: |p_ref - p| in NED, m.
NormErrorStats PositionErrorStatistics(const sim::Log& log, const TimeWindow& window = {});
/// Column err.att: angle of the rotation from the vehicle to the reference attitude, rad.
NormErrorStats AttitudeErrorStatistics(const sim::Log& log, const TimeWindow& window = {});

/// Per-DOF error integrals of e = err.<dof> (m for x y z, rad for phi theta psi).
struct DofErrorStats {
  double rmse = 0.0;     ///< sqrt( (1/T) ∫ e² dt )
  double iae = 0.0;      ///< ∫ |e| dt
  double itae = 0.0;     ///< ∫ (t - t_b) |e| dt, time measured from the window start t_b
  double max_abs = 0.0;  ///< max_k |e_k|
};
DofErrorStats DofErrorStatistics(const sim::Log& log, int dof, const TimeWindow& window = {});

/// Settling time into an absolute band: with k* the first sample after which |e_k| <= band for
/// every remaining sample of the window, the crossing time interpolated linearly between the
/// samples k*-1 (outside) and k* (inside), minus the window start t_b. 0 when the signal is in
/// the band from the start; std::nullopt when the last sample is outside the band (never
/// settles). Throws when band is not a positive finite number.
std::optional<double> SettlingTime(const sim::Log& log, std::string_view column, double band,
                                   const TimeWindow& window = {});
/// As SettlingTime with band = fraction |e(t_b)| (e.g. 0.02 for the "2 % settling time").
/// Throws when fraction is not a positive finite number. With e(t_b) = 0 the band is 0, so the
/// result is the time from which the signal is identically 0 (std::nullopt if never).
std::optional<double> SettlingTimeRelative(const sim::Log& log, std::string_view column, double fraction,
                                           const TimeWindow& window = {});

/// Overshoot of an error response relative to the step it starts with: with e0 = e(t_b),
///   overshoot = max(0, max_k ( -sign(e0) e_k )) / |e0|,
/// the largest excursion of the opposite sign to the initial error (the output passing the
/// reference) as a fraction of |e0|. 0 for a response that never crosses. std::nullopt when
/// e0 = 0 or is not finite (no step to refer to).
std::optional<double> Overshoot(const sim::Log& log, std::string_view column, const TimeWindow& window = {});

// ---------------------------------------------------------------------------------------------
// Control metrics.

/// Control effort ∫ Σ_{i in dofs} τ_i² dt  (N² s for forces, (N m)² s for moments, summed).
double ControlEffort(const sim::Log& log, TauSignal signal, DofMask dofs = DofMask::All(),
                     const TimeWindow& window = {});

/// Total variation of τ over the window samples (a chattering index).
struct TauVariation {
  std::array<double, 6> per_dof{};  ///< Σ_k |τ_i,k - τ_i,k-1|; 0 for DOFs not selected
  double total = 0.0;               ///< Σ over the selected DOFs
  double per_second = 0.0;          ///< total / (t_e - t_b)
};
TauVariation TauTotalVariation(const sim::Log& log, TauSignal signal, DofMask dofs = DofMask::All(),
                               const TimeWindow& window = {});

/// Fraction of time the actuation reported saturation (column `saturated`, 0/1). The flag is
/// held between samples (it is set when a command is applied), so the time-weighted fraction
/// uses the zero-order-hold rule: Σ_{k<e-1} s_k (t_{k+1} - t_k) / (t_e - t_b).
double SaturatedFraction(const sim::Log& log, const TimeWindow& window = {});

/// Controller wall-clock compute time per logged sample (column compute_ns). Not reproducible
/// bit for bit: depends on the machine and its load.
struct ComputeTimeStats {
  double mean_ns = 0.0;
  double p99_ns = 0.0;  ///< Percentile(…, 99)
  double max_ns = 0.0;
};
ComputeTimeStats ComputeTimeStatistics(const sim::Log& log, const TimeWindow& window = {});

// ---------------------------------------------------------------------------------------------
// Exponential-coordinate tracking errors and model-match errors of seed paper 000 (JHU ROV):
// §I-C eqs. (2)-(4), §III-B ("MNE", "MAE"), §III-D and Fig. 4 (MNE over consecutive 15-minute
// windows), Fig. 5 (MAE of simulated vs measured states). Definitions: docs/metrics.md.

/// Per-row exponential-coordinate errors of a log. At each row k (poses from the log columns):
///   H_d = [R(ref.phi, ref.theta, ref.psi)  (ref.x, ref.y, ref.z); 0 1]     (desired, world <- d)
///   H_a = [R_a  (x, y, z); 0 1],  R_a from qw qx qy qz when the log has them, else from phi theta psi
///   dH = H_d^-1 H_a (2),  dpsi = log_SE(3)(dH) (3),  dv = ^a v_a - Ad_{dH^-1} ^d v_d (4)
/// with ^a v_a = (u v w p q r) and ^d v_d = (ref.u .. ref.r) (translation first). The norms mix
/// metres and radians (m/s and rad/s) as the paper does.
struct Se3ErrorSeries {
  std::vector<double> t;         ///< s
  std::vector<double> position;  ///< |dpsi_k|
  std::vector<double> velocity;  ///< |dv_k|
};
Se3ErrorSeries Se3TrackingErrorSeries(const sim::Log& log, const TimeWindow& window = {});

/// Exponential position and velocity MNE over one window: the time averages
/// (1/T) ∫ |dpsi| dt and (1/T) ∫ |dv| dt (trapezoidal rule, as every MNE here).
struct Se3TrackingMne {
  double t_from = 0.0;       ///< first sample of the window, s
  double t_to = 0.0;         ///< last sample of the window, s
  double position_mne = 0.0; ///< mean |dpsi| (m, rad mixed)
  double velocity_mne = 0.0; ///< mean |dv| (m/s, rad/s mixed)
};
Se3TrackingMne Se3TrackingMneOf(const sim::Log& log, const TimeWindow& window = {});

/// The same over consecutive windows [t_0 + j L, t_0 + (j + 1) L], j = 0, 1, ..., where t_0 is the
/// first sample inside `span` (the paper: L = 900 s). Only complete windows are returned (the end
/// t_0 + (j + 1) L must not lie after the last sample in `span` by more than 1e-9 L); a sample on a
/// boundary belongs to both neighbours. Throws when L is not a positive finite number or when
/// `span` holds no complete window.
std::vector<Se3TrackingMne> Se3TrackingMneWindows(const sim::Log& log, double window_length,
                                                  const TimeWindow& span = {});

/// Mean absolute error between a simulated and a measured ("actual") run of the paper's eight
/// open-loop-stable states (§III-B): roll, pitch, u, v, w, p, q, r (columns phi theta u v w p q r).
/// The samples of `simulated` inside `window` are compared with `actual` linearly interpolated at
/// the same times (angle differences wrapped to (-pi, pi]); MAE_i = (1/T) ∫ |s_i - a_i| dt
/// (trapezoidal). Throws when a column is missing, when `actual` does not cover the window's
/// samples, or when its time column is not increasing.
struct StateMae {
  static constexpr std::array<std::string_view, 8> kStates = {"phi", "theta", "u", "v", "w", "p", "q", "r"};
  std::array<double, 8> mae{};  ///< rad, rad, m/s x3, rad/s x3, in the order of kStates
  double Of(std::string_view state) const;  ///< throws for an unknown state name
};
StateMae ModelMatchMae(const sim::Log& simulated, const sim::Log& actual, const TimeWindow& window = {});

// ---------------------------------------------------------------------------------------------
// Standard metric set.

struct Metric {
  std::string name;         ///< stable snake_case identifier, e.g. "pos_rmse"
  double value = 0.0;       ///< NaN when undefined (never settles, no initial error, NaN data)
  std::string unit;         ///< SI unit, "1" for dimensionless, "ns" for compute time
  std::string description;  ///< one line
  bool deterministic = true;  ///< false for wall-clock metrics (compute_ns_*)
};

struct MetricOptions {
  TimeWindow window;                ///< rows the metrics are computed over
  DofMask dofs = DofMask::All();    ///< DOFs for the per-DOF errors and for the τ sums
  double settling_band = 0.1;       ///< m, band on err.pos for settling_time_pos
  /// When set, adds settling_time_pos_rel with band = fraction |err.pos(t_b)|.
  std::optional<double> settling_fraction;
  bool overshoot = false;           ///< adds <eta>_overshoot for every selected DOF
  bool compute_time = true;         ///< adds compute_ns_*; needs the column compute_ns
};

/// An ordered list of metrics.
struct MetricSet {
  std::vector<Metric> metrics;

  std::size_t size() const { return metrics.size(); }
  auto begin() const { return metrics.begin(); }
  auto end() const { return metrics.end(); }
  /// nullptr when absent.
  const Metric* Find(std::string_view name) const;
  /// Throws uvtrack::Error when absent.
  double Value(std::string_view name) const;
};

/// Streaming form of the standard set: a fold over the log's rows, fed in chunks in time order
/// (a long run's log streamed to disk never has to be in memory at once). The result equals
/// ComputeStandardMetrics of the concatenated chunks bit for bit -- ComputeStandardMetrics is
/// this accumulator fed with one chunk -- except compute_ns_p99 once more than
/// `exact_percentile_limit` compute_ns samples have been seen: the exact values are then folded
/// into a histogram of logarithmic bins 0.1 % wide and the percentile is read from it (relative
/// error below 0.05 %; the metric's description says so). Memory: O(exact_percentile_limit)
/// plus a fixed 0.3 MB, whatever the number of rows.
/// Errors are those of ComputeStandardMetrics: option errors and missing columns when built,
/// a non-finite or decreasing time in Add (with the global row index), an empty log or window and
/// a window too short for a time average in Finish.
class StandardMetricsAccumulator {
 public:
  StandardMetricsAccumulator(const std::vector<std::string>& column_names, const MetricOptions& options,
                             std::size_t exact_percentile_limit = std::numeric_limits<std::size_t>::max());
  ~StandardMetricsAccumulator();
  StandardMetricsAccumulator(StandardMetricsAccumulator&&) noexcept;
  StandardMetricsAccumulator& operator=(StandardMetricsAccumulator&&) noexcept;
  /// Consumes every row of `chunk`, whose columns must be the ones given at construction.
  void Add(const sim::Log& chunk);
  /// The metric set of every row added so far.
  MetricSet Finish() const;
  std::size_t rows_seen() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The standard set, in this order (names for the selected DOFs only, eta = x y z phi theta psi):
///   pos_rmse pos_mne pos_max pos_final att_rmse att_mne att_max att_final settling_time_pos
///   [settling_time_pos_rel] <eta>_rmse <eta>_iae <eta>_itae <eta>_max (per DOF)
///   [<eta>_overshoot (per DOF)] effort effort_cmd tv_tau tv_tau_per_s tv_tau_cmd tv_tau_cmd_per_s
///   saturated_fraction [compute_ns_mean compute_ns_p99 compute_ns_max]
/// std::nullopt results (never settles, zero initial error) are reported as NaN.
MetricSet ComputeStandardMetrics(const sim::Log& log, const MetricOptions& options = {});

}  // namespace uvtrack::metrics
