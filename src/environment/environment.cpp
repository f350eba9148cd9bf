#include "uvtrack/environment/environment.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"

namespace uvtrack::environment {

namespace {

void RequireFinite(const std::string& key, double v) {
  if (!std::isfinite(v)) throw Error::ForKey(key, "must be a finite number");
}

/// The window of a disturbance on [t_start, t_end) (t_end none = never ends); errors at t_start / t_end.
ActiveWindow CheckedWindow(double t_start, const std::optional<double>& t_end) {
  RequireFinite("t_start", t_start);
  ActiveWindow w;
  w.t_start = t_start;
  if (t_end) {
    if (std::isnan(*t_end) || !(*t_end > t_start)) throw Error::ForKey("t_end", "t_end must be later than t_start");
    w.t_end = *t_end;
  }
  return w;
}

double SumSin(const std::vector<Sinusoid>& s, double t) {
  double v = 0.0;
  for (const auto& x : s) v += x.amplitude * std::sin(x.omega * t + x.phase);
  return v;
}

double SumSinRate(const std::vector<Sinusoid>& s, double t) {
  double v = 0.0;
  for (const auto& x : s) v += x.amplitude * x.omega * std::cos(x.omega * t + x.phase);
  return v;
}

/// SplitMix64's output function (Steele, Lea, Flood 2014).
std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

// ---------------------------------------------------------------- currents

ConstantCurrent::ConstantCurrent(const Vector3& v_N) : v_N_(v_N) {
  if (!v_N_.allFinite()) throw Error::ForKey("velocity", "the current velocity must be finite (m/s, NED)");
}

TimeVaryingCurrent::TimeVaryingCurrent(TimeVaryingCurrentParams p) : p_(std::move(p)) {
  if (!p_.mean.allFinite()) throw Error::ForKey("mean", "the mean current must be finite (m/s, NED)");
  const char* names[3] = {"north", "east", "down"};
  for (int i = 0; i < 3; ++i) {
    const auto& list = Component(i);
    for (std::size_t j = 0; j < list.size(); ++j) {
      const std::string k = std::string(names[i]).append("[").append(std::to_string(j)).append("].");
      if (list[j].omega < 0.0) throw Error::ForKey(k + "omega", "omega must be >= 0 rad/s");
      RequireFinite(k + "omega", list[j].omega);
      RequireFinite(k + "amplitude", list[j].amplitude);
      RequireFinite(k + "phase", list[j].phase);
    }
  }
}

Vector3 TimeVaryingCurrent::VelocityN(double t, const EnvironmentState&) const {
  Vector3 v = p_.mean;
  for (int i = 0; i < 3; ++i) v[i] += SumSin(Component(i), t);
  return v;
}

Vector3 TimeVaryingCurrent::AccelerationN(double t, const EnvironmentState&) const {
  Vector3 a;
  for (int i = 0; i < 3; ++i) a[i] = SumSinRate(Component(i), t);
  return a;
}

double TimeVaryingCurrent::SpeedBound() const {
  Vector3 b = p_.mean.cwiseAbs();
  for (int i = 0; i < 3; ++i) {
    for (const auto& s : Component(i)) b[i] += std::abs(s.amplitude);
  }
  return b.norm();
}

namespace {

GaussMarkovCurrent::Process Resolve(const GaussMarkovParams& g, const std::string& key, double def_min,
                                    double def_max) {
  GaussMarkovCurrent::Process p;
  p.mean = g.mean;
  p.mu = g.mu;
  p.sigma = g.sigma;
  p.min = g.min.value_or(def_min);
  p.max = g.max.value_or(def_max);
  if (p.mu < 0.0) throw Error::ForKey(key + ".mu", "mu must be >= 0 (1/s)");
  if (p.sigma < 0.0) throw Error::ForKey(key + ".sigma", "sigma must be >= 0");
  if (!(p.min <= p.max)) throw Error::ForKey(key, "inverted limits: min > max");
  if (p.mean < p.min || p.mean > p.max) throw Error::ForKey(key + ".mean", "mean must lie within [min, max]");
  return p;
}

}  // namespace

GaussMarkovCurrent::GaussMarkovCurrent(const GaussMarkovCurrentParams& p)
    : speed_(Resolve(p.speed, "speed", 0.0, std::max(0.0, p.speed.mean) * 10 + 5.0)),
      alpha_(Resolve(p.alpha, "alpha", -1.5707963267948966, 1.5707963267948966)),
      beta_(Resolve(p.beta, "beta", -1e9, 1e9)) {}

void GaussMarkovCurrent::Init(EnvironmentState* s) const {
  s->speed = speed_.mean;
  s->alpha = alpha_.mean;
  s->beta = beta_.mean;
}

void GaussMarkovCurrent::Advance(double dt, EnvironmentState* s) const {
  std::normal_distribution<double> n01(0.0, 1.0);
  auto step = [&](const Process& p, double* x) {
    if (p.sigma == 0.0 && p.mu == 0.0) return;
    // dx/dt = -mu (x - mean) + w, w white with intensity sigma (per sqrt(s)), Euler-Maruyama.
    const double w = p.sigma * n01(s->rng) / std::sqrt(dt);
    *x += dt * (w - p.mu * (*x - p.mean));
    *x = std::clamp(*x, p.min, p.max);
  };
  step(speed_, &s->speed);
  step(alpha_, &s->alpha);
  step(beta_, &s->beta);
}

Vector3 GaussMarkovCurrent::VelocityN(double, const EnvironmentState& s) const {
  return s.speed * Vector3(std::cos(s.alpha) * std::cos(s.beta), std::sin(s.beta),
                           std::sin(s.alpha) * std::cos(s.beta));
}

double GaussMarkovCurrent::SpeedBound() const { return std::max(std::abs(speed_.min), std::abs(speed_.max)); }

// ---------------------------------------------------------------- disturbances

TermDisturbance::TermDisturbance(const DisturbanceTerm& p) : p_(p) {
  RequireFinite("constant", p_.constant);
  RequireFinite("amplitude", p_.sine.amplitude);
  if (p_.sine.omega < 0.0) throw Error::ForKey("omega", "omega must be >= 0 rad/s");
  RequireFinite("omega", p_.sine.omega);
  RequireFinite("phase", p_.sine.phase);
  window_ = CheckedWindow(p_.t_start, p_.t_end);
}

Vector6 TermDisturbance::Force(const DisturbanceInput& in, const DisturbanceState*) const {
  Vector6 f = Vector6::Zero();
  if (!window_.contains(in.t)) return f;
  f[static_cast<int>(p_.dof)] = p_.constant + p_.sine.amplitude * std::sin(p_.sine.omega * in.t + p_.sine.phase);
  return f;
}

GaussMarkovDisturbance::GaussMarkovDisturbance(const GaussMarkovDisturbanceParams& p) : p_(p) {
  if (!(p_.sigma >= 0.0) || !std::isfinite(p_.sigma)) {
    throw Error::ForKey("sigma", "the standard deviation must be >= 0 and finite (N or N m)");
  }
  if (!(p_.time_constant > 0.0) || !std::isfinite(p_.time_constant)) {
    throw Error::ForKey("time_constant", "the time constant must be > 0 s and finite (e.g. 10)");
  }
  window_ = CheckedWindow(p_.t_start, p_.t_end);
}

std::unique_ptr<DisturbanceState> GaussMarkovDisturbance::CreateState(std::uint64_t seed) const {
  auto s = std::make_unique<State>();
  s->rng.seed(seed);
  s->b = p_.sigma * s->n01(s->rng);  // stationary from the start
  return s;
}

void GaussMarkovDisturbance::Advance(double dt, DisturbanceState* state) const {
  auto* s = static_cast<State*>(state);
  // Exact discretisation of db/dt = -b/T + w over dt (the Ornstein-Uhlenbeck
  // update of Gillespie 1996, relaxation time T, stationary variance sigma^2).
  const double phi = std::exp(-dt / p_.time_constant);
  const double gain = p_.sigma * std::sqrt(-std::expm1(-2.0 * dt / p_.time_constant));
  s->b = phi * s->b + gain * s->n01(s->rng);
}

Vector6 GaussMarkovDisturbance::Force(const DisturbanceInput& in, const DisturbanceState* state) const {
  Vector6 f = Vector6::Zero();
  if (!window_.contains(in.t)) return f;
  f[static_cast<int>(p_.dof)] = static_cast<const State*>(state)->b;
  return f;
}

// ---------------------------------------------------------------- waves

double JonswapSpectrum(double omega, double significant_height, double peak_omega, double gamma) {
  if (!(omega > 0.0)) return 0.0;
  const double r = peak_omega / omega;
  const double r4 = (r * r) * (r * r);
  // S_PM = 5/16 H_s^2 omega_p^4 omega^-5 exp(-5/4 (omega_p / omega)^4)
  const double s_pm = 5.0 / 16.0 * significant_height * significant_height * r4 / omega * std::exp(-1.25 * r4);
  if (gamma == 1.0) return s_pm;
  const double sigma = omega <= peak_omega ? 0.07 : 0.09;
  const double x = (omega - peak_omega) / (sigma * peak_omega);
  return (1.0 - 0.287 * std::log(gamma)) * s_pm * std::pow(gamma, std::exp(-0.5 * x * x));
}

namespace {

void RequirePositive(const std::string& key, double v, const std::string& what) {
  if (!(v > 0.0) || !std::isfinite(v)) throw Error::ForKey(key, what);
}

/// A uniform draw in [0, 1) from the top 53 bits (the same on every standard library).
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// The integrals along the axis of a prolate spheroid of semi-length a, times es = e^s:
///   I = e^s int_{-a}^{a} (1 - x^2/a^2) e^{kappa x} dx = 4 a e^s f(u),
///   J = e^s int_{-a}^{a} x (1 - x^2/a^2) e^{kappa x} dx = dI/dkappa = 4 a^2 e^s f'(u),
/// u = kappa a, f(u) = (u cosh u - sinh u) / u^3 (docs/environment.md §3.3). e^s multiplies the
/// exponentials e^{+-Re u} before they are combined, so that e^{-k d} cosh(u) does not overflow
/// for short waves on a long body (|Re u| <= k a <= length / diameter <= 100 by validation).
void AxisIntegrals(std::complex<double> u, double es, double a, std::complex<double>* I, std::complex<double>* J) {
  if (std::abs(u) < 0.05) {
    // Taylor series of f and f' (the closed forms cancel for small u).
    const std::complex<double> u2 = u * u;
    *I = 4.0 * a * es * (1.0 / 3.0 + u2 * (1.0 / 30.0 + u2 * (1.0 / 840.0 + u2 / 45360.0)));
    *J = 4.0 * a * a * es * u * (1.0 / 15.0 + u2 * (1.0 / 210.0 + u2 / 7560.0));
    return;
  }
  // e^{s +- u} = e^s e^{+-Re u} (cos Im u +- i sin Im u): one exponential and one sin/cos.
  const double c = std::cos(u.imag()), sn = std::sin(u.imag());
  const double er = std::exp(u.real());
  const double mp = es * er, mm = es / er;
  const std::complex<double> ep(mp * c, mp * sn), em(mm * c, -mm * sn);
  const std::complex<double> ch = 0.5 * (ep + em), sh = 0.5 * (ep - em);
  const std::complex<double> u2 = u * u;
  *I = 4.0 * a * (u * ch - sh) / (u2 * u);
  *J = 4.0 * a * a * (u2 * sh - 3.0 * u * ch + 3.0 * sh) / (u2 * u2);
}

}  // namespace

WaveDisturbance::WaveDisturbance(const WaveDisturbanceParams& p) : p_(p) {
  RequirePositive("significant_height", p_.significant_height, "the significant wave height must be > 0 m (e.g. 1.5)");
  RequirePositive("peak_period", p_.peak_period, "the peak period must be > 0 s (e.g. 8)");
  if (!(p_.gamma >= 1.0 && p_.gamma <= 7.0)) {
    throw Error::ForKey("gamma", "the JONSWAP peak enhancement must be in [1, 7] (1: Pierson-Moskowitz, 3.3: "
                                 "the JONSWAP mean; outside, DNV-RP-C205's normalisation 1 - 0.287 ln(gamma) fails)");
  }
  RequireFinite("direction", p_.direction);
  cos_beta_ = std::cos(p_.direction);
  sin_beta_ = std::sin(p_.direction);
  if (p_.components < 1 || p_.components > 2000) {
    throw Error::ForKey("components", "the number of harmonics must be in 1 .. 2000 (e.g. 40)");
  }
  const double wp = 2.0 * std::numbers::pi / p_.peak_period;
  omega_min_ = p_.omega_min.value_or(0.5 * wp);
  omega_max_ = p_.omega_max.value_or(3.0 * wp);
  RequirePositive("omega_min", omega_min_, "the lowest wave frequency must be > 0 rad/s");
  if (!(omega_max_ > omega_min_) || !std::isfinite(omega_max_)) {
    throw Error::ForKey("omega_max", "the highest wave frequency must be finite and above omega_min (" +
                                         FormatNumber(omega_min_, 6) + " rad/s)");
  }
  RequirePositive("diameter", p_.diameter, "the body diameter must be > 0 m");
  RequirePositive("gravity", p_.gravity, "gravity must be > 0 m/s^2 (e.g. 9.81)");
  // Strip theory with the long-wave section forces needs sections small against the wavelength.
  const double kb = omega_max_ * omega_max_ / p_.gravity * 0.5 * p_.diameter;
  if (kb > 1.0) {
    throw Error::ForKey("omega_max", "the shortest waves (k = omega_max^2 / g) give k b = " + FormatNumber(kb, 3) +
                                         " for the body radius b: the model needs k b <= 1 (sections small against "
                                         "the wavelength); lower omega_max");
  }
  if (!(p_.length > p_.diameter) || !(p_.length <= 100.0 * p_.diameter)) {
    throw Error::ForKey("length", "the body length must be longer than its diameter (a prolate spheroid) and at most 100 "
                                  "diameters");
  }
  for (int i = 0; i < 3; ++i) RequireFinite("center", p_.center[i]);
  if (!(p_.inertia_coefficient >= 1.0 && p_.inertia_coefficient <= 2.0)) {
    throw Error::ForKey("inertia_coefficient",
                        "the transverse inertia coefficient must be in [1, 2] (1: Froude-Krylov only, 2: with the "
                        "added mass of a circular section)");
  }
  RequirePositive("density", p_.density, "the water density must be > 0 kg/m^3 (e.g. 1025)");
  window_ = CheckedWindow(p_.t_start, p_.t_end);
}

std::unique_ptr<DisturbanceState> WaveDisturbance::CreateState(std::uint64_t seed) const {
  auto s = std::make_unique<State>();
  std::mt19937_64 rng(seed);
  const auto n = static_cast<std::size_t>(p_.components);
  const double dw = (omega_max_ - omega_min_) / static_cast<double>(n);
  const double wp = 2.0 * std::numbers::pi / p_.peak_period;
  s->amplitude.resize(n);
  s->omega.resize(n);
  s->k.resize(n);
  s->phase.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = omega_min_ + (static_cast<double>(i) + Uniform01(rng)) * dw;
    s->omega[i] = w;
    s->k[i] = w * w / p_.gravity;
    s->amplitude[i] = std::sqrt(2.0 * JonswapSpectrum(w, p_.significant_height, wp, p_.gamma) * dw);
    s->phase[i] = 2.0 * std::numbers::pi * Uniform01(rng);
  }
  return s;
}

double WaveDisturbance::Elevation(double t, double north, double east, const State& s) const {
  const double xb = north * cos_beta_ + east * sin_beta_;
  double z = 0.0;
  for (std::size_t i = 0; i < s.omega.size(); ++i) {
    z += s.amplitude[i] * std::cos(s.k[i] * xb - s.omega[i] * t + s.phase[i]);
  }
  return z;
}

Vector6 WaveDisturbance::Force(const DisturbanceInput& in, const DisturbanceState* state) const {
  Vector6 f = Vector6::Zero();
  if (!window_.contains(in.t)) return f;
  const auto& s = *static_cast<const State*>(state);
  const double cb = cos_beta_, sb = sin_beta_;
  const Vector3 c_N = in.p_N + in.R_NB * p_.center;
  const Vector3 axis = in.R_NB.col(0);  // body x in NED
  const double along = axis.x() * cb + axis.y() * sb;  // the axis along the propagation direction
  const double depth = std::max(c_N.z(), 0.0);          // below the mean free surface (z = 0)
  const double xb = c_N.x() * cb + c_N.y() * sb;
  const double a = 0.5 * p_.length, b = 0.5 * p_.diameter;
  // The incident fluid acceleration of harmonic i along the axis x (linear deep-water waves):
  //   a_N(x) = Re{ zeta_a omega^2 e^{-k d(x)} e^{i theta(x)} h },  h = (-i cos beta, -i sin beta, 1),
  //   theta(x) = k xbar(x) - omega t + phase; along the axis e^{-k d(x) + i theta(x)} =
  //   e^{-k d_c + i theta_c} e^{kappa x}, kappa = k (i along - axis_down).
  // The convective part of the material acceleration Du/Dt = du/dt + (u . grad) u at the centre
  // (second order in the wave amplitude): with u_i = A_i (cos th_i cos beta, cos th_i sin beta,
  // -sin th_i), A_i = zeta_i omega_i e^{-k_i d}, (v . grad) u_i = k_i (v_h du_i/dth - v_d u_i), so
  // it needs only the sums U = sum u_i, P = sum k_i du_i/dth, Q = sum k_i u_i (horizontal along
  // beta: h, down: d). With Kc = sum k_i A_i cos th_i and Ks = sum k_i A_i sin th_i these are
  // P = (-Ks, -Kc) and Q = (Kc, -Ks).
  std::complex<double> sum_f(0.0, 0.0), sum_g(0.0, 0.0);
  double Uh = 0.0, Ud = 0.0, Kc = 0.0, Ks = 0.0;
  for (std::size_t i = 0; i < s.omega.size(); ++i) {
    const double k = s.k[i], w = s.omega[i];
    const double theta = k * xb - w * in.t + s.phase[i];
    const double ct = std::cos(theta), st = std::sin(theta);
    const double es = std::exp(-k * depth);
    const std::complex<double> u = k * a * std::complex<double>(-axis.z(), along);
    std::complex<double> I, J;
    AxisIntegrals(u, es, a, &I, &J);
    const std::complex<double> e = s.amplitude[i] * w * w * std::complex<double>(ct, st);
    sum_f += e * I;
    sum_g += e * J;
    const double amp = s.amplitude[i] * w * es;
    Uh += amp * ct;
    Ud -= amp * st;
    Kc += k * amp * ct;
    Ks += k * amp * st;
  }
  const double area = p_.density * std::numbers::pi * b * b;
  // Re{h z} = (Im z cos beta, Im z sin beta, Re z).
  // (U . grad) u = U_h P - U_d Q.
  const double conv_h = -Uh * Ks - Ud * Kc, conv_d = -Uh * Kc + Ud * Ks;
  const double volume = 4.0 / 3.0 * a;  // times pi b^2 (in `area`)
  const Vector3 F_N = area * (Vector3(sum_f.imag() * cb, sum_f.imag() * sb, sum_f.real()) +
                              volume * Vector3(conv_h * cb, conv_h * sb, conv_d));
  const Vector3 G_N = area * Vector3(sum_g.imag() * cb, sum_g.imag() * sb, sum_g.real());
  const Vector3 cm(1.0, p_.inertia_coefficient, p_.inertia_coefficient);
  const Vector3 F_B = cm.cwiseProduct(in.R_NB.transpose() * F_N);
  const Vector3 G_B = cm.cwiseProduct(in.R_NB.transpose() * G_N);  // int x dF along the axis
  f.head<3>() = F_B;
  f.tail<3>() = p_.center.cross(F_B) + Vector3::UnitX().cross(G_B);
  return f;
}

DisturbanceList TermDisturbances(const std::vector<DisturbanceTerm>& terms) {
  DisturbanceList out;
  out.reserve(terms.size());
  for (const auto& t : terms) out.push_back(std::make_shared<TermDisturbance>(t));
  return out;
}

std::uint64_t DisturbanceSeed(std::uint64_t run_seed, std::size_t index) {
  constexpr std::uint64_t kGamma = 0x9E3779B97F4A7C15ull;  // SplitMix64's increment
  return Mix(Mix(run_seed + kGamma) + kGamma * (static_cast<std::uint64_t>(index) + 1));
}

// ---------------------------------------------------------------- the environment

Environment::Environment() : current_(std::make_shared<NoCurrent>()) {}

Environment::Environment(std::shared_ptr<const CurrentModel> current, DisturbanceList disturbances)
    : current_(std::move(current)), disturbances_(std::move(disturbances)) {
  if (!current_) current_ = std::make_shared<NoCurrent>();
  for (const auto& d : disturbances_) {
    if (!d) throw Error("environment: a disturbance model is null");
  }
}

EnvironmentState Environment::CreateState(std::uint64_t seed) const {
  EnvironmentState s;
  s.rng.seed(seed);
  current_->Init(&s);
  s.disturbances.reserve(disturbances_.size());
  for (std::size_t i = 0; i < disturbances_.size(); ++i) {
    s.disturbances.push_back(disturbances_[i]->CreateState(DisturbanceSeed(seed, i)));
  }
  return s;
}

void Environment::Advance(double dt, EnvironmentState* s) const {
  UVTRACK_DASSERT(s->disturbances.size() == disturbances_.size());
  current_->Advance(dt, s);
  for (std::size_t i = 0; i < disturbances_.size(); ++i) disturbances_[i]->Advance(dt, s->disturbances[i].get());
}

Vector6 Environment::DisturbanceForce(const DisturbanceInput& in, const EnvironmentState& s) const {
  UVTRACK_DASSERT(s.disturbances.size() == disturbances_.size());
  Vector6 f = Vector6::Zero();
  for (std::size_t i = 0; i < disturbances_.size(); ++i) f += disturbances_[i]->Force(in, s.disturbances[i].get());
  return f;
}

}  // namespace uvtrack::environment
