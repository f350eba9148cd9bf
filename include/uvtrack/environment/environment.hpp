// Environment: ocean current (applied through the relative velocity) and generalized disturbance
// forces (docs/environment.md). Effects are on only when declared (architecture.md §10).
//
// Every current and disturbance type is a parameter struct — a static kType tag and a Serialize()
// field list visiting its fields by their scenario keys (common/serialize.hpp) — and an immutable
// model built from it. The model's constructor validates the parameters and throws
// Error::ForKey("<field>", ...) with the field relative to the struct. The one list of the types
// of each kind is environment/registry.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "uvtrack/common/serialize.hpp"
#include "uvtrack/common/types.hpp"

namespace uvtrack::environment {

/// Per-run state of one disturbance model (created by the model; see DisturbanceModel).
struct DisturbanceState {
  virtual ~DisturbanceState() = default;
};

/// Per-run state of the environment's processes (seeded, deterministic; Environment::CreateState).
struct EnvironmentState {
  std::mt19937_64 rng;  ///< the current's random stream, seeded with the run seed
  double speed = 0.0;   ///< Gauss-Markov current speed V_c, m/s
  double alpha = 0.0;   ///< current vertical angle (angle of attack) alpha_c, rad
  double beta = 0.0;    ///< current horizontal direction beta_c, rad
  /// One entry per disturbance model of the environment, in its order (null for stateless models).
  std::vector<std::unique_ptr<DisturbanceState>> disturbances;
};

/// One sinusoid a sin(omega t + phase).
struct Sinusoid {
  double amplitude = 0.0;
  double omega = 0.0;  ///< rad/s
  double phase = 0.0;  ///< rad
  template <class A>
  void Serialize(A* a) {
    a->Visit("amplitude", &amplitude, kRequired);
    a->Visit("omega", &omega, kRequired);
    a->Visit("phase", &phase);
  }
};

// ================================================================ currents

/// Ocean current in NED. Irrotational: only the linear part of nu_c is non-zero.
class CurrentModel {
 public:
  virtual ~CurrentModel() = default;
  virtual std::string_view type() const = 0;
  /// Initialise the per-run state.
  virtual void Init(EnvironmentState* s) const { (void)s; }
  /// Advance stochastic parts by one plant step (held constant within the step). Must not allocate.
  virtual void Advance(double dt, EnvironmentState* s) const {
    (void)dt;
    (void)s;
  }
  /// Current velocity v_c in NED, m/s. Must not allocate.
  virtual Vector3 VelocityN(double t, const EnvironmentState& s) const = 0;
  /// d/dt v_c in NED at the held state (zero for piecewise-constant stochastic processes).
  virtual Vector3 AccelerationN(double t, const EnvironmentState& s) const = 0;
  /// An upper bound of |v_c| over every time and every run (documented per type), m/s.
  virtual double SpeedBound() const = 0;
};

/// `none`: still water (the default; echoed as `current: {type: none}`).
struct NoCurrentParams {
  static constexpr std::string_view kType = "none";
  template <class A>
  void Serialize(A*) {}
};

/// `constant`: a constant NED current.
struct ConstantCurrentParams {
  static constexpr std::string_view kType = "constant";
  Vector3 velocity = Vector3::Zero();  ///< v_c in NED, m/s
  template <class A>
  void Serialize(A* a) {
    a->Visit("velocity", &velocity, kRequired);
  }
};

/// `time_varying`: each NED component a constant plus a sum of sinusoids (exact derivative).
struct TimeVaryingCurrentParams {
  static constexpr std::string_view kType = "time_varying";
  Vector3 mean = Vector3::Zero();           ///< m/s
  std::vector<Sinusoid> north, east, down;  ///< amplitude m/s, omega rad/s (>= 0), phase rad
  template <class A>
  void Serialize(A* a) {
    a->Visit("mean", &mean);
    a->Visit("north", &north);
    a->Visit("east", &east);
    a->Visit("down", &down);
  }
};

/// One first-order Gauss-Markov process of the `gauss_markov` current: dx/dt = -mu (x - mean) + w,
/// clipped to [min, max]. Limits not given default per process (GaussMarkovCurrent).
struct GaussMarkovParams {
  double mean = 0.0;
  double mu = 0.0;     ///< 1/s, >= 0
  double sigma = 0.0;  ///< noise intensity per sqrt(s), >= 0
  std::optional<double> min, max;
  template <class A>
  void Serialize(A* a) {
    a->Visit("mean", &mean, kRequired);
    a->Visit("mu", &mu);
    a->Visit("sigma", &sigma);
    a->Visit("min", &min);
    a->Visit("max", &max);
  }
};

/// `gauss_markov`: Fossen's first-order Gauss-Markov current (Fossen 2021 §10.3).
struct GaussMarkovCurrentParams {
  static constexpr std::string_view kType = "gauss_markov";
  GaussMarkovParams speed;  ///< V_c, m/s
  GaussMarkovParams alpha;  ///< vertical angle alpha_c, rad
  GaussMarkovParams beta;   ///< horizontal direction beta_c, rad (0 = towards north)
  template <class A>
  void Serialize(A* a) {
    a->Visit("speed", &speed, kRequired);
    a->Visit("alpha", &alpha);
    a->Visit("beta", &beta);
  }
};

/// No current.
class NoCurrent final : public CurrentModel {
 public:
  NoCurrent() = default;
  explicit NoCurrent(const NoCurrentParams&) {}
  std::string_view type() const override { return NoCurrentParams::kType; }
  Vector3 VelocityN(double, const EnvironmentState&) const override { return Vector3::Zero(); }
  Vector3 AccelerationN(double, const EnvironmentState&) const override { return Vector3::Zero(); }
  double SpeedBound() const override { return 0.0; }
};

/// Constant NED current. Throws Error::ForKey("velocity") when it is not finite.
class ConstantCurrent final : public CurrentModel {
 public:
  explicit ConstantCurrent(const Vector3& v_N);
  explicit ConstantCurrent(const ConstantCurrentParams& p) : ConstantCurrent(p.velocity) {}
  std::string_view type() const override { return ConstantCurrentParams::kType; }
  Vector3 VelocityN(double, const EnvironmentState&) const override { return v_N_; }
  Vector3 AccelerationN(double, const EnvironmentState&) const override { return Vector3::Zero(); }
  double SpeedBound() const override { return v_N_.norm(); }

