#include "uvtrack/reference/guidance.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/reference/reference.hpp"

namespace uvtrack::reference {
namespace {

constexpr double kMaxLegSlope = 80.0 * math::kPi / 180.0;
constexpr double kProjectionMargin = 0.001;  // M_hat - M of G10, rad (as in MSS GNC/ALOS3D.m)

void RequirePositive(double v, const char* key, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw Error::ForKey(key, std::string(key) + " must be a finite number > 0 (" + what + "), got " + FormatNumber(v, 9));
  }
}

}  // namespace

std::vector<Vector3> LawnmowerWaypoints(const SurveySpec& s) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(s.origin[i])) throw Error::ForKey("origin", "origin must be finite (NED, m)");
  }
  RequirePositive(s.leg_length, "leg_length", "m");
  if (!(s.leg_spacing != 0.0) || !std::isfinite(s.leg_spacing)) {
    throw Error::ForKey("leg_spacing", "leg_spacing must be finite and != 0 m (> 0: next leg to starboard)");
  }
  if (s.legs < 1) throw Error::ForKey("legs", "legs must be >= 1, got " + std::to_string(s.legs));
  if (!std::isfinite(s.heading)) throw Error::ForKey("heading", "heading must be finite (rad)");
  const Vector3 d(std::cos(s.heading), std::sin(s.heading), 0.0);
  const Vector3 right(-std::sin(s.heading), std::cos(s.heading), 0.0);  // starboard of d (NED)
  std::vector<Vector3> wp;
  wp.reserve(static_cast<std::size_t>(2 * s.legs));
  for (int i = 0; i < s.legs; ++i) {
    const Vector3 base = s.origin + static_cast<double>(i) * s.leg_spacing * right;
    const bool forward = i % 2 == 0;
    wp.push_back(forward ? base : Vector3(base + s.leg_length * d));
    wp.push_back(forward ? Vector3(base + s.leg_length * d) : base);
  }
  return wp;
}

std::vector<Vector3> GuidanceWaypoints(const GuidanceSpec& spec) {
  if (spec.survey && !spec.waypoints.empty()) {
    throw Error::ForKey("waypoints", "give exactly one of 'waypoints' (a list) or 'survey' (a lawnmower pattern)");
  }
  std::vector<Vector3> wp;
  if (spec.survey) {
    try {
      wp = LawnmowerWaypoints(*spec.survey);
    } catch (const Error& e) {
      throw Error::ForKey(e.key().empty() ? "survey" : "survey." + e.key(), e.message());
    }
  } else {
    wp = spec.waypoints;
  }
  if (wp.size() < 2) {
    throw Error::ForKey(spec.survey ? "survey" : "waypoints",
                        "the path needs at least two waypoints (got " + std::to_string(wp.size()) + ")");
  }
  for (std::size_t i = 0; i < wp.size(); ++i) {
    const std::string key = spec.survey ? std::string("survey") : "waypoints[" + std::to_string(i) + "]";
    if (!wp[i].allFinite()) throw Error::ForKey(key, "waypoints must be finite (NED, m)");
    if (i > 0 && (wp[i] - wp[i - 1]).norm() < 1e-6) {
      throw Error::ForKey(key, "waypoint " + std::to_string(i) + " repeats waypoint " + std::to_string(i - 1) +
                                   " (consecutive waypoints must differ: a leg needs a direction)");
    }
    if (i > 0) {
      const Vector3 d = wp[i] - wp[i - 1];
      if (std::abs(std::atan2(d.z(), d.head<2>().norm())) > kMaxLegSlope) {
        throw Error::ForKey(key, "leg " + std::to_string(i - 1) + " is steeper than 80 deg (its heading is undefined "
                                                                   "or its pitch near the Euler singularity)");
      }
    }
  }
  return wp;
}

