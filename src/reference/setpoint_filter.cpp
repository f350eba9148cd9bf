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
  const auto store = [&](double t, const State& S, const std::array<double, kChannels>& rr) {
    const State d = m.Derivative(S, rr);
    std::array<std::array<double, 3>, kNumSignals> n{};
    n[kDepth] = {S[0], S[1], d[1]};
    n[kHeading] = {S[3], S[4], d[4]};
    n[kSpeed] = {S[6], S[7], d[7]};
    const double psi = S[3], U = S[6], psid = S[4], Ud = d[7];
    n[kNorth] = {S[9], U * std::cos(psi), Ud * std::cos(psi) - U * std::sin(psi) * psid};
    n[kEast] = {S[10], U * std::sin(psi), Ud * std::sin(psi) + U * std::cos(psi) * psid};
    t_.push_back(t);
    node_.push_back(n);
  };
  std::size_t seg = 0;
  double t = 0.0;
  store(t, X, r[0]);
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
    // The node at a set-point time stores the derivatives under the new set point's segment only
    // for the jerk, which is not stored: x, v, a_eff are continuous there.
    std::size_t seg_at = seg;
    while (seg_at + 1 < p.setpoints.size() && p.setpoints[seg_at + 1].time <= t + 1e-12) ++seg_at;
    store(t, X, r[seg_at]);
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
  // Quintic Hermite in s = (t - t0) / h: c0..c5 from the end values and derivatives.
  const double c0 = a[0], c1 = h * a[1], c2 = 0.5 * h * h * a[2];
  const double P = b[0] - (c0 + c1 + c2), V = h * b[1] - (c1 + 2.0 * c2), A = h * h * b[2] - 2.0 * c2;
  const double c3 = 10.0 * P - 4.0 * V + 0.5 * A;
  const double c4 = -15.0 * P + 7.0 * V - A;
  const double c5 = 6.0 * P - 3.0 * V + 0.5 * A;
  const double s = (t - t0) / h;
  const double f = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
  const double fs = c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)));
  const double fss = 2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5));
  const double fsss = 6.0 * c3 + s * (24.0 * c4 + s * 60.0 * c5);
  out = {f, fs / h, fss / (h * h), fsss / (h * h * h)};
  return out;
}

void SetpointFilter::Evaluate(double t, TrajectoryPoint* out) const {
  const auto n = SignalAt(kNorth, t), e = SignalAt(kEast, t), z = SignalAt(kDepth, t), psi = SignalAt(kHeading, t);
  for (int k = 0; k < 4; ++k) out->p[static_cast<std::size_t>(k)] = Vector3(n[k], e[k], z[k]);
  out->p[4].setZero();
  for (int k = 0; k < 3; ++k) out->att[static_cast<std::size_t>(k)] = Vector3(0.0, 0.0, psi[k]);
  out->has_attitude = true;
}

}  // namespace uvtrack::reference
