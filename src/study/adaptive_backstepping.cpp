// Reproduction study of seed 004 (docs/studies/adaptive-backstepping.md).
//
// Rezazadegan & Shojaei (2013): an underactuated AUV (surge force, pitch and yaw torque; roll
// neglected) tracks a virtual vehicle (eq. 3: straight line, then helix) with adaptive
// backstepping, tanh-bounded virtual controls and projected parameter estimates starting at 30 %
// of the true values. The paper reports figures only and states: position and orientation errors
// converge asymptotically (Fig. 3), the estimates stay bounded (projection), and the saturation
// functions keep the inputs bounded. These become three checks with criteria fixed below.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "study/study_internal.hpp"
#include "uvtrack/control/saturated_adaptive_backstepping.hpp"
#include "uvtrack/metrics/log_analysis.hpp"
#include "uvtrack/metrics/metrics.hpp"
#include "uvtrack/output/staging.hpp"

namespace uvtrack::study::internal {

namespace {

constexpr const char* kStudy = "adaptive-backstepping";
constexpr const char* kSat = "backstepping";
constexpr const char* kLin = "backstepping_unsaturated";

// Criteria (fixed before evaluation; docs/studies/adaptive-backstepping.md §2).
constexpr double kFinalFraction = 0.01;  // converged: |e_i(end)| <= 1 % of max_t |e_i(t)|, each of 5 errors
// estimates_settle_inside_box (issue 13; replaces estimates_bounded, which the clamp made
// unfailable): the estimates neither ride the projection box nor still drift at the end.
constexpr double kOnBoxFraction = 0.05;    // at most 5 % of the samples with any estimate on its box bound
constexpr double kLateChange = 0.05;       // ... and no estimate changing by more than 5 % over the last quarter
constexpr double kLateFrom = 0.75;         // the last quarter of the run
// Readings (issue 13), run beside the default (u_d(0) = 30 m/s, plant with the higher-order
// damping, cross terms of (12) outside the estimated-mass factor):
//  - psi_d(0) = 30 deg with u_d(0) = 5 m/s: the printed 10-vector's "30" as the heading instead
//    of the surge speed; u_d(0) must then be read from elsewhere, and 5 m/s is the speed the
//    schedule's surge input 5 d11 holds (Assumption 1 needs u_d > 0);
//  - the plant equal to the design model (no higher-order sway/heave damping);
//  - the cross terms of (12) multiplied by the estimated masses (cross_terms_scaled_by_mass).
const std::vector<std::string> kPsiReading = {"reference.trajectory.psi=0.52359877559829882",
                                              "reference.trajectory.velocity=[5,0,0,0,0]"};
const std::vector<std::string> kDesignModelPlant = {"vehicle_overrides.damping.quadratic=[0,0,0,0,0,0]",
                                                    "vehicle_overrides.damping.terms=[]"};
const std::vector<std::string> kCrossInMass = {"controllers[0].cross_terms_scaled_by_mass=true",
                                               "controllers[1].cross_terms_scaled_by_mass=true"};
// The scenario's projection box and initial estimates (helix.yaml uses the controller defaults).
constexpr double kInitialFraction = 0.3, kBoxMin = 0.1, kBoxMax = 3.0;

const std::vector<std::string> kErrors = {"x_e", "y_e", "z_e", "theta_e", "psi_e"};

struct ErrorNumbers {
  double initial = 0.0, peak = 0.0, final_value = 0.0, t5 = std::nan("");
};

ErrorNumbers Analyse(const sim::Log& log, const std::string& name) {
  const std::string col = "tel." + name;
  ErrorNumbers n;
  const auto& e = log.column(col);
  n.initial = e.front();
  n.final_value = e.back();
  n.peak = metrics::ColumnMaxAbs(log, col);
  if (std::abs(n.initial) > 0.0) {
    const auto t = metrics::SettlingTimeRelative(log, col, 0.05);
    if (t) n.t5 = *t;
  }
  return n;
}

/// Everything the checks of one reading read (both controllers of one helix case).
struct ReadingNumbers {
  bool ok_s = false, ok_l = false;  // saturated (the paper's) and unsaturated runs reached their end
  std::vector<ErrorNumbers> en;     // the paper's controller, per error of kErrors
  double worst_ratio = 0.0;
  std::string worst_name;
  bool converged = false;
  double on_box_fraction = std::nan(""), late_change = std::nan("");
  std::string late_worst;
  int on_box_at_end = 0;
  double peak_s[3] = {0, 0, 0}, peak_l[3] = {0, 0, 0};
};

const char* const kTauCols[3] = {"tau.X", "tau.M", "tau.N"};

ReadingNumbers AnalyseReading(const sim::RunResult& rs, const sim::RunResult& rl,
                              const control::SaturatedAdaptiveBacksteppingParams& bp) {
  ReadingNumbers n;
  n.ok_s = rs.status == sim::RunStatus::kReachedEnd;
  n.ok_l = rl.status == sim::RunStatus::kReachedEnd;
  n.converged = n.ok_s;
  for (const auto& e : kErrors) {
    n.en.push_back(Analyse(rs.log, e));
    const double pk = n.en.back().peak, fin = n.en.back().final_value;
    const double ratio = !(std::isfinite(pk) && std::isfinite(fin)) ? std::nan("") : pk > 0.0 ? std::abs(fin) / pk : 0.0;
    if (std::isnan(ratio) || ratio > n.worst_ratio || n.worst_name.empty()) {
      n.worst_ratio = ratio;
      n.worst_name = e;
    }
    n.converged = n.converged && ratio <= kFinalFraction;  // false for NaN
  }
  // Estimates: the fraction of samples with any estimate on its box bound (the controller's
  // box_hits telemetry), and the largest relative change over the last quarter of the run.
  const auto& hits = rs.log.column("tel.box_hits");
  const auto& t = rs.log.column("t");
  if (!hits.empty()) {
    std::size_t on = 0;
    for (double h : hits) on += h > 0.0 ? 1 : 0;
    n.on_box_fraction = static_cast<double>(on) / static_cast<double>(hits.size());
    const double t_q = t.front() + kLateFrom * (t.back() - t.front());
    std::size_t k_q = 0;
    while (k_q + 1 < t.size() && t[k_q] < t_q) ++k_q;
    n.late_change = 0.0;
    const auto& names = control::BacksteppingThetaNames();
    for (int i = 0; i < control::kBacksteppingNumTheta; ++i) {
      const auto& v = rs.log.column(std::string("tel.hat.") + names[static_cast<std::size_t>(i)]);
      const double change = std::abs(v.back() - v[k_q]) / std::max(std::abs(v.back()), 1e-6);
      if (!std::isfinite(change) || change > n.late_change) {
        n.late_change = std::isfinite(change) ? change : std::numeric_limits<double>::infinity();
        n.late_worst = names[static_cast<std::size_t>(i)];
      }
      const double lo = bp.theta_min[static_cast<std::size_t>(i)], hi = bp.theta_max[static_cast<std::size_t>(i)];
      if (v.back() <= lo || v.back() >= hi) ++n.on_box_at_end;
    }
  }
  for (int i = 0; i < 3; ++i) {
    n.peak_s[i] = metrics::ColumnMaxAbs(rs.log, kTauCols[i]);
    n.peak_l[i] = metrics::ColumnMaxAbs(rl.log, kTauCols[i]);
  }
  return n;
}

/// The three named checks of one reading; `tracking_note` is appended to the tracking check's note.
std::vector<Check> BuildChecks(const ReadingNumbers& n, const std::string& tracking_note) {
  std::vector<Check> checks;
  const std::vector<ErrorNumbers>& en = n.en;
  {
    Check ch;
    ch.name = "tracking_errors_converge";
    ch.description =
        "Largest ratio |e_i(end)| / max_t |e_i(t)| over the five errors x_e, y_e, z_e (eq. 4, vehicle frame), theta_e, "
        "psi_e of the paper's (saturated) controller; the run is 600 s.";
    ch.paper_value = 0.0;
    ch.paper_text = "position and orientation tracking errors converge asymptotically to zero (Fig. 3)";
    ch.ours = n.worst_ratio;
    ch.unit = "(fraction)";
    ch.tolerance = "each error ends below 1 % of its largest excursion (ours <= 0.01)";
    ch.pass = n.converged;
    std::ostringstream note;
    note << "Worst: " << n.worst_name << ". Time to stay within 5 % of the initial error: x_e " << Num(en[0].t5) << " s, y_e "
         << Num(en[1].t5) << " s, z_e " << Num(en[2].t5)
         << " s (theta_e, psi_e start at 0). Final values: x_e " << Num(en[0].final_value, 3) << " m, y_e "
         << Num(en[1].final_value, 3) << " m, z_e " << Num(en[2].final_value, 3) << " m, theta_e "
         << Num(en[3].final_value, 3) << " rad, psi_e " << Num(en[4].final_value, 3) << " rad." << tracking_note;
    ch.note = note.str();
    checks.push_back(ch);
  }
  {
    Check ch;
    ch.name = "estimates_settle_inside_box";
    ch.description =
        "The 19 estimates of the paper's controller: max of (a) the fraction of logged samples with any estimate on its "
        "projection bound ([0.1, 3] x nominal) and (b) the largest relative change of any estimate over the last "
        "quarter of the run, |x(T) - x(3T/4)| / max(|x(T)|, 1e-6). (That the projection keeps them in the box is "
        "tested separately: it cannot fail here.)";
    ch.paper_value = 0.0;
    ch.paper_text = "projection keeps the estimates bounded and avoids parameter drift";
    ch.ours = std::max(n.on_box_fraction, n.late_change);
    ch.unit = "(fraction)";
    ch.tolerance = "ours <= 0.05: the estimates neither ride the box nor still drift at the end";
    ch.pass = n.ok_s && ch.ours <= kOnBoxFraction && n.late_change <= kLateChange;
    ch.note = "On the box " + Num(100.0 * n.on_box_fraction, 3) + " % of the samples (" + std::to_string(n.on_box_at_end) +
              " estimates on it at the end); largest late change " + Num(100.0 * n.late_change, 3) + " % (" +
              n.late_worst + "). The estimates need not converge to the true values (no persistent excitation).";
    checks.push_back(ch);
  }
  {
    double worst = 0.0;
    bool smaller = n.ok_s && n.ok_l;
    for (int i = 0; i < 3; ++i) {
      worst = std::max(worst, n.peak_s[i] / n.peak_l[i]);
      smaller = smaller && n.peak_s[i] < n.peak_l[i];
    }
    Check ch;
    ch.name = "inputs_bounded";
    ch.description =
        "Largest ratio over (tau_u, tau_q, tau_r) of the peak |input| of the paper's controller to the peak of the same "
        "law with identity in place of every tanh, same case.";
    ch.paper_text = "saturation functions are used to avoid actuator saturation; control signals are bounded";
    ch.ours = worst;
    ch.unit = "(fraction)";
    ch.tolerance = "ours < 1: every input peak is lower with the saturation functions";
    ch.pass = smaller;
    ch.note = "Peaks with tanh: tau_u " + Num(n.peak_s[0]) + " N, tau_q " + Num(n.peak_s[1]) + " N m, tau_r " +
              Num(n.peak_s[2]) + " N m; without: " + Num(n.peak_l[0]) + " N, " + Num(n.peak_l[1]) + " N m, " +
              Num(n.peak_l[2]) + " N m. The paper gives no input limits, so none are imposed.";
    checks.push_back(ch);
  }
  return checks;
}

}  // namespace

StudyContent RunAdaptiveBackstepping(const StudyContext& ctx) {
  StudyContent out;
  out.paper =
      "F. Rezazadegan, K. Shojaei (2013), An Adaptive Control Scheme for 6-DOF Control of an AUV Using Saturation "
      "Functions, ICICS 2013, Singapore (seed 004)";
  out.summary_md =
      "The paper simulates a 5-DOF underactuated AUV (surge force, pitch and yaw torque) tracking a virtual vehicle "
      "(eq. 3) driven by reference inputs that give a straight line and then a helix, with adaptive backstepping "
      "(eqs. 4-15): tanh-bounded virtual controls and a projection-based adaptive law whose estimates start at 30 % "
      "of the true values. It reports figures only (paths, errors, inputs, estimates) and claims asymptotic "
      "convergence, bounded estimates and bounded inputs. We run its case with `seed4_auv`, our readings of the "
      "garbled reference schedule, initial conditions and gains (the extraction prints no gain values; "
      "docs/controllers/saturated_adaptive_backstepping.md), and, for the input claim, the same law with identity in place of "
      "every tanh.";

  const scenario::Scenario s = LoadStudyScenario(kStudy, "helix.yaml");
  const CaseRuns c = RunCase(ctx, "helix", s);
  CountRuns(c, &out);
  const sim::RunResult& rs = c.results[c.index(kSat)];
  const sim::RunResult& rl = c.results[c.index(kLin)];
  // Diagnostic case (ours): the plant without the higher-order sway/heave damping that eq. (2), the
  // virtual vehicle and the controller do not model, i.e. plant = design model.
  const scenario::Scenario sm = LoadStudyScenario(kStudy, "helix.yaml", kDesignModelPlant);
  const CaseRuns cm = RunCase(ctx, "helix_design_model_plant", sm);
  CountRuns(cm, &out);
  const sim::RunResult& rm = cm.results[cm.index(kSat)];

  // ---- checks (default reading) ----
  control::SaturatedAdaptiveBacksteppingParams bp;
  const control::BacksteppingTheta truth = control::BacksteppingThetaOf(s.nominal_params());
  control::SetBacksteppingEstimatesFromNominal(truth, kInitialFraction, kBoxMin, kBoxMax, &bp);
  const ReadingNumbers nd = AnalyseReading(rs, rl, bp);
  std::vector<ErrorNumbers> em;
  for (const auto& e : kErrors) em.push_back(Analyse(rm.log, e));
  const std::vector<ErrorNumbers>& en = nd.en;
  {
    std::ostringstream note;
    note << " With the plant reduced to the design model (no higher-order sway/heave damping, case "
            "helix_design_model_plant) the final errors are y_e "
         << Num(em[1].final_value, 3) << " m, psi_e " << Num(em[4].final_value, 3) << " rad.";
    if (std::abs(em[4].final_value) < 0.01 * std::abs(en[4].final_value)) {
      note << " The residual is the unmodelled damping, not the control law.";
    }
    out.checks = BuildChecks(nd, note.str());
  }

  // ---- the projection box, recomputed independently of the controller (a property of our
  // implementation, tested in tests/integration/study_backstepping_test.cpp, not a check) ----
  const auto& names = control::BacksteppingThetaNames();
  double worst_violation = 0.0;
  output::Json estimates = output::Json::Object();
  for (int i = 0; i < control::kBacksteppingNumTheta; ++i) {
    const std::string col = std::string("tel.hat.") + names[static_cast<std::size_t>(i)];
    const auto& v = rs.log.column(col);
    const double lo = bp.theta_min[static_cast<std::size_t>(i)], hi = bp.theta_max[static_cast<std::size_t>(i)];
    const double scale = std::max(std::abs(lo), std::abs(hi));
    for (double x : v) {
      const double viol = std::isfinite(x) ? std::max(lo - x, x - hi) / scale : std::numeric_limits<double>::infinity();
      worst_violation = std::max(worst_violation, viol);
    }
    output::Json e = output::Json::Object();
    e.Set("initial", v.front());
    e.Set("final", v.back());
    e.Set("true", truth[static_cast<std::size_t>(i)]);
    e.Set("box_min", lo);
    e.Set("box_max", hi);
    estimates.Set(names[static_cast<std::size_t>(i)], e);
  }
  worst_violation = std::max(0.0, worst_violation);
  out.details.Set("worst_box_violation", worst_violation);

  // ---- readings (issue 13) ----
  struct Reading {
    std::string name, start, plant, cross;
  };
  const std::vector<Reading> readings = {
      {"default", "u_d(0) = 30 m/s, psi_d(0) = 0", "with higher-order damping", "outside m^ (...)"},
      {"psi_d0_30deg", "psi_d(0) = 30 deg, u_d(0) = 5 m/s", "with higher-order damping", "outside m^ (...)"},
      {"design_model_plant", "u_d(0) = 30 m/s, psi_d(0) = 0", "= design model", "outside m^ (...)"},
      {"cross_terms_in_mass_factor", "u_d(0) = 30 m/s, psi_d(0) = 0", "with higher-order damping", "times m^"},
  };
  std::vector<ReadingResult> rr;
  std::vector<ReadingNumbers> rn;
  for (const auto& rd : readings) {
    ReadingNumbers n;
    if (rd.name == "default") {
      n = nd;
    } else if (rd.name == "design_model_plant") {
      n = AnalyseReading(rm, cm.results[cm.index(kLin)], bp);
    } else {
      if (ctx.options->progress) *ctx.options->progress << "  " << kStudy << ": reading " << rd.name << "\n";
      const scenario::Scenario sr =
          LoadStudyScenario(kStudy, "helix.yaml", rd.name == "psi_d0_30deg" ? kPsiReading : kCrossInMass);
      const std::filesystem::path dir = ctx.dir / "runs" / ("reading_" + rd.name);
      std::filesystem::create_directories(dir);
      output::WriteTextFile(dir / "resolved_scenario.yaml", sr.ResolvedYaml());
      const sim::RunResult a = SimulateOnly(ctx, sr, 0), b = SimulateOnly(ctx, sr, 1);
      for (const sim::RunResult* x : {&a, &b}) {
        ++out.runs;
        out.diverged_runs += x->status != sim::RunStatus::kReachedEnd ? 1 : 0;
      }
      n = AnalyseReading(a, b, bp);
    }
    rr.push_back({rd.name, {{"start", rd.start}, {"plant", rd.plant}, {"cross terms of (12)", rd.cross}}, BuildChecks(n, "")});
    rn.push_back(n);
  }
  out.details.Set("readings", ReadingsJson(rr));

  // ---- details and report body ----
  output::Json errs = output::Json::Object();
  for (std::size_t i = 0; i < kErrors.size(); ++i) {
    output::Json e = output::Json::Object();
    e.Set("initial", en[i].initial);
    e.Set("peak_abs", en[i].peak);
    e.Set("final", en[i].final_value);
    e.Set("time_to_5pct_s", en[i].t5);
    errs.Set(kErrors[i], e);
  }
  out.details.Set("errors", errs);
  output::Json errs_m = output::Json::Object();
  for (std::size_t i = 0; i < kErrors.size(); ++i) {
    output::Json e = output::Json::Object();
    e.Set("peak_abs", em[i].peak);
    e.Set("final", em[i].final_value);
    errs_m.Set(kErrors[i], e);
  }
  out.details.Set("errors_design_model_plant", errs_m);
  out.details.Set("estimates", estimates);
  output::Json peaks = output::Json::Object();
  for (int i = 0; i < 3; ++i) {
    output::Json p = output::Json::Object();
    p.Set("saturated", nd.peak_s[i]);
    p.Set("unsaturated", nd.peak_l[i]);
    peaks.Set(kTauCols[i], p);
  }
  out.details.Set("input_peaks", peaks);

  std::ostringstream md;
  md << "## Setup\n\n`scenarios/studies/" << kStudy << "/helix.yaml`:\n\n";
  for (const auto& e : s.EffectSummary()) md << "- " << e << "\n";
  md << "\n## Tracking errors (paper's controller)\n\n| error | initial | max abs | time to 5 % | final |\n|---|---|---|---|---|\n";
  const char* units[5] = {"m", "m", "m", "rad", "rad"};
  for (std::size_t i = 0; i < kErrors.size(); ++i) {
    md << "| " << kErrors[i] << " | " << Num(en[i].initial) << " " << units[i] << " | " << Num(en[i].peak) << " | "
       << (std::isnan(en[i].t5) ? std::string("— (starts at 0)") : Num(en[i].t5) + " s") << " | "
       << Num(en[i].final_value, 3) << " |\n";
  }
  md << "\nSame, plant reduced to the design model (case `helix_design_model_plant`: `vehicle_overrides` remove "
        "the quadratic and cubic sway/heave damping):\n\n| error | max abs | final |\n|---|---|---|\n";
  for (std::size_t i = 0; i < kErrors.size(); ++i) {
    md << "| " << kErrors[i] << " | " << Num(em[i].peak) << " | " << Num(em[i].final_value, 3) << " |\n";
  }
  md << "\n## Estimates (initial 30 % of the nominal = true values; box [0.1, 3] x nominal)\n\n"
     << "| parameter | true | initial | final | box |\n|---|---|---|---|---|\n";
  for (int i = 0; i < control::kBacksteppingNumTheta; ++i) {
    const auto& v = rs.log.column(std::string("tel.hat.") + names[static_cast<std::size_t>(i)]);
    md << "| " << names[static_cast<std::size_t>(i)] << " | " << Num(truth[static_cast<std::size_t>(i)]) << " | "
       << Num(v.front()) << " | " << Num(v.back()) << " | [" << Num(bp.theta_min[static_cast<std::size_t>(i)]) << ", "
       << Num(bp.theta_max[static_cast<std::size_t>(i)]) << "] |\n";
  }
  md << "\n(\"true\" = the parameter vector of the plant's eq. (2) model, which the estimates would reach only "
        "with persistent excitation.)\n\n";
  md << "## Readings side by side\n\nThe three checks under each reading we had to make (both controllers rerun; "
        "the readings' logs are not written except the design-model case's, their resolved scenarios are in "
        "`runs/reading_<name>/`):\n\n"
     << ReadingsMarkdown(rr) << "\nInput peaks of the paper's controller per reading (tau_u N / tau_q N m / tau_r N m): ";
  for (std::size_t k = 0; k < readings.size(); ++k) {
    md << (k ? "; " : "") << "`" << readings[k].name << "` " << Num(rn[k].peak_s[0], 3) << " / " << Num(rn[k].peak_s[1], 3)
       << " / " << Num(rn[k].peak_s[2], 3);
  }
  md << ".\n\n";
  md << "## Where we differ from the paper, and why\n\n"
     << "- **No gains, schedule or initial conditions can be read with certainty.** The extraction prints no gain "
        "values; ours are chosen (docs/controllers/saturated_adaptive_backstepping.md). The reference initial state "
        "[0, 0, -20, 0, 0, 30, 0, 0, 0, 0] is read as (x, y, z, theta, psi, u, v, w, q, r) with u_d(0) = 30 m/s (the "
        "other reading, psi_d(0) = 30 and u_d(0) = 0, violates the paper's Assumption 1, u_d >= u_d,min > 0); the "
        "reference then slows to 5 m/s under tau_ud = ... + 5 d11. The large input peaks come from accelerating "
        "towards that reference with 30 % estimates.\n"
     << "- **Plant and controller model.** The plant has the listed higher-order sway/heave damping "
        "(docs/vehicles/seed4_auv.md); the virtual vehicle and the controller use only the constant d_ii, as eq. (2) "
        "is printed. This mismatch is what leaves the small heading and sway offsets in the turn.\n"
     << "- **Figures only.** The paper gives no numbers to compare; each criterion says how its statement became a "
        "number.\n\n";
  output::TelemetryPlot errors_plot;
  errors_plot.name = "tracking_errors";
  errors_plot.title = "tracking errors x_e, y_e, z_e, theta_e, psi_e (eq. 4; Fig. 3)";
  for (const auto& e : kErrors) errors_plot.columns.push_back("tel." + e);
  errors_plot.panels = true;
  output::TelemetryPlot est_plot;
  est_plot.name = "parameter_estimates";
  est_plot.title = "selected estimates (30 % start, projection box)";
  est_plot.columns = {"tel.hat.u.m11", "tel.hat.u.d11", "tel.hat.q.m55", "tel.hat.q.G", "tel.hat.r.m66", "tel.hat.r.d66"};
  est_plot.panels = true;
  for (const auto& col : est_plot.columns) {
    for (int i = 0; i < control::kBacksteppingNumTheta; ++i) {
      if (col == std::string("tel.hat.") + names[static_cast<std::size_t>(i)]) {
        est_plot.reference_lines.push_back({"true", truth[static_cast<std::size_t>(i)], col});
      }
    }
  }
  output::TelemetryPlot virt;
  virt.name = "virtual_control_errors";
  virt.title = "velocity errors to the virtual controls u~, q~, r~ (eq. 9)";
  virt.columns = {"tel.u_tilde", "tel.q_tilde", "tel.r_tilde"};
  virt.panels = true;
  md << "## Figures\n\nBoth controllers overlaid (`backstepping` = the paper's, `backstepping_unsaturated` = identity "
        "instead of tanh).\n\n";
  md << FigureLines(CaseFigures(ctx, c,
                                {output::Figure::kPath3d, output::Figure::kPathXy, output::Figure::kPathXz,
                                 output::Figure::kVelocities, output::Figure::kControlInputs},
                                {errors_plot, virt, est_plot}, "seed 004"));
  out.body_md = md.str();
  return out;
}

}  // namespace uvtrack::study::internal