 private:
  Vector3 v_N_;
};

/// Time-varying NED current. Throws Error::ForKey("north[j].omega", ...) on omega < 0 and on
/// non-finite numbers. SpeedBound: the norm of the per-component bounds |mean_i| + sum |a_ij|.
class TimeVaryingCurrent final : public CurrentModel {
 public:
  explicit TimeVaryingCurrent(TimeVaryingCurrentParams p);
  std::string_view type() const override { return TimeVaryingCurrentParams::kType; }
  Vector3 VelocityN(double t, const EnvironmentState&) const override;
  Vector3 AccelerationN(double t, const EnvironmentState&) const override;
  double SpeedBound() const override;
  const TimeVaryingCurrentParams& params() const { return p_; }

 private:
  const std::vector<Sinusoid>& Component(int i) const { return i == 0 ? p_.north : i == 1 ? p_.east : p_.down; }
  TimeVaryingCurrentParams p_;
};

/// Fossen's first-order Gauss-Markov current (Fossen 2021 §10.3):
///   dV/dt + mu (V - mean) = w, w white noise of intensity sigma, Euler-Maruyama at the plant step
///   and clipped to [min, max]; the same for the directions alpha_c, beta_c.
///   v_c^N = V [cos(alpha) cos(beta), sin(beta), sin(alpha) cos(beta)].
/// Unlike UUV Simulator (which decays to 0), the process here relaxes to `mean` (documented).
/// Default limits: speed [0, 10 max(mean, 0) + 5] m/s, alpha [-pi/2, pi/2], beta [-1e9, 1e9] rad.
/// Throws Error::ForKey: "<p>.mu" (mu < 0), "<p>.sigma" (sigma < 0), "<p>" (min > max),
/// "<p>.mean" (mean outside [min, max]), p = speed, alpha, beta. SpeedBound: max(|min|, |max|) of
/// the speed.
class GaussMarkovCurrent final : public CurrentModel {
 public:
  /// A process with its limits resolved.
  struct Process {
    double mean = 0.0, mu = 0.0, sigma = 0.0, min = 0.0, max = 0.0;
  };
  explicit GaussMarkovCurrent(const GaussMarkovCurrentParams& p);
  GaussMarkovCurrent(const GaussMarkovParams& speed, const GaussMarkovParams& alpha, const GaussMarkovParams& beta)
      : GaussMarkovCurrent(GaussMarkovCurrentParams{speed, alpha, beta}) {}
  std::string_view type() const override { return GaussMarkovCurrentParams::kType; }
  void Init(EnvironmentState* s) const override;
  void Advance(double dt, EnvironmentState* s) const override;
  Vector3 VelocityN(double t, const EnvironmentState& s) const override;
  Vector3 AccelerationN(double, const EnvironmentState&) const override { return Vector3::Zero(); }
  double SpeedBound() const override;
  const Process& speed() const { return speed_; }
  const Process& alpha() const { return alpha_; }
  const Process& beta() const { return beta_; }