LegErrors LegErrorsOf(const Vector3& a, const Vector3& b, const Vector3& p) {
  LegErrors e;
  const Vector3 d = b - a;
  e.pi_h = std::atan2(d.y(), d.x());
  e.pi_v = std::atan2(-d.z(), d.head<2>().norm());
  const Vector3 r = p - a;
  const double ch = std::cos(e.pi_h), sh = std::sin(e.pi_h), cv = std::cos(e.pi_v), sv = std::sin(e.pi_v);
  // R_z^T r
  const double x1 = ch * r.x() + sh * r.y();
  const double y1 = -sh * r.x() + ch * r.y();
  const double z1 = r.z();
  // R_y^T (R_y = [cv 0 sv; 0 1 0; -sv 0 cv])
  e.x_e = cv * x1 - sv * z1;
  e.y_e = y1;
  e.z_e = sv * x1 + cv * z1;
  return e;
}

double ProjectEstimate(double theta_hat, double tau, double M) {
  const double M_hat = M + kProjectionMargin;
  if (std::abs(theta_hat) > M && theta_hat * tau > 0.0) {
    const double c = std::min(1.0, (theta_hat * theta_hat - M * M) / (M_hat * M_hat - M * M));
    return (1.0 - c) * tau;
  }
  return tau;
}

Guidance::Guidance(const GuidanceSpec& spec) : spec_(spec), wp_(GuidanceWaypoints(spec)) {
  RequirePositive(spec.speed, "speed", "commanded surge speed, m/s");
  RequirePositive(spec.lookahead, "lookahead", "Delta_h, m");
  if (spec.law == LosLaw::kAlos3d) RequirePositive(spec.lookahead_vertical, "lookahead_vertical", "Delta_v, m");
  if (spec.law == LosLaw::kAlos || spec.law == LosLaw::kAlos3d) {
    RequirePositive(spec.gamma_h, "gamma_h", "adaptation gain");
    if (!(spec.crab_limit > 0.0 && spec.crab_limit < 0.5 * math::kPi)) {
      throw Error::ForKey("crab_limit", "crab_limit must be in (0, pi/2) rad, got " + FormatNumber(spec.crab_limit, 9));
    }
  }
  if (spec.law == LosLaw::kAlos3d) RequirePositive(spec.gamma_v, "gamma_v", "adaptation gain");
  if (spec.law == LosLaw::kIlos) RequirePositive(spec.kappa, "kappa", "integral gain");
  const bool circle = spec.switching == LegSwitching::kCircle;
  if (!std::isfinite(spec.acceptance_radius) || (circle ? !(spec.acceptance_radius > 0.0) : !(spec.acceptance_radius >= 0.0))) {
    throw Error::ForKey("acceptance_radius", std::string("acceptance_radius must be finite and ") +
                                                 (circle ? "> 0 m (circle)" : ">= 0 m (normal_plane)"));
  }
  for (std::size_t i = 1; i < wp_.size(); ++i) {
    const double L = (wp_[i] - wp_[i - 1]).norm();
    if (spec.acceptance_radius >= L) {
      throw Error::ForKey("acceptance_radius", "acceptance_radius " + FormatNumber(spec.acceptance_radius, 9) +
                                                   " m is not below the length of leg " + std::to_string(i - 1) + " (" +
                                                   FormatNumber(L, 9) + " m)");
    }
  }
}

bool Guidance::Switches(const GuidanceState& s, const Vector3& p) const {
  if (s.leg + 1 >= num_legs()) return false;  // the last leg is followed beyond its end
  const Vector3& a = wp_[static_cast<std::size_t>(s.leg)];
  const Vector3& b = wp_[static_cast<std::size_t>(s.leg) + 1];
  if (spec_.switching == LegSwitching::kCircle) {
    const double d = spec_.law == LosLaw::kAlos3d ? (b - p).norm() : (b - p).head<2>().norm();
    return d < spec_.acceptance_radius;
  }
  const LegErrors e = LegErrorsOf(a, b, p);
  const double L = spec_.law == LosLaw::kAlos3d ? (b - a).norm() : (b - a).head<2>().norm();
  const double x_e = spec_.law == LosLaw::kAlos3d ? e.x_e : std::cos(e.pi_v) * e.x_e + std::sin(e.pi_v) * e.z_e;
  return L - x_e < spec_.acceptance_radius;
}

