// REMUS 100 manoeuvring tests (docs/studies/remus100-manoeuvres.md): the same open-loop and
// zig-zag tests on three models of one vehicle — `remus100` (constant-coefficient hull,
// generalized force), `remus100_full` (Fossen's full hull terms, generalized force) and
// `remus100_fins` (full hull with the propeller and fins, Fossen's reference model) — and the
// published steady speed; depth and heading steps with the torpedo autopilot through the reference
// model and unfiltered. Criteria fixed before the first evaluation (section 3 of the page).
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>

#include "study/study_internal.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/metrics/log_analysis.hpp"
#include "uvtrack/metrics/manoeuvres.hpp"
#include "uvtrack/model/dynamics.hpp"
#include "uvtrack/output/table.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::study::internal {

namespace {

constexpr const char* kStudy = "remus100-manoeuvres";
constexpr double kPi = 3.14159265358979323846;

// ---- Criteria (fixed before evaluation) ----
constexpr double kPublishedSpeed = 2.5;       // m/s at 1525 rpm (Allen, Vorus, Prestero 2000)
constexpr double kSpeedTolerance = 0.125;     // m/s: 5 %
constexpr double kBalanceTolerance = 0.2;     // %: simulated steady speed vs the surge balance root
constexpr double kMomentTolerance = 1.0;      // %: fin yaw moment vs 1/2 rho U_rh^2 A CL delta_max |x_r|
constexpr double kSteadyWindow = 20.0;        // s: steady values are means over the last 20 s
constexpr double kTurnExecute = 40.0;         // s (turning.yaml)
constexpr double kTurnSteady = 40.0;          // s: steady-turn window of the turning circle
// Depth and heading steps with the torpedo autopilot (depth_step.yaml, heading_step.yaml; section 3):
constexpr double kStepAt = 20.0;              // s: the set point changes
constexpr double kDepth0 = 10.0, kDepth1 = 20.0, kDepthBand = 0.2;   // m
constexpr double kHeading1 = kPi / 2.0;                               // rad (from 0)
constexpr double kHeadingBand = 2.0 * kPi / 180.0;                    // rad
constexpr double kUnfilteredOmega = 20.0;     // rad/s: the "unfiltered" variant of the reference model
// Steady speed against propeller rpm below n_max (remus100_fins; section 3): the open-loop surge
// forces of the curve's points (the allocation sets the propeller speed; the rpm is measured).
const std::vector<double> kCurveSurge = {8.0, 16.0, 24.0, 32.0};  // N
constexpr double kRpmBalanceTolerance = 0.2;  // %: simulated steady speed vs the balance root at the measured rpm
constexpr double kRpmBelowLimit = 1.0;        // rpm: a curve point must stay this far below n_max

// ---- Published model numbers (PVS remus100.py, commit c717e073d7a8; docs/vehicles/remus100.md §2) ----
constexpr double kRho = 1026.0;
constexpr double kDp = 0.14, kKT0 = 0.4566, kKTmax = 0.1798, kJmax = 0.6632, kWake = 0.944, kTdeduct = 0.1;
constexpr double kNmax = 1525.0 / 60.0;       // rps
constexpr double kSurgeDrag = 6.10891;        // 1/2 rho S CD_0, kg/m
constexpr double kD11 = 1.59341;              // N s/m (low-speed)
constexpr double kSurgeLimit = 41.20;         // N (generalized-force vehicles)
constexpr double kFinArea = 2 * 0.00665, kClRudder = 0.5, kXr = 0.8, kDeltaMax = 15.0 * kPi / 180.0;

struct Vehicle {
  std::string name;   ///< vehicle file
  std::string label;  ///< for the tables
  bool fins = false;
  bool fade = false;  ///< linear surge damping fades with exp(-3 U)
};

const std::vector<Vehicle>& Vehicles() {
  static const std::vector<Vehicle> v = {
      {"remus100", "remus100 (constant coefficients, generalized force)", false, false},
      {"remus100_full", "remus100_full (full hull, generalized force)", false, true},
      {"remus100_fins", "remus100_fins (full hull, propeller and fins)", true, true},
  };
  return v;
}

/// The root of `excess` (positive below it, negative above) in [a, b], by 100 bisections.
template <class F>
double Bisect(const F& excess, double a, double b) {
  for (int i = 0; i < 100; ++i) {
    const double m = 0.5 * (a + b);
    (excess(m) > 0.0 ? a : b) = m;
  }
  return 0.5 * (a + b);
}

/// Root of the surge balance thrust(U) = drag(U) by bisection on [0.5, 4] m/s, from the published
/// formulas (not from uvtrack's model code).
double BalanceSpeed(const Vehicle& v) {
  auto thrust = [&](double U) {
    if (!v.fins) return kSurgeLimit;
    const double slope = (kKTmax - kKT0) / kJmax;
    return (1.0 - kTdeduct) * kRho * std::pow(kDp, 4) * (kKT0 * kNmax * kNmax + slope * (kWake * U / kDp) * kNmax);
  };
  auto drag = [&](double U) { return kSurgeDrag * U * U + kD11 * (v.fade ? std::exp(-3.0 * U) : 1.0) * U; };
  return Bisect([&](double U) { return thrust(U) - drag(U); }, 0.5, 4.0);
}

/// Root of the remus100_fins surge balance at the propeller speed n (rev/s), fins at zero:
/// (1 - t) rho D^4 (K_T0 n^2 + (K_Tmax - K_T0)/J_max (w U / D) n) = 1/2 rho S CD_0 U^2 + D11 exp(-3 U) U,
/// by bisection on [0.01, 4] m/s from the published formulas (not from uvtrack's model code).
double BalanceSpeedAtRpm(double n) {
  const double slope = (kKTmax - kKT0) / kJmax;
  auto excess = [&](double U) {
    const double thrust = (1.0 - kTdeduct) * kRho * std::pow(kDp, 4) * (kKT0 * n * n + slope * (kWake * U / kDp) * n);
    return thrust - (kSurgeDrag * U * U + kD11 * std::exp(-3.0 * U) * U);
  };
  return Bisect(excess, 0.01, 4.0);
}

/// Mean of a log column over the last `window` seconds.
double MeanOfLast(const sim::Log& log, const std::vector<double>& x, double window) {
  const auto& t = log.column("t");
  double s = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= t.back() - window) {
      s += x[k];
      ++n;
    }
  }
  return s / n;
}

