// Which controllers keep tracking under which faults (docs/studies/remus100-faults.md): the
// REMUS 100 with its propeller and fins on a helix with three controllers (torpedo autopilot,
// seed-003 NTSMC, seed-004 adaptive backstepping), one fault per case from t = 150 s; and the
// BlueROV2 Heavy with one failed thruster. Faults: docs/faults.md. Criteria fixed before the
// first evaluation (section 3 of the page).
#include <cmath>
#include <limits>
#include <sstream>

#include "study/study_internal.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/metrics/log_analysis.hpp"
#include "uvtrack/metrics/metrics.hpp"
#include "uvtrack/output/table.hpp"

namespace uvtrack::study::internal {

namespace {

constexpr const char* kStudy = "remus100-faults";

// ---- Criteria (fixed before evaluation; section 3 of the page) ----
constexpr double kTrackingLimit = 3.0;   // m: "keeps tracking" = reached the end, position RMSE <= 3 m
constexpr double kBaselineFrom = 100.0;  // s: the fault-free window [100, 300] (the scenario's metric window)
constexpr double kFaultAt = 150.0;       // s: every REMUS fault starts here
constexpr double kAfterFrom = 200.0;     // s: the verdict window [200, 300], 50 s after the onset
constexpr double kEnd = 300.0;           // s
constexpr double kSpeedTolerance = 0.1;  // m/s: half the propeller's thrust, mean u within 0.1 m/s of fault-free
constexpr double kRovFaultAt = 100.0;    // s: the BlueROV2 thruster failure
constexpr double kRovFrom = 120.0, kRovEnd = 200.0;  // s: its window

struct FaultCase {
  std::string name;    ///< runs/<name>
  std::string label;   ///< for the tables
  std::string faults;  ///< the --set value; empty: fault-free
};

const std::vector<FaultCase>& RemusCases() {
  static const std::vector<FaultCase> c = {
      {"fault_free", "no fault", ""},
      {"rudder_stuck_neutral", "rudder stuck at 0 rad", "[{type: stuck, actuator: rudder, at: 150, value: 0}]"},
      {"rudder_stuck_in_place", "rudder stuck where it is", "[{type: stuck, actuator: rudder, at: 150}]"},
      {"rudder_half", "rudder effectiveness 0.5", "[{type: effectiveness, actuator: rudder, at: 150, factor: 0.5}]"},
      {"stern_plane_stuck_in_place", "stern planes stuck where they are",
       "[{type: stuck, actuator: stern_plane, at: 150}]"},
      {"propeller_half", "propeller effectiveness 0.5",
       "[{type: effectiveness, actuator: propeller, at: 150, factor: 0.5}]"},
      {"position_dropout", "position dropout 150-170 s",
       "[{type: sensor_dropout, sensor: position, at: 150, until: 170}]"},
      {"heading_bias", "heading bias +5 deg",
       "[{type: sensor_bias, sensor: attitude, at: 150, bias: [0, 0, 0.08726646259971647]}]"},
  };
  return c;
}

const std::vector<FaultCase>& RovCases() {
  static const std::vector<FaultCase> c = {
      {"bluerov2_fault_free", "no fault", ""},
      {"bluerov2_T1_failed", "horizontal thruster T1 failed", "[{type: failed, actuator: T1, at: 100}]"},
      {"bluerov2_T5_failed", "vertical thruster T5 failed", "[{type: failed, actuator: T5, at: 100}]"},
  };
  return c;
}

/// One controller's run of one case.
struct RunNumbers {
  bool reached_end = false;
  std::string status;
  double rmse_window = std::nan("");  ///< position RMSE over the verdict window
  double rmse_before = std::nan("");  ///< over [baseline_from, fault onset)
  double max_error = std::nan("");    ///< largest err.pos over the verdict window
  double mean_u = std::nan("");       ///< mean surge speed over the verdict window
  double saturated = std::nan("");    ///< fraction of the verdict window with `saturated` = 1
  bool keeps_tracking() const { return reached_end && rmse_window <= kTrackingLimit; }
};

RunNumbers Measure(const CaseRuns& c, std::size_t i, double before_from, double fault_at, double from, double to) {
  RunNumbers r;
  const sim::RunResult& res = c.results[i];
  r.status = std::string(sim::ToString(res.status));
  r.reached_end = res.status == sim::RunStatus::kReachedEnd;
  const sim::Log& log = res.log;
  if (log.rows() < 2 || log.column("t").back() < from) return r;
  const auto w = metrics::TimeWindow::Between(from, to);
  const auto stats = metrics::PositionErrorStatistics(log, w);
  r.rmse_window = stats.rmse;
  r.max_error = stats.max;
  r.rmse_before = metrics::PositionErrorStatistics(log, metrics::TimeWindow::Between(before_from, fault_at)).rmse;
  r.mean_u = metrics::ColumnMean(log, "u", w);
  r.saturated = metrics::SaturatedFraction(log, w);
  return r;
}

using Matrix = std::vector<std::vector<RunNumbers>>;  // [case][controller]

/// Runs every case of `cases` on the study's scenario `file` (the case's faults set with --set), and
/// measures each controller's run with `measure(runs, i, fault_free)`; the controllers' names into
/// `controllers`. Only the fault-free case writes its logs when `log_fault_free`.
template <typename MeasureFn>
Matrix RunFaultCases(const StudyContext& ctx, StudyContent* out, const std::vector<FaultCase>& cases,
                     const std::string& file, bool log_fault_free, MeasureFn measure,
                     std::vector<std::string>* controllers) {
  Matrix m;
  for (const FaultCase& fc : cases) {
    if (ctx.options->progress) *ctx.options->progress << "  " << kStudy << ": " << fc.name << "\n";
    std::vector<std::string> set;
    if (!fc.faults.empty()) set.push_back("faults=" + fc.faults);
    const CaseRuns c = RunCase(ctx, fc.name, LoadStudyScenario(kStudy, file, set),
                               /*write_logs=*/log_fault_free && fc.faults.empty());
    CountRuns(c, out);
    if (controllers->empty()) {
      for (const auto& s : c.summaries) controllers->push_back(s.controller);
    }
    std::vector<RunNumbers> row;
    for (std::size_t i = 0; i < c.results.size(); ++i) row.push_back(measure(c, i, fc.faults.empty()));
    m.push_back(row);
  }
  return m;
}

std::string Verdict(const RunNumbers& r) {
  if (!r.reached_end) return r.status;
  return r.keeps_tracking() ? "keeps tracking" : "lost";
}

}  // namespace

StudyContent RunRemus100Faults(const StudyContext& ctx) {
  StudyContent out;
  out.paper =
      "Fault injection on uvtrack's REMUS 100 with its propeller and fins (Fossen's reference model: T. I. Fossen, "
      "Python Vehicle Simulator remus100.py, commit c717e073d7a8) under the controllers of seed 003 (J. Jiang, "
      "Guo, Yu 2018) and seed 004 (Rezazadegan, Shojaei 2013) and the torpedo autopilot; and the BlueROV2 Heavy "
      "(von Benzon et al. 2022) with a failed thruster";
  out.summary_md =
      "Which controllers keep tracking under which faults. The REMUS 100 with its propeller and fins "
      "(`remus100_fins`, cross layout: one rudder pair for yaw, one stern-plane pair for pitch) follows the "
      "descending helix of `scenarios/remus100_helix_underactuated.yaml` in a 0.2 m/s current with three "
      "controllers; in each case one fault starts at t = 150 s (docs/faults.md). Neither the controllers nor the "
      "allocation are told of the fault. A run keeps tracking when it reaches the end with a position RMSE of at "
      "most 3 m over [200, 300] s. The BlueROV2 Heavy cases show a thruster failure on the thruster vehicle. "
      "This is not a paper reproduction: the checks are predictions made from the vehicle's actuator layout "
      "before the runs (section 3 of the page).";

  // ---- REMUS 100 ----
  const auto& cases = RemusCases();
  std::vector<std::string> names;
  std::vector<RunNumbers> free_after;  // the fault-free runs over the verdict window (speed comparison)
  const Matrix m = RunFaultCases(
      ctx, &out, cases, "helix.yaml", /*log_fault_free=*/true,
      [&](const CaseRuns& c, std::size_t i, bool fault_free) {
        if (fault_free) free_after.push_back(Measure(c, i, kBaselineFrom, kFaultAt, kAfterFrom, kEnd));
        return Measure(c, i, kBaselineFrom, kFaultAt, fault_free ? kBaselineFrom : kAfterFrom, kEnd);
      },
      &names);
  auto index_of = [&](const std::string& case_name) {
    for (std::size_t k = 0; k < cases.size(); ++k) {
      if (cases[k].name == case_name) return k;
    }
    throw Error("remus100-faults: no case " + case_name);
  };
  // ---- checks ----
  const std::vector<RunNumbers>& base = m[index_of("fault_free")];
  for (std::size_t i = 0; i < names.size(); ++i) {
    Check c;
    c.name = "fault_free_tracks_" + names[i];
    c.description = "fault-free: " + names[i] + " reaches the end and its position RMSE over [100, 300] s is at most 3 m";
    c.paper_text = "the controllers track the helix on the generalized-force REMUS (scenarios/remus100_helix_underactuated.yaml)";
    c.ours = base[i].rmse_window;
    c.unit = "m";
    c.tolerance = "reached the end and RMSE <= 3 m";
    c.pass = base[i].keeps_tracking();
    c.note = "status " + base[i].status + "; without this the fault cases of " + names[i] + " say little";
    out.checks.push_back(c);
  }
  {
    const std::vector<RunNumbers>& r = m[index_of("rudder_stuck_neutral")];
    double smallest = std::numeric_limits<double>::infinity();
    bool all_lost = true;
    for (const auto& x : r) {
      if (x.keeps_tracking()) all_lost = false;
      if (std::isfinite(x.rmse_window)) smallest = std::min(smallest, x.rmse_window);
    }
    Check c;
    c.name = "rudder_stuck_neutral_loses_the_helix";
    c.description =
        "rudder stuck at 0 rad from 150 s: no controller keeps tracking (smallest RMSE over [200, 300] s of the "
        "three)";
    c.paper_text =
        "prediction from the layout: the cross layout has one yaw actuator (the rudder pair); with it at zero the "
        "vehicle cannot hold the helix's 0.05 rad/s turn";
    c.ours = smallest;
    c.unit = "m";
    c.tolerance = "every controller lost (RMSE > 3 m) or stopped";
    c.pass = all_lost;
    out.checks.push_back(c);
  }
  {
    const std::vector<RunNumbers>& r = m[index_of("propeller_half")];
    double worst = 0.0;
    bool all_end = true;
    std::ostringstream note;
    for (std::size_t i = 0; i < r.size(); ++i) {
      all_end = all_end && r[i].reached_end;
      const double d = std::abs(r[i].mean_u - free_after[i].mean_u);
      worst = std::max(worst, std::isfinite(d) ? d : std::numeric_limits<double>::infinity());
      note << names[i] << ": " << Num(r[i].mean_u, 4) << " vs " << Num(free_after[i].mean_u, 4) << " m/s; ";
    }
    Check c;
    c.name = "propeller_half_holds_speed";
    c.description =
        "propeller effectiveness 0.5 from 150 s: largest difference, over the controllers, of the mean surge speed "
        "over [200, 300] s from the fault-free run's";
    c.paper_text =
        "prediction: 1.5 m/s needs about 900 rpm (2.55 m/s at 1525 rpm, thrust ~ n^2, drag ~ U^2); half the thrust "
        "needs sqrt(2) x 900 = 1270 rpm, inside the 1525 rpm limit, so a speed loop can make it up";
    c.ours = worst;
    c.unit = "m/s";
    c.tolerance = "every run reached the end and |mean u - fault-free| <= 0.1 m/s";
    c.pass = all_end && worst <= kSpeedTolerance;
    c.note = note.str();
    out.checks.push_back(c);
  }
  {
    const std::vector<RunNumbers>& r = m[index_of("position_dropout")];
    double worst = 0.0;
    bool all = true;
    for (const auto& x : r) {
      all = all && x.keeps_tracking();
      worst = std::max(worst, std::isfinite(x.rmse_window) ? x.rmse_window : std::numeric_limits<double>::infinity());
    }
    Check c;
    c.name = "position_dropout_recovers";
    c.description =
        "position reading held 150-170 s: every controller keeps tracking over [200, 300] s (largest RMSE of the three)";
    c.paper_text = "prediction: a 20 s hold at 1.5 m/s is a 30 m stale fix; once fixes return the errors are those of "
                   "a new initial condition, which the controllers converge from";
    c.ours = worst;
    c.unit = "m";
    c.tolerance = "every controller keeps tracking (reached the end, RMSE <= 3 m)";
    c.pass = all;
    out.checks.push_back(c);
  }

  // ---- tables ----
  std::ostringstream body;
  body << "## REMUS 100 with propeller and fins: who keeps tracking\n\n"
       << "Position RMSE over [200, 300] s (fault-free: [100, 300] s), m, and the verdict (keeps tracking: reached "
          "the end, RMSE <= 3 m).\n\n";
  {
    std::vector<std::string> header = {"fault (from 150 s)"};
    for (const auto& n : names) header.push_back(n);
    output::TextTable t(header);
    for (std::size_t k = 0; k < cases.size(); ++k) {
      std::vector<std::string> cells = {cases[k].label};
      for (const auto& x : m[k]) cells.push_back(Num(x.rmse_window, 3) + " (" + Verdict(x) + ")");
      t.AddRow(cells);
    }
    body << t.Markdown() << "\n";
  }
  body << "Mean surge speed u over the same window (m/s), largest position error (m) and the fraction of the window "
          "with the allocation saturated:\n\n";
  {
    std::vector<std::string> header = {"fault"};
    for (const auto& n : names) header.push_back(n + ": u / max err / sat");
    output::TextTable t(header);
    for (std::size_t k = 0; k < cases.size(); ++k) {
      std::vector<std::string> cells = {cases[k].label};
      for (const auto& x : m[k]) cells.push_back(Num(x.mean_u, 4) + " / " + Num(x.max_error, 3) + " / " + Num(x.saturated, 3));
      t.AddRow(cells);
    }
    body << t.Markdown() << "\n";
  }
  body << "Every case re-runs with `uvtrack compare scenarios/studies/remus100-faults/helix.yaml --set 'faults=...'` "
          "(the values are in runs/<case>/resolved_scenario.yaml and on the study page); the fault-free case writes "
          "its logs, the fault cases their metrics, events and resolved scenarios.\n\n";

  // ---- BlueROV2 Heavy ----
  const auto& rov = RovCases();
  std::vector<std::string> rov_names;
  const Matrix rm = RunFaultCases(
      ctx, &out, rov, "bluerov2.yaml", /*log_fault_free=*/false,
      [&](const CaseRuns& c, std::size_t i, bool) { return Measure(c, i, 60.0, kRovFaultAt, kRovFrom, kRovEnd); },
      &rov_names);
  body << "## BlueROV2 Heavy: one thruster fails at 100 s\n\n"
       << "Position RMSE over [120, 200] s, m (before the failure, [60, 100) s, in brackets), and the fraction of the "
          "window with the allocation saturated.\n\n";
  {
    std::vector<std::string> header = {"fault"};
    for (const auto& n : rov_names) header.push_back(n);
    output::TextTable t(header);
    for (std::size_t k = 0; k < rov.size(); ++k) {
      std::vector<std::string> cells = {rov[k].label};
      for (const auto& x : rm[k]) {
        cells.push_back(Num(x.rmse_window, 3) + " [" + Num(x.rmse_before, 3) + "], sat " + Num(x.saturated, 3) +
                        (x.reached_end ? "" : ", " + x.status));
      }
      t.AddRow(cells);
    }
    body << t.Markdown() << "\n";
  }
  out.body_md = body.str();

  // ---- details ----
  output::Json d = output::Json::Object();
  auto matrix_json = [](const std::vector<FaultCase>& cs, const Matrix& mm, const std::vector<std::string>& ns) {
    output::Json j = output::Json::Object();
    for (std::size_t k = 0; k < cs.size(); ++k) {
      output::Json row = output::Json::Object();
      for (std::size_t i = 0; i < ns.size(); ++i) {
        const RunNumbers& x = mm[k][i];
        output::Json e = output::Json::Object();
        e.Set("status", x.status);
        e.Set("rmse", x.rmse_window);
        e.Set("rmse_before_fault", x.rmse_before);
        e.Set("max_error", x.max_error);
        e.Set("mean_u", x.mean_u);
        e.Set("saturated_fraction", x.saturated);
        e.Set("keeps_tracking", x.keeps_tracking());
        row.Set(ns[i], e);
      }
      row.Set("faults", cs[k].faults);
      j.Set(cs[k].name, row);
    }
    return j;
  };
  d.Set("remus100_fins", matrix_json(cases, m, names));
  d.Set("bluerov2_heavy", matrix_json(rov, rm, rov_names));
  out.details = d;
  return out;
}

}  // namespace uvtrack::study::internal
