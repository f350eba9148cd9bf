// The prescribed-time disturbance observer of Hong et al. (2024), J. Mar. Sci. Eng. 12(6):883,
// doi:10.3390/jmse12060883, Lemma 2 (header and docs/observers.md §3).
#include "uvtrack/estimation/prescribed_time_disturbance_observer.hpp"

#include <cmath>
#include <string>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"

namespace uvtrack::estimation {

namespace {

struct PtdoState final : ObserverState {
  bool initialised = false;
  bool advanced = false;      ///< an Advance since the last Estimate
  double t0 = 0.0;            ///< time origin of the prescribed time: the first Estimate
  Vector6 d_hat = Vector6::Zero();
  Vector6 xi = Vector6::Zero();        ///< xi_{k+1}, set by Advance
  Vector6 g = Vector6::Zero();         ///< G_k = (1 - Phi_k) / h
  Vector6 half = Vector6::Zero();      ///< (1 - Phi_k) / 2 (trapezoidal weight of n_{k+1})
};

void RequireEntries(const Vector6& v, const char* key, const std::string& unit) {
  for (int i = 0; i < 6; ++i) {
    if (!(std::isfinite(v[i]) && v[i] >= 0.0)) {
      std::string m = "every entry must be finite and >= 0";
      m.append(unit).append(" (").append(kDofNames[i]).append(" is ").append(FormatNumber(v[i], 6)).append(")");
      throw Error::ForKey(key, m);
    }
  }
}

}  // namespace

PrescribedTimeDisturbanceObserver::PrescribedTimeDisturbanceObserver(PrescribedTimeDisturbanceObserverParams p,
                                                                     double period, model::VehicleParams nominal)
    : p_(p), period_(period), model_(std::move(nominal)) {
  if (!(std::isfinite(period) && period > 0.0)) {
    std::string m = "prescribed_time_disturbance_observer: the sample period must be finite and > 0 s (got ";
    m.append(FormatNumber(period, 6)).append(")");
    throw Error(m);
  }
  RequireEntries(p_.k0, "k0", " 1/s");
  RequireEntries(p_.c0, "c0", "");
  if (!(std::isfinite(p_.prescribed_time) && p_.prescribed_time > 0.0)) {
    std::string m = "must be finite and > 0 s (got ";
    m.append(FormatNumber(p_.prescribed_time, 6)).append(")");
    throw Error::ForKey("prescribed_time", m);
  }
  const double varpi_max = std::log(2.0) / p_.prescribed_time;
  if (!(std::isfinite(p_.varpi) && p_.varpi > 0.0 && p_.varpi <= varpi_max)) {
    std::string m = "must be in (0, ln(2) / prescribed_time] = (0, ";
    m.append(FormatNumber(varpi_max, 6))
        .append("] 1/s (Hong et al. 2024, Lemma 2; got ")
        .append(FormatNumber(p_.varpi, 6))
        .append(")");
    throw Error::ForKey("varpi", m);
  }
  const double sign = p_.gain_reading == PtdoGainReading::kSigned ? -1.0 : 1.0;
  bool any = false;
  for (int i = 0; i < 6; ++i) {
    const bool on = p_.k0[i] > 0.0 || p_.c0[i] > 0.0;
    any = any || on;
    active_[i] = (on && !model_.locked().has(i)) ? 1.0 : 0.0;
    l_inf_[i] = p_.k0[i] + sign * p_.c0[i] * p_.varpi;
    if (on && !(l_inf_[i] > 0.0)) {
      std::string m = "with gain_reading signed the gain after the prescribed time, k0 - c0 varpi, must be > 0 (";
      m.append(kDofNames[i]).append(": ").append(FormatNumber(p_.k0[i], 6)).append(" - ");
      m.append(FormatNumber(p_.c0[i], 6)).append(" * ").append(FormatNumber(p_.varpi, 6)).append(")");
      throw Error::ForKey("k0", m);
    }
  }
  if (!any) throw Error::ForKey("k0", "k0 or c0 must be > 0 on at least one DOF (both are 0 everywhere)");
  M_ = active_.asDiagonal() * model_.M();
}

double PrescribedTimeDisturbanceObserver::Zeta(double s) const {
  const double T = p_.prescribed_time;
  return s < T ? std::expm1(p_.varpi * (T - s)) : std::exp(p_.varpi * (s - T));
}

Vector6 PrescribedTimeDisturbanceObserver::Transition(double a, double b) const {
  const double T = p_.prescribed_time;
  const double tol = 1e-9 * period_;
  if (std::abs(a - T) <= tol) a = T;
  if (std::abs(b - T) <= tol) b = T;
  const double dt = b - a;
  Vector6 phi;
  if (b < T) {
    // int_a^b mu = ln zeta(a) - ln zeta(b) (zeta decreasing to 0 at T).
    const double ratio = Zeta(b) / Zeta(a);
    for (int i = 0; i < 6; ++i) phi[i] = std::exp(-p_.k0[i] * dt) * std::pow(ratio, p_.c0[i]);
  } else if (a < T) {
    // The period reaches T: the integral of mu diverges on every DOF with C0 > 0.
    for (int i = 0; i < 6; ++i) phi[i] = p_.c0[i] > 0.0 ? 0.0 : std::exp(-p_.k0[i] * dt);
  } else {
    for (int i = 0; i < 6; ++i) phi[i] = std::exp(-l_inf_[i] * dt);
  }
  return phi;
}

std::unique_ptr<ObserverState> PrescribedTimeDisturbanceObserver::CreateState() const {
  return std::make_unique<PtdoState>();
}

Vector6 PrescribedTimeDisturbanceObserver::Estimate(double t, const control::MeasuredState& x,
                                                    ObserverState* state) const {
  auto& s = static_cast<PtdoState&>(*state);
  if (!s.initialised) {
    s.initialised = true;
    s.t0 = t;  // the prescribed time runs from here
    s.d_hat.setZero();
    s.advanced = false;
    return s.d_hat;
  }
  if (s.advanced) {
    // The model knows no current: nu_r = nu.
    const Vector6 n = model_.BiasForce(x.R_NB, x.nu, x.nu);
    s.d_hat = (s.xi + s.g.cwiseProduct(M_ * x.nu) + s.half.cwiseProduct(n)).cwiseProduct(active_);
    s.advanced = false;
  }
  return s.d_hat;
}

void PrescribedTimeDisturbanceObserver::Advance(double t, const control::MeasuredState& x, const Vector6& tau,
                                                ObserverState* state) const {
  auto& s = static_cast<PtdoState&>(*state);
  if (!s.initialised) {  // Advance before any Estimate: start the clock here, zero estimate
    s.initialised = true;
    s.t0 = t;
    s.d_hat.setZero();
  }
  const double a = t - s.t0;
  const Vector6 phi = Transition(a, a + period_);
  const Vector6 one_minus = Vector6::Ones() - phi;
  s.g = one_minus / period_;
  s.half = 0.5 * one_minus;
  const Vector6 n = model_.BiasForce(x.R_NB, x.nu, x.nu);
  // d_hat_{k+1} = Phi d_hat_k + (1 - Phi) [(p_{k+1} - p_k) / h + (n_k + n_{k+1}) / 2 - tau_k]:
  // everything but the terms of sample k+1 (added by the next Estimate).
  s.xi = (phi.cwiseProduct(s.d_hat) + s.half.cwiseProduct(n) - one_minus.cwiseProduct(tau) -
          s.g.cwiseProduct(M_ * x.nu))
             .cwiseProduct(active_);
  s.advanced = true;
}

}  // namespace uvtrack::estimation