 private:
  Process speed_, alpha_, beta_;
};

// ================================================================ disturbances

/// What a disturbance force may depend on at one evaluation (an RK4 stage of the plant).
struct DisturbanceInput {
  double t = 0.0;                      ///< s
  Vector3 p_N = Vector3::Zero();       ///< NED position, m
  Matrix3 R_NB = Matrix3::Identity();  ///< attitude (body to NED)
  Vector6 nu = Vector6::Zero();        ///< body velocity (u v w p q r)
  Vector6 nu_c = Vector6::Zero();      ///< current velocity in B (linear part; irrotational current)
};

/// The time window [t_start, t_end) outside which a disturbance force is zero.
struct ActiveWindow {
  double t_start = -std::numeric_limits<double>::infinity();  ///< s
  double t_end = std::numeric_limits<double>::infinity();     ///< s
  bool contains(double t) const { return t >= t_start && t < t_end; }
};

/// A generalized disturbance force tau_d in the body frame, added to the actuation's force.
///
/// Immutable; everything a run changes is in the DisturbanceState it creates, seeded from the run
/// seed (Environment::CreateState). The simulator evaluates Force at every RK4 stage with the
/// state held, and calls Advance once per plant step after the step (like the Gauss-Markov
/// current). Force and Advance must not allocate.
class DisturbanceModel {
 public:
  virtual ~DisturbanceModel() = default;
  virtual std::string_view type() const = 0;
  /// The per-run state for a run whose disturbance seed is `seed`; null for a stateless model.
  virtual std::unique_ptr<DisturbanceState> CreateState(std::uint64_t seed) const {
    (void)seed;
    return nullptr;
  }
  /// Advances the state by one plant step of dt seconds.
  virtual void Advance(double dt, DisturbanceState* s) const {
    (void)dt;
    (void)s;
  }
  /// tau_d in B (N, N m) at the input's time and plant state; `s` is this model's state.
  virtual Vector6 Force(const DisturbanceInput& in, const DisturbanceState* s) const = 0;
  /// Where the force may be non-zero (default: always).
  virtual ActiveWindow window() const { return {}; }
};

/// `term` (also an entry without `type:`): on one DOF, constant + amplitude sin(omega t + phase)
/// for t_start <= t < t_end.
struct DisturbanceTerm {
  static constexpr std::string_view kType = "term";
  Dof dof = Dof::kSurge;
  double constant = 0.0;  ///< N (surge, sway, heave) or N m (roll, pitch, yaw)
  Sinusoid sine;          ///< amplitude N or N m, omega rad/s (>= 0), phase rad
  double t_start = 0.0;   ///< s
  std::optional<double> t_end{};  ///< s, > t_start; none = never
  template <class A>
  void Serialize(A* a) {
    a->Visit("dof", &dof, kRequired);
    a->Visit("constant", &constant);
    a->Visit("amplitude", &sine.amplitude);
    a->Visit("omega", &sine.omega);
    a->Visit("phase", &sine.phase);
    a->Visit("t_start", &t_start);
    a->Visit("t_end", &t_end);
  }
};

/// `gauss_markov`: a first-order Gauss-Markov force on one DOF (docs/environment.md §3.2),
///   db/dt = -b / T + w,  E[w(t) w(s)] = (2 sigma^2 / T) delta(t - s),
/// so b is stationary with standard deviation sigma and correlation exp(-|tau| / T). Discretised
/// exactly at the plant step h: b <- exp(-h/T) b + sigma sqrt(1 - exp(-2h/T)) n, n ~ N(0, 1); held
/// over the step; b(0) ~ N(0, sigma^2). The force is b on `dof` for t_start <= t < t_end.
struct GaussMarkovDisturbanceParams {
  static constexpr std::string_view kType = "gauss_markov";
  Dof dof = Dof::kSurge;
  double sigma = 0.0;          ///< stationary standard deviation of b, N or N m (>= 0)
  double time_constant = 0.0;  ///< correlation time T, s (> 0)
  double t_start = 0.0;        ///< s
  std::optional<double> t_end{};  ///< s, > t_start; none = never
  template <class A>
  void Serialize(A* a) {
    a->Visit("dof", &dof, kRequired);
    a->Visit("sigma", &sigma, kRequired);
    a->Visit("time_constant", &time_constant, kRequired);
    a->Visit("t_start", &t_start);
    a->Visit("t_end", &t_end);
  }
};

/// `waves`: first-order wave excitation of a submerged slender body of revolution (a prolate
/// spheroid) in a long-crested irregular sea, deep water (docs/environment.md §3.3).
///
/// Sea: the JONSWAP spectrum in the form of DNV-RP-C205 (2010) §3.5.5 (Pierson-Moskowitz for
/// gamma = 1) of significant height H_s and peak period T_p, cut to [omega_min, omega_max] and
/// split into `components` harmonics, one per equal frequency bin at a seeded random frequency
/// inside it, with amplitude sqrt(2 S(omega_i) d_omega) and a seeded random phase; they travel
/// towards `direction` (rad from north, as the current's beta). z = 0 of NED is the mean free
/// surface; k = omega^2 / g.
/// Loads: linear potential-flow excitation by strip theory along the body axis: per unit length
/// rho S(x) (1 along the axis, inertia_coefficient across it) times the incident-wave fluid
/// acceleration at the axis, S(x) = pi b^2 (1 - x^2/a^2), a = length/2, b = diameter/2, the
/// spheroid centred at `center` (body frame, m) and aligned with body x. The integrals along the
/// axis are closed-form. The acceleration is the material one: the convective part (u . grad) u
/// (second order) is added at the centre, rho V C times it (without it a hull drifting with the
/// water sinks). Moments about the body origin. Zero outside [t_start, t_end).
struct WaveDisturbanceParams {
  static constexpr std::string_view kType = "waves";
  double significant_height = 0.0;  ///< H_s, m (> 0)
  double peak_period = 0.0;         ///< T_p, s (> 0)
  double gamma = 3.3;               ///< JONSWAP peak enhancement, [1, 7] (1: Pierson-Moskowitz)
  double direction = 0.0;           ///< propagation direction (towards), rad from north
  int components = 40;              ///< harmonics, 1 .. 2000
  std::optional<double> omega_min;  ///< rad/s; default 0.5 * 2 pi / T_p
  std::optional<double> omega_max;  ///< rad/s; default 3 * 2 pi / T_p
  double length = 0.0;              ///< body length 2a, m (> diameter)
  double diameter = 0.0;            ///< body diameter 2b, m (> 0)
  Vector3 center = Vector3::Zero();  ///< spheroid centre in the body frame, m
  double inertia_coefficient = 2.0;  ///< C_M across the axis: 1 = Froude-Krylov only, 2 = + circle's added mass
  double density = 1025.0;          ///< kg/m^3
  double gravity = 9.81;            ///< m/s^2
  double t_start = 0.0;             ///< s
  std::optional<double> t_end{};    ///< s, > t_start; none = never
  template <class A>
  void Serialize(A* a) {
    a->Visit("significant_height", &significant_height, kRequired);
    a->Visit("peak_period", &peak_period, kRequired);
    a->Visit("gamma", &gamma);
    a->Visit("direction", &direction);
    a->Visit("components", &components);
    a->Visit("omega_min", &omega_min);
    a->Visit("omega_max", &omega_max);
    a->Visit("length", &length, kRequired);
    a->Visit("diameter", &diameter, kRequired);
    a->Visit("center", &center);
    a->Visit("inertia_coefficient", &inertia_coefficient);
    a->Visit("density", &density);
    a->Visit("gravity", &gravity);
    a->Visit("t_start", &t_start);
    a->Visit("t_end", &t_end);
  }
};

/// The JONSWAP spectral density S(omega), m^2 s (DNV-RP-C205 (2010) eq. 3.5.5.1-3.5.5.4):
///   S = A_g S_PM(omega) gamma^exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2)),
///   S_PM = 5/16 H_s^2 omega_p^4 omega^-5 exp(-5/4 (omega / omega_p)^-4), A_g = 1 - 0.287 ln(gamma),
///   sigma = 0.07 for omega <= omega_p, 0.09 above. 0 for omega <= 0.
double JonswapSpectrum(double omega, double significant_height, double peak_omega, double gamma);

/// A WaveDisturbanceParams. Throws Error::ForKey: "significant_height", "peak_period" (not > 0),
/// "gamma" (outside [1, 7]), "components" (outside 1 .. 2000), "omega_min" (not > 0), "omega_max"
/// (not > omega_min, or k b > 1 at omega_max: sections not small against the wavelength), "length"
/// (not > diameter, or > 100 diameters), "diameter" (not > 0), "inertia_coefficient" (outside [1, 2]), "density",
/// "gravity" (not > 0), "t_start", "t_end", and the field of any non-finite number.
class WaveDisturbance final : public DisturbanceModel {
 public:
  /// The run's sea: one entry per harmonic.
  struct State final : DisturbanceState {
    std::vector<double> amplitude;  ///< zeta_a,i, m
    std::vector<double> omega;      ///< rad/s
    std::vector<double> k;          ///< wave number omega^2 / g, rad/m
    std::vector<double> phase;      ///< rad
  };
  explicit WaveDisturbance(const WaveDisturbanceParams& p);
  std::string_view type() const override { return WaveDisturbanceParams::kType; }
  std::unique_ptr<DisturbanceState> CreateState(std::uint64_t seed) const override;
  Vector6 Force(const DisturbanceInput& in, const DisturbanceState* s) const override;
  ActiveWindow window() const override { return window_; }
  const WaveDisturbanceParams& params() const { return p_; }
  double omega_min() const { return omega_min_; }
  double omega_max() const { return omega_max_; }
  /// The free-surface elevation of the run's sea at time t and NED (north, east), m (up positive):
  ///   zeta = sum_i zeta_a,i cos(k_i (n cos beta + e sin beta) - omega_i t + phase_i).
  double Elevation(double t, double north, double east, const State& s) const;