/// A point of the steady-speed-against-rpm curve (remus100_fins).
struct CurvePoint {
  double surge = 0.0;    ///< commanded surge force, N
  double rpm = 0.0;      ///< measured steady propeller speed
  double speed = 0.0;    ///< measured steady speed, m/s
  double balance = 0.0;  ///< balance root at the measured rpm, m/s
};

/// Linearized sway-yaw and heave-pitch derivatives of a vehicle's hull at straight flight
/// (model::HydrodynamicDerivatives) and the directional stability of the linear sway-yaw motion.
struct Derivatives {
  double Yv = 0, Yr = 0, Nv = 0, Nr = 0, Zw = 0, Zq = 0, Mw = 0, Mq = 0;
  std::complex<double> lambda1, lambda2;  ///< eigenvalues of the linear sway-yaw system, 1/s
};

Derivatives HullDerivatives(const model::VehicleParams& p, double U) {
  Vector6 nu = Vector6::Zero();
  nu[0] = U;
  const Matrix6 H = model::HydrodynamicDerivatives(p, nu);
  Derivatives d;
  d.Yv = H(1, 1), d.Yr = H(1, 5), d.Nv = H(5, 1), d.Nr = H(5, 5);
  d.Zw = H(2, 2), d.Zq = H(2, 4), d.Mw = H(4, 2), d.Mq = H(4, 4);
  // M [v r]' = (H - dC_RB(nu)nu/dnu) [v r]' in the sway-yaw block: the classic directional-stability
  // test (Fossen 2021 section 7.1), which neglects the sway-roll coupling through z_g.
  const Matrix6 M = model::RigidBodyMassMatrix(p) + p.M_A;
  const Matrix6 A = H - model::CoriolisForceJacobian(model::RigidBodyMassMatrix(p), nu);
  Eigen::Matrix2d Ms, As;
  Ms << M(1, 1), M(1, 5), M(5, 1), M(5, 5);
  As << A(1, 1), A(1, 5), A(5, 1), A(5, 5);
  const Eigen::Matrix2d S = Ms.inverse() * As;
  const double tr = S.trace(), det = S.determinant();
  const std::complex<double> disc = std::sqrt(std::complex<double>(tr * tr / 4.0 - det, 0.0));
  d.lambda1 = tr / 2.0 + disc;
  d.lambda2 = tr / 2.0 - disc;
  return d;
}

std::string Eigen2(const std::complex<double>& l) {
  if (std::abs(l.imag()) < 1e-12) return Num(l.real(), 4);
  return Num(l.real(), 4) + (l.imag() > 0 ? " + " : " - ") + Num(std::abs(l.imag()), 4) + "i";
}

std::vector<double> Speed(const sim::Log& log) {
  const auto& u = log.column("u");
  const auto& v = log.column("v");
  const auto& w = log.column("w");
  std::vector<double> U(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) U[k] = std::sqrt(u[k] * u[k] + v[k] * v[k] + w[k] * w[k]);
  return U;
}

