// Reproduction study of seed 003 (docs/studies/underactuated-ntsmc.md).
//
// Jiang, Guo, Yu (2018): an underactuated AUV (surge force, pitch and yaw torque) tracks a spiral
// (Case 1, eq. 34) and a cosine trajectory (Case 2, eq. 35) with virtual-velocity backstepping
// (eq. 10) and adaptive non-singular terminal SMC (eqs. 15-29), under a +-10 % parameter
// perturbation and a slow disturbance (Sec. 4). The paper reports figures only; its statements
// (convergence "around 35 s", "no obvious overshoot", "v ~ 0.1 m/s, w ~ 0", "no chattering") are
// turned into checks whose criteria are fixed below.
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "study/study_internal.hpp"
#include "uvtrack/metrics/log_analysis.hpp"
#include "uvtrack/metrics/metrics.hpp"
#include "uvtrack/model/five_dof_model.hpp"
#include "uvtrack/model/vehicle_model.hpp"
#include "uvtrack/output/staging.hpp"

namespace uvtrack::study::internal {

namespace {

constexpr const char* kStudy = "underactuated-ntsmc";
constexpr const char* kTanh = "ntsmc_tanh";
constexpr const char* kSign = "ntsmc_sign";

// Criteria (fixed before evaluation; docs/studies/underactuated-ntsmc.md §3).
constexpr double kConvergenceBand = 0.02;     // converged: |e_p| stays within 2 % of |e_p(0)|
constexpr double kPaperSpiralConvergence = 35.0;  // s, "converges to zero around 35 s" (Fig. 6a)
constexpr double kConvergenceTolerance = 10.0;    // s, reading "around 35 s" off a figure
constexpr double kSteadyFraction = 0.01;      // steady RMS <= 1 % of |e_p(0)|: zero at the figure's scale
constexpr double kMaxRebound = 0.05;          // "no obvious overshoot": |e_p| never rises > 5 % of |e_p(0)|
constexpr double kPaperSway = 0.1;            // m/s, "v ~ 0.1 m/s" (Fig. 7a)
constexpr double kSwayTolerance = 0.05;       // m/s
constexpr double kHeaveTolerance = 0.02;      // m/s, "w ~ 0"
constexpr double kBoundedSpeed = 1.0;         // m/s: |v|, |w| stay below the cruise speed
constexpr double kChatterRatio = 0.01;        // TV rate of tanh <= 1 % of sign's
constexpr int kSweepSeeds = 10;
// Cosine convergence on the paper's own scale (issue 13): the outer loop (10) closes each axis at
// most at alpha, so a convergence time scales with the kinematic bound max_i |e_i(0)| / alpha. The
// paper's spiral converges in about 35 s against its bound (10 m / 0.5 m/s = 20 s); the cosine
// case is expected at 35 s x (cosine bound / spiral bound), with the spiral's 10 s tolerance
// scaled the same way.
constexpr double kAlpha = 0.5;                // m/s, the paper's alpha (Sec. 4), every axis
// Readings of the text (issue 13), run beside the default:
//  - the tanh argument of (10) as alpha tanh(e / beta) (the code's form alpha tanh(beta' e / alpha)
//    with beta' = alpha / beta = 0.5 / 2 = 0.25) instead of alpha tanh(beta e / alpha);
//  - the perturbation also on z_h (our r_g; in eq. (2) W enters only through z_h W, so scaling r_g
//    scales the restoring moment z_h W, which is what perturbing z_h and W can change without a
//    net heave force the paper's model does not have).
constexpr const char* kBetaAlternative = "[0.25,0.25,0.25]";
constexpr const char* kPerturbWithZh =
    "perturbation.parameters=[mass,inertia,added_mass,damping.linear,damping.quadratic,r_g]";

/// max_i |e_i(0)| / alpha: the time the saturated outer loop needs at least.
double KinematicBound(const sim::Log& lg) {
  return std::max({std::abs(lg.column("err.x").front()), std::abs(lg.column("err.y").front()),
                   std::abs(lg.column("err.z").front())}) /
         kAlpha;
}

struct CaseNumbers {
  double e0 = 0.0;
  double t_conv = std::nan("");   // 2 % band
  double t_conv5 = std::nan("");
  double t_conv1 = std::nan("");
  double rebound = std::nan("");
  double steady_rms = std::nan("");
  double steady_max = std::nan("");
  double steady_from = 0.0;
  double v_mean = std::nan(""), w_mean = std::nan("");
  double v_max = std::nan(""), w_max = std::nan("");
  double tv_rate = std::nan("");
  bool reached_end = false;
};

double OrNan(const std::optional<double>& v) { return v ? *v : std::nan(""); }

CaseNumbers Analyse(const sim::RunResult& r, double steady_from) {
  CaseNumbers n;
  n.reached_end = r.status == sim::RunStatus::kReachedEnd;
  const sim::Log& log = r.log;
  if (log.rows() < 2) return n;
  n.e0 = log.column("err.pos").front();
  n.rebound = metrics::LargestRebound(log, "err.pos");
  n.v_max = metrics::ColumnMaxAbs(log, "v");
  n.w_max = metrics::ColumnMaxAbs(log, "w");
  if (!n.reached_end) return n;
  n.t_conv = OrNan(metrics::SettlingTimeRelative(log, "err.pos", kConvergenceBand));
  n.t_conv5 = OrNan(metrics::SettlingTimeRelative(log, "err.pos", 0.05));
  n.t_conv1 = OrNan(metrics::SettlingTimeRelative(log, "err.pos", 0.01));
  n.steady_from = steady_from;
  const auto st = metrics::PositionErrorStatistics(log, metrics::TimeWindow::After(steady_from));
  n.steady_rms = st.rmse;
  n.steady_max = st.max;
  n.v_mean = metrics::ColumnMean(log, "v", metrics::TimeWindow::After(steady_from));
  n.w_mean = metrics::ColumnMean(log, "w", metrics::TimeWindow::After(steady_from));
  const DofMask inputs = model::kFiveDofInputs;
  n.tv_rate = metrics::TauTotalVariation(log, metrics::TauSignal::kApplied, inputs,
                                         metrics::TimeWindow::After(steady_from))
                  .per_second;
  return n;
}

output::Json NumbersJson(const CaseNumbers& n) {
  output::Json j = output::Json::Object();
  j.Set("reached_end", n.reached_end);
  j.Set("initial_position_error_m", n.e0);
  j.Set("convergence_time_2pct_s", n.t_conv);
  j.Set("convergence_time_5pct_s", n.t_conv5);
  j.Set("convergence_time_1pct_s", n.t_conv1);
  j.Set("largest_rebound_fraction", n.rebound);
  j.Set("steady_window_from_s", n.steady_from);
  j.Set("steady_rms_position_error_m", n.steady_rms);
  j.Set("steady_max_position_error_m", n.steady_max);
  j.Set("steady_mean_v_mps", n.v_mean);
  j.Set("steady_mean_w_mps", n.w_mean);
  j.Set("max_abs_v_mps", n.v_max);
  j.Set("max_abs_w_mps", n.w_max);
  j.Set("tau_total_variation_per_s", n.tv_rate);
  return j;
}

std::string NumbersRow(const std::string& label, const CaseNumbers& n) {
  std::ostringstream os;
  os << "| " << label << " | " << Num(n.e0) << " | " << Num(n.t_conv5) << " | " << Num(n.t_conv) << " | "
     << Num(n.t_conv1) << " | " << Num(100.0 * n.rebound, 3) << " | " << Num(1000.0 * n.steady_rms) << " | "
     << Num(1000.0 * n.steady_max) << " | " << Num(n.v_mean, 3) << " | " << Num(n.w_mean, 3) << " | "
     << Num(n.v_max, 3) << " / " << Num(n.w_max, 3) << " | " << Num(n.tv_rate, 3) << " |\n";
  return os.str();
}

constexpr const char* kNumbersHeader =
    "| run | e_p(0) m | t 5 % s | t 2 % s | t 1 % s | rebound % | steady RMS mm | steady max mm | mean v m/s | "
    "mean w m/s | max abs v / w m/s | TV(tau) N/s |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";

struct Sweep {
  std::vector<double> t_conv, steady_rms;
  int diverged = 0;
};

Sweep SeedSweep(const StudyContext& ctx, const std::string& file, double steady_from, std::size_t* runs,
                std::size_t* diverged) {
  Sweep s;
  for (int seed = 1; seed <= kSweepSeeds; ++seed) {
    const scenario::Scenario sc = LoadStudyScenario(kStudy, file, {"seed=" + std::to_string(seed)});
    const sim::RunResult r = SimulateOnly(ctx, sc, 0);
    ++*runs;
    const CaseNumbers n = Analyse(r, steady_from);
    if (!n.reached_end) {
      ++s.diverged;
      ++*diverged;
      continue;
    }
    s.t_conv.push_back(n.t_conv);
    s.steady_rms.push_back(n.steady_rms);
  }
  return s;
}

std::string SweepRow(const std::string& label, const Sweep& s) {
  auto mm = [](const std::vector<double>& v, double scale) {
    if (v.empty()) return std::string("n/a");
    return Num(scale * *std::min_element(v.begin(), v.end())) + " / " + Num(scale * metrics::Percentile(v, 50.0)) + " / " +
           Num(scale * *std::max_element(v.begin(), v.end()));
  };
  std::ostringstream os;
  os << "| " << label << " | " << kSweepSeeds << " | " << s.diverged << " | " << mm(s.t_conv, 1.0) << " | "
     << mm(s.steady_rms, 1000.0) << " |\n";
  return os.str();
}

output::Json SweepJson(const Sweep& s) {
  output::Json j = output::Json::Object();
  j.Set("seeds", kSweepSeeds);
  j.Set("diverged", s.diverged);
  j.Set("convergence_time_2pct_s", output::Json::Array(s.t_conv));
  j.Set("steady_rms_position_error_m", output::Json::Array(s.steady_rms));
  return j;
}

std::vector<output::TelemetryPlot> TelemetryFigures() {
  output::TelemetryPlot vel;
  vel.name = "virtual_velocity_errors";
  vel.title = "velocity errors u_e, v_e, w_e (eq. 7)";
  vel.columns = {"tel.inner.u_e", "tel.inner.v_e", "tel.inner.w_e"};
  vel.panels = true;
  output::TelemetryPlot est;
  est.name = "disturbance_estimates";
  est.title = "adaptive estimates f1_hat, f5_hat, f6_hat (eq. 29)";
  est.columns = {"tel.inner.f1_hat", "tel.inner.f5_hat", "tel.inner.f6_hat"};
  est.panels = true;
  output::TelemetryPlot sl;
  sl.name = "sliding_variables";
  sl.title = "sliding variables S1, S2, S3 (eqs. 15, 21, 22)";
  sl.columns = {"tel.inner.S1", "tel.inner.S2", "tel.inner.S3"};
  sl.panels = true;
  return {vel, est, sl};
}

const std::vector<output::Figure> kFigures = {output::Figure::kPath3d,         output::Figure::kPathXy,
                                              output::Figure::kPathXz,         output::Figure::kPositionErrors,
                                              output::Figure::kVelocities,     output::Figure::kControlInputs};

/// What the checks of one reading read.
struct ReadingInputs {
  CaseNumbers sp_t, sp_s, co_t, co_s;
  const sim::Log* sp_log = nullptr;  // spiral, tanh
  const sim::Log* co_log = nullptr;  // cosine, tanh
  const model::VehicleParams* nominal = nullptr;
  double spiral_steady = 0.0, cosine_steady = 0.0;
};

/// The named checks of one reading (criteria: the constants above).
std::vector<Check> BuildChecks(const ReadingInputs& in) {
  std::vector<Check> checks;
  const CaseNumbers& sp_t = in.sp_t;
  const CaseNumbers& sp_s = in.sp_s;
  const CaseNumbers& co_t = in.co_t;
  const CaseNumbers& co_s = in.co_s;
  const double spiral_steady = in.spiral_steady, cosine_steady = in.cosine_steady;
  {
    Check c;
    c.name = "spiral_convergence_time";
    c.description = "Spiral: time after which the position error norm |e_p| stays within 2 % of |e_p(0)| (tanh).";
    c.paper_value = kPaperSpiralConvergence;
    c.paper_text = "position errors converge to zero around 35 s (Fig. 6a)";
    c.ours = sp_t.t_conv;
    c.unit = "s";
    c.tolerance = "|ours - 35| <= 10 s (a time read off a figure)";
    c.pass = std::abs(c.ours - kPaperSpiralConvergence) <= kConvergenceTolerance;
    // Kinematic bound: eq. (10) closes each position error at most at the saturation speed alpha
    // (the paper's alpha = 0.5 m/s on every axis), so |e_i(0)| / alpha is a lower bound.
    const double bound = KinematicBound(*in.sp_log);
    c.note = "5 % / 1 % band times: " + Num(sp_t.t_conv5) + " s / " + Num(sp_t.t_conv1) +
             " s. The outer loop (eq. 10) closes each axis at most at alpha = 0.5 m/s, so the largest initial "
             "component error gives a lower bound of " + Num(bound, 3) + " s.";
    if (sp_t.t_conv <= 1.25 * bound) {
      c.note += " Ours is within 25 % of that bound, i.e. our inner loop tracks the virtual velocities almost at "
                "once.";
      if (sp_t.t_conv < kPaperSpiralConvergence - kConvergenceTolerance) {
        c.note += " The paper's slower 35 s points to a slower velocity loop in its simulation, which its text "
                  "does not let us reproduce.";
      }
    }
    checks.push_back(c);
  }
  {
    Check c;
    c.name = "spiral_no_overshoot";
    c.description = "Spiral: largest rise of |e_p| above its running minimum, relative to |e_p(0)| (tanh).";
    c.paper_value = 0.0;
    c.paper_text = "no obvious overshoot and oscillation (Fig. 6a)";
    c.ours = sp_t.rebound;
    c.unit = "(fraction)";
    c.tolerance = "ours <= 0.05";
    c.pass = sp_t.reached_end && c.ours <= kMaxRebound;
    checks.push_back(c);
  }
  {
    Check c;
    c.name = "spiral_steady_error";
    c.description = "Spiral: RMS of |e_p| over t >= " + Num(spiral_steady) + " s (tanh).";
    c.paper_text = "errors at zero after convergence (Fig. 6a; no number given)";
    c.ours = sp_t.steady_rms;
    c.unit = "m";
    c.tolerance = "ours <= 1 % of |e_p(0)| = " + Num(kSteadyFraction * sp_t.e0, 3) + " m (zero at the figure's scale)";
    c.pass = c.ours <= kSteadyFraction * sp_t.e0;
    c.note = "Steady maximum " + Num(sp_t.steady_max) + " m; the sign() variant: RMS " + Num(sp_s.steady_rms) + " m.";
    checks.push_back(c);
  }
  {
    Check c;
    c.name = "cosine_convergence_time";
    c.description = "Cosine: time after which |e_p| stays within 2 % of |e_p(0)| (tanh).";
    c.paper_text = "position errors gradually converge to zero in finite time (Fig. 10; no time given)";
    c.ours = co_t.t_conv;
    c.unit = "s";
    // The paper's own scale: its spiral time relative to the spiral's kinematic bound, applied to
    // the cosine case's bound (constants above).
    const double b_sp = KinematicBound(*in.sp_log), b_co = KinematicBound(*in.co_log);
    const double expected = kPaperSpiralConvergence * b_co / b_sp, tol = kConvergenceTolerance * b_co / b_sp;
    c.paper_value = expected;
    c.tolerance = "|ours - " + Num(expected, 3) + "| <= " + Num(tol, 3) +
                  " s: the paper's 35 +- 10 s for the spiral scaled by the kinematic bounds max|e_i(0)|/alpha (cosine " +
                  Num(b_co, 3) + " s, spiral " + Num(b_sp, 3) + " s)";
    c.pass = std::isfinite(c.ours) && std::abs(c.ours - expected) <= tol;
    c.note = "5 % / 1 % band times: " + Num(co_t.t_conv5) + " s / " + Num(co_t.t_conv1) + " s; initial error " +
             Num(co_t.e0) + " m. The paper gives no cosine time; the expected value is derived from its spiral time "
             "(docs/studies/underactuated-ntsmc.md section 3).";
    checks.push_back(c);
  }
  {
    Check c;
    c.name = "cosine_steady_error";
    c.description = "Cosine: RMS of |e_p| over t >= " + Num(cosine_steady) + " s (tanh).";
    c.paper_text = "accurate tracking after convergence (Fig. 8-10; no number given)";
    c.ours = co_t.steady_rms;
    c.unit = "m";
    c.tolerance = "ours <= 1 % of |e_p(0)| = " + Num(kSteadyFraction * co_t.e0, 3) + " m";
    c.pass = c.ours <= kSteadyFraction * co_t.e0;
    c.note = "Steady maximum " + Num(co_t.steady_max) + " m.";
    checks.push_back(c);
  }
  {
    Check c;
    c.name = "sway_velocity_bounded";
    c.description = "Spiral: mean sway velocity v over t >= 50 s (tanh); bounded: max |v| over the run.";
    c.paper_value = kPaperSway;
    c.paper_text = "sway velocity v ~ 0.1 m/s, bounded (Fig. 7a, Lemma 1)";
    c.ours = sp_t.v_mean;
    c.unit = "m/s";
    c.tolerance = "|ours - 0.1| <= 0.05 m/s and max |v| <= 1 m/s over the run";
    c.pass = std::abs(c.ours - kPaperSway) <= kSwayTolerance && sp_t.v_max <= kBoundedSpeed;
    // Steady turn balance of the sway equation of eq. (2): 0 = -m1 u r - (Y_v + Y_|v|v |v|) v.
    const model::VehicleParams& nom = *in.nominal;
    const sim::Log& lg = *in.sp_log;
    const double u_mean = metrics::ColumnMean(lg, "u", metrics::TimeWindow::After(spiral_steady));
    const double r_mean = metrics::ColumnMean(lg, "r", metrics::TimeWindow::After(spiral_steady));
    const double m1 = model::VehicleModel(nom).M()(0, 0);
    const double d2 = nom.D_lin(1, 1) + nom.D_quad(1) * std::abs(sp_t.v_mean);
    const double v_balance = -m1 * u_mean * r_mean / d2;
    c.note = "max |v| = " + Num(sp_t.v_max, 3) +
             " m/s (transient included). With the paper's listed parameters the steady turn balance of eq. (2)'s "
             "sway equation, v = -m1 u r / (Y_v + Y_|v|v |v|) with m1 = " + Num(m1) + " kg, mean u = " +
             Num(u_mean, 3) + " m/s, mean r = " + Num(r_mean, 3) + " rad/s, gives v = " + Num(v_balance, 3) + " m/s.";
    if (std::abs(v_balance - sp_t.v_mean) <= 0.2 * std::abs(v_balance) &&
        std::abs(v_balance - kPaperSway) > kSwayTolerance) {
      c.note += " Our value is what the listed model implies, so the paper's 0.1 m/s does not follow from its own "
                "parameters (or was read in the transient).";
    }
    checks.push_back(c);
  }
  {
    Check c;
    c.name = "heave_velocity_near_zero";
    c.description = "Spiral: mean heave velocity w over t >= 50 s (tanh); bounded: max |w| over the run.";
    c.paper_value = 0.0;
    c.paper_text = "heave velocity w ~ 0 m/s, bounded (Fig. 7a, Lemma 1)";
    c.ours = sp_t.w_mean;
    c.unit = "m/s";
    c.tolerance = "|ours| <= 0.02 m/s and max |w| <= 1 m/s over the run";
    c.pass = std::abs(c.ours) <= kHeaveTolerance && sp_t.w_max <= kBoundedSpeed;
    c.note = "max |w| = " + Num(sp_t.w_max, 3) + " m/s (transient included).";
    checks.push_back(c);
  }
  {
    Check c;
    c.name = "no_chattering";
    c.description =
        "Spiral: total variation of (tau_u, tau_q, tau_r) per second over t >= 50 s, tanh controller, compared with "
        "the same controller using sign().";
    c.paper_text = "control inputs smooth, no chattering (Fig. 7b); sign() is what tanh replaces";
    c.ours = sp_t.tv_rate;
    c.unit = "N/s";
    c.tolerance = "ours <= 1 % of the sign() controller's (" + Num(sp_s.tv_rate, 3) + " N/s)";
    c.pass = c.ours <= kChatterRatio * sp_s.tv_rate;
    c.note = "Cosine case: " + Num(co_t.tv_rate, 3) + " N/s (tanh) vs " + Num(co_s.tv_rate, 3) + " N/s (sign).";
    checks.push_back(c);
  }

  return checks;
}

}  // namespace

StudyContent RunUnderactuatedNtsmc(const StudyContext& ctx) {
  StudyContent out;
  out.paper =
      "Y. Jiang, C. Guo, H. Yu (2018), Three-dimensional trajectory tracking control of an underactuated AUV based "
      "on robust adaptive algorithm, Trans. Can. Soc. Mech. Eng. (seed 003)";
  out.summary_md =
      "The paper simulates an underactuated AUV (surge force, pitch and yaw torque; roll neglected) with "
      "virtual-velocity backstepping (eq. 10) and adaptive non-singular terminal sliding-mode control (eqs. 15-29, "
      "tanh instead of sign) under a +-10 % parameter perturbation and the slow disturbance of Sec. 4. It reports "
      "figures only. We run both of its cases with the vehicle `seed3_auv`, the paper's gains and initial states, "
      "the controller as published with tanh and the same controller with sign (the chattering comparison), and "
      "a sweep over 10 perturbation seeds. Our reading of the garbled equations and our one deliberate deviation "
      "(the sway/heave loop inverts the kinematic coupling; see below) are in docs/controllers/ntsmc_backstepping.md.";

  const scenario::Scenario spiral = LoadStudyScenario(kStudy, "spiral.yaml");
  const scenario::Scenario cosine = LoadStudyScenario(kStudy, "cosine.yaml");
  // Steady windows = the scenario files' metric windows (metrics.t_from: 50 s and 100 s).
  const double spiral_steady = spiral.metric_window().t_from.value_or(0.0);
  const double cosine_steady = cosine.metric_window().t_from.value_or(0.0);
  const scenario::Scenario literal = LoadStudyScenario(kStudy, "spiral_literal.yaml");
  const CaseRuns sp = RunCase(ctx, "spiral", spiral);
  const CaseRuns co = RunCase(ctx, "cosine", cosine);
  const CaseRuns li = RunCase(ctx, "spiral_literal", literal);
  for (const CaseRuns* c : {&sp, &co, &li}) CountRuns(*c, &out);
  const CaseNumbers sp_t = Analyse(sp.results[sp.index(kTanh)], spiral_steady);
  const CaseNumbers sp_s = Analyse(sp.results[sp.index(kSign)], spiral_steady);
  const CaseNumbers co_t = Analyse(co.results[co.index(kTanh)], cosine_steady);
  const CaseNumbers co_s = Analyse(co.results[co.index(kSign)], cosine_steady);

  if (ctx.options->progress) *ctx.options->progress << "  " << kStudy << ": seed sweep (2 x " << kSweepSeeds << " runs)\n";
  const Sweep sw_sp = SeedSweep(ctx, "spiral.yaml", spiral_steady, &out.runs, &out.diverged_runs);
  const Sweep sw_co = SeedSweep(ctx, "cosine.yaml", cosine_steady, &out.runs, &out.diverged_runs);

  const ReadingInputs def_in{sp_t, sp_s, co_t, co_s, &sp.log(kTanh), &co.log(kTanh), &spiral.nominal_params(),
                            spiral_steady, cosine_steady};
  out.checks = BuildChecks(def_in);

  // ---- readings (issue 13): the same checks under the other readings of the text ----
  struct Reading {
    std::string name, tanh_argument, perturbation;
    std::vector<std::string> sets;
  };
  const std::vector<Reading> readings = {
      {"default", "alpha tanh(beta e / alpha)", "mass, inertia, added mass, damping", {}},
      {"tanh_e_over_beta", "alpha tanh(e / beta)", "mass, inertia, added mass, damping",
       {std::string("controllers[0].beta=") + kBetaAlternative, std::string("controllers[1].beta=") + kBetaAlternative}},
      {"perturb_zh", "alpha tanh(beta e / alpha)", "also z_h (r_g), i.e. the restoring moment z_h W", {kPerturbWithZh}},
  };
  std::vector<std::vector<Check>> reading_checks = {out.checks};
  std::vector<std::array<CaseNumbers, 4>> reading_numbers = {{sp_t, sp_s, co_t, co_s}};
  for (std::size_t k = 1; k < readings.size(); ++k) {
    if (ctx.options->progress) *ctx.options->progress << "  " << kStudy << ": reading " << readings[k].name << "\n";
    const scenario::Scenario rs = LoadStudyScenario(kStudy, "spiral.yaml", readings[k].sets);
    const scenario::Scenario rc = LoadStudyScenario(kStudy, "cosine.yaml", readings[k].sets);
    const std::filesystem::path dir = ctx.dir / "runs" / ("reading_" + readings[k].name);
    std::filesystem::create_directories(dir);
    output::WriteTextFile(dir / "spiral_resolved_scenario.yaml", rs.ResolvedYaml());
    output::WriteTextFile(dir / "cosine_resolved_scenario.yaml", rc.ResolvedYaml());
    std::array<sim::RunResult, 4> r = {SimulateOnly(ctx, rs, 0), SimulateOnly(ctx, rs, 1), SimulateOnly(ctx, rc, 0), SimulateOnly(ctx, rc, 1)};
    for (const auto& x : r) {
      ++out.runs;
      out.diverged_runs += x.status != sim::RunStatus::kReachedEnd ? 1 : 0;
    }
    const ReadingInputs in{Analyse(r[0], spiral_steady), Analyse(r[1], spiral_steady), Analyse(r[2], cosine_steady),
                           Analyse(r[3], cosine_steady), &r[0].log, &r[2].log, &rs.nominal_params(), spiral_steady,
                           cosine_steady};
    reading_checks.push_back(BuildChecks(in));
    reading_numbers.push_back({in.sp_t, in.sp_s, in.co_t, in.co_s});
  }

  // ---- details ----
  output::Json cases = output::Json::Object();
  output::Json jsp = output::Json::Object();
  jsp.Set(kTanh, NumbersJson(sp_t));
  jsp.Set(kSign, NumbersJson(sp_s));
  jsp.Set("seed_sweep_tanh", SweepJson(sw_sp));
  cases.Set("spiral", jsp);
  output::Json jco = output::Json::Object();
  jco.Set(kTanh, NumbersJson(co_t));
  jco.Set(kSign, NumbersJson(co_s));
  jco.Set("seed_sweep_tanh", SweepJson(sw_co));
  cases.Set("cosine", jco);
  output::Json jli = output::Json::Object();
  for (std::size_t i = 0; i < li.summaries.size(); ++i) {
    output::Json r = output::Json::Object();
    r.Set("status", std::string(sim::ToString(li.summaries[i].status)));
    r.Set("reason", li.summaries[i].reason);
    r.Set("t_end", li.summaries[i].t_end);
    jli.Set(li.summaries[i].controller, r);
  }
  cases.Set("spiral_literal", jli);
  out.details.Set("cases", cases);
  std::vector<ReadingResult> rr;
  for (std::size_t k = 0; k < readings.size(); ++k) {
    rr.push_back({readings[k].name,
                  {{"tanh argument of (10)", readings[k].tanh_argument}, {"perturbed", readings[k].perturbation}},
                  reading_checks[k]});
  }
  out.details.Set("readings", ReadingsJson(rr));

  // ---- report body ----
  std::ostringstream md;
  md << "## Setup\n\n";
  for (const auto* s : {&spiral, &cosine}) {
    md << "**" << s->name() << "** (`scenarios/studies/" << kStudy << "/" << (s == &spiral ? "spiral" : "cosine")
       << ".yaml`):\n\n";
    for (const auto& e : s->EffectSummary()) md << "- " << e << "\n";
    md << "\n";
  }
  md << "## Results per run\n\n"
     << "Convergence time t X % = time after which |e_p| stays within X % of |e_p(0)|; rebound = largest rise of "
        "|e_p| above its running minimum; steady values over t >= 50 s (spiral) / 100 s (cosine); TV = total "
        "variation of the applied inputs per second over the same window.\n\n"
     << kNumbersHeader << NumbersRow("spiral, tanh", sp_t) << NumbersRow("spiral, sign", sp_s)
     << NumbersRow("cosine, tanh", co_t) << NumbersRow("cosine, sign", co_s) << "\n"
     << "Seed sweep (tanh; seeds 1-" << kSweepSeeds << " re-draw the +-10 % perturbation; min / median / max):\n\n"
     << "| case | seeds | diverged | t 2 % s | steady RMS mm |\n|---|---|---|---|---|\n"
     << SweepRow("spiral", sw_sp) << SweepRow("cosine", sw_co) << "\n";

  md << "## Readings side by side\n\nThe checks under each reading of the text we had to make (spiral and cosine, "
        "tanh and sign, seed as shipped; the other readings' runs are not logged, their resolved scenarios are in "
        "`runs/reading_<name>/`):\n\n"
     << ReadingsMarkdown(rr) << "\nConvergence times per reading (t 2 %, tanh): ";
  for (std::size_t k = 0; k < readings.size(); ++k) {
    md << (k ? "; " : "") << "`" << readings[k].name << "` spiral " << Num(reading_numbers[k][0].t_conv, 3) << " s, cosine "
       << Num(reading_numbers[k][2].t_conv, 3) << " s";
  }
  md << ".\n\n";
  md << "## Where we differ from the paper, and why\n\n"
     << "- **Kinematic coupling in the sway/heave loop.** Controlled literally (each of tau_q, tau_r inverting only "
        "its own diagonal term, `kinematic_coupling: false`), the paper's gains do not work in our simulation: ";
  for (std::size_t i = 0; i < li.summaries.size(); ++i) {
    md << "`" << li.summaries[i].controller << "` " << sim::ToString(li.summaries[i].status) << " at t = "
       << Num(li.summaries[i].t_end) << " s" << (li.summaries[i].reason.empty() ? "" : " (" + li.summaries[i].reason + ")")
       << (i + 1 < li.summaries.size() ? ", " : ". ");
  }
  md << "The shipped default inverts the 2x2 coupling of the virtual velocities with pitch and yaw "
        "(docs/controllers/ntsmc_backstepping.md §3); all results above use it.\n"
     << "- **Model.** The paper's garbled parameter list was reconstructed into `seed3_auv` "
        "(docs/vehicles/seed3_auv.md); the perturbation draw (our seed) cannot be the paper's.\n"
     << "- **Figures only.** The paper gives no numbers; each criterion above states how a figure statement was "
        "turned into a number. The cosine trajectory's formula is garbled; our reading is in docs/references.md "
        "(CosinePath) and the run length (300 s) is our choice.\n\n";

  md << "## Figures\n\n### Spiral (Case 1)\n\n";
  md << FigureLines(CaseFigures(ctx, sp, kFigures, TelemetryFigures(), "seed 003 spiral"));
  md << "\n### Cosine (Case 2)\n\n";
  md << FigureLines(CaseFigures(ctx, co, kFigures, TelemetryFigures(), "seed 003 cosine"));
  out.body_md = md.str();
  return out;
}

}  // namespace uvtrack::study::internal