 private:
  WaveDisturbanceParams p_;
  ActiveWindow window_;
  double omega_min_ = 0.0, omega_max_ = 0.0;
  double cos_beta_ = 1.0, sin_beta_ = 0.0;  ///< of the propagation direction
};

/// A DisturbanceTerm. Throws Error::ForKey: "omega" (< 0), "t_end" (not later than t_start), and
/// the field of any non-finite number.
class TermDisturbance final : public DisturbanceModel {
 public:
  explicit TermDisturbance(const DisturbanceTerm& p);
  std::string_view type() const override { return DisturbanceTerm::kType; }
  Vector6 Force(const DisturbanceInput& in, const DisturbanceState* s) const override;
  ActiveWindow window() const override { return window_; }
  const DisturbanceTerm& params() const { return p_; }

 private:
  DisturbanceTerm p_;
  ActiveWindow window_;
};

/// A GaussMarkovDisturbanceParams. Throws Error::ForKey: "sigma" (< 0 or not finite),
/// "time_constant" (not > 0 or not finite), "t_start" (not finite), "t_end" (not later than t_start).
class GaussMarkovDisturbance final : public DisturbanceModel {
 public:
  struct State final : DisturbanceState {
    std::mt19937_64 rng;
    std::normal_distribution<double> n01{0.0, 1.0};
    double b = 0.0;  ///< the force, N or N m
  };
  explicit GaussMarkovDisturbance(const GaussMarkovDisturbanceParams& p);
  std::string_view type() const override { return GaussMarkovDisturbanceParams::kType; }
  std::unique_ptr<DisturbanceState> CreateState(std::uint64_t seed) const override;
  void Advance(double dt, DisturbanceState* s) const override;
  Vector6 Force(const DisturbanceInput& in, const DisturbanceState* s) const override;
  ActiveWindow window() const override { return window_; }
  const GaussMarkovDisturbanceParams& params() const { return p_; }

