// Manoeuvring-test measures (manoeuvres.hpp, docs/metrics.md "Manoeuvring tests").
#include "uvtrack/metrics/manoeuvres.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "uvtrack/common/error.hpp"

namespace uvtrack::metrics {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Linear interpolation of y at the crossing of level by x between samples k-1 and k.
double At(const std::vector<double>& x, const std::vector<double>& y, std::size_t k, double level) {
  const double x0 = x[k - 1], x1 = x[k];
  const double f = x1 == x0 ? 1.0 : (level - x0) / (x1 - x0);
  return y[k - 1] + f * (y[k] - y[k - 1]);
}

}  // namespace

TurningCircle MeasureTurningCircle(const std::vector<double>& t, const std::vector<double>& north,
                                   const std::vector<double>& east, const std::vector<double>& psi,
                                   const std::vector<double>& speed, const std::vector<double>& yaw_rate,
                                   double t_exec, double steady_time) {
  const std::size_t n = t.size();
  if (north.size() != n || east.size() != n || psi.size() != n || speed.size() != n || yaw_rate.size() != n) {
    throw Error("turning circle: the series have different lengths");
  }
  if (n < 2 || !(t_exec >= t.front() && t_exec < t.back())) {
    throw Error("turning circle: the execute time is outside the run");
  }
  std::size_t k0 = 0;
  while (k0 + 1 < n && t[k0] < t_exec) ++k0;
  // Unwrapped heading change from the execute point.
  std::vector<double> dpsi(n, 0.0);
  double acc = 0.0;
  for (std::size_t k = k0 + 1; k < n; ++k) {
    double d = psi[k] - psi[k - 1];
    d = std::remainder(d, 2.0 * kPi);
    acc += d;
    dpsi[k] = acc;
  }
  double side = 0.0;
  for (std::size_t k = k0; k < n && side == 0.0; ++k) {
    if (std::abs(dpsi[k]) > 1e-3) side = dpsi[k] > 0.0 ? 1.0 : -1.0;
  }
  if (side == 0.0) side = 1.0;
  const double c = std::cos(psi[k0]), s = std::sin(psi[k0]);
  std::vector<double> along(n), across(n), turned(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double dn = north[k] - north[k0], de = east[k] - east[k0];
    along[k] = c * dn + s * de;
    across[k] = side * (-s * dn + c * de);  // starboard of the approach course for side = +1
    turned[k] = side * dpsi[k];
  }
  TurningCircle r;
  for (std::size_t k = k0 + 1; k < n; ++k) {
    if (!r.reached_90 && turned[k] >= kPi / 2 && turned[k - 1] < kPi / 2) {
      r.reached_90 = true;
      r.advance = At(turned, along, k, kPi / 2);
      r.transfer = At(turned, across, k, kPi / 2);
    }
    if (!r.reached_180 && turned[k] >= kPi && turned[k - 1] < kPi) {
      r.reached_180 = true;
      r.tactical_diameter = At(turned, across, k, kPi);
    }
  }
  if (!r.reached_90) r.advance = r.transfer = kNaN;
  if (!r.reached_180) r.tactical_diameter = kNaN;
  r.approach_speed = speed[k0];
  double su = 0.0, sr = 0.0, sradius = 0.0;
  int m = 0;
  for (std::size_t k = k0; k < n; ++k) {
    if (t[k] < t.back() - steady_time) continue;
    su += speed[k];
    sr += yaw_rate[k];
    sradius += std::abs(yaw_rate[k]) > 0.0 ? speed[k] / std::abs(yaw_rate[k]) : kNaN;
    ++m;
  }
  r.steady_speed = m > 0 ? su / m : kNaN;
  r.steady_yaw_rate = m > 0 ? sr / m : kNaN;
  r.steady_radius = m > 0 ? sradius / m : kNaN;
  r.speed_loss = r.approach_speed > 0.0 ? 1.0 - r.steady_speed / r.approach_speed : kNaN;
  return r;
}

