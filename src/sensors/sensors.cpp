// Sensor models (seed paper 000 §III-A). See include/uvtrack/sensors/sensors.hpp and
// docs/simulation.md §4.
#include "uvtrack/sensors/sensors.hpp"

#include <cmath>
#include <string>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/math/rotations.hpp"

namespace uvtrack::sensors {

namespace {

void RequireRate(double r, const char* who) {
  if (!std::isfinite(r) || r < 0.0) {
    throw Error(std::string("sensors.") + who + ".rate must be a finite number >= 0 Hz (got " + FormatNumber(r, 6) +
                "; 0 = sample at every plant step)");
  }
}

void RequireSigma(double s, const char* who, const char* key) {
  if (!std::isfinite(s) || s < 0.0) {
    throw Error(std::string("sensors.") + who + "." + key + " must be a finite standard deviation >= 0 (got " +
                FormatNumber(s, 6) + "; 0 = exact)");
  }
}

void RequireLatency(double latency, double rate, const char* who) {
  if (!std::isfinite(latency) || latency < 0.0 || latency > 60.0) {
    throw Error(std::string("sensors.") + who + ".latency must be a finite number of seconds in [0, 60] (got " +
                FormatNumber(latency, 6) + ")");
  }
  if (latency > 0.0 && rate == 0.0) {
    throw Error(std::string("sensors.") + who + ".latency needs a sampling rate > 0 (rate 0 samples at every "
                "plant step; give the rate, e.g. rate: 100 for dt = 0.01 s)");
  }
}

/// Ring capacity for a group: the samples of one latency window, plus slack.
std::size_t PendingCapacity(double latency, double rate) {
  return latency > 0.0 ? static_cast<std::size_t>(std::ceil(latency * rate)) + 2 : 0;
}

/// True when the group with `rate` is due at time t; advances *next past t.
bool Due(double t, double rate, std::int64_t* next) {
  if (rate == 0.0) return true;
  const double x = t * rate;  // grid index of t, j = x at a sample time
  const double slack = 1e-9 * std::max(1.0, x);
  if (x + slack < static_cast<double>(*next)) return false;
  *next = static_cast<std::int64_t>(std::floor(x + slack)) + 1;
  return true;
}

}  // namespace

SensorSuite::SensorSuite(SensorParams p) : p_(std::move(p)) {
  RequireRate(p_.attitude.rate, "attitude");
  RequireRate(p_.angular_rate.rate, "angular_rate");
  RequireRate(p_.linear_velocity.rate, "linear_velocity");
  RequireRate(p_.position.rate, "position");
  RequireSigma(p_.attitude.sigma_roll, "attitude", "sigma_roll");
  RequireSigma(p_.attitude.sigma_pitch, "attitude", "sigma_pitch");
  RequireSigma(p_.attitude.sigma_heading, "attitude", "sigma_heading");
  RequireSigma(p_.angular_rate.sigma, "angular_rate", "sigma");
  RequireSigma(p_.position.sigma_horizontal, "position", "sigma_horizontal");
  RequireSigma(p_.position.sigma_depth, "position", "sigma_depth");
  const double rs = p_.linear_velocity.relative_sigma;
  if (!std::isfinite(rs) || rs < 0.0 || rs >= 1.0) {
    throw Error("sensors.linear_velocity.relative_sigma must be in [0, 1) (a fraction of the reading, e.g. 0.003 for "
                "0.3 %; got " + FormatNumber(rs, 6) + ")");
  }
  if (!p_.linear_velocity.bias.allFinite()) throw Error("sensors.linear_velocity.bias must be finite (m/s)");
  RequireLatency(p_.attitude.latency, p_.attitude.rate, "attitude");
  RequireLatency(p_.angular_rate.latency, p_.angular_rate.rate, "angular_rate");
  RequireLatency(p_.linear_velocity.latency, p_.linear_velocity.rate, "linear_velocity");
  RequireLatency(p_.position.latency, p_.position.rate, "position");
}

std::unique_ptr<SensorState> SensorSuite::CreateState(std::uint64_t seed) const {
  auto s = std::make_unique<SensorState>();
  s->rng.seed(seed ^ kSeedSalt);
  const double lat[4] = {p_.attitude.latency, p_.angular_rate.latency, p_.linear_velocity.latency, p_.position.latency};
  const double rate[4] = {p_.attitude.rate, p_.angular_rate.rate, p_.linear_velocity.rate, p_.position.rate};
  for (int g = 0; g < 4; ++g) s->pending[g].ring.resize(PendingCapacity(lat[g], rate[g]));
  return s;
}

namespace {

/// Writes a released sample of group g into the held state; true for the attitude group.
bool Apply(int g, const Vector3& v, SensorState* s) {
  switch (g) {
    case 0: s->rpy_held = v; return true;
    case 1: s->held.nu.tail<3>() = v; return false;
    case 2: s->held.nu.head<3>() = v; return false;
    default: s->held.p_N = v; return false;
  }
}

/// A new sample of group g: applied now without latency, else queued for t + latency (and on the
/// first call also applied now). Returns true when the attitude changed.
bool Take(int g, double t, double latency, const Vector3& v, bool first, SensorState* s) {
  if (latency <= 0.0) return Apply(g, v, s);
  PendingSamples& q = s->pending[g];
  bool changed = first && Apply(g, v, s);
  if (q.size == q.ring.size()) {  // cannot happen with the capacity of PendingCapacity; never allocate
    changed = Apply(g, q.ring[q.head].value, s) || changed;
    q.head = (q.head + 1) % q.ring.size();
    --q.size;
  }
  q.ring[(q.head + q.size) % q.ring.size()] = {t + latency, v};
  ++q.size;
  return changed;
}

/// Releases the queued samples of group g due at t.
bool Release(int g, double t, SensorState* s) {
  PendingSamples& q = s->pending[g];
  bool changed = false;
  while (q.size > 0 && q.ring[q.head].release <= t + 1e-9 * std::max(1.0, std::abs(t))) {
    changed = Apply(g, q.ring[q.head].value, s) || changed;
    q.head = (q.head + 1) % q.ring.size();
    --q.size;
  }
  return changed;
}

}  // namespace

void SensorSuite::Sample(double t, const TrueState& x, SensorState* s) const {
  auto n = [s]() { return s->normal(s->rng); };
  const bool first = !s->started;
  s->started = true;
  bool attitude_changed = false;
  if (Due(t, p_.attitude.rate, &s->next[0])) {
    const double a = n(), b = n(), c = n();
    Vector3 v(x.rpy[0] + p_.attitude.sigma_roll * a, x.rpy[1] + p_.attitude.sigma_pitch * b, 0.0);
    const double psi = x.rpy[2] + p_.attitude.sigma_heading * c;
    // Wrap only when needed: WrapAngle rounds, and an exact sensor must return the exact heading.
    v[2] = (psi > math::kPi || psi <= -math::kPi) ? math::WrapAngle(psi) : psi;
    attitude_changed = Take(0, t, p_.attitude.latency, v, first, s);
  }
  if (Due(t, p_.angular_rate.rate, &s->next[1])) {
    Vector3 v;
    for (int i = 0; i < 3; ++i) {
      const double e = n();
      v[i] = x.nu[3 + i] + p_.angular_rate.sigma * e;
    }
    Take(1, t, p_.angular_rate.latency, v, first, s);
  }
  if (Due(t, p_.linear_velocity.rate, &s->next[2])) {
    Vector3 v;
    for (int i = 0; i < 3; ++i) {
      const double e = n();
      v[i] = x.nu[i] * (1.0 + p_.linear_velocity.relative_sigma * e) + p_.linear_velocity.bias[i];
    }
    Take(2, t, p_.linear_velocity.latency, v, first, s);
  }
  if (Due(t, p_.position.rate, &s->next[3])) {
    const double a = n(), b = n(), c = n();
    const Vector3 v(x.p_N[0] + p_.position.sigma_horizontal * a, x.p_N[1] + p_.position.sigma_horizontal * b,
                    x.p_N[2] + p_.position.sigma_depth * c);
    Take(3, t, p_.position.latency, v, first, s);
  }
  for (int g = 0; g < 4; ++g) {
    if (Release(g, t, s) && g == 0) attitude_changed = true;
  }
  if (attitude_changed) {
    s->held.rpy = s->rpy_held;
    s->held.q_NB = math::QuaternionFromEuler(s->rpy_held);
    s->held.R_NB = s->held.q_NB.toRotationMatrix();
  }
}

}  // namespace uvtrack::sensors
