// Figures of one or several runs, drawn by gnuplot (docs/outputs.md, "Plots").
//
// For every figure uvtrack writes, into the output directory:
//   <figure>.gp          the gnuplot script (editable; re-run with `gnuplot <figure>.gp` from that directory)
//   <figure>.png/.svg    the images (pngcairo and svg terminals)
//   plotdata/run<k>_*.dat  whitespace-separated data the scripts read, per run (and per figure), with a
//                        header row of column names (gnuplot reads columns by name)
// and runs `gnuplot -d <figure>.gp` in that directory (-d: ignore the user's ~/.gnuplot).
//
// Several runs (compare) are overlaid in the same figures with a legend. The reference is drawn
// once; a run whose reference differs from every reference drawn so far (e.g. stages switched
// at other times because the switch depends on the vehicle's position) gets its own, labelled.
//
// Long logs are thinned for plotting only (log.csv is never touched), to at most
// PlotOptions::max_points rows per run (max_points / C for a grid of C panel columns):
//  - paths (geometry) keep every k-th row plus the last one (StrideRows);
//  - time series keep, per bucket of consecutive rows and per column, the minimum and the
//    maximum in their order of occurrence (ThinEnvelope), so chattering and spikes stay
//    visible as the band they occupy; a value is shifted in time by less than one bucket.
//
// Axes: NED world frame, z positive down. The 3-D view and the XY projection are drawn as a map
// (East = y horizontal, North = x vertical / into the page), so the picture is not mirrored, and
// depth z increases downwards; the XZ projection has North horizontally and depth downwards.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "uvtrack/sim/log.hpp"

namespace uvtrack::output {

/// One run to draw. `log` must stay valid during the call.
struct PlotSeries {
  std::string label;  ///< legend text; empty: "run <k>"
  const sim::Log* log = nullptr;
};

enum class Figure {
  kPath3d,          ///< path3d: 3-D path of every run and the reference
  kPathXy,          ///< path_xy: horizontal projection (map view, equal axis scales)
  kPathXz,          ///< path_xz: vertical projection, depth down
  kPositionErrors,  ///< position_errors: err.x, err.y, err.z, err.pos vs t
  kAttitudeErrors,  ///< attitude_errors: err.phi, err.theta, err.psi (deg) vs t
  kControlInputs,   ///< control_inputs: tau.* applied (solid) and tau_cmd.* commanded (dashed)
  kVelocities,      ///< velocities: u..r vs ref.u..ref.r
  /// actuators: one panel per actuator channel act.<name> (e.g. each thruster's thrust), with its
  /// held command act.<name>.cmd dashed; only when a run logs channels that are not merely a copy
  /// of tau.* (the generalized-force actuation's channels are), else skipped without error
  kActuators,
  /// current: current.n, .e, .d, the speed and the horizontal direction vs t; only when the
  /// current is non-zero somewhere in some run, else skipped without error
  kCurrent,
};

/// File basename of a figure, e.g. "position_errors".
std::string_view ToString(Figure f);
/// Inverse of ToString; throws uvtrack::Error listing the valid names.
Figure ParseFigure(std::string_view name);
/// All figures, in the order above.
std::vector<Figure> AllFigures();

/// Limits of one actuator channel (PlotOptions::channel_limits), e.g. a thruster's thrust box.
struct ChannelLimits {
  std::string channel;  ///< channel name as in Actuation::channel_names(), without "act."
  double min = -std::numeric_limits<double>::infinity();  ///< N (thrust) or N, N m (force); -inf: none
  double max = std::numeric_limits<double>::infinity();   ///< +inf: none
};

struct PlotOptions {
  std::string title;                       ///< prefix of every figure's title (e.g. scenario name)
  std::vector<Figure> figures = AllFigures();
  int width = 1200;                        ///< image width, px
  int height = 800;                        ///< image height, px
  bool png = true;
  bool svg = true;
  /// Rows per run in the plot data of a path or of a one-column grid of panels, >= 4; a grid of
  /// C panel columns gets max_points / C (at least 4). The default is two rows (a bucket's
  /// minimum and maximum) per pixel column of the default 1200-px width: a panel of a C-column
  /// grid is at most width / C wide, so every pixel column of a time series still gets at least
  /// one bucket's envelope. Raise it with `width`.
  std::size_t max_points = 2400;
  std::string gnuplot = "gnuplot";         ///< gnuplot executable (name on PATH or a path)
  /// gnuplot processes at once, each drawing several images in turn (at most one SVG);
  /// 0: as many as cores. The images are the same whatever the number (docs/outputs.md,
  /// "Rendering in parallel").
  unsigned plot_jobs = 0;
  /// Actuation limits on the generalized force (N, N m): finite entries are drawn on the
  /// control-input panels, which are scaled to the applied force and these limits.
  std::array<double, 6> tau_min = Unlimited(-1.0), tau_max = Unlimited(1.0);
  /// Limits of the actuator channels (ActuationConstraints::u_min/u_max of the first num_inputs()
  /// channels): finite ones are drawn on the actuators figure, whose panels are scaled to the
  /// applied values and these limits. Channels not listed have none (the default: none at all).
  std::vector<ChannelLimits> channel_limits;
  /// The metric window (s): finite ends inside the run are drawn as vertical lines on the
  /// time-series figures.
  double window_from = -std::numeric_limits<double>::infinity();
  double window_to = std::numeric_limits<double>::infinity();