void Guidance::Commands(GuidanceState* s) const {
  const Vector3& a = wp_[static_cast<std::size_t>(s->leg)];
  const Vector3& b = wp_[static_cast<std::size_t>(s->leg) + 1];
  s->e = LegErrorsOf(a, b, s->p);
  const double Dh = spec_.lookahead;
  double psi = s->e.pi_h;
  double theta = s->e.pi_v;
  switch (spec_.law) {
    case LosLaw::kLos:
      psi -= std::atan(s->e.y_e / Dh);
      break;
    case LosLaw::kIlos:
      psi -= std::atan((s->e.y_e + spec_.kappa * s->y_int) / Dh);
      break;
    case LosLaw::kAlos:
      psi -= s->beta_hat + std::atan(s->e.y_e / Dh);
      break;
    case LosLaw::kAlos3d:
      psi -= s->beta_hat + std::atan(s->e.y_e / Dh);
      theta += s->alpha_hat + std::atan(s->e.z_e / spec_.lookahead_vertical);
      break;
  }
  s->psi_d = math::WrapAngle(psi);
  s->theta_d = theta;
}

void Guidance::Update(double t, const Vector3& p_N, GuidanceState* s) const {
  if (s->started) {
    const double h = t - s->t;
    if (h > 0.0) {
      const double Dh = spec_.lookahead, y = s->e.y_e;
      switch (spec_.law) {
        case LosLaw::kLos:
          break;
        case LosLaw::kIlos: {
          const double v = y + spec_.kappa * s->y_int;
          s->y_int += h * Dh * y / (Dh * Dh + v * v);
          break;
        }
        case LosLaw::kAlos3d: {
          const double Dv = spec_.lookahead_vertical, z = s->e.z_e;
          s->alpha_hat += h * spec_.gamma_v * Dv / std::sqrt(Dv * Dv + z * z) * ProjectEstimate(s->alpha_hat, z, spec_.crab_limit);
          [[fallthrough]];
        }
        case LosLaw::kAlos:
          s->beta_hat += h * spec_.gamma_h * Dh / std::sqrt(Dh * Dh + y * y) * ProjectEstimate(s->beta_hat, y, spec_.crab_limit);
          break;
      }
      // G10 keeps the continuous estimates within +-(M + 0.001); a forward-Euler step can pass
      // that bound by one increment, so the discrete update clamps to it.
      const double M_hat = spec_.crab_limit + kProjectionMargin;
      s->beta_hat = std::clamp(s->beta_hat, -M_hat, M_hat);
      s->alpha_hat = std::clamp(s->alpha_hat, -M_hat, M_hat);
    }
  } else {
    *s = GuidanceState{};
    s->started = true;
  }
  s->t = t;
  s->p = p_N;
  while (Switches(*s, p_N)) ++s->leg;
  Commands(s);
}

void Guidance::Sample(double t, const GuidanceState& s, ReferenceSample* out) const {
  const Vector3& a = wp_[static_cast<std::size_t>(s.leg)];
  const Vector3& b = wp_[static_cast<std::size_t>(s.leg) + 1];
  const Vector3 tangent = (b - a).normalized();
  // Before the first update the state holds no position: the path's start.
  const double x_e = s.started ? s.e.x_e : 0.0;
  const double dt = s.started ? t - s.t : 0.0;
  const double U = spec_.speed;
  out->eta.head<3>() = a + (x_e + U * dt) * tangent;
  out->eta.tail<3>() = Vector3(0.0, s.started ? s.theta_d : std::atan2(-tangent.z(), tangent.head<2>().norm()),
                               s.started ? s.psi_d : std::atan2(tangent.y(), tangent.x()));
  out->eta_dot.head<3>() = U * tangent;
  out->eta_dot.tail<3>().setZero();
  out->eta_ddot.setZero();
  out->p_dddot.setZero();
  out->p_ddddot.setZero();
  out->stage = s.leg;
  CompleteSample(out);
}

}  // namespace uvtrack::reference