struct VehicleResults {
  double steady_speed = 0.0, balance_speed = 0.0, t95 = 0.0;
  double steady_rpm = std::nan("");  ///< fins only: the propeller speed over the same window
  metrics::TurningCircle turn;
  double fin_moment_ratio = std::nan("");  ///< fins only: mean |N| / formula over the steady turn
  metrics::ZigZag zz20, zz10, vzz;
  /// Depth and heading steps with the torpedo autopilot: through the reference model and unfiltered.
  metrics::StepResponse depth_filtered, depth_raw, heading_filtered, heading_raw;
  double depth_follow = 0.0;    ///< filtered depth step: max |z - z_d| after the step, m
  double heading_follow = 0.0;  ///< filtered heading step: max |psi - psi_d| after the step, rad
};

/// Unwrapped copy of an angle series.
std::vector<double> Unwrap(const std::vector<double>& a) {
  std::vector<double> u(a);
  for (std::size_t k = 1; k < u.size(); ++k) {
    double d = a[k] - a[k - 1];
    while (d > kPi) d -= 2.0 * kPi;
    while (d < -kPi) d += 2.0 * kPi;
    u[k] = u[k - 1] + d;
  }
  return u;
}

const sim::RunResult& Only(const CaseRuns& c) { return c.results.front(); }

}  // namespace