ZigZag MeasureZigZag(const std::vector<double>& t, const std::vector<double>& deviation,
                     const std::vector<double>& sign, double switch_angle) {
  const std::size_t n = t.size();
  if (deviation.size() != n || sign.size() != n) throw Error("zig-zag: the series have different lengths");
  ZigZag z;
  z.first_overshoot = z.second_overshoot = z.period = z.time_to_first_switch = kNaN;
  std::vector<std::size_t> rev;
  double t_exec = kNaN;
  for (std::size_t k = 1; k < n; ++k) {
    if (std::isnan(t_exec) && sign[k] != 0.0) t_exec = t[k];
    if (sign[k - 1] != 0.0 && sign[k] != 0.0 && sign[k] != sign[k - 1]) rev.push_back(k);
  }
  z.reversals = static_cast<int>(rev.size());
  if (!rev.empty() && !std::isnan(t_exec)) z.time_to_first_switch = t[rev[0]] - t_exec;
  // Overshoot after reversal j: the extreme deviation (in the direction it was moving) between
  // reversal j and reversal j+1 (or the end), beyond the switch angle.
  auto overshoot = [&](std::size_t j) {
    const std::size_t a = rev[j], b = j + 1 < rev.size() ? rev[j + 1] : n;
    const double dir = sign[a - 1];  // the command before the reversal drove the angle this way
    double extreme = dir * deviation[a];
    for (std::size_t k = a; k < b; ++k) extreme = std::max(extreme, dir * deviation[k]);
    return extreme - switch_angle;
  };
  if (rev.size() >= 2) z.first_overshoot = overshoot(0);
  if (rev.size() >= 3) {
    z.second_overshoot = overshoot(1);
    z.period = t[rev[2]] - t[rev[0]];
  }
  return z;
}

StepResponse MeasureStepResponse(const std::vector<double>& t, const std::vector<double>& y, double t_step, double y0,
                                 double y1, double band) {
  if (t.size() != y.size() || t.size() < 2) throw Error("MeasureStepResponse: t and y must have the same length (>= 2)");
  if (!(t_step >= t.front() && t_step <= t.back())) throw Error("MeasureStepResponse: t_step is outside the series");
  if (!(y1 != y0)) throw Error("MeasureStepResponse: the step must change the set point (y0 != y1)");
  if (!(band > 0.0)) throw Error("MeasureStepResponse: band must be > 0");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double A = y1 - y0;
  StepResponse r;
  auto x = [&](std::size_t k) { return (y[k] - y0) / A; };
  // First crossing of level `lv` after t_step, interpolated.
  auto crossing = [&](double lv) {
    for (std::size_t k = 1; k < t.size(); ++k) {
      if (t[k] < t_step) continue;
      if (x(k) >= lv) {
        const double xa = x(k - 1), xb = x(k);
        if (t[k - 1] < t_step || xa >= lv || xb == xa) return t[k];
        return t[k - 1] + (lv - xa) / (xb - xa) * (t[k] - t[k - 1]);
      }
    }
    return nan;
  };
  const double t10 = crossing(0.1), t90 = crossing(0.9);
  r.rise_time = t90 - t10;  // NaN when either is missing
  double peak = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= t_step) peak = std::max(peak, x(k));
  }
  r.overshoot = std::max(0.0, peak - 1.0) * std::abs(A);
  r.final_error = y1 - y.back();
  if (std::abs(y.back() - y1) > band) {
    r.settling_time = nan;
  } else {
    r.settling_time = 0.0;
    for (std::size_t k = t.size() - 1; k > 0; --k) {
      if (t[k - 1] < t_step) break;
      if (std::abs(y[k - 1] - y1) > band) {
        // Interpolate where |y - y1| enters the band between samples k-1 (outside) and k (inside).
        const double ea = std::abs(y[k - 1] - y1), eb = std::abs(y[k] - y1);
        const double f = ea == eb ? 1.0 : (ea - band) / (ea - eb);
        r.settling_time = t[k - 1] + f * (t[k] - t[k - 1]) - t_step;
        break;
      }
    }
  }
  return r;
}

}  // namespace uvtrack::metrics
