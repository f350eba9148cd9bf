// The papers' controllers on the real REMUS 100 actuators (docs/studies/remus100-real-actuators.md,
// issue 11): the seed-003, seed-004, seed-001 and seed-002 controllers and the torpedo autopilot,
// each case run on the same hull with a generalized force (`remus100_full`) and with the propeller
// and fins through the allocation (`remus100_fins`), plus the constant-coefficient hull
// (`remus100`) to separate the hull's effect from the actuators'. Tracking, allocation residual,
// actuator saturation and run status per run; criteria fixed before the first evaluation (§3 of
// the page).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "study/study_internal.hpp"
#include "uvtrack/actuation/fins_propeller.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/metrics/actuator_metrics.hpp"
#include "uvtrack/metrics/metrics.hpp"
#include "uvtrack/output/table.hpp"

namespace uvtrack::study::internal {

namespace {

constexpr const char* kStudy = "remus100-real-actuators";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// ---- Criteria (fixed before the first evaluation; docs/studies/remus100-real-actuators.md §3) ----
constexpr double kTrackingFactor = 2.0;   // fins error <= 2 x generalized-force error ...
constexpr double kTrackingOffset = 0.5;   // ... + 0.5 m (about a third of the 1.6 m REMUS)
constexpr double kRoundTripTolerance = 0.05;  // residual RMS / command RMS on unsaturated samples
constexpr double kRoundTripMinUnsaturated = 0.1;  // a DOF is evaluated with >= 10 % unsaturated time
constexpr double kRoundTripMinCommand = 1e-3;     // ... and an RMS command >= 1e-3 N or N m
constexpr double kLimitBand = 0.01;       // "at its limit": within 1 % of it

/// The paper (or core component) a controller belongs to; each group has its transfer check.
enum class Group { kSeed003, kSeed004, kSeed001, kSeed002, kAutopilot };

struct GroupInfo {
  Group group;
  const char* check;
  const char* label;
};
const std::vector<GroupInfo>& Groups() {
  static const std::vector<GroupInfo> g = {
      {Group::kSeed003, "seed003_tracking_transfers", "seed 003 (ntsmc_backstepping)"},
      {Group::kSeed004, "seed004_tracking_transfers", "seed 004 (saturated_adaptive_backstepping)"},
      {Group::kSeed001, "seed001_tracking_transfers", "seed 001 (state_transform_mpc)"},
      {Group::kSeed002, "seed002_tracking_transfers", "seed 002 (inner/outer io_flc, io_smc, io_atsmc)"},
      {Group::kAutopilot, "autopilot_tracking_transfers", "torpedo_autopilot (core)"},
  };
  return g;
}

struct CaseSpec {
  std::string name;   ///< case name (runs/<name>_<arm>, figures/<name>)
  std::string file;   ///< scenarios/studies/remus100-real-actuators/<file>
  std::string title;  ///< one line for the report
  /// The paper's actuation as overrides of the file (the file itself is the remus100_fins arm);
  /// empty when the paper's actuation is the vehicle files' default generalized force on surge,
  /// pitch and yaw.
  std::vector<std::string> paper_actuation;
  bool path = false;  ///< tracking = path cross-track RMS (guidance) instead of position RMSE
  std::vector<std::pair<std::string, Group>> controllers;
};

const std::vector<CaseSpec>& Cases() {
  static const std::vector<CaseSpec> c = {
      {"spiral", "spiral.yaml", "seed-003 spiral (eq. 34) x1.5: radius 150 m, 1.5 m/s, from rest", {}, false,
       {{"ntsmc_tanh", Group::kSeed003}, {"ntsmc_sign", Group::kSeed003}}},
      {"cosine", "cosine.yaml", "seed-003 cosine (eq. 35) x1.1: 1.1-1.91 m/s, up to 35 deg pitch, from rest", {}, false,
       {{"ntsmc_tanh", Group::kSeed003}, {"ntsmc_sign", Group::kSeed003}}},
      {"virtual_vehicle", "virtual_vehicle.yaml",
       "seed-004 virtual vehicle (line, then climbing turn) x0.3: 1.5 m/s, from rest", {}, false,
       {{"backstepping", Group::kSeed004}}},
      {"helix_current", "helix_current.yaml",
       "REMUS helix (radius 30 m, 1.5 m/s) in a 0.2 m/s current (scenarios/remus100_helix_underactuated.yaml)", {},
       false, {{"autopilot_los", Group::kAutopilot}, {"ntsmc", Group::kSeed003}, {"backstepping", Group::kSeed004}}},
      {"stmpc_line", "stmpc_line.yaml",
       "seed-001 descending line, 1.5 m/s, roll locked (scenarios/remus100_state_transform_mpc.yaml)",
       {"actuation={type: generalized_force, dofs: [surge, sway, heave, pitch, yaw]}"}, false,
       {{"proposed", Group::kSeed001}, {"mpc_smc", Group::kSeed001}, {"mpc", Group::kSeed001}}},
      {"inner_outer_helix", "inner_outer_helix.yaml",
       "seed-002 helix (radius 10 m, 0.3 m/s), perturbed plant, disturbance (40) (scenarios/remus100_inner_outer.yaml)",
       {"actuation={type: generalized_force, dofs: [surge, sway, heave], limits: {surge: 41.2, sway: 41.2, heave: 41.2}}"},
       false, {{"flc", Group::kSeed002}, {"smc", Group::kSeed002}, {"atsmc", Group::kSeed002}}},
      {"survey", "survey.yaml",
       "lawnmower survey, 3 legs of 150 m, 30 m apart, ALOS, 0.3 m/s cross current (scenarios/remus100_survey_alos.yaml)",
       {}, true, {{"autopilot", Group::kAutopilot}, {"autopilot_stiff_heading", Group::kAutopilot}}},
  };
  return c;
}

/// One vehicle model and actuation a case runs on.
struct Arm {
  std::string name;   ///< remus100, remus100_full, remus100_full_spy, remus100_fins
  std::string label;  ///< for the tables
  std::vector<std::string> sets;
  bool fins = false;
  bool reference = false;  ///< the generalized-force arm the fins are compared with (full hull, paper's actuation)
};

std::vector<Arm> ArmsOf(const CaseSpec& c) {
  const bool own = !c.paper_actuation.empty();
  std::vector<Arm> a;
  auto with = [&](const std::string& vehicle) {
    std::vector<std::string> s = {"vehicle=" + vehicle};
    s.insert(s.end(), c.paper_actuation.begin(), c.paper_actuation.end());
    return s;
  };
  const std::string gf = own ? "generalized force of the paper" : "generalized force on surge, pitch, yaw (REMUS limits)";
  a.push_back({"remus100", "constant-coefficient hull, " + gf, with("remus100"), false, false});
  a.push_back({"remus100_full", "full hull, " + gf, with("remus100_full"), false, true});
  if (own) {
    a.push_back({"remus100_full_spy", "full hull, generalized force on surge, pitch, yaw (REMUS limits)",
                 {"vehicle=remus100_full"}, false, false});
  }
  a.push_back({"remus100_fins", "full hull, propeller and fins through the allocation", {}, true, false});
  return a;
}

struct RunNumbers {
  std::string case_name, arm, controller;
  Group group = Group::kSeed003;
  bool fins = false, reference = false, path = false;
  sim::RunStatus status = sim::RunStatus::kReachedEnd;
  std::string reason;
  double t_end = 0.0, t_from = 0.0;
  double tracking = kNaN;     ///< position RMSE or path cross-track RMS over the window, m
  double pos_rmse = kNaN;     ///< m, window
  double pos_max = kNaN;      ///< m, window
  std::array<double, 6> residual{};   ///< RMS per DOF over the window: fins act.residual_*, else tau_cmd - tau
  std::array<double, 6> shortfall{};  ///< RMS of tau_cmd - tau per DOF over the window (also for fins)
  double sat_window = kNaN, sat_run = kNaN;
  std::vector<std::pair<std::string, double>> fin_at_limit;  ///< fins: fraction of the window per fin
  double prop_at_limit = kNaN;
  std::array<metrics::UnsaturatedResidual, 3> round_trip{};  ///< fins: surge, pitch, yaw
  bool ok() const { return status == sim::RunStatus::kReachedEnd; }
};

constexpr std::array<int, 3> kCommanded = {0, 4, 5};  // surge, pitch, yaw: the cross layout's DOFs

RunNumbers Analyse(const CaseSpec& cs, const Arm& arm, const scenario::Scenario& s, const CaseRuns& c, std::size_t i) {
  RunNumbers n;
  n.case_name = cs.name;
  n.arm = arm.name;
  n.controller = c.summaries[i].controller;
  for (const auto& [name, g] : cs.controllers) {
    if (name == n.controller) n.group = g;
  }
  n.fins = arm.fins;
  n.reference = arm.reference;
  n.path = cs.path;
  const sim::RunResult& r = c.results[i];
  n.status = r.status;
  n.reason = r.reason;
  n.t_end = r.t_end;
  n.residual.fill(kNaN);
  n.shortfall.fill(kNaN);
  const sim::Log& log = r.log;
  const scenario::MetricWindow mw = s.metric_window();
  n.t_from = mw.t_from.value_or(0.0);
  const metrics::TimeWindow w{n.t_from, mw.t_to.value_or(std::numeric_limits<double>::infinity())};
  if (log.rows() >= 2) n.sat_run = metrics::SaturatedFraction(log);
  // The window's numbers need at least two samples inside it (a run that diverged before it has none).
  const auto& t = log.column("t");
  const bool window_ok = log.rows() >= 2 && t.back() > n.t_from + 1e-9;
  if (!window_ok) return n;
  const metrics::NormErrorStats pe = metrics::PositionErrorStatistics(log, w);
  n.pos_rmse = pe.rmse;
  n.pos_max = pe.max;
  if (cs.path) {
    const metrics::Metric* m = c.summaries[i].metrics.Find("path_cross_track_rmse");
    n.tracking = m ? m->value : kNaN;
  } else {
    n.tracking = n.pos_rmse;
  }
  for (int d = 0; d < 6; ++d) {
    n.shortfall[d] = metrics::CommandShortfallRms(log, d, w);
    n.residual[d] = arm.fins ? metrics::ColumnRms(log, metrics::ResidualColumn(d), w) : n.shortfall[d];
  }
  n.sat_window = metrics::SaturatedFraction(log, w);
  if (arm.fins) {
    const auto* fp = dynamic_cast<const actuation::FinsPropellerActuation*>(&s.plant().actuation());
    if (!fp) throw Error("internal: case " + cs.name + ": the remus100_fins arm has no fins_propeller actuation");
    for (const auto& f : fp->spec().fins) {
      double limit = f.max_angle;
      if (f.stall_angle) limit = std::min(limit, *f.stall_angle);
      n.fin_at_limit.emplace_back(f.name, metrics::FractionAtLimit(log, "act." + f.name + ".angle_deg",
                                                                   limit * 180.0 / kPi, kLimitBand, w));
    }
    n.prop_at_limit = metrics::FractionAtLimit(log, "act.propeller.rpm", fp->spec().propeller.n_max_rpm, kLimitBand, w);
    for (std::size_t k = 0; k < kCommanded.size(); ++k) {
      n.round_trip[k] = metrics::UnsaturatedResidualRatio(log, kCommanded[k], w);
    }
  }
  return n;
}

std::string Pct(double f) { return std::isfinite(f) ? Num(100.0 * f, 3) : "n/a"; }
std::string StatusText(const RunNumbers& n) {
  return std::string(sim::ToString(n.status)) + (n.ok() ? "" : " at " + Num(n.t_end, 4) + " s");
}

const RunNumbers* FindRun(const std::vector<RunNumbers>& runs, const std::string& cs, const std::string& arm,
                          const std::string& controller) {
  for (const auto& r : runs) {
    if (r.case_name == cs && r.arm == arm && r.controller == controller) return &r;
  }
  return nullptr;
}

/// fins / (2 GF + 0.5 m); +inf when the fins run did not reach its end or has no number.
double TransferRatio(const RunNumbers& gf, const RunNumbers& fins) {
  if (!fins.ok() || !std::isfinite(fins.tracking)) return kInf;
  return fins.tracking / (kTrackingFactor * gf.tracking + kTrackingOffset);
}

}  // namespace

StudyContent RunRemus100RealActuators(const StudyContext& ctx) {
  StudyContent out;
  out.paper =
      "the controllers of seeds 003 (Y. Jiang, C. Guo, H. Yu 2018, Trans. Can. Soc. Mech. Eng., manuscript "
      "TCSME-2018-0123.R1), 004 (F. Rezazadegan, K. Shojaei 2013, ICICS'2013), 001 (H. Hong, Z. Yang, J. Li, G. Xu, "
      "Y. Xia, K. Xu 2024, J. Mar. Sci. Eng. 12(6):883, doi:10.3390/jmse12060883) and 002 (F. S. Tabatabaee-Nasab, "
      "S. A. A. Moosavian 2024, AUT J. Mech. Eng. 8(1):53-66, doi:10.22060/ajme.2024.22757.6072) on the REMUS 100 "
      "with Fossen's propeller and fins (T. I. Fossen, Python Vehicle Simulator remus100.py, commit c717e073d7a8; "
      "B. Allen, W. S. Vorus, T. Prestero 2000, OCEANS 2000, doi:10.1109/OCEANS.2000.882209) against the same hull "
      "with a generalized force";
  out.summary_md =
      "Not a reproduction: no paper ran its controller on fins. Each case is a paper's trajectory (seeds 003 and 004 "
      "scaled to REMUS speed) or one of the project's REMUS scenarios, run on the same hull with the paper's "
      "generalized force (`remus100_full`) and with the propeller and cross-layout fins through the speed-dependent "
      "allocation (`remus100_fins`); the constant-coefficient hull (`remus100`) with the same generalized force "
      "separates the hull's effect from the actuators'. For seeds 001 and 002, whose papers command sway and heave "
      "forces, `remus100_full_spy` (the full hull with a generalized force on the fins' DOFs surge, pitch, yaw) "
      "separates the DOF set from the fin physics. Per run: tracking, allocation residual, saturation, status.";

  std::vector<RunNumbers> runs;
  std::ostringstream body;
  body << "## Arms\n\n";
  {
    output::TextTable t({"arm", "vehicle", "actuation"});
    t.AddRow({"`remus100`", "`remus100` (constant-coefficient hull)", "the case's generalized force"});
    t.AddRow({"`remus100_full`", "`remus100_full` (Fossen's full hull terms)",
              "the case's generalized force (the reference of the transfer checks)"});
    t.AddRow({"`remus100_full_spy`", "`remus100_full`",
              "seeds 001, 002 only: generalized force on surge, pitch, yaw with the REMUS limits (41.20 N, 6.252 N m, "
              "4.466 N m)"});
    t.AddRow({"`remus100_fins`", "`remus100_fins` (the full hull)",
              "propeller (1525 rpm) and rudder and stern-plane pairs (15 deg, servo 0.1 s) through the allocation"});
    body << t.Markdown() << "\n";
  }
  body << "The case's generalized force is the vehicle files' (surge, pitch, yaw; REMUS limits) except for "
          "`stmpc_line` (surge, sway, heave, pitch, yaw, no limits, as the seed-001 paper) and `inner_outer_helix` "
          "(surge, sway, heave, 41.2 N each, as the seed-002 paper). Windows: tracking, residual, saturation and "
          "at-limit fractions over the case's metric window (t >= t_from); `sat run` over the whole run. "
          "Residual: fins `act.residual_<dof>` (command minus what the allocation expects the settled actuators to "
          "produce); generalized force: `tau_cmd - tau` (what the limits and unactuated DOFs removed).\n\n";

  for (const CaseSpec& cs : Cases()) {
    if (ctx.options->progress) *ctx.options->progress << "  " << kStudy << ": case " << cs.name << "\n" << std::flush;
    std::vector<Arm> arms = ArmsOf(cs);
    std::vector<CaseRuns> case_runs;
    std::vector<std::size_t> first;  // index in `runs` of each arm's first run
    double t_from = 0.0;
    for (const Arm& arm : arms) {
      const scenario::Scenario s = LoadStudyScenario(kStudy, cs.file, arm.sets);
      t_from = s.metric_window().t_from.value_or(0.0);
      CaseRuns c = RunCase(ctx, cs.name + "_" + arm.name, s);
      CountRuns(c, &out);
      if (c.summaries.size() != cs.controllers.size()) {
        throw Error("internal: case " + cs.name + " has " + std::to_string(c.summaries.size()) +
                    " controllers, the study expects " + std::to_string(cs.controllers.size()));
      }
      first.push_back(runs.size());
      for (std::size_t i = 0; i < c.summaries.size(); ++i) runs.push_back(Analyse(cs, arm, s, c, i));
      case_runs.push_back(std::move(c));
    }

    // ---- per-case table ----
    body << "## Case `" << cs.name << "`\n\n" << cs.title << ". Scenario `" << cs.file << "`; window t >= "
         << Num(t_from, 4) << " s.\n\n";
    output::TextTable t({"arm", "controller", "status", cs.path ? "cross-track RMS, m" : "pos. RMSE, m",
                         "residual RMS X / Y / Z, N", "residual RMS M / N, N m", "sat window %", "sat run %",
                         "rudder / stern plane at limit %", "propeller at limit %"});
    for (std::size_t a = 0; a < arms.size(); ++a) {
      for (std::size_t i = 0; i < case_runs[a].summaries.size(); ++i) {
        const RunNumbers& n = runs[first[a] + i];
        std::string fins = "—", prop = "—";
        if (n.fins) {
          fins.clear();
          for (const auto& [name, f] : n.fin_at_limit) fins += (fins.empty() ? "" : " / ") + Pct(f);
          if (fins.empty()) fins = "n/a";
          prop = Pct(n.prop_at_limit);
        }
        t.AddRow({"`" + n.arm + "`", "`" + n.controller + "`", StatusText(n), Num(n.tracking, 3),
                  Num(n.residual[0], 3) + " / " + Num(n.residual[1], 3) + " / " + Num(n.residual[2], 3),
                  Num(n.residual[4], 3) + " / " + Num(n.residual[5], 3), Pct(n.sat_window), Pct(n.sat_run), fins,
                  prop});
      }
    }
    body << t.Markdown() << "\n";
    for (std::size_t a = 0; a < arms.size(); ++a) {
      for (std::size_t i = 0; i < case_runs[a].summaries.size(); ++i) {
        const RunNumbers& n = runs[first[a] + i];
        if (!n.ok()) body << "- `" << n.arm << "` / `" << n.controller << "`: " << n.reason << "\n";
      }
    }

    // ---- figures: every arm and controller overlaid; the fins arm's actuators ----
    std::vector<output::PlotSeries> series;
    for (std::size_t a = 0; a < arms.size(); ++a) {
      for (std::size_t i = 0; i < case_runs[a].summaries.size(); ++i) {
        series.push_back({arms[a].name + " " + case_runs[a].summaries[i].controller, &case_runs[a].results[i].log});
      }
    }
    std::vector<std::string> pngs = SeriesFigures(
        ctx, cs.name, series,
        {cs.path ? output::Figure::kPathXy : output::Figure::kPath3d, output::Figure::kPositionErrors}, {},
        kStudy + std::string(" ") + cs.name);
    const std::size_t fa = arms.size() - 1;  // the fins arm is last
    std::vector<output::PlotSeries> fins_series;
    for (std::size_t i = 0; i < case_runs[fa].summaries.size(); ++i) {
      fins_series.push_back({case_runs[fa].summaries[i].controller, &case_runs[fa].results[i].log});
    }
    output::TelemetryPlot tp;
    tp.name = "fins_actuators";
    tp.title = "remus100_fins: fin angles (deg), propeller speed (rpm), saturated";
    tp.columns = {"act.rudder.angle_deg", "act.stern_plane.angle_deg", "act.propeller.rpm", "saturated"};
    tp.panels = true;
    const std::vector<std::string> more = SeriesFigures(ctx, cs.name, fins_series, {}, {tp}, kStudy + std::string(" ") + cs.name);
    pngs.insert(pngs.end(), more.begin(), more.end());
    body << FigureLines(pngs) << "\n";
  }

  // ---- checks ----
  {
    Check c;
    c.name = "fins_runs_complete";
    c.description =
        "number of (case, controller) pairs whose run reaches its end on every `remus100_full` arm (generalized "
        "force) but not on `remus100_fins`";
    c.paper_text = "expectation: a controller that completes with a generalized force also completes with fins";
    c.unit = "runs";
    c.tolerance = "= 0";
    std::ostringstream note;
    int bad = 0, evaluated = 0;
    for (const CaseSpec& cs : Cases()) {
      for (const auto& [ctrl, g] : cs.controllers) {
        bool gf_ok = true;
        for (const Arm& arm : ArmsOf(cs)) {
          if (arm.name.rfind("remus100_full", 0) != 0) continue;
          const RunNumbers* r = FindRun(runs, cs.name, arm.name, ctrl);
          gf_ok = gf_ok && r && r->ok();
        }
        if (!gf_ok) continue;
        ++evaluated;
        const RunNumbers* f = FindRun(runs, cs.name, "remus100_fins", ctrl);
        if (!f || !f->ok()) {
          ++bad;
          note << cs.name << "/" << ctrl << ": " << (f ? StatusText(*f) + " (" + f->reason + ")" : "missing") << "; ";
        }
      }
    }
    c.ours = bad;
    c.pass = bad == 0;
    c.note = std::to_string(evaluated) + " pairs evaluated. " + note.str();
    out.checks.push_back(c);
  }
  {
    Check c;
    c.name = "allocation_round_trip_inside_limits";
    c.description =
        "`remus100_fins` runs that reached their end, over the window and the samples where the allocation did not "
        "saturate (`saturated` = 0): largest RMS(act.residual_<dof>) / RMS(tau_cmd.<dof>) on the commanded DOFs "
        "surge, pitch, yaw (a DOF is evaluated with >= 10 % unsaturated time and an RMS command >= 1e-3)";
    c.paper_text =
        "docs/actuation.md §3.13.4: inside the limits the allocation reproduces the commanded DOFs exactly for "
        "straight-ahead flow; under sideslip the error is of order (v^2 + w^2) / u^2";
    c.unit = "1";
    c.tolerance = "<= 0.05";
    double worst = -1.0;
    std::string where;
    int evaluated = 0;
    for (const RunNumbers& r : runs) {
      if (!r.fins || !r.ok()) continue;
      for (std::size_t k = 0; k < kCommanded.size(); ++k) {
        const metrics::UnsaturatedResidual& u = r.round_trip[k];
        if (!(u.unsaturated_fraction >= kRoundTripMinUnsaturated) || !(u.command_rms >= kRoundTripMinCommand)) continue;
        ++evaluated;
        const double v = std::isfinite(u.ratio) ? u.ratio : kInf;
        if (v > worst) {
          worst = v;
          where = r.case_name + "/" + r.controller + " " + std::string(kDofNames[kCommanded[k]]) + " (command RMS " +
                  Num(u.command_rms, 3) + ", residual RMS " + Num(u.residual_rms, 3) + ", unsaturated " +
                  Pct(u.unsaturated_fraction) + " % of the window)";
        }
      }
    }
    c.ours = evaluated > 0 ? worst : kNaN;
    c.pass = evaluated > 0 && worst <= kRoundTripTolerance;
    c.note = std::to_string(evaluated) + " (run, DOF) pairs evaluated" + (evaluated > 0 ? "; worst: " + where : "") + ".";
    out.checks.push_back(c);
  }
  for (const GroupInfo& gi : Groups()) {
    Check c;
    c.name = gi.check;
    c.description = std::string("controllers of ") + gi.label +
                    ": largest, over their cases, of E_fins / (2 E_gf + 0.5 m), E = position RMSE over the window "
                    "(path cross-track RMS in the survey), gf = the `remus100_full` arm (the same hull with the "
                    "case's generalized force); pairs whose generalized-force run did not reach its end are left out, "
                    "a fins run that did not is +inf";
    c.paper_text = "expectation: the real actuators at most double the tracking error, plus 0.5 m";
    c.unit = "1";
    c.tolerance = "<= 1 (E_fins <= 2 E_gf + 0.5 m)";
    double worst = -1.0;
    int evaluated = 0, skipped = 0;
    std::ostringstream note;
    for (const CaseSpec& cs : Cases()) {
      for (const auto& [ctrl, g] : cs.controllers) {
        if (g != gi.group) continue;
        const RunNumbers* gf = FindRun(runs, cs.name, "remus100_full", ctrl);
        const RunNumbers* fi = FindRun(runs, cs.name, "remus100_fins", ctrl);
        if (!gf || !fi) throw Error("internal: missing run " + cs.name + "/" + ctrl);
        if (!gf->ok() || !std::isfinite(gf->tracking)) {
          ++skipped;
          note << cs.name << "/" << ctrl << ": left out (generalized force " << StatusText(*gf) << "); ";
          continue;
        }
        ++evaluated;
        const double v = TransferRatio(*gf, *fi);
        worst = std::max(worst, v);
        note << cs.name << "/" << ctrl << ": " << Num(fi->tracking, 3) << " vs " << Num(gf->tracking, 3) << " m ("
             << Num(v, 3) << "); ";
      }
    }
    c.ours = evaluated > 0 ? worst : kNaN;
    c.pass = evaluated > 0 && worst <= 1.0;
    c.note = note.str();
    out.checks.push_back(c);
  }

  // ---- GF vs fins per controller ----
  {
    body << "## Generalized force vs fins, per controller\n\n"
            "E: position RMSE (survey: path cross-track RMS) over the window, m. Ratio: E_fins / (2 E_gf + 0.5 m), "
            "the transfer checks' measure (gf = `remus100_full`). Residual Y / Z: the fins arm's RMS sway and heave "
            "allocation residual (N); M / N: pitch and yaw (N m).\n\n";
    output::TextTable t({"case", "controller", "E remus100", "E remus100_full", "E remus100_full_spy", "E remus100_fins",
                         "ratio", "fins residual Y / Z, N", "fins residual M / N, N m", "sat % full / fins",
                         "status full / fins"});
    for (const CaseSpec& cs : Cases()) {
      for (const auto& [ctrl, g] : cs.controllers) {
        const RunNumbers* s = FindRun(runs, cs.name, "remus100", ctrl);
        const RunNumbers* f = FindRun(runs, cs.name, "remus100_full", ctrl);
        const RunNumbers* p = FindRun(runs, cs.name, "remus100_full_spy", ctrl);
        const RunNumbers* x = FindRun(runs, cs.name, "remus100_fins", ctrl);
        const double ratio = f->ok() && std::isfinite(f->tracking) ? TransferRatio(*f, *x) : kNaN;
        t.AddRow({"`" + cs.name + "`", "`" + ctrl + "`", Num(s->tracking, 3), Num(f->tracking, 3),
                  p ? Num(p->tracking, 3) : "—", Num(x->tracking, 3), Num(ratio, 3),
                  Num(x->residual[1], 3) + " / " + Num(x->residual[2], 3),
                  Num(x->residual[4], 3) + " / " + Num(x->residual[5], 3),
                  Pct(f->sat_window) + " / " + Pct(x->sat_window), StatusText(*f) + " / " + StatusText(*x)});
      }
    }
    body << t.Markdown() << "\n";
  }
  out.body_md = body.str();

  // ---- details ----
  output::Json arr = output::Json::Array();
  for (const RunNumbers& r : runs) {
    output::Json j = output::Json::Object();
    j.Set("case", r.case_name);
    j.Set("arm", r.arm);
    j.Set("controller", r.controller);
    j.Set("status", std::string(sim::ToString(r.status)));
    if (!r.reason.empty()) j.Set("reason", r.reason);
    j.Set("t_end", r.t_end);
    j.Set("t_from", r.t_from);
    j.Set("tracking", r.tracking);
    j.Set("tracking_measure", std::string(r.path ? "path_cross_track_rmse" : "pos_rmse"));
    j.Set("pos_rmse", r.pos_rmse);
    j.Set("pos_max", r.pos_max);
    j.Set("residual_rms", output::Json::Array(std::vector<double>(r.residual.begin(), r.residual.end())));
    j.Set("shortfall_rms", output::Json::Array(std::vector<double>(r.shortfall.begin(), r.shortfall.end())));
    j.Set("saturated_fraction_window", r.sat_window);
    j.Set("saturated_fraction_run", r.sat_run);
    if (r.fins) {
      output::Json fl = output::Json::Object();
      for (const auto& [name, f] : r.fin_at_limit) fl.Set(name, f);
      j.Set("fin_at_limit_fraction", fl);
      j.Set("propeller_at_limit_fraction", r.prop_at_limit);
      output::Json rt = output::Json::Object();
      for (std::size_t k = 0; k < kCommanded.size(); ++k) {
        output::Json u = output::Json::Object();
        u.Set("command_rms", r.round_trip[k].command_rms);
        u.Set("residual_rms", r.round_trip[k].residual_rms);
        u.Set("ratio", r.round_trip[k].ratio);
        u.Set("unsaturated_fraction", r.round_trip[k].unsaturated_fraction);
        rt.Set(std::string(kDofNames[kCommanded[k]]), u);
      }
      j.Set("round_trip_unsaturated", rt);
    }
    arr.Push(j);
  }
  output::Json d = output::Json::Object();
  d.Set("residual_dof_order", std::string("surge, sway, heave, roll, pitch, yaw"));
  d.Set("runs", arr);
  out.details = d;
  return out;
}

}  // namespace uvtrack::study::internal