  static std::array<double, 6> Unlimited(double sign) {
    std::array<double, 6> a;
    a.fill(sign * std::numeric_limits<double>::infinity());
    return a;
  }
};

/// True when `gnuplot` runs and has the pngcairo and svg terminals. Asked once per executable
/// and process (a gnuplot start, about 0.07 s), then remembered: a study asks before each case's
/// figures.
bool GnuplotAvailable(const std::string& gnuplot = "gnuplot");

/// Starts GnuplotAvailable's check in the background (a run calls it before simulating, so the
/// answer is ready when the figures are drawn); GnuplotAvailable then waits for it.
void PrefetchGnuplotCheck(const std::string& gnuplot = "gnuplot");

/// Writes the selected figures of `runs` into `dir` (created if needed) and returns the image
/// files written. Throws uvtrack::Error when a run has no log, an empty log or lacks a column a
/// selected figure needs, on bad options, on I/O errors, and when gnuplot fails (with its output).
/// control_inputs shows only DOFs whose applied or commanded force is non-zero in some run.
/// actuators and current are written only where their data exists (see Figure); a run that lacks
/// their columns is left out of them, never an error.
std::vector<std::filesystem::path> WritePlots(const std::vector<PlotSeries>& runs, const std::filesystem::path& dir,
                                              const PlotOptions& options);

/// A horizontal line in a telemetry plot (e.g. the true value of an estimated parameter).
struct ReferenceLine {
  std::string label;   ///< legend text, e.g. "true m"
  double value = 0.0;
  std::string column;  ///< panel it belongs to (a column of TelemetryPlot::columns); empty: every panel
};

/// A figure of chosen log columns vs t (parameter histories, sliding variables, ...).
struct TelemetryPlot {
  std::string name;                  ///< file basename: letters, digits, '_' and '-' only
  std::string title;                 ///< figure title (PlotOptions::title is prefixed)
  std::vector<std::string> columns;  ///< log column names, e.g. "tel.inner.theta_hat.0"
  std::string y_label;               ///< y axis label with unit (single panel)
  bool panels = false;               ///< one panel per column (y label = column name) instead of one panel
  std::vector<ReferenceLine> reference_lines;
  /// Abscissa label of the single-panel form; the column `t` is the abscissa whatever it holds
  /// (e.g. the evaluation count of a tuning history).
  std::string x_label = "t (s)";
};

/// Writes <name>.gp, the images and plotdata/run<k>_<name>.dat; returns the image files.
/// Throws uvtrack::Error as WritePlots (a missing column names the run and the column).
std::vector<std::filesystem::path> WriteTelemetryPlot(const std::vector<PlotSeries>& runs,
                                                      const std::filesystem::path& dir, const TelemetryPlot& plot,
                                                      const PlotOptions& options);

/// Rows kept when thinning a path of n rows to at most max_points (>= 2): 0, k, 2k, ..., n-1.
std::vector<std::size_t> StrideRows(std::size_t n, std::size_t max_points);

/// Min/max envelope thinning of time series: a log with column `t` and `columns` and at most
/// max_points (>= 4) rows. Unthinned (copied) when the log already fits. Otherwise rows are
/// grouped in buckets of b = ceil(n / floor(max_points / 2)) consecutive rows; each bucket gives two rows at
/// the bucket's first and last t holding, per column, the bucket's extremes in their order of
/// occurrence (a bucket of one row gives that row). A NaN anywhere in a bucket makes that column
/// NaN in both rows (a visible gap). Throws uvtrack::Error on a missing column.
sim::Log ThinEnvelope(const sim::Log& log, const std::vector<std::string>& columns, std::size_t max_points);

}  // namespace uvtrack::output
