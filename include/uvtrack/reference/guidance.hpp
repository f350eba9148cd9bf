// Waypoint guidance: a closed-loop reference that reads the vehicle position (docs/guidance.md).
//
// A path of straight legs between 3-D waypoints (NED, m), given as a list or generated as a
// lawnmower survey, is followed with a line-of-sight law on the active leg:
//   los     psi_d = pi_h - atan(y_e / Delta_h)                                       (G3)
//   ilos    psi_d = pi_h - atan((y_e + kappa y_int) / Delta_h),
//           y_int' = Delta_h y_e / (Delta_h^2 + (y_e + kappa y_int)^2)                (G4, G5)
//           (Borhaug, Pavlov, Pettersen 2008, as in MSS GNC/ILOSpsi.m)
//   alos    psi_d = pi_h - beta_hat - atan(y_e / Delta_h),
//           beta_hat' = gamma_h Delta_h / sqrt(Delta_h^2 + y_e^2) Proj(beta_hat, y_e) (G6, G7)
//           (Fossen 2023, MSS GNC/ALOSpsi.m)
//   alos_3d the above for the heading and
//           theta_d = pi_v + alpha_hat + atan(z_e / Delta_v),
//           alpha_hat' = gamma_v Delta_v / sqrt(Delta_v^2 + z_e^2) Proj(alpha_hat, z_e) (G8, G9)
//           (Fossen and Aguiar 2024, MSS GNC/ALOS3D.m)
// with (x_e, y_e, z_e) = R_y(pi_v)^T R_z(pi_h)^T (p - p_k) the along-, cross- and vertical-track
// errors w.r.t. the active leg from waypoint k to k + 1 (G1, G2).
//
// The guidance state (active leg, estimates, the last position) is per-run state advanced by
// Update(t, p_N) (forward Euler over the time between updates, as the MSS functions do with
// their sampling time h); Sample(t, state) is a pure function of t and the state. The sample's
// position is the vehicle's projection onto the active leg at the last update, moved along the
// leg at the commanded speed for t after it; its velocity is speed * leg tangent; its attitude is
// (0, theta_d, psi_d) with zero rates; `stage` is the active leg.
#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "uvtrack/common/serialize.hpp"
#include "uvtrack/common/types.hpp"

namespace uvtrack::reference {

struct ReferenceSample;

/// The line-of-sight law (`law:`).
enum class LosLaw {
  kLos,     ///< proportional LOS, no current compensation
  kIlos,    ///< integral LOS (Borhaug et al. 2008)
  kAlos,    ///< adaptive LOS, heading only (Fossen 2023)
  kAlos3d,  ///< adaptive LOS, heading and pitch (Fossen and Aguiar 2024)
};
constexpr std::array<NamedValue<LosLaw>, 4> NameTable(LosLaw) {
  return {{{LosLaw::kLos, "los"}, {LosLaw::kIlos, "ilos"}, {LosLaw::kAlos, "alos"}, {LosLaw::kAlos3d, "alos_3d"}}};
}

/// When the next leg becomes active (`switching:`).
enum class LegSwitching {
  kCircle,       ///< the vehicle is within acceptance_radius of the leg's end waypoint
  kNormalPlane,  ///< the along-track distance to the leg's end waypoint is below acceptance_radius
};
constexpr std::array<NamedValue<LegSwitching>, 2> NameTable(LegSwitching) {
  return {{{LegSwitching::kCircle, "circle"}, {LegSwitching::kNormalPlane, "normal_plane"}}};
}

/// A lawnmower (boustrophedon) survey: `legs` parallel legs of length `leg_length` in the
/// direction `heading` (first leg; the legs alternate), `leg_spacing` apart, the first starting
/// at `origin` (its z is the survey depth). leg_spacing > 0 places the next leg to starboard of
/// the first leg's heading, < 0 to port. Waypoints: 2 legs, in order of travel.
struct SurveySpec {
  Vector3 origin = Vector3::Zero();  ///< NED, m (z = depth)
  double leg_length = 0.0;           ///< m, > 0
  double leg_spacing = 0.0;          ///< m, != 0
  int legs = 0;                      ///< >= 1
  double heading = 0.0;              ///< rad, direction of the first leg

