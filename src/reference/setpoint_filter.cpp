#include "uvtrack/reference/setpoint_filter.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/math/rotations.hpp"

namespace uvtrack::reference {
namespace {

// Integrated state: per channel (depth, heading, speed) x, v, a; then north, east.
constexpr int kChannels = 3;
constexpr int kN = 3 * kChannels + 2;
using State = std::array<double, kN>;

void CheckChannel(const SetpointChannel& c, const std::string& key) {
  if (!(c.omega > 0.0) || !std::isfinite(c.omega)) throw Error::ForKey(key + ".omega", "omega must be finite and > 0 rad/s");
  if (!(c.zeta > 0.0) || !std::isfinite(c.zeta)) throw Error::ForKey(key + ".zeta", "zeta must be finite and > 0");
  if (c.max_rate && !(*c.max_rate > 0.0)) throw Error::ForKey(key + ".max_rate", "max_rate must be > 0");
  if (c.max_accel && !(*c.max_accel > 0.0)) throw Error::ForKey(key + ".max_accel", "max_accel must be > 0");
}

struct Model {
  std::array<const SetpointChannel*, kChannels> ch{};

  /// v' of channel c (a, or 0 while v sits at its limit and a pushes outwards), F3.
  double RateOfV(int c, const State& X) const {
    const double v = X[3 * c + 1], a = X[3 * c + 2];
    const auto& lim = ch[static_cast<std::size_t>(c)]->max_rate;
    if (lim && std::abs(v) >= *lim && a * v > 0.0) return 0.0;
    return a;
  }
  /// The derivative of v' of channel c given the right-hand side d: the jerk, or 0 while v is
  /// held at its limit (v' = 0 there).
  double RateOfA(int c, const State& X, const State& d) const {
    if (d[3 * c + 1] == 0.0 && X[3 * c + 2] != 0.0) return 0.0;
    return d[3 * c + 2];
  }
  /// Right-hand side F2-F4 for the set points r (depth, heading, speed).
  State Derivative(const State& X, const std::array<double, kChannels>& r) const {
    State d{};
    for (int c = 0; c < kChannels; ++c) {
      const SetpointChannel& p = *ch[static_cast<std::size_t>(c)];
      const double x = X[3 * c], v = X[3 * c + 1], a = X[3 * c + 2];
      const double e = c == 1 ? math::WrapAngle(r[1] - x) : r[static_cast<std::size_t>(c)] - x;
      const double w = p.omega, k = 2.0 * p.zeta + 1.0;
      double j = w * w * w * e - k * w * w * v - k * w * a;
      if (p.max_accel && std::abs(a) >= *p.max_accel && j * a > 0.0) j = 0.0;
      d[3 * c] = v;
      d[3 * c + 1] = RateOfV(c, X);
      d[3 * c + 2] = j;
    }
    const double psi = X[3], U = X[6];
    d[9] = U * std::cos(psi);
    d[10] = U * std::sin(psi);
    return d;
  }
  void Clamp(State* X) const {
    for (int c = 0; c < kChannels; ++c) {
      const SetpointChannel& p = *ch[static_cast<std::size_t>(c)];
      if (p.max_rate) X->at(3 * c + 1) = std::clamp(X->at(3 * c + 1), -*p.max_rate, *p.max_rate);
      if (p.max_accel) X->at(3 * c + 2) = std::clamp(X->at(3 * c + 2), -*p.max_accel, *p.max_accel);
    }
  }
};

State Axpy(const State& x, double h, const State& d) {
  State y;
  for (int i = 0; i < kN; ++i) y[i] = x[i] + h * d[i];
  return y;
}

}  // namespace

SetpointFilter::SetpointFilter(SetpointFilterParams params) : params_(std::move(params)) {
  const SetpointFilterParams& p = params_;
  if (!std::isfinite(p.north)) throw Error::ForKey("north", "north must be finite (m)");
  if (!std::isfinite(p.east)) throw Error::ForKey("east", "east must be finite (m)");
  if (!(p.duration > 0.0) || !std::isfinite(p.duration)) throw Error::ForKey("duration", "duration must be finite and > 0 s");
  if (!(p.dt > 0.0 && p.dt <= 0.05)) throw Error::ForKey("dt", "dt must be in (0, 0.05] s");
  CheckChannel(p.depth, "depth");
  CheckChannel(p.heading, "heading");
  CheckChannel(p.speed, "speed");
  if (p.setpoints.empty()) throw Error::ForKey("setpoints", "setpoints must hold at least one set point");
  for (std::size_t i = 0; i < p.setpoints.size(); ++i) {
    const Setpoint& s = p.setpoints[i];
    const std::string key = "setpoints[" + std::to_string(i) + "]";
    if (i == 0 && s.time != 0.0) throw Error::ForKey(key + ".time", "the first set point must be at time 0");
    if (i > 0 && !(s.time > p.setpoints[i - 1].time)) {
      throw Error::ForKey(key + ".time", "set-point times must increase strictly");
    }
    if (!std::isfinite(s.time)) throw Error::ForKey(key + ".time", "time must be finite (s)");
    if (i == 0 && !s.depth) throw Error::ForKey(key + ".depth", "the first set point needs a depth");
    if (i == 0 && !s.heading) throw Error::ForKey(key + ".heading", "the first set point needs a heading");
    if (s.depth && !std::isfinite(*s.depth)) throw Error::ForKey(key + ".depth", "depth must be finite (m)");
    if (s.heading && !std::isfinite(*s.heading)) throw Error::ForKey(key + ".heading", "heading must be finite (rad)");
    if (s.speed && !std::isfinite(*s.speed)) throw Error::ForKey(key + ".speed", "speed must be finite (m/s)");
  }
  Model m;
  m.ch = {&p.depth, &p.heading, &p.speed};
  // Set points as held values per segment.
  std::vector<std::array<double, kChannels>> r(p.setpoints.size());
  for (std::size_t i = 0; i < p.setpoints.size(); ++i) {
    const Setpoint& s = p.setpoints[i];
    const std::array<double, kChannels> prev = i == 0 ? std::array<double, kChannels>{0.0, 0.0, 0.0} : r[i - 1];
    r[i] = {s.depth.value_or(prev[0]), s.heading.value_or(prev[1]), s.speed.value_or(prev[2])};
  }
  State X{};
  X[0] = r[0][0];
  X[3] = r[0][1];
  X[6] = r[0][2];
  X[9] = p.north;
  X[10] = p.east;
  m.Clamp(&X);
  // Node data: value and derivatives 1..3 of each signal; the third derivative (jerk) jumps at a
  // set-point time, so a node stores it under the set point before (left) and after (right).
  const auto derivs = [&](const State& S, const std::array<double, kChannels>& rr) {
    const State d = m.Derivative(S, rr);
    std::array<std::array<double, 4>, kNumSignals> n{};
    n[kDepth] = {S[0], S[1], d[1], m.RateOfA(0, S, d)};
    n[kHeading] = {S[3], S[4], d[4], m.RateOfA(1, S, d)};
    n[kSpeed] = {S[6], S[7], d[7], m.RateOfA(2, S, d)};
    // n' = U cos psi, e' = U sin psi and their derivatives (U1 = v and U2 = a_eff of the speed
    // channel, p1 = v and p2 = a_eff of the heading channel).
    const double psi = S[3], p1 = S[4], p2 = d[4], U = S[6], U1 = S[7], U2 = d[7];
    const double c = std::cos(psi), sn = std::sin(psi);
    n[kNorth] = {S[9], U * c, U1 * c - U * sn * p1, U2 * c - 2.0 * U1 * sn * p1 - U * c * p1 * p1 - U * sn * p2};
    n[kEast] = {S[10], U * sn, U1 * sn + U * c * p1, U2 * sn + 2.0 * U1 * c * p1 - U * sn * p1 * p1 + U * c * p2};
    return n;
  };
  const auto store = [&](double t, const State& S, const std::array<double, kChannels>& left,
                         const std::array<double, kChannels>& right) {
    const auto l = derivs(S, left);
    const auto r = derivs(S, right);
    std::array<std::array<double, 5>, kNumSignals> n{};
    for (std::size_t k = 0; k < kNumSignals; ++k) n[k] = {r[k][0], r[k][1], r[k][2], l[k][3], r[k][3]};
    t_.push_back(t);
    node_.push_back(n);
  };
  std::size_t seg = 0;
  double t = 0.0;
  store(t, X, r[0], r[0]);
  while (t < p.duration - 1e-12) {
    while (seg + 1 < p.setpoints.size() && p.setpoints[seg + 1].time <= t + 1e-12) ++seg;
    double t_next = std::min(p.duration, (std::floor(t / p.dt + 1e-9) + 1.0) * p.dt);
    if (seg + 1 < p.setpoints.size()) t_next = std::min(t_next, p.setpoints[seg + 1].time);
    if (t_next - t < 1e-9) t_next = std::min(p.duration, t_next + p.dt);
    const double h = t_next - t;
    const auto& rr = r[seg];
    const State k1 = m.Derivative(X, rr);
    const State k2 = m.Derivative(Axpy(X, 0.5 * h, k1), rr);
    const State k3 = m.Derivative(Axpy(X, 0.5 * h, k2), rr);
    const State k4 = m.Derivative(Axpy(X, h, k3), rr);
    for (int i = 0; i < kN; ++i) X[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    m.Clamp(&X);
    for (double v : X) {
      if (!std::isfinite(v)) throw Error::ForKey("setpoints", "the filter state became non-finite");
    }
    t = t_next;
    std::size_t seg_at = seg;
    while (seg_at + 1 < p.setpoints.size() && p.setpoints[seg_at + 1].time <= t + 1e-12) ++seg_at;
    store(t, X, r[seg], r[seg_at]);
  }
}

std::array<double, 4> SetpointFilter::SignalAt(int sig, double t) const {
  const std::size_t n = t_.size();
  std::array<double, 4> out{};
  const auto& first = node_.front()[static_cast<std::size_t>(sig)];
  const auto& last = node_.back()[static_cast<std::size_t>(sig)];
  if (t <= 0.0) {
    out = {first[0] + first[1] * t, first[1], 0.0, 0.0};
    return out;
  }
  if (t >= t_.back()) {
    const double dt = t - t_.back();
    out = {last[0] + last[1] * dt, last[1], 0.0, 0.0};
    return out;
  }
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin());
  const std::size_t i = std::min(k, n - 1) - 1;
  const double t0 = t_[i], h = t_[i + 1] - t0;
  const auto& a = node_[i][static_cast<std::size_t>(sig)];
  const auto& b = node_[i + 1][static_cast<std::size_t>(sig)];
  // Septic Hermite in s = (t - t0) / h through value and derivatives 1..3 at both nodes (the
  // jerk of node i after it, of node i + 1 before it): c0..c3 from the start, c4..c7 from the end.
  const double h2 = h * h, h3 = h2 * h;
  const double c0 = a[0], c1 = h * a[1], c2 = 0.5 * h2 * a[2], c3 = h3 * a[4] / 6.0;
  const double P = b[0] - (c0 + c1 + c2 + c3);
  const double V = h * b[1] - (c1 + 2.0 * c2 + 3.0 * c3);
  const double A = h2 * b[2] - (2.0 * c2 + 6.0 * c3);
  const double J = h3 * b[3] - 6.0 * c3;
  const double c4 = 35.0 * P - 15.0 * V + 2.5 * A - J / 6.0;
  const double c5 = -84.0 * P + 39.0 * V - 7.0 * A + 0.5 * J;
  const double c6 = 70.0 * P - 34.0 * V + 6.5 * A - 0.5 * J;
  const double c7 = -20.0 * P + 10.0 * V - 2.0 * A + J / 6.0;
  const double s = (t - t0) / h;
  const double f = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * (c5 + s * (c6 + s * c7))))));
  const double fs = c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * (5.0 * c5 + s * (6.0 * c6 + s * 7.0 * c7)))));
  const double fss = 2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * (20.0 * c5 + s * (30.0 * c6 + s * 42.0 * c7))));
  const double fsss = 6.0 * c3 + s * (24.0 * c4 + s * (60.0 * c5 + s * (120.0 * c6 + s * 210.0 * c7)));
  out = {f, fs / h, fss / h2, fsss / h3};
  return out;
}

void SetpointFilter::Evaluate(double t, TrajectoryPoint* out) const {
  const auto n = SignalAt(kNorth, t), e = SignalAt(kEast, t), z = SignalAt(kDepth, t), psi = SignalAt(kHeading, t);
  // Position derivatives 0..2 only: the interpolant's third derivative carries the integrator's
  // local error amplified by 1/dt^3 (up to 1e-7 m/s^3 off its own finite difference, seen in the
  // conformance battery), so p[3] and p[4] are not provided (zero).
  for (int k = 0; k < 3; ++k) out->p[static_cast<std::size_t>(k)] = Vector3(n[k], e[k], z[k]);
  out->p[3].setZero();
  out->p[4].setZero();
  for (int k = 0; k < 3; ++k) out->att[static_cast<std::size_t>(k)] = Vector3(0.0, 0.0, psi[k]);
  out->has_attitude = true;
}

}  // namespace uvtrack::reference
