// Reproduction study of seed 002 (docs/studies/inner-outer-atsmc.md).
//
// Tabatabaee-Nasab & Moosavian (2024): an outer position PID (eq. 16) whose nine gains are found
// by SQP, with three inner kinetic loops — feedback linearization (18), integral SMC (24) and the
// adaptive integral terminal SMC (30)-(31) — on a REMUS 100 with forces in x, y, z, from four
// starting points (Fig. 3) and under the disturbance of eq. (40) (Figs. 4-7). The paper prints no
// numbers: every check turns one of its statements into a number with a criterion fixed below
// (committed before the first evaluation). Steps:
//   1. tune the FLC's outer PID with tune::Tune (SLSQP, the code of `uvtrack tune`), check it on
//      held-out seeds;
//   2. the four starts without disturbance;
//   3. the disturbance case with the same tuned outer gains for all three inner laws, under the
//      default reading and four other readings of the paper's text.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "study/study_internal.hpp"
#include "uvtrack/common/cancel.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/control/inner_outer.hpp"
#include "uvtrack/metrics/log_analysis.hpp"
#include "uvtrack/metrics/metrics.hpp"
#include "uvtrack/output/staging.hpp"
#include "uvtrack/tune/tuner.hpp"

namespace uvtrack::study::internal {

namespace {

constexpr const char* kStudy = "inner-outer-atsmc";
constexpr const char* kFile = "helix.yaml";
const std::array<const char*, 3> kLaws = {"flc", "smc", "atsmc"};
const std::array<const char*, 3> kLawNames = {"FL", "SMC", "ATSMC"};
constexpr const char* kAtsmc = "atsmc";

// ---- Criteria (fixed before evaluation; docs/studies/inner-outer-atsmc.md section 4) ----
constexpr double kAfterWindow = 20.0;        // s: tracking is judged over [t_on, t_off + 20 s]
constexpr double kPreWindow = 10.0;          // s: the undisturbed level is the RMS over [t_on - 10 s, t_on)
constexpr double kBandFactor = 2.0;          // recovery band = 2 x that level ...
constexpr double kBandFloor = 1e-3;          // ... + 1 mm
constexpr double kRecoveryHorizon = 40.0;    // s: stay in the band until t_off + 40 s
constexpr double kRecoveryMax = 10.0;        // s: "promptly"
constexpr double kConvergeFraction = 0.01;   // four starts: band = 1 % of e(0)
constexpr double kConvergeBy = 60.0;         // s
constexpr double kEstimateLimit = 0.05;      // projection-active fraction and late relative change
constexpr double kComputeRatio = 2.0;        // ATSMC <= 2 x FLC ...
constexpr double kComputeBudget = 0.01;      // ... and <= 1 % of the control period
constexpr double kLateFrom = 20.0;           // s: start of the diagnostic "after the approach" TV (not a criterion)

// ---- Tuning step (section 3) ----
constexpr const char* kTuneParams =
    "controllers[0].outer.kp=0.05:1,controllers[0].outer.ki=0:0.5,controllers[0].outer.kd=0:1";
constexpr const char* kTuneObjective = "x_itae=1,y_itae=1,z_itae=1";
constexpr int kTuneSeeds = 3;  // run seeds 1, 2, 3
constexpr int kTuneIterations = 50;
const std::array<std::uint64_t, 5> kHeldOutSeeds = {101, 102, 103, 104, 105};
constexpr double kCaseDuration = 100.0;  // s: tuning and four starts

// ---- Disturbance (40) and the starts ----
constexpr double kOnEquation = 35.0, kOffEquation = 55.0;  // u_s(t - 35) - u_s(t - 55)
constexpr double kOnText = 30.0, kOffText = 50.0;          // "between 30 to 50 seconds"
const std::array<std::array<double, 3>, 4> kStarts = {{{3.0, -3.0, 2.0}, {-3.0, 3.0, 2.0}, {3.0, 3.0, 8.0}, {-3.0, -3.0, 8.0}}};

std::string Exact(double v) { return FormatNumber(v, 17); }

std::string Vec3(const double* v) { return "[" + Exact(v[0]) + "," + Exact(v[1]) + "," + Exact(v[2]) + "]"; }

/// `environment.disturbances=[...]`: (40) rows 1 and 3 (and optionally row 4 as a yaw moment) as
/// sums of sinusoids, switched on for [on, off).
std::string DisturbanceSet(double on, double off, bool fourth_row_yaw) {
  const double pi = 3.14159265358979323846;
  const auto term = [&](const char* dof, double amp, double omega, double phase) {
    return std::string("{dof: ") + dof + ", amplitude: " + Exact(amp) + ", omega: " + Exact(omega) +
           ", phase: " + Exact(phase) + ", t_start: " + Exact(on) + ", t_end: " + Exact(off) + "}";
  };
  // 3 sin(t/15) cos(t/5) = 1.5 sin(4t/15) + 1.5 sin(2t/15 + pi)
  // 3 sin(t/15) sin(t/5) = 1.5 sin(2t/15 + pi/2) + 1.5 sin(4t/15 - pi/2)
  std::string s = "environment.disturbances=[" + term("surge", 1.5, 4.0 / 15.0, 0.0) + "," +
                  term("surge", 1.5, 2.0 / 15.0, pi) + "," + term("heave", 1.5, 2.0 / 15.0, 0.5 * pi) + "," +
                  term("heave", 1.5, 4.0 / 15.0, -0.5 * pi);
  if (fourth_row_yaw) s += "," + term("yaw", 3.0, 1.0 / 15.0, 0.5 * pi);  // 3 cos(t/15)
  return s + "]";
}

struct Gains {
  std::array<double, 3> kp{}, ki{}, kd{};
};

/// `--set` lines giving every controller of the study file the same outer gains.
std::vector<std::string> GainSets(const Gains& g) {
  std::vector<std::string> sets;
  for (std::size_t k = 0; k < kLaws.size(); ++k) {
    const std::string c = "controllers[" + std::to_string(k) + "].outer.";
    sets.push_back(c + "kp=" + Vec3(g.kp.data()));
    sets.push_back(c + "ki=" + Vec3(g.ki.data()));
    sets.push_back(c + "kd=" + Vec3(g.kd.data()));
  }
  return sets;
}

std::vector<std::string> Join(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

double MetricValue(const metrics::MetricSet& m, const std::string& name) {
  const metrics::Metric* x = m.Find(name);
  return x ? x->value : std::nan("");
}

// ---- Step 1: tuning ----

struct TuningOutcome {
  tune::TuneResult result;
  Gains initial, tuned;
  std::vector<double> held_initial, held_tuned;  // J per held-out seed
};

Gains GainsOf(const std::vector<std::string>& names, const Eigen::VectorXd& x) {
  Gains g;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& n = names[i];
    // "controllers[0].outer.kp[2]": the axis is the digit before the closing bracket
    const std::size_t axis = n.size() >= 3 && n.back() == ']' ? static_cast<std::size_t>(n[n.size() - 2] - '0') : 99;
    const double v = x[static_cast<Eigen::Index>(i)];
    if (axis > 2) throw Error("internal: unexpected tuning parameter " + n);
    if (n.find(".kp[") != std::string::npos) g.kp[axis] = v;
    else if (n.find(".ki[") != std::string::npos) g.ki[axis] = v;
    else if (n.find(".kd[") != std::string::npos) g.kd[axis] = v;
    else throw Error("internal: unexpected tuning parameter " + n);
  }
  return g;
}

TuningOutcome RunTuning(const StudyContext& ctx) {
  const std::vector<std::string> base = {"environment.disturbances=[]", "simulation.duration=" + Exact(kCaseDuration)};
  const scenario::Scenario s = LoadStudyScenario(kStudy, kFile, base);
  tune::TuneOptions to;
  to.controller = 0;  // flc
  to.params = tune::ParseParameters(kTuneParams);
  to.objective = tune::ParseObjective(kTuneObjective);
  to.seeds = kTuneSeeds;
  to.minimize.max_iterations = kTuneIterations;
  std::ostream* progress = ctx.options->progress;
  to.minimize.on_iteration = [progress](const tune::IterationRecord& r) {
    if (progress) {
      *progress << "  " << kStudy << ": tuning iteration " << r.iteration << ", objective " << FormatNumber(r.f, 6)
                << ", best " << FormatNumber(r.best, 6) << " (" << r.evaluations << " evaluations)\n"
                << std::flush;
    }
    return !CancelRequested();
  };
  TuningOutcome out;
  out.result = tune::Tune(s.spec(), to);
  if (CancelRequested()) throw Interrupted(CancelSignal());
  out.initial = GainsOf(out.result.names, out.result.x0);
  out.tuned = GainsOf(out.result.names, out.result.x);

  // Held-out plant realisations: the same objective, one seed at a time.
  const scenario::VectorArchive archive(s.spec(), to.params);
  for (std::uint64_t seed : kHeldOutSeeds) {
    scenario::ScenarioSpec spec = s.spec();
    spec.seed = seed;
    tune::TuneOptions one = to;
    one.seeds = 1;
    out.held_initial.push_back(tune::EvaluateScenario(spec, archive, out.result.x0, one, out.result.penalty).objective);
    out.held_tuned.push_back(tune::EvaluateScenario(spec, archive, out.result.x, one, out.result.penalty).objective);
  }

  // runs/tuning: the history and the tuned scenario (loads and runs as is).
  const std::filesystem::path dir = ctx.dir / "runs" / "tuning";
  std::filesystem::create_directories(dir);
  std::ostringstream csv;
  csv << "iteration,evaluations,objective,best";
  for (const auto& n : out.result.names) csv << "," << n;
  csv << "\n";
  for (const auto& h : out.result.run.history) {
    csv << h.iteration << "," << h.evaluations << "," << Exact(h.f) << "," << Exact(h.best);
    for (Eigen::Index i = 0; i < h.x.size(); ++i) csv << "," << Exact(h.x[i]);
    csv << "\n";
  }
  output::WriteTextFile(dir / "history.csv", csv.str());
  output::WriteTextFile(dir / "tuned_scenario.yaml", scenario::Scenario::FromSpec(out.result.tuned_spec).ResolvedYaml());
  return out;
}

// ---- Step 3: the disturbance-case checks (default reading and every other reading) ----

struct LawNumbers {
  bool reached_end = false;
  double rmse = std::nan(""), peak = std::nan("");  // err.pos over [t_on, t_off + 20 s]
  double pre_rms = std::nan(""), band = std::nan(""), recovery = std::nan("");
  double tv_per_s = std::nan(""), saturated = std::nan(""), compute_us = std::nan("");
  double tv_per_s_late = std::nan("");  // diagnostic only: TV per second over t >= 20 s (after the approach)
};

LawNumbers AnalyseLaw(const sim::RunResult& r, const metrics::MetricSet& m, double on, double off) {
  LawNumbers n;
  n.reached_end = r.status == sim::RunStatus::kReachedEnd;
  n.tv_per_s = MetricValue(m, "tv_tau_cmd_per_s");
  n.saturated = MetricValue(m, "saturated_fraction");
  const auto& cns = r.log.column("compute_ns");
  if (!cns.empty()) n.compute_us = 1e-3 * metrics::Percentile(cns, 50.0);
  if (!n.reached_end) return n;
  n.tv_per_s_late = metrics::TauTotalVariation(r.log, metrics::TauSignal::kCommanded, DofMask::All(),
                                               metrics::TimeWindow::After(kLateFrom))
                        .per_second;
  const auto s = metrics::PositionErrorStatistics(r.log, metrics::TimeWindow::Between(on, off + kAfterWindow));
  n.rmse = s.rmse;
  n.peak = s.max;
  n.pre_rms = metrics::PositionErrorStatistics(r.log, metrics::TimeWindow::Between(on - kPreWindow, on)).rmse;
  n.band = kBandFactor * n.pre_rms + kBandFloor;
  const auto t = metrics::SettlingTime(r.log, "err.pos", n.band, metrics::TimeWindow::Between(off, off + kRecoveryHorizon));
  n.recovery = t ? *t : std::nan("");
  return n;
}

struct EstimateNumbers {
  double on_bound_fraction = std::nan("");
  double late_change = std::nan("");
  std::string late_worst;
  std::map<std::string, std::array<double, 3>> values;  // name -> initial, at 3T/4, final
};

EstimateNumbers AnalyseEstimates(const sim::Log& log, const control::InnerOuterAtsmcGains& g) {
  EstimateNumbers e;
  std::vector<std::pair<std::string, std::pair<double, double>>> cols;  // name -> bounds (lower, upper) that count
  const double inf = std::numeric_limits<double>::infinity();
  for (const char* dof : {"surge", "sway", "heave"}) {
    cols.push_back({std::string("tel.inner.lambda_hat.") + dof, {g.gain_min, g.gain_max}});
    cols.push_back({std::string("tel.inner.kappa_hat.") + dof, {g.gain_min, g.gain_max}});
  }
  // gamma^ starts at (or above) its lower bound 0 and can only grow: only gamma_max is a projection.
  for (const char* j : {"tel.inner.gamma0_hat", "tel.inner.gamma1_hat", "tel.inner.gamma2_hat"}) {
    cols.push_back({j, {-inf, g.gamma_max}});
  }
  const auto& t = log.column("t");
  const std::size_t n = t.size();
  if (n == 0) return e;
  const double t_q = t.front() + 0.75 * (t.back() - t.front());
  std::size_t k_q = 0;
  while (k_q + 1 < n && t[k_q] < t_q) ++k_q;
  std::size_t on_bound = 0;
  std::vector<const std::vector<double>*> data;
  for (const auto& c : cols) data.push_back(&log.column(c.first));
  for (std::size_t k = 0; k < n; ++k) {
    bool any = false;
    for (std::size_t i = 0; i < cols.size(); ++i) {
      const double x = (*data[i])[k];
      const double lo = cols[i].second.first, hi = cols[i].second.second;
      // On a bound: within 1e-9 of it (relative to the bound), or outside (not finite counts).
      const double tol_lo = 1e-9 * std::max(1.0, std::abs(lo)), tol_hi = 1e-9 * std::max(1.0, std::abs(hi));
      if (!std::isfinite(x) || x <= lo + tol_lo || x >= hi - tol_hi) any = true;
    }
    on_bound += any ? 1 : 0;
  }
  e.on_bound_fraction = static_cast<double>(on_bound) / static_cast<double>(n);
  e.late_change = 0.0;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    const auto& v = *data[i];
    const double change = std::abs(v.back() - v[k_q]) / std::max(std::abs(v.back()), 1e-6);
    if (!std::isfinite(change) || change > e.late_change) {
      e.late_change = std::isfinite(change) ? change : std::numeric_limits<double>::infinity();
      e.late_worst = cols[i].first;
    }
    e.values[cols[i].first] = {v.front(), v[k_q], v.back()};
  }
  return e;
}

/// One simulated disturbance case: the runs (logs in memory), their metrics and numbers.
struct DisturbanceCase {
  std::string name;
  double on = kOnEquation, off = kOffEquation;
  std::vector<sim::RunResult> results;
  std::vector<metrics::MetricSet> metrics;
  std::array<LawNumbers, 3> laws;
  EstimateNumbers estimates;
  double control_period = 0.02;
  std::vector<Check> checks;
};

std::size_t LawIndex(const char* name) {
  for (std::size_t i = 0; i < kLaws.size(); ++i) {
    if (std::string(kLaws[i]) == name) return i;
  }
  throw Error(std::string("internal: no law ") + name);
}

std::vector<Check> DisturbanceChecks(const DisturbanceCase& c) {
  std::vector<Check> checks;
  const LawNumbers& fl = c.laws[0];
  const LawNumbers& smc = c.laws[1];
  const LawNumbers& at = c.laws[2];
  const std::string window = "[" + Num(c.on) + ", " + Num(c.off) + ") s";
  {
    Check ch;
    ch.name = "atsmc_best_tracking";
    ch.description = "Position error norm over [t_on, t_off + 20 s] (the disturbance window " + window +
                     " and the 20 s after it): RMSE_ATSMC / min(RMSE_FL, RMSE_SMC).";
    ch.paper_text = "ATSMC tracks best among FL, SMC and ATSMC under the disturbance (Figs. 4-6, conclusions)";
    const double best_other = std::min(fl.rmse, smc.rmse), best_peak = std::min(fl.peak, smc.peak);
    ch.ours = at.rmse / best_other;
    ch.unit = "(ratio)";
    ch.tolerance = "ours < 1 and peak_ATSMC / min(peak_FL, peak_SMC) < 1";
    ch.pass = fl.reached_end && smc.reached_end && at.reached_end && at.rmse < best_other && at.peak < best_peak;
    ch.note = "RMSE FL " + Num(fl.rmse * 1e3) + " mm, SMC " + Num(smc.rmse * 1e3) + " mm, ATSMC " + Num(at.rmse * 1e3) +
              " mm; peak FL " + Num(fl.peak * 1e3) + " mm, SMC " + Num(smc.peak * 1e3) + " mm, ATSMC " +
              Num(at.peak * 1e3) + " mm (peak ratio " + Num(at.peak / best_peak, 3) + ").";
    checks.push_back(ch);
  }
  {
    Check ch;
    ch.name = "disturbance_recovery_time";
    ch.description = "ATSMC: time after t_off from which the position error stays within 2 x its RMS over the 10 s "
                     "before t_on + 1 mm, until t_off + 40 s.";
    ch.paper_text = "the controllers demonstrated their resilience by promptly addressing the situation";
    ch.ours = at.recovery;
    ch.unit = "s";
    ch.tolerance = "ours <= 10 s (NaN: not back in the band by t_off + 40 s, fails)";
    ch.pass = at.reached_end && std::isfinite(at.recovery) && at.recovery <= kRecoveryMax;
    ch.note = "Band " + Num(at.band * 1e3) + " mm (undisturbed RMS " + Num(at.pre_rms * 1e3) + " mm). FL: " +
              Num(fl.recovery) + " s (band " + Num(fl.band * 1e3) + " mm), SMC: " + Num(smc.recovery) + " s (band " +
              Num(smc.band * 1e3) + " mm).";
    checks.push_back(ch);
  }
  {
    Check ch;
    ch.name = "atsmc_less_chattering_than_smc";
    ch.description = "Total variation per second of the commanded tau (surge + sway + heave), whole run: "
                     "TV_ATSMC / TV_SMC.";
    ch.paper_text = "the new switching method successfully mitigates the sliding mode chattering";
    ch.ours = at.tv_per_s / smc.tv_per_s;
    ch.unit = "(ratio)";
    ch.tolerance = "ours < 1";
    ch.pass = smc.reached_end && at.reached_end && ch.ours < 1.0;
    ch.note = "TV per second: FL " + Num(fl.tv_per_s) + " N/s, SMC " + Num(smc.tv_per_s) + " N/s, ATSMC " +
              Num(at.tv_per_s) + " N/s; saturated fraction FL " + Num(fl.saturated, 3) + ", SMC " +
              Num(smc.saturated, 3) + ", ATSMC " + Num(at.saturated, 3) +
              ". Diagnostic, not the criterion: TV per second over t >= 20 s (after the approach from the start) FL " +
              Num(fl.tv_per_s_late) + ", SMC " + Num(smc.tv_per_s_late) + ", ATSMC " + Num(at.tv_per_s_late) + " N/s.";
    checks.push_back(ch);
  }
  {
    Check ch;
    ch.name = "adaptive_gains_bounded";
    ch.description = "ATSMC estimates lambda^, kappa^ (surge, sway, heave) and gamma^0..2: max of (a) the fraction of "
                     "samples with any on a projection bound and (b) the largest relative change over the last "
                     "quarter of the run.";
    ch.paper_text = "adaptive laws (31) keep the closed loop stable (Lyapunov function (33), (39)); bounded estimates";
    ch.ours = std::max(c.estimates.on_bound_fraction, c.estimates.late_change);
    ch.unit = "(fraction)";
    ch.tolerance = "ours <= 0.05";
    ch.pass = at.reached_end && ch.ours <= kEstimateLimit;
    ch.note = "On a bound " + Num(100.0 * c.estimates.on_bound_fraction, 3) + " % of the samples; largest late change " +
              Num(100.0 * c.estimates.late_change, 3) + " % (" + c.estimates.late_worst + ").";
    checks.push_back(ch);
  }
  return checks;
}

DisturbanceCase RunDisturbanceCase(const StudyContext& ctx, const std::string& name, const std::vector<std::string>& sets,
                                   double on, double off, bool write_logs, StudyContent* out) {
  DisturbanceCase c;
  c.name = name;
  c.on = on;
  c.off = off;
  const scenario::Scenario s = LoadStudyScenario(kStudy, kFile, sets);
  c.control_period = s.spec().simulation.control_period;
  // write_logs false (1 kHz): logs too large to keep; the resolved scenario and the metrics only.
  CaseRuns runs = RunCase(ctx, name, s, write_logs);
  CountRuns(runs, out);
  for (std::size_t i = 0; i < kLaws.size(); ++i) {
    const std::size_t k = runs.index(kLaws[i]);
    c.metrics.push_back(runs.summaries[k].metrics);
    c.results.push_back(std::move(runs.results[k]));
  }
  for (std::size_t i = 0; i < kLaws.size(); ++i) c.laws[i] = AnalyseLaw(c.results[i], c.metrics[i], on, off);
  c.estimates = AnalyseEstimates(c.results[LawIndex(kAtsmc)].log, control::InnerOuterAtsmcGains{});
  c.checks = DisturbanceChecks(c);
  return c;
}

}  // namespace