StudyContent RunRemus100Manoeuvres(const StudyContext& ctx) {
  StudyContent out;
  out.paper =
      "REMUS 100 manoeuvring tests on Fossen's model (T. I. Fossen, Python Vehicle Simulator remus100.py, commit "
      "c717e073d7a8; Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed., Wiley 2021, section 8.4.2) "
      "with the speed calibration of B. Allen, W. S. Vorus, T. Prestero (2000), Propulsion system performance "
      "enhancements on REMUS AUVs, OCEANS 2000, doi:10.1109/OCEANS.2000.882209";
  out.summary_md =
      "The standard manoeuvring tests (steady speed at full propulsion, turning circle at full rudder, horizontal "
      "zig-zag full rudder / 20 deg and / 10 deg, vertical zig-zag full stern planes / 10 deg; ITTC 7.5-04-02-01) "
      "on three models of the REMUS 100: the constant-coefficient hull with a generalized force (`remus100`), "
      "Fossen's full hull terms with the same generalized force (`remus100_full`), and the full hull with its "
      "propeller and fins through the allocation (`remus100_fins`, Fossen's reference model). The published "
      "number is the steady speed of 2.5 m/s at 1525 rpm; the other checks compare the simulation with the "
      "models' own equations evaluated independently.";

  const double sw20 = 20.0 * kPi / 180.0, sw10 = 10.0 * kPi / 180.0;
  std::vector<VehicleResults> res;
  std::vector<CurvePoint> curve;
  output::Json derivatives_json = output::Json::Object();  // filled with the tables
  for (const Vehicle& v : Vehicles()) {
    if (ctx.options->progress) *ctx.options->progress << "  " << kStudy << ": " << v.name << "\n";
    const std::vector<std::string> set = {"vehicle=" + v.name};
    VehicleResults r;
    {
      const CaseRuns c = RunCase(ctx, v.name + "_straight", LoadStudyScenario(kStudy, "straight.yaml", set));
      CountRuns(c, &out);
      const sim::Log& log = Only(c).log;
      const std::vector<double> U = Speed(log);
      const auto& t = log.column("t");
      r.steady_speed = MeanOfLast(log, U, kSteadyWindow);
      if (v.fins) r.steady_rpm = MeanOfLast(log, log.column("act.propeller.rpm"), kSteadyWindow);
      r.balance_speed = BalanceSpeed(v);
      r.t95 = std::nan("");
      for (std::size_t k = 0; k < t.size(); ++k) {
        if (U[k] >= 0.95 * r.steady_speed) {
          r.t95 = t[k];
          break;
        }
      }
    }
    if (v.fins) {
      // The curve: the same straight run at smaller surge forces, each ending below n_max.
      for (const double X : kCurveSurge) {
        const std::vector<std::string> sets = {"vehicle=" + v.name, "controllers[0].terms[0].value=" + FormatNumber(X, 17)};
        const CaseRuns c =
            RunCase(ctx, v.name + "_straight_" + FormatNumber(X, 6) + "N", LoadStudyScenario(kStudy, "straight.yaml", sets));
        CountRuns(c, &out);
        const sim::Log& log = Only(c).log;
        CurvePoint p;
        p.surge = X;
        p.rpm = MeanOfLast(log, log.column("act.propeller.rpm"), kSteadyWindow);
        p.speed = MeanOfLast(log, Speed(log), kSteadyWindow);
        p.balance = BalanceSpeedAtRpm(p.rpm / 60.0);
        curve.push_back(p);
      }
    }
    {
      const CaseRuns c = RunCase(ctx, v.name + "_turning", LoadStudyScenario(kStudy, "turning.yaml", set));
      CountRuns(c, &out);
      const sim::Log& log = Only(c).log;
      r.turn = metrics::MeasureTurningCircle(log.column("t"), log.column("x"), log.column("y"), log.column("psi"),
                                             Speed(log), log.column("r"), kTurnExecute, kTurnSteady);
      if (v.fins) {
        const auto& t = log.column("t");
        const auto& u = log.column("u");
        const auto& vv = log.column("v");
        const auto& N = log.column("tau.N");
        double s = 0.0;
        int n = 0;
        for (std::size_t k = 0; k < t.size(); ++k) {
          if (t[k] < t.back() - kTurnSteady) continue;
          const double Urh2 = u[k] * u[k] + vv[k] * vv[k];
          const double formula = kXr * 0.5 * kRho * Urh2 * kFinArea * kClRudder * kDeltaMax;
          s += std::abs(N[k]) / formula;
          ++n;
        }
        r.fin_moment_ratio = s / n;
      }
    }
    auto zigzag = [&](const std::string& file, const std::string& name, std::vector<std::string> sets, double sw) {
      sets.insert(sets.begin(), "vehicle=" + v.name);
      const CaseRuns c = RunCase(ctx, v.name + "_" + name, LoadStudyScenario(kStudy, file, sets));
      CountRuns(c, &out);
      const sim::Log& log = Only(c).log;
      return metrics::MeasureZigZag(log.column("t"), log.column("tel.zigzag.deviation"), log.column("tel.zigzag.sign"),
                                    sw);
    };
    r.zz20 = zigzag("zigzag.yaml", "zigzag20", {}, sw20);
    r.zz10 = zigzag("zigzag.yaml", "zigzag10", {"controllers[0].switch_angle=" + FormatNumber(sw10, 17)}, sw10);
    r.vzz = zigzag("vertical_zigzag.yaml", "vertical_zigzag", {}, sw10);
    auto step = [&](const std::string& kind, bool filtered, double* follow) {
      std::vector<std::string> sets = {"vehicle=" + v.name};
      if (!filtered) sets.push_back("reference.trajectory." + kind + ".omega=" + FormatNumber(kUnfilteredOmega, 17));
      const std::string name = v.name + "_" + kind + "_step" + (filtered ? "" : "_unfiltered");
      const CaseRuns c = RunCase(ctx, name, LoadStudyScenario(kStudy, kind + "_step.yaml", sets));
      CountRuns(c, &out);
      const sim::Log& log = Only(c).log;
      if (follow) *follow = metrics::ColumnMaxAbs(log, kind == "depth" ? "err.z" : "err.psi", metrics::TimeWindow::After(kStepAt));
      if (kind == "depth") {
        return metrics::MeasureStepResponse(log.column("t"), log.column("z"), kStepAt, kDepth0, kDepth1, kDepthBand);
      }
      return metrics::MeasureStepResponse(log.column("t"), Unwrap(log.column("psi")), kStepAt, 0.0, kHeading1,
                                          kHeadingBand);
    };
    r.depth_filtered = step("depth", true, &r.depth_follow);
    r.depth_raw = step("depth", false, nullptr);
    r.heading_filtered = step("heading", true, &r.heading_follow);
    r.heading_raw = step("heading", false, nullptr);
    res.push_back(r);
  }

  // ---- checks ----
  const std::size_t kFins = 2;
  {
    Check c;
    c.name = "steady_speed_at_1525_rpm";
    c.description = "steady speed of remus100_fins at full propulsion (n_max = 1525 rpm), fins at zero, mean over the last 20 s";
    c.paper_value = kPublishedSpeed;
    c.paper_text = "2.5 m/s at 1525 rpm (Allen et al. 2000, the calibration point of PVS remus100.py)";
    c.ours = res[kFins].steady_speed;
    c.unit = "m/s";
    c.tolerance = "|ours - 2.5| <= 0.125 m/s (5 %)";
    c.pass = std::abs(c.ours - kPublishedSpeed) <= kSpeedTolerance;
    c.note = "the thrust falls with the advance ratio (linearized K_T(J)); the hull drag is 1/2 rho S CD_0 U^2 plus the faded D11";
    out.checks.push_back(c);
  }
  {
    double worst = 0.0;
    std::ostringstream note;
    for (std::size_t i = 0; i < res.size(); ++i) {
      const double dev = 100.0 * std::abs(res[i].steady_speed - res[i].balance_speed) / res[i].balance_speed;
      worst = std::max(worst, dev);
      note << Vehicles()[i].name << ": simulated " << Num(res[i].steady_speed, 5) << ", balance " << Num(res[i].balance_speed, 5)
           << " m/s; ";
    }
    Check c;
    c.name = "steady_speed_matches_force_balance";
    c.description =
        "largest relative difference, over the three models, between the simulated steady speed and the root of the "
        "surge balance thrust(U) = drag(U) computed from the published formulas";
    c.paper_text = "the models' own equations (PVS remus100.py), evaluated independently of the simulator";
    c.ours = worst;
    c.unit = "%";
    c.tolerance = "<= 0.2 %";
    c.pass = worst <= kBalanceTolerance;
    c.note = note.str();
    out.checks.push_back(c);
  }
  {
    double worst = 0.0;
    bool below = true;
    std::ostringstream note;
    for (const CurvePoint& p : curve) {
      worst = std::max(worst, 100.0 * std::abs(p.speed - p.balance) / p.balance);
      below = below && p.rpm <= 60.0 * kNmax - kRpmBelowLimit;
      note << Num(p.rpm, 5) << " rpm: " << Num(p.speed, 5) << " (balance " << Num(p.balance, 5) << ") m/s; ";
    }
    Check c;
    c.name = "speed_against_rpm_matches_force_balance";
    c.description =
        "remus100_fins at surge commands of 8, 16, 24, 32 N (propeller below n_max), fins at zero: largest relative "
        "difference between the simulated steady speed and the root of the surge balance at the measured steady rpm, "
        "computed from the published formulas";
    c.paper_text = "PVS remus100.py: thrust (1 - t) rho D^4 K_T(J) |n| n, K_T linear in J = (1 - w) U / (n D); hull "
                   "drag 1/2 rho S CD_0 U^2 + D11 exp(-3 U) U";
    c.ours = worst;
    c.unit = "%";
    c.tolerance = "<= 0.2 % at every point, every point at least 1 rpm below n_max = 1525 rpm";
    c.pass = below && worst <= kRpmBalanceTolerance;
    c.note = note.str() + (below ? "" : "a point reached n_max (the check needs the propeller below its limit)");
    out.checks.push_back(c);
  }
  {
    Check c;
    c.name = "fin_moment_follows_speed_squared";
    c.description =
        "remus100_fins in the steady turn at full rudder: mean of |N| / (|x_r| 1/2 rho U_rh^2 A_r CL_delta_r delta_max) "
        "with U_rh^2 = u^2 + v^2 from the log";
    c.paper_text = "PVS rudder force Y_r = -1/2 rho U_rh^2 A_r CL_delta_r delta_r, N = x_r Y_r, |delta_r| <= 15 deg";
    c.ours = 100.0 * std::abs(res[kFins].fin_moment_ratio - 1.0);
    c.unit = "% off";
    c.tolerance = "<= 1 %";
    c.pass = c.ours <= kMomentTolerance;
    c.note = "the generalized-force models keep the 2.5 m/s moment (4.466 N m) at every speed";
    out.checks.push_back(c);
  }

  {
    // The reference model should not make the autopilot overshoot more than the bare step.
    auto filter_check = [&](const std::string& kind, double scale, const char* unit) {
      double worst = -std::numeric_limits<double>::infinity();
      std::ostringstream note;
      for (std::size_t i = 0; i < res.size(); ++i) {
        const auto& f = kind == "depth" ? res[i].depth_filtered : res[i].heading_filtered;
        const auto& u = kind == "depth" ? res[i].depth_raw : res[i].heading_raw;
        worst = std::max(worst, (f.overshoot - u.overshoot) * scale);
        note << Vehicles()[i].name << ": " << Num(f.overshoot * scale, 3) << " filtered, " << Num(u.overshoot * scale, 3)
             << " unfiltered; ";
      }
      Check c;
      c.name = kind + "_step_filter_reduces_overshoot";
      c.description = "torpedo autopilot, " + std::string(kind == "depth" ? "depth step 10 -> 20 m" : "heading step 0 -> 90 deg") +
                      " at 1.5 m/s: largest, over the three models, of (overshoot through the reference model - overshoot "
                      "of the unfiltered step)";
      c.paper_text = "expectation (issue 11): the third-order reference model (Fossen 2021, section 12.1.1) smooths the "
                     "set point so the autopilot overshoots less than when it steps straight in";
      c.ours = worst;
      c.unit = unit;
      c.tolerance = "<= 0 (no model overshoots more with the filter)";
      c.pass = worst <= 0.0;
      c.note = note.str();
      out.checks.push_back(c);
    };
    filter_check("depth", 1.0, "m");
    filter_check("heading", 180.0 / kPi, "deg");
    Check c;
    c.name = "unfiltered_heading_step_slower_on_fins";
    c.description =
        "unfiltered heading step 0 -> 90 deg at 1.5 m/s: rise time (10 -> 90 %) of remus100_fins over that of "
        "remus100_full (same hull, generalized force)";
    c.paper_text =
        "prediction: the rudder pair's largest yaw moment goes with U^2, (1.5/2.5)^2 4.466 = 1.61 N m at 1.5 m/s, "
        "while the generalized force keeps its constant 4.466 N m limit; the autopilot asks kp_psi pi/2 = 7.5 N m";
    c.ours = res[kFins].heading_raw.rise_time / res[1].heading_raw.rise_time;
    c.unit = "ratio";
    c.tolerance = "> 1 (the fins turn onto the new heading more slowly)";
    c.pass = c.ours > 1.0;
    c.note = "rise times " + Num(res[kFins].heading_raw.rise_time, 4) + " s (fins), " + Num(res[1].heading_raw.rise_time, 4) +
             " s (remus100_full)";
    out.checks.push_back(c);
  }

  // ---- tables ----
  std::ostringstream body;
  body << "## Results\n\n";
  output::TextTable t({"measure", Vehicles()[0].name, Vehicles()[1].name, Vehicles()[2].name});
  auto row = [&](const std::string& what, auto get, int digits = 4) {
    std::vector<std::string> cells = {what};
    for (const auto& r : res) cells.push_back(Num(get(r), digits));
    t.AddRow(cells);
  };
  row("steady speed, m/s", [](const VehicleResults& r) { return r.steady_speed; }, 5);
  row("surge-balance root, m/s", [](const VehicleResults& r) { return r.balance_speed; }, 5);
  row("time to 95 % of it from rest, s", [](const VehicleResults& r) { return r.t95; });
  row("turn: approach speed, m/s", [](const VehicleResults& r) { return r.turn.approach_speed; });
  row("turn: advance, m", [](const VehicleResults& r) { return r.turn.advance; });
  row("turn: transfer, m", [](const VehicleResults& r) { return r.turn.transfer; });
  row("turn: tactical diameter, m", [](const VehicleResults& r) { return r.turn.tactical_diameter; });
  row("turn: steady radius, m", [](const VehicleResults& r) { return r.turn.steady_radius; });
  row("turn: steady yaw rate, deg/s", [](const VehicleResults& r) { return r.turn.steady_yaw_rate * 180.0 / kPi; });
  row("turn: speed loss, %", [](const VehicleResults& r) { return 100.0 * r.turn.speed_loss; });
  row("zig-zag full/20: 1st overshoot, deg", [](const VehicleResults& r) { return r.zz20.first_overshoot * 180.0 / kPi; });
  row("zig-zag full/20: 2nd overshoot, deg", [](const VehicleResults& r) { return r.zz20.second_overshoot * 180.0 / kPi; });
  row("zig-zag full/20: period, s", [](const VehicleResults& r) { return r.zz20.period; });
  row("zig-zag full/20: time to 1st switch, s", [](const VehicleResults& r) { return r.zz20.time_to_first_switch; });
  row("zig-zag full/10: 1st overshoot, deg", [](const VehicleResults& r) { return r.zz10.first_overshoot * 180.0 / kPi; });
  row("zig-zag full/10: 2nd overshoot, deg", [](const VehicleResults& r) { return r.zz10.second_overshoot * 180.0 / kPi; });
  row("zig-zag full/10: period, s", [](const VehicleResults& r) { return r.zz10.period; });
  row("vertical zig-zag full/10: 1st overshoot, deg", [](const VehicleResults& r) { return r.vzz.first_overshoot * 180.0 / kPi; });
  row("vertical zig-zag full/10: 2nd overshoot, deg", [](const VehicleResults& r) { return r.vzz.second_overshoot * 180.0 / kPi; });
  row("vertical zig-zag full/10: period, s", [](const VehicleResults& r) { return r.vzz.period; });
  const double rad2deg = 180.0 / kPi;
  row("depth step 10->20 m, filtered: rise time, s", [](const VehicleResults& r) { return r.depth_filtered.rise_time; });
  row("depth step, filtered: overshoot, m", [](const VehicleResults& r) { return r.depth_filtered.overshoot; });
  row("depth step, filtered: settling (0.2 m), s", [](const VehicleResults& r) { return r.depth_filtered.settling_time; });
  row("depth step, filtered: max |z - z_d|, m", [](const VehicleResults& r) { return r.depth_follow; });
  row("depth step unfiltered: rise time, s", [](const VehicleResults& r) { return r.depth_raw.rise_time; });
  row("depth step unfiltered: overshoot, m", [](const VehicleResults& r) { return r.depth_raw.overshoot; });
  row("depth step unfiltered: settling (0.2 m), s", [](const VehicleResults& r) { return r.depth_raw.settling_time; });
  row("heading step 0->90 deg, filtered: rise time, s", [](const VehicleResults& r) { return r.heading_filtered.rise_time; });
  row("heading step, filtered: overshoot, deg", [&](const VehicleResults& r) { return r.heading_filtered.overshoot * rad2deg; });
  row("heading step, filtered: settling (2 deg), s", [](const VehicleResults& r) { return r.heading_filtered.settling_time; });
  row("heading step, filtered: max |psi - psi_d|, deg", [&](const VehicleResults& r) { return r.heading_follow * rad2deg; });
  row("heading step unfiltered: rise time, s", [](const VehicleResults& r) { return r.heading_raw.rise_time; });
  row("heading step unfiltered: overshoot, deg", [&](const VehicleResults& r) { return r.heading_raw.overshoot * rad2deg; });
  row("heading step unfiltered: settling (2 deg), s", [](const VehicleResults& r) { return r.heading_raw.settling_time; });
  body << t.Markdown() << "\n";
  {
    // The full-propulsion point closes the curve at n_max.
    output::TextTable ct({"surge command, N", "steady rpm", "steady speed, m/s", "balance root, m/s",
                          "speed per 1000 rpm, m/s", "advance ratio J = (1 - w) U / (n D)"});
    std::vector<CurvePoint> all = curve;
    CurvePoint full;
    full.surge = std::nan("");
    full.speed = res[kFins].steady_speed;
    full.balance = res[kFins].balance_speed;
    full.rpm = res[kFins].steady_rpm;
    all.push_back(full);
    for (const CurvePoint& p : all) {
      const double n = p.rpm / 60.0;
      ct.AddRow({std::isfinite(p.surge) ? Num(p.surge, 3) : "full propulsion", Num(p.rpm, 5), Num(p.speed, 5),
                 Num(p.balance, 5), Num(1000.0 * p.speed / p.rpm, 4), Num(kWake * p.speed / (n * kDp), 4)});
    }
    body << "### Steady speed against propeller rpm (remus100_fins)\n\n"
         << "The open-loop surge force is allocated to the propeller speed; the rpm and the speed are the means over "
            "the last 20 s of a 150 s run from rest (the last row is the full-propulsion run of the first table).\n\n"
         << ct.Markdown() << "\n";
  }
  {
    // Linearized hull derivatives at 2.5 m/s against Prestero's published coefficients.
    constexpr double kU = 2.5;
    struct Col {
      std::string label;
      Derivatives d;
    };
    std::vector<Col> cols;
    for (const char* name : {"remus100", "remus100_full", "remus100_prestero"}) {
      cols.push_back({name, HullDerivatives(scenario::LoadVehicle(name).params, kU)});
    }
    // Prestero (2001) Table B.1 (vehicles/remus100_prestero.yaml): Y_uv, Y_ur, N_uv, N_ur, Z_uw,
    // Z_uq, M_uw, M_uq times U.
    Derivatives pub;
    pub.Yv = -28.6 * kU, pub.Yr = 5.22 * kU, pub.Nv = -24.0 * kU, pub.Nr = -2.00 * kU;
    pub.Zw = -28.6 * kU, pub.Zq = -5.22 * kU, pub.Mw = 24.0 * kU, pub.Mq = -2.00 * kU;
    std::vector<std::string> header = {"derivative at U = 2.5 m/s"};
    for (const auto& c : cols) header.push_back(c.label);
    header.push_back("Prestero (2001) coefficient x U");
    output::TextTable dt(header);
    auto drow = [&](const std::string& what, double Derivatives::*f) {
      std::vector<std::string> cells = {what};
      for (const auto& c : cols) cells.push_back(Num(c.d.*f + 0.0, 4));  // + 0.0: no "-0"
      cells.push_back(Num(pub.*f, 4));
      dt.AddRow(cells);
    };
    drow("Y_v, N s/m", &Derivatives::Yv);
    drow("Y_r, N s/rad", &Derivatives::Yr);
    drow("N_v, N s", &Derivatives::Nv);
    drow("N_r, N m s/rad", &Derivatives::Nr);
    drow("Z_w, N s/m", &Derivatives::Zw);
    drow("Z_q, N s/rad", &Derivatives::Zq);
    drow("M_w, N s", &Derivatives::Mw);
    drow("M_q, N m s/rad", &Derivatives::Mq);
    std::vector<std::string> e1 = {"sway-yaw eigenvalues (fins at zero), 1/s"};
    for (const auto& c : cols) e1.push_back(Eigen2(c.d.lambda1) + ", " + Eigen2(c.d.lambda2));
    e1.push_back("");
    dt.AddRow(e1);
    for (const auto& c : cols) {
      output::Json x = output::Json::Object();
      x.Set("Y_v", c.d.Yv + 0.0), x.Set("Y_r", c.d.Yr + 0.0), x.Set("N_v", c.d.Nv + 0.0), x.Set("N_r", c.d.Nr + 0.0);
      x.Set("Z_w", c.d.Zw + 0.0), x.Set("Z_q", c.d.Zq + 0.0), x.Set("M_w", c.d.Mw + 0.0), x.Set("M_q", c.d.Mq + 0.0);
      x.Set("sway_yaw_eigenvalue_real_parts",
            output::Json::Array(std::vector<double>{c.d.lambda1.real(), c.d.lambda2.real()}));
      derivatives_json.Set(c.label, x);
    }
    body << "### Linearized hull derivatives (model::HydrodynamicDerivatives)\n\n"
         << "At straight flight, 2.5 m/s: the slopes of the added-mass Coriolis, damping and hull force in v, r, w, q "
            "(rigid-body terms excluded, as in coefficient tables). remus100_fins has the hull of remus100_full; its "
            "fins in PVS's form (inflow none) see the deflection only, not the flow angle, so they add no slope. The "
            "eigenvalues are those of the linear sway-yaw motion M [v r]' = (H - dC_RB/dnu) [v r]'; a positive one "
            "means the hull alone is directionally unstable (docs/vehicle_model.md, \"Stability derivatives\").\n\n"
         << dt.Markdown() << "\n";
  }
  body << "Definitions: docs/metrics.md, \"Manoeuvring tests\". Full rudder is 15 deg on remus100_fins and the "
          "constant 4.466 N m yaw moment (the 15 deg moment at 2.5 m/s) on the generalized-force models; full stern "
          "planes 15 deg and 6.252 N m.\n";
  out.body_md = body.str();

  output::Json d = output::Json::Object();
  for (std::size_t i = 0; i < res.size(); ++i) {
    const VehicleResults& r = res[i];
    output::Json j = output::Json::Object();
    j.Set("steady_speed", r.steady_speed);
    j.Set("balance_speed", r.balance_speed);
    j.Set("t95", r.t95);
    j.Set("advance", r.turn.advance);
    j.Set("transfer", r.turn.transfer);
    j.Set("tactical_diameter", r.turn.tactical_diameter);
    j.Set("steady_radius", r.turn.steady_radius);
    j.Set("speed_loss", r.turn.speed_loss);
    const double deg = 180.0 / kPi;
    j.Set("zigzag20_overshoots_deg", output::Json::Array(std::vector<double>{r.zz20.first_overshoot * deg, r.zz20.second_overshoot * deg}));
    j.Set("zigzag10_overshoots_deg", output::Json::Array(std::vector<double>{r.zz10.first_overshoot * deg, r.zz10.second_overshoot * deg}));
    j.Set("vertical_zigzag_overshoots_deg", output::Json::Array(std::vector<double>{r.vzz.first_overshoot * deg, r.vzz.second_overshoot * deg}));
    if (std::isfinite(r.fin_moment_ratio)) j.Set("fin_moment_ratio", r.fin_moment_ratio);
    auto step_json = [&](const metrics::StepResponse& s, double scale) {
      output::Json x = output::Json::Object();
      x.Set("rise_time", s.rise_time);
      x.Set("overshoot", s.overshoot * scale);
      x.Set("settling_time", s.settling_time);
      x.Set("final_error", s.final_error * scale);
      return x;
    };
    j.Set("depth_step_filtered", step_json(r.depth_filtered, 1.0));
    j.Set("depth_step_unfiltered", step_json(r.depth_raw, 1.0));
    j.Set("heading_step_filtered_deg", step_json(r.heading_filtered, deg));
    j.Set("heading_step_unfiltered_deg", step_json(r.heading_raw, deg));
    d.Set(Vehicles()[i].name, j);
  }
  output::Json cj = output::Json::Array();
  for (const CurvePoint& p : curve) {
    output::Json x = output::Json::Object();
    x.Set("surge_command", p.surge);
    x.Set("rpm", p.rpm);
    x.Set("speed", p.speed);
    x.Set("balance_speed", p.balance);
    cj.Push(x);
  }
  d.Set("speed_against_rpm", cj);
  d.Set("hull_derivatives_at_2.5_mps", derivatives_json);
  out.details = d;
  return out;
}

}  // namespace uvtrack::study::internal