 private:
  GaussMarkovDisturbanceParams p_;
  ActiveWindow window_;
};

using DisturbanceList = std::vector<std::shared_ptr<const DisturbanceModel>>;

/// One TermDisturbance per term, in order (for environments built in code).
DisturbanceList TermDisturbances(const std::vector<DisturbanceTerm>& terms);

/// The seed of disturbance `index` in a run seeded `run_seed`: SplitMix64 (Steele, Lea, Flood
/// 2014) of the pair, so every disturbance has its own stream, independent of the current's.
std::uint64_t DisturbanceSeed(std::uint64_t run_seed, std::size_t index);

// ================================================================ the environment

/// The environment a run sees: one current and any number of disturbances (their forces add).
class Environment {
 public:
  Environment();
  explicit Environment(std::shared_ptr<const CurrentModel> current, DisturbanceList disturbances = {});
  const CurrentModel& current() const { return *current_; }
  const DisturbanceList& disturbances() const { return disturbances_; }
  /// The state of a run: the current's (seeded with `seed`) and one per disturbance (seeded with
  /// DisturbanceSeed(seed, i)).
  EnvironmentState CreateState(std::uint64_t seed) const;
  /// Advances the current and every disturbance by one plant step. Does not allocate.
  void Advance(double dt, EnvironmentState* s) const;
  /// The sum of the disturbance forces, in list order. Does not allocate.
  Vector6 DisturbanceForce(const DisturbanceInput& in, const EnvironmentState& s) const;

 private:
  std::shared_ptr<const CurrentModel> current_;
  DisturbanceList disturbances_;
};

}  // namespace uvtrack::environment