StudyContent RunInnerOuterAtsmc(const StudyContext& ctx) {
  StudyContent out;
  out.paper =
      "F. S. Tabatabaee-Nasab, S. A. A. Moosavian (2024), Tracking Control of Underwater Vehicles Based on Adaptive "
      "Nonlinear Robust Inner/Outer Loop Approach, AUT J. Mech. Eng. 8(1) 53-66, doi:10.22060/ajme.2024.22757.6072 "
      "(seed 002)";
  out.summary_md =
      "The paper tunes an outer position PID by SQP and compares three inner kinetic loops — feedback linearization "
      "(FL, eq. 18), integral sliding mode (SMC, eq. 24) and its adaptive integral terminal sliding mode (ATSMC, eqs. "
      "28-31) — on a REMUS 100 with forces in x, y and z, from four starting points (Fig. 3) and under the "
      "disturbance of eq. (40) (Figs. 4-7). It prints no gains, no path and no numbers, only figures (missing from "
      "the text we worked from) and statements. We tune the outer PID with the library's SLSQP tuner, give the same "
      "outer gains to all three laws, choose a helix path, four starts and the inner gains before evaluating "
      "anything, and turn each statement into a check with a criterion of our own (docs/studies/"
      "inner-outer-atsmc.md). The checks of the disturbance case are repeated under every reading of the text we "
      "had to make.";

  // ---- 1. tuning ----
  const TuningOutcome tuning = RunTuning(ctx);
  const std::vector<std::string> gains = GainSets(tuning.tuned);
  double mean_init = 0.0, mean_tuned = 0.0;
  bool every_seed = true;
  for (std::size_t i = 0; i < kHeldOutSeeds.size(); ++i) {
    mean_init += tuning.held_initial[i] / static_cast<double>(kHeldOutSeeds.size());
    mean_tuned += tuning.held_tuned[i] / static_cast<double>(kHeldOutSeeds.size());
    every_seed = every_seed && tuning.held_tuned[i] < tuning.held_initial[i];
  }

  // ---- 2. four starts ----
  std::vector<CaseRuns> starts;
  for (std::size_t k = 0; k < kStarts.size(); ++k) {
    const std::vector<std::string> sets = Join(gains, {"environment.disturbances=[]",
                                                       "simulation.duration=" + Exact(kCaseDuration),
                                                       "initial_state.position=" + Vec3(kStarts[k].data())});
    starts.push_back(RunCase(ctx, "start_" + std::to_string(k + 1), LoadStudyScenario(kStudy, kFile, sets)));
    CountRuns(starts.back(), &out);
  }
  // settle[law][start]: settling time into 1 % of e(0) (NaN: never, or the run did not finish)
  std::array<std::array<double, 4>, 3> settle{};
  for (std::size_t l = 0; l < kLaws.size(); ++l) {
    for (std::size_t k = 0; k < starts.size(); ++k) {
      const std::size_t i = starts[k].index(kLaws[l]);
      const sim::RunResult& r = starts[k].results[i];
      settle[l][k] = std::nan("");
      if (r.status != sim::RunStatus::kReachedEnd) continue;
      const auto t = metrics::SettlingTimeRelative(r.log, "err.pos", kConvergeFraction);
      if (t) settle[l][k] = *t;
    }
  }

  // ---- 3. disturbance case, default reading and the others ----
  std::vector<DisturbanceCase> cases;
  struct Reading {
    std::string name, window, fourth_row, switching, rate;
    std::vector<std::string> sets;
    double on, off;
    bool write_logs;
  };
  const std::vector<Reading> readings = {
      {"default", "[35, 55) s (eq. 40)", "not used", "sat, phi = 0.05 m/s", "50 Hz", gains, kOnEquation, kOffEquation, true},
      {"window_text_30_50", "[30, 50) s (text)", "not used", "sat, phi = 0.05 m/s", "50 Hz",
       Join(gains, {DisturbanceSet(kOnText, kOffText, false)}), kOnText, kOffText, true},
      {"fourth_row_yaw_moment", "[35, 55) s (eq. 40)", "yaw moment 3 cos(t/15) N m", "sat, phi = 0.05 m/s", "50 Hz",
       Join(gains, {DisturbanceSet(kOnEquation, kOffEquation, true)}), kOnEquation, kOffEquation, true},
      {"literal_sign", "[35, 55) s (eq. 40)", "not used", "sign (as printed)", "50 Hz",
       Join(gains, {"controllers[1].switching=sign", "controllers[2].switching=sign"}), kOnEquation, kOffEquation, true},
      {"literal_sign_1kHz", "[35, 55) s (eq. 40)", "not used", "sign (as printed)", "1 kHz (plant and controllers)",
       Join(gains, {"controllers[1].switching=sign", "controllers[2].switching=sign", "simulation.dt=0.001",
                    "simulation.control_period=0.001"}),
       kOnEquation, kOffEquation, false},
  };
  for (const auto& rd : readings) {
    cases.push_back(RunDisturbanceCase(ctx, rd.name == "default" ? "disturbance" : "reading_" + rd.name, rd.sets, rd.on,
                                       rd.off, rd.write_logs, &out));
  }
  // Diagnostic (not a reading, no check of its own): the ATSMC with the lambda^, kappa^ laws of (31)
  // switched off (rates 0), i.e. the surface gains kept at lambda(0), kappa(0): does the adaptation
  // of the surface gains explain the ATSMC's tracking?
  const DisturbanceCase frozen = RunDisturbanceCase(
      ctx, "diagnostic_frozen_surface_gains",
      Join(gains, {"controllers[2].rate_lambda=0", "controllers[2].rate_kappa=0"}), kOnEquation, kOffEquation, true, &out);
  const DisturbanceCase& def = cases.front();

  // ---- checks (default reading) ----
  out.checks = def.checks;
  {
    double worst = 0.0;
    bool ok = true;
    for (std::size_t k = 0; k < starts.size(); ++k) {
      const double t = settle[LawIndex(kAtsmc)][k];
      ok = ok && std::isfinite(t) && t <= kConvergeBy;
      worst = std::isfinite(t) ? std::max(worst, t) : std::nan("");
      if (std::isnan(worst)) break;
    }
    Check ch;
    ch.name = "converges_from_four_starts";
    ch.description = "ATSMC from the four starts of Fig. 3 (5.2 m off the reference, no disturbance): the largest "
                     "settling time of the position error into 1 % of its initial value.";
    ch.paper_text = "the robot effectively followed the intended trajectory, commencing from any random location (Fig. 3)";
    ch.ours = worst;
    ch.unit = "s";
    ch.tolerance = "every run reaches its end and settles by t = 60 s";
    ch.pass = ok;
    std::ostringstream note;
    note << "Settling times per start (1..4): ";
    for (std::size_t l = 0; l < kLaws.size(); ++l) {
      note << (l ? "; " : "") << kLawNames[l] << " ";
      for (std::size_t k = 0; k < starts.size(); ++k) note << (k ? ", " : "") << Num(settle[l][k], 3);
      note << " s";
    }
    note << ".";
    ch.note = note.str();
    out.checks.insert(out.checks.begin() + 2, ch);
  }
  {
    Check ch;
    ch.name = "tuning_improves_objective";
    ch.description = std::string("Tuning objective J = ") + kTuneObjective +
                     " (FL, no disturbance, 100 s) with the initial and the SLSQP-tuned outer gains on the held-out run "
                     "seeds 101-105: mean J_tuned / mean J_initial.";
    ch.paper_text = "the nine PID gains are estimated using the Sequential Quadratic Programming algorithm";
    ch.ours = mean_tuned / mean_init;
    ch.unit = "(ratio)";
    ch.tolerance = "ours < 1 and J_tuned < J_initial on every held-out seed";
    ch.pass = tuning.result.tuned.feasible && ch.ours < 1.0 && every_seed;
    ch.note = "Tuning seeds 1-3: J " + Num(tuning.result.initial.objective) + " -> " + Num(tuning.result.tuned.objective) +
              " in " + std::to_string(tuning.result.run.iterations) + " iterations (" +
              std::to_string(tuning.result.run.evaluations) + " evaluations, " + tuning.result.run.stop_reason +
              "). Held out: mean " + Num(mean_init) + " -> " + Num(mean_tuned) + ".";
    out.checks.push_back(ch);
  }
  {
    const double fl = def.laws[0].compute_us, smc = def.laws[1].compute_us, at = def.laws[2].compute_us;
    const double budget = kComputeBudget * def.control_period * 1e6;
    Check ch;
    ch.name = "computation_cost";
    ch.description = "Median wall-clock time of one controller call (outer + inner loop, the simulator's compute_ns) "
                     "of the ATSMC in the default disturbance case.";
    ch.paper_text = "this innovative approach simplifies the algorithm, and streamlines implementation on the AUVs "
                    "embedded platform (low computation cost)";
    ch.ours = at;
    ch.unit = "µs";
    ch.tolerance = "ATSMC <= 2 x FL and <= 1 % of the control period (" + Num(budget) + " µs)";
    ch.pass = std::isfinite(at) && at <= kComputeRatio * fl && at <= budget;
    ch.note = "Median per call: FL " + Num(fl, 3) + " µs, SMC " + Num(smc, 3) + " µs, ATSMC " + Num(at, 3) +
              " µs (ratio to FL " + Num(at / fl, 3) + "). Wall-clock: varies between machines and runs.";
    out.checks.push_back(ch);
  }

  // ---- details ----
  output::Json jt = output::Json::Object();
  jt.Set("method", "slsqp");
  jt.Set("objective", kTuneObjective);
  jt.Set("seeds", kTuneSeeds);
  output::Json names = output::Json::Array();
  for (const auto& n : tuning.result.names) names.Push(n);
  jt.Set("parameters", names);
  const auto vec = [](const Eigen::VectorXd& v) {
    output::Json a = output::Json::Array();
    for (Eigen::Index i = 0; i < v.size(); ++i) a.Push(v[i]);
    return a;
  };
  const auto list = [](const std::vector<double>& v) {
    output::Json a = output::Json::Array();
    for (double x : v) a.Push(x);
    return a;
  };
  jt.Set("lower", vec(tuning.result.lower));
  jt.Set("upper", vec(tuning.result.upper));
  jt.Set("initial", vec(tuning.result.x0));
  jt.Set("tuned", vec(tuning.result.x));
  jt.Set("objective_initial", tuning.result.initial.objective);
  jt.Set("objective_tuned", tuning.result.tuned.objective);
  jt.Set("iterations", tuning.result.run.iterations);
  jt.Set("evaluations", tuning.result.run.evaluations);
  jt.Set("stop_reason", tuning.result.run.stop_reason);
  output::Json held = output::Json::Array();
  for (auto s : kHeldOutSeeds) held.Push(static_cast<unsigned long long>(s));
  jt.Set("held_out_seeds", held);
  jt.Set("held_out_initial", list(tuning.held_initial));
  jt.Set("held_out_tuned", list(tuning.held_tuned));
  out.details.Set("tuning", jt);

  output::Json js = output::Json::Object();
  for (std::size_t l = 0; l < kLaws.size(); ++l) {
    js.Set(kLaws[l], list(std::vector<double>(settle[l].begin(), settle[l].end())));
  }
  out.details.Set("four_starts_settling_time_s", js);

  std::vector<ReadingResult> rr;
  output::Json jr = output::Json::Object();  // per reading: the numbers of every law
  for (std::size_t i = 0; i < readings.size(); ++i) {
    const auto& rd = readings[i];
    rr.push_back({rd.name,
                  {{"window", rd.window}, {"fourth row", rd.fourth_row}, {"switching", rd.switching}, {"rate", rd.rate}},
                  cases[i].checks});
    output::Json laws = output::Json::Object();
    for (std::size_t l = 0; l < kLaws.size(); ++l) {
      const LawNumbers& n = cases[i].laws[l];
      output::Json x = output::Json::Object();
      x.Set("reached_end", n.reached_end);
      x.Set("pos_rmse_window_m", n.rmse);
      x.Set("pos_peak_window_m", n.peak);
      x.Set("recovery_s", n.recovery);
      x.Set("tv_tau_cmd_per_s", n.tv_per_s);
      x.Set("tv_tau_cmd_per_s_after_20s", n.tv_per_s_late);
      x.Set("saturated_fraction", n.saturated);
      x.Set("compute_us_median", n.compute_us);
      laws.Set(kLaws[l], x);
    }
    jr.Set(rd.name, laws);
  }
  out.details.Set("readings", ReadingsJson(rr));
  out.details.Set("reading_law_numbers", jr);
  {
    const LawNumbers& n = frozen.laws[LawIndex(kAtsmc)];
    output::Json d = output::Json::Object();
    d.Set("description", "ATSMC with rate_lambda = rate_kappa = 0 (surface gains kept at lambda(0), kappa(0)), default "
                         "reading otherwise; not a reading of the paper");
    d.Set("pos_rmse_window_m", n.rmse);
    d.Set("pos_peak_window_m", n.peak);
    d.Set("recovery_s", n.recovery);
    d.Set("tv_tau_cmd_per_s", n.tv_per_s);
    d.Set("tv_tau_cmd_per_s_after_20s", n.tv_per_s_late);
    d.Set("saturated_fraction", n.saturated);
    output::Json cs = output::Json::Array();
    for (const auto& ch : frozen.checks) {
      output::Json x = output::Json::Object();
      x.Set("name", ch.name);
      x.Set("ours", ch.ours);
      x.Set("pass", ch.pass);
      cs.Push(x);
    }
    d.Set("checks_for_comparison", cs);
    out.details.Set("diagnostic_frozen_surface_gains", d);
  }

  // ---- report body ----
  std::ostringstream md;
  md << "## Setup\n\n`scenarios/studies/" << kStudy << "/" << kFile << "` (default reading):\n\n";
  for (const auto& e : LoadStudyScenario(kStudy, kFile).EffectSummary()) md << "- " << e << "\n";
  md << "\n## 1. Tuning the outer PID (SLSQP)\n\nFL inner loop, no disturbance, 100 s from start 1, objective `"
     << kTuneObjective << "` averaged over run seeds 1-3; the tuned gains are then used by all three laws. "
     << "History: `runs/tuning/history.csv`; the tuned scenario: `runs/tuning/tuned_scenario.yaml`.\n\n"
     << "| parameter | lower | upper | initial | tuned |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < tuning.result.names.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    md << "| `" << tuning.result.names[i] << "` | " << Num(tuning.result.lower[k]) << " | " << Num(tuning.result.upper[k])
       << " | " << Num(tuning.result.x0[k]) << " | " << Num(tuning.result.x[k]) << " |\n";
  }
  md << "\nObjective (seeds 1-3): " << Num(tuning.result.initial.objective) << " -> " << Num(tuning.result.tuned.objective)
     << " (" << tuning.result.run.iterations << " iterations, " << tuning.result.run.evaluations << " evaluations, "
     << tuning.result.run.stop_reason << ").\n\n| held-out seed | J initial | J tuned |\n|---|---|---|\n";
  for (std::size_t i = 0; i < kHeldOutSeeds.size(); ++i) {
    md << "| " << kHeldOutSeeds[i] << " | " << Num(tuning.held_initial[i]) << " | " << Num(tuning.held_tuned[i]) << " |\n";
  }
  {
    std::vector<double> ev, f, best;
    for (const auto& h : tuning.result.run.history) {
      ev.push_back(h.evaluations);
      f.push_back(h.f);
      best.push_back(h.best);
    }
    const sim::Log hist = sim::Log::FromColumns({"t", "objective", "best"}, {ev, f, best});
    output::TelemetryPlot tp;
    tp.name = "tuning_history";
    tp.title = std::string("tuning objective ") + kTuneObjective;
    tp.columns = {"objective", "best"};
    tp.y_label = "objective (m s^2)";
    tp.x_label = "objective evaluations";
    md << "\n" << FigureLines(SeriesFigures(ctx, "tuning", {{"SLSQP", &hist}}, {}, {tp}, "seed 002"));
  }

  md << "\n## 2. Four starts (Fig. 3), no disturbance\n\nSettling time of the position error into 1 % of its initial "
        "5.2 m (s; n/a = not within the 100 s or did not finish):\n\n| law | start 1 | start 2 | start 3 | start 4 |\n"
        "|---|---|---|---|---|\n";
  for (std::size_t l = 0; l < kLaws.size(); ++l) {
    md << "| " << kLawNames[l];
    for (std::size_t k = 0; k < starts.size(); ++k) md << " | " << Num(settle[l][k], 3);
    md << " |\n";
  }
  {
    std::vector<output::PlotSeries> series;
    for (std::size_t k = 0; k < starts.size(); ++k) {
      series.push_back({"start " + std::to_string(k + 1), &starts[k].log(kAtsmc)});
    }
    md << "\nATSMC from the four starts:\n\n"
       << FigureLines(SeriesFigures(ctx, "four_starts", series, {output::Figure::kPath3d, output::Figure::kPathXy}, {},
                                    "seed 002, ATSMC, four starts"));
  }

  md << "\n## 3. Disturbance (40), all three laws\n\nPer reading: position RMSE and peak over [t_on, t_off + 20 s] (mm), "
        "recovery time (s), total variation of the commanded τ per second (N/s) over the whole run and over t ≥ 20 s "
        "(after the approach; a diagnostic, not a criterion), saturated fraction, median compute time per controller "
        "call (µs).\n\n"
        "| reading | law | RMSE | peak | recovery | TV/s | TV/s, t ≥ 20 s | saturated | compute |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < readings.size(); ++i) {
    for (std::size_t l = 0; l < kLaws.size(); ++l) {
      const LawNumbers& n = cases[i].laws[l];
      md << "| " << (l == 0 ? "`" + readings[i].name + "`" : std::string()) << " | " << kLawNames[l] << " | "
         << Num(n.rmse * 1e3, 3) << " | " << Num(n.peak * 1e3, 3) << " | " << Num(n.recovery, 3) << " | "
         << Num(n.tv_per_s, 3) << " | " << Num(n.tv_per_s_late, 3) << " | " << Num(n.saturated, 3) << " | " << Num(n.compute_us, 3) << " |\n";
    }
  }
  {
    const LawNumbers& n = frozen.laws[LawIndex(kAtsmc)];
    md << "| diagnostic: ATSMC, lambda^ and kappa^ not adapted | ATSMC | " << Num(n.rmse * 1e3, 3) << " | "
       << Num(n.peak * 1e3, 3) << " | " << Num(n.recovery, 3) << " | " << Num(n.tv_per_s, 3) << " | "
       << Num(n.tv_per_s_late, 3) << " | " << Num(n.saturated, 3) << " | " << Num(n.compute_us, 3) << " |\n";
  }
  md << "\n### Readings side by side\n\n" << ReadingsMarkdown(rr);
  md << "\nThe 1 kHz reading's logs are not written (about 150 MB per run); its resolved scenario and metrics are in "
        "`runs/reading_literal_sign_1kHz/` (`uvtrack compare` on the resolved scenario re-runs it).\n\n";

  {
    output::TelemetryPlot xyz;
    xyz.name = "tracking_errors_xyz";
    xyz.title = "tracking errors in x, y, z (Fig. 6)";
    xyz.columns = {"err.x", "err.y", "err.z"};
    xyz.panels = true;
    std::vector<output::PlotSeries> series;
    for (std::size_t l = 0; l < kLaws.size(); ++l) series.push_back({kLawNames[l], &def.results[l].log});
    md << "Default reading (Figs. 4-7: paths, errors, inputs):\n\n"
       << FigureLines(SeriesFigures(ctx, "disturbance", series,
                                    {output::Figure::kPath3d, output::Figure::kPathXy, output::Figure::kPositionErrors,
                                     output::Figure::kControlInputs},
                                    {xyz}, "seed 002, disturbance [35, 55) s"));
    output::TelemetryPlot est;
    est.name = "atsmc_estimates";
    est.title = "ATSMC adaptive estimates (31)";
    est.columns = {"tel.inner.lambda_hat.sway", "tel.inner.kappa_hat.sway", "tel.inner.gamma0_hat",
                   "tel.inner.gamma1_hat", "tel.inner.gamma2_hat", "tel.inner.V"};
    est.panels = true;
    md << "\n"
       << FigureLines(SeriesFigures(ctx, "disturbance_atsmc", {{"ATSMC", &def.results[LawIndex(kAtsmc)].log}}, {}, {est},
                                    "seed 002"));
    std::vector<output::PlotSeries> sign;
    for (std::size_t l = 0; l < kLaws.size(); ++l) sign.push_back({kLawNames[l], &cases[3].results[l].log});
    md << "\nReading `literal_sign` (the printed sgn/sign at 50 Hz): inputs\n\n"
       << FigureLines(SeriesFigures(ctx, "literal_sign", sign, {output::Figure::kControlInputs}, {}, "seed 002, sign"));
  }

  md << "\n## ATSMC estimates, default reading\n\n| estimate | initial | at 3T/4 | final |\n|---|---|---|---|\n";
  for (const auto& [name, v] : def.estimates.values) {
    md << "| `" << name << "` | " << Num(v[0]) << " | " << Num(v[1]) << " | " << Num(v[2]) << " |\n";
  }
  md << "\n## Where we differ from the paper, and why\n\n"
     << "- **Nothing numeric to compare.** The paper prints no gains, path, starts or results; every check is a "
        "statement of the paper made measurable by us (criteria in docs/studies/inner-outer-atsmc.md, fixed before "
        "the first run). A pass means our implementation of the paper's laws behaves as the paper says on a case of "
        "our choosing, not that we reproduced its figures.\n"
     << "- **Forces in x, y, z on a REMUS.** The paper's inputs; a REMUS 100 has a propeller and fins and cannot "
        "produce sway or heave force. The same three laws on the fin-and-propeller `remus100_fins` are a case of "
        "`uvtrack reproduce remus100-real-actuators` (`inner_outer_helix`, check `seed002_tracking_transfers`): they "
        "command no moment, so the allocation never deflects the fins, nothing turns the vehicle and it runs "
        "straight, about 20 m RMS from the helix (docs/studies/remus100-real-actuators.md). The attitude is not "
        "controlled (nine gains, position only).\n"
     << "- **Inner gains are the library's defaults**, not tuned: the comparison depends on them (a larger SMC "
        "W_s or ATSMC beta changes both tracking and chattering). The paper's are unknown.\n"
     << "- **Readings.** The disturbance window, its fourth row, the switching function and the control rate are "
        "ours to choose; the table above shows which outcomes move with them.\n";
  out.body_md = md.str();
  return out;
}

}  // namespace uvtrack::study::internal