  template <class A>
  void Serialize(A* a) {
    a->Visit("origin", &origin, kRequired);
    a->Visit("leg_length", &leg_length, kRequired);
    a->Visit("leg_spacing", &leg_spacing, kRequired);
    a->Visit("legs", &legs, kRequired);
    a->Visit("heading", &heading);
  }
};

/// The waypoints of a survey. Throws uvtrack::Error::ForKey (key relative to the SurveySpec).
std::vector<Vector3> LawnmowerWaypoints(const SurveySpec& s);

/// The guidance as configured (scenario key `reference.guidance`, docs/guidance.md).
struct GuidanceSpec {
  LosLaw law = LosLaw::kAlos;
  std::vector<Vector3> waypoints;   ///< NED, m; exactly one of waypoints / survey
  std::optional<SurveySpec> survey;
  LegSwitching switching = LegSwitching::kCircle;
  double acceptance_radius = 10.0;  ///< m; > 0 (circle), >= 0 (normal_plane); below every leg's length
  double speed = 1.5;               ///< commanded surge speed U_d, m/s, > 0
  double lookahead = 20.0;          ///< Delta_h, m, > 0
  double lookahead_vertical = 20.0; ///< Delta_v, m, > 0 (alos_3d)
  double gamma_h = 0.001;           ///< ALOS horizontal adaptation gain, > 0 (alos, alos_3d)
  double gamma_v = 0.001;           ///< ALOS vertical adaptation gain, > 0 (alos_3d)
  double kappa = 0.5;               ///< ILOS integral gain, > 0 (ilos)
  double crab_limit = 0.5;          ///< M_theta, rad: projection bound of the crab estimates, in (0, pi/2)

  template <class A>
  void Serialize(A* a) {
    a->Visit("law", &law);
    a->Visit("waypoints", &waypoints);
    a->Visit("survey", &survey);
    a->Visit("switching", &switching);
    a->Visit("acceptance_radius", &acceptance_radius);
    a->Visit("speed", &speed);
    a->Visit("lookahead", &lookahead);
    a->Visit("lookahead_vertical", &lookahead_vertical);
    a->Visit("gamma_h", &gamma_h);
    a->Visit("gamma_v", &gamma_v);
    a->Visit("kappa", &kappa);
    a->Visit("crab_limit", &crab_limit);
  }
};

/// Errors of a position w.r.t. a straight leg from a to b (G1, G2).
struct LegErrors {
  double pi_h = 0.0;  ///< path azimuth, rad
  double pi_v = 0.0;  ///< path elevation, rad (> 0: climbing)
  double x_e = 0.0;   ///< along-track, m (from a)
  double y_e = 0.0;   ///< cross-track, m (> 0: to starboard of the leg)
  double z_e = 0.0;   ///< vertical-track, m (> 0: below the leg)
};
/// (x_e, y_e, z_e) = R_y(pi_v)^T R_z(pi_h)^T (p - a). a != b.
LegErrors LegErrorsOf(const Vector3& a, const Vector3& b, const Vector3& p);

/// Smooth projection (G10): tau, except when |theta_hat| > M and theta_hat tau > 0, where it is
/// (1 - c) tau with c = min(1, (theta_hat^2 - M^2) / (M_hat^2 - M^2)), M_hat = M + 0.001.
double ProjectEstimate(double theta_hat, double tau, double M);

/// Per-run guidance state.
struct GuidanceState {
  bool started = false;
  int leg = 0;              ///< active leg: from waypoint leg to leg + 1
  double t = 0.0;           ///< time of the last update, s
  Vector3 p = Vector3::Zero();  ///< position at the last update
  LegErrors e;              ///< errors at the last update
  double beta_hat = 0.0;    ///< horizontal crab-angle estimate, rad (alos, alos_3d)
  double alpha_hat = 0.0;   ///< vertical crab-angle estimate, rad (alos_3d)
  double y_int = 0.0;       ///< ILOS integral state, m
  double psi_d = 0.0;       ///< commanded heading at the last update, rad, wrapped
  double theta_d = 0.0;     ///< commanded pitch at the last update, rad
};

class Guidance {
 public:
  /// Validates. Throws uvtrack::Error::ForKey with the key relative to the GuidanceSpec.
  explicit Guidance(const GuidanceSpec& spec);

  /// Advances the state to time t with the measured position p_N: the estimates by forward
  /// Euler over t - state.t with the errors of the last update, then leg switching, then the
  /// errors and commands at p_N. The first call only initializes.
  void Update(double t, const Vector3& p_N, GuidanceState* s) const;
  /// The reference at t for the state (the commands of the last update). Pure, allocation free.
  void Sample(double t, const GuidanceState& s, ReferenceSample* out) const;

  const std::vector<Vector3>& waypoints() const { return wp_; }
  int num_legs() const { return static_cast<int>(wp_.size()) - 1; }
  const GuidanceSpec& spec() const { return spec_; }

 private:
  void Commands(GuidanceState* s) const;
  bool Switches(const GuidanceState& s, const Vector3& p) const;
  GuidanceSpec spec_;
  std::vector<Vector3> wp_;
};

/// The waypoints of a spec (its list, or its survey's). Throws as Guidance does.
std::vector<Vector3> GuidanceWaypoints(const GuidanceSpec& spec);

}  // namespace uvtrack::reference
