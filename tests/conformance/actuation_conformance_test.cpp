// Conformance suite for every actuation type (architecture.md §8): written once against the
// actuation::Actuation interface and run over every example of the actuation registry
// (actuation::ActuationExamples(): the shipped vehicles' default actuations, the shipped layouts
// of vehicles/actuation/ and option variants of them), plus two synthetic layouts with options no
// shipped layout has (allocation weights, a deadband). A new actuation type gets the whole battery
// through its Registration's examples (src/actuation/registry.cpp).
//
// Properties checked for each case:
//  - interface consistency: channel count, channels -> applied tau, initial states;
//  - limits hold for random (also infeasible) commands: every channel stays inside its hard
//    limits, a rate limit is respected between samples, and for direct generalized-force
//    actuation the applied tau stays inside [tau_min, tau_max]; an actuation with a finite bound
//    reports saturation, one without any never does;
//  - unactuated DOFs receive exactly zero force and have zero limits;
//  - zero command -> exactly zero force and no saturation, from rest and after any command
//    history once the actuator has settled (no deadband, stiction or lag artefact);
//  - a feasible tau (inside the convex hull of tau_min_j e_j, tau_max_j e_j) is reproduced after
//    the actuator settles, without saturation;
//  - determinism and state isolation (bit-identical outputs for the same command sequence, even
//    when another state is driven in between);
//  - no heap allocation in SetCommand()/Evaluate() (tests/test_utilities/alloc_counter.hpp);
//  - the exported constraint set (constraints(): tau = B u, u_min <= u <= u_max, per-sample
//    |du| <= du_max) is well formed, agrees with the channels, holds for every applied force, and
//    is tight: for random directions w the support point tau* = B u* (u* at the limits, picked by
//    the sign of B' w) is on the boundary -- commanding it scaled by 1 + 1e-3 always saturates and
//    never pushes w' tau past w' tau*; where the allocation is exact (generalized force, as many
//    thrusters as actuated DOFs) tau* scaled by 1 - 1e-3 is reproduced without saturation, and
//    with first-order thrusters the thrust state u* applies exactly tau*.
// Over the registry itself: every registered type has examples with unique names that build into
// an actuation of that type; an example marked as a vehicle's default builds the same actuation as
// the vehicle file; and a broken spec of every registered type is refused with an Error whose
// key() names the broken field.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <ostream>
#include <random>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "test_utilities/alloc_counter.hpp"
#include "uvtrack/actuation/fins_propeller.hpp"
#include "uvtrack/actuation/generalized_force.hpp"
#include "uvtrack/actuation/registry.hpp"
#include "uvtrack/actuation/thrusters.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::actuation {
namespace {

constexpr int kSubsteps = 2;  // RK4 plant steps per controller sample

struct ActuationCase {
  std::shared_ptr<const Actuation> actuation;
  double period = 0.01;                          ///< s, controller sample period (the build context's)
  std::vector<double> channel_min, channel_max;  ///< hard limits of each channel
  std::vector<double> channel_step_max;          ///< largest change per sample (rate limit), inf if none
  /// Applied tau implied by the channel values (consistency of Evaluate's two outputs).
  std::function<Vector6(const double*)> channels_to_tau;
  Vector6 feasible_tolerance = Vector6::Zero();  ///< allowed |applied - tau| for a feasible tau
  double settle_time = 0.0;                      ///< s for a held command to be reached
  bool tau_limits_are_hard = false;              ///< applied tau in [tau_min, tau_max] for any command
  bool allocation_is_exact = false;  ///< every tau of the constraint set is allocated exactly (B is square on
                                     ///< the actuated rows), so an interior tau is reproduced unsaturated
  bool states_are_inputs = false;    ///< the continuous states are the inputs u (first-order thrusters)
  /// Allowed |applied force| of a settled zero command, and added to feasible_tolerance: what a
  /// physical thruster model (one_state, two_state) leaves after settle_time. Its spin-down and
  /// spin-up near zero speed are not exponential (the local time constant grows like 1/|omega|),
  /// so a finite settle time leaves a bounded remainder, not e^-40 (docs/actuation.md §3.12.1).
  Vector6 settled_force_tolerance = Vector6::Zero();
  /// False for thruster models whose steady state is not the command (shaft friction of one_state
  /// / two_state): the properties that need a held command to be reproduced are skipped.
  bool settles_on_command = true;
  /// The relative velocity of every Evaluate (and the sensed velocity of every SetCommand): the
  /// example's nu_r (zero for the speed-independent types, the design speed for fins_propeller).
  Vector6 nu_r = Vector6::Zero();
};

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- generalized force ----

ActuationCase FromGeneralizedForce(std::shared_ptr<const GeneralizedForceActuation> a) {
  ActuationCase c;
  const GeneralizedForceParams& p = a->params();
  c.period = a->control_period() > 0.0 ? a->control_period() : 0.01;
  for (int j = 0; j < 6; ++j) {
    if (!p.actuated.has(j)) continue;
    c.channel_min.push_back(p.tau_min[j]);
    c.channel_max.push_back(p.tau_max[j]);
    c.channel_step_max.push_back(p.rate_limit[j] > 0 ? p.rate_limit[j] * a->control_period() : kInf);
  }
  const DofMask mask = p.actuated;
  c.channels_to_tau = [mask](const double* ch) {
    Vector6 tau = Vector6::Zero();
    for (int j = 0, k = 0; j < 6; ++j) {
      if (mask.has(j)) tau[j] = ch[k++];
    }
    return tau;
  };
  // A slew of at most |tau_max - tau_min| at the rate limit, with margin.
  double settle = 0.0;
  for (int j = 0; j < 6; ++j) {
    if (p.rate_limit[j] > 0) {
      const double span = std::min(p.tau_max[j] - p.tau_min[j], 1e4);  // commands stay below 1e4 (RandomCommand)
      settle = std::max(settle, 2.0 * span / p.rate_limit[j]);
    }
  }
  c.settle_time = settle + 2 * c.period;
  c.tau_limits_are_hard = true;
  c.allocation_is_exact = true;
  c.actuation = std::move(a);
  return c;
}

// ---- thrusters ----

ActuationCase FromThrusters(std::shared_ptr<const ThrusterActuation> a, double period) {
  ActuationCase c;
  c.period = period;
  const ThrusterParams& p = a->params();
  double max_reversal = 0.0;
  for (int i = 0; i < a->num_thrusters(); ++i) max_reversal = std::max(max_reversal, a->reversal_threshold(i));
  for (const auto& t : p.thrusters) {
    c.channel_min.push_back(t.f_min);
    c.channel_max.push_back(t.f_max);
    // First-order lag: |f_dot| <= (f_max - f_min) / T_f, and the simulator step adds nothing more.
    double step = kInf;
    if (p.dynamics == ThrusterParams::Dynamics::kFirstOrder) {
      step = (t.f_max - t.f_min) / p.time_constant * period;
    } else if (p.dynamics == ThrusterParams::Dynamics::kPropellerSpeed) {
      // f = k w|w| with |w|, |w_c| <= w_max = sqrt(F / k), F = max(f_max, -f_min):
      // |f_dot| = 2 k |w| |w_c - w| / T <= 4 F / T.
      step = 4.0 * std::max(t.f_max, -t.f_min) / p.time_constant * period;
    } else if (p.dynamics == ThrusterParams::Dynamics::kOneState && !p.coulomb_friction && !p.viscous_friction) {
      // Frictionless: |w| <= w_max = sqrt(F / k) and |tau_cmd| <= K_q w_max^2, so
      // |f_dot| = 2 k |w| |tau_cmd - K_q w|w|| / J <= 4 K_q F w_max / J.
      const double F = std::max(t.f_max, -t.f_min);
      const double k = t.thrust_coefficient.value_or(p.thrust_coefficient);
      step = 4.0 * *p.torque_coefficient * F * std::sqrt(F / k) / *p.rotor_inertia * period;
    }
    c.channel_step_max.push_back(step);
  }
  if (a->has_command_channels()) {
    // "<name>.cmd": the held allocated command, inside the box, free to jump at each sample.
    for (const auto& t : p.thrusters) {
      c.channel_min.push_back(t.f_min);
      c.channel_max.push_back(t.f_max);
      c.channel_step_max.push_back(kInf);
    }
  }
  const ThrusterActuation::ConfigurationMatrix T = a->configuration_matrix();
  const int n = a->num_thrusters();
  c.channels_to_tau = [T, n](const double* ch) {
    Vector6 tau = Vector6::Zero();
    for (int i = 0; i < n; ++i) tau += T.col(i) * ch[i];
    return tau;
  };
  // The deadband changes each thrust by less than `deadband`, and from rest the reversal gate
  // holds a thrust below its threshold F_i at zero: |d tau_j| < (deadband + max F_i) sum_i |T_ji|.
  c.feasible_tolerance = (p.deadband + max_reversal) * T.cwiseAbs().rowwise().sum();
  // First-order lag: 40 time constants leave e^-40 ~ 4e-18 of a step.
  // Propeller speed: the speed error decays as e^-t/T, the thrust error with it (f is smooth in w).
  c.settle_time =
      (p.dynamics != ThrusterParams::Dynamics::kNone ? 40.0 * p.time_constant : 0.0) + 2 * period;
  if (p.dynamics == ThrusterParams::Dynamics::kOneState || p.dynamics == ThrusterParams::Dynamics::kTwoState) {
    // Frictionless one_state: a spin-down from any speed leaves |w| <= J / (K_q t), so
    // |f| <= k J^2 / (K_q t)^2, and a spin-up from rest to w_c leaves f_c sech^2(w_c K_q t / J)
    // <= 0.44 k J^2 / (K_q t)^2. Settling for t = (J / K_q) sqrt(k / e) leaves at most e = 1e-4 F.
    // two_state: the same 1/t law with the steady-state coefficients (c_Q, c_T) in place of
    // (K_q, k); it has no closed form, so 4 times that time and 1e-3 F are allowed.
    double e = 0.0, t_settle = 0.0;
    for (int i = 0; i < a->num_thrusters(); ++i) {
      const double F = std::max(p.thrusters[i].f_max, -p.thrusters[i].f_min);
      const double J = *p.rotor_inertia;
      if (p.dynamics == ThrusterParams::Dynamics::kOneState) {
        e = std::max(e, 1e-4 * F);
        t_settle = std::max(t_settle, J / *p.torque_coefficient * std::sqrt(a->thrust_coefficient(i) / (1e-4 * F)));
      } else {
        const auto& ss = a->steady_state_coefficients();
        e = std::max(e, 1e-3 * F);
        t_settle = std::max(t_settle, 4.0 * J / ss.c_q * std::sqrt(ss.c_t / (1e-4 * F)));
      }
    }
    c.settle_time = t_settle + 2 * period;
    c.settled_force_tolerance = e * T.cwiseAbs().rowwise().sum();
    c.settles_on_command = !p.coulomb_friction && !p.viscous_friction && !p.static_friction;
    c.feasible_tolerance += c.settled_force_tolerance;
  }
  c.tau_limits_are_hard = false;  // the thrust box is the hard limit; T*box reaches beyond tau_min/max
  c.allocation_is_exact = n == a->actuated().count();
  c.states_are_inputs = p.dynamics == ThrusterParams::Dynamics::kFirstOrder;
  c.actuation = std::move(a);
  return c;
}

// ---- fins and propeller ----

ActuationCase FromFinsPropeller(std::shared_ptr<const FinsPropellerActuation> a, double period, const Vector6& nu_r) {
  ActuationCase c;
  c.period = period;
  c.nu_r = nu_r;
  const ActuationConstraints& k = a->constraints();
  const FinsPropellerSpec& s = a->spec();
  // The inputs (propeller thrust and torque, fin lifts and drags at the design flow): the box of
  // constraints(), free to jump (the forces follow n and delta, whose steps are bounded below).
  for (int i = 0; i < k.num_inputs(); ++i) {
    c.channel_min.push_back(k.u_min[i]);
    c.channel_max.push_back(k.u_max[i]);
    c.channel_step_max.push_back(kInf);
  }
  // Propeller rpm and fin angles (deg): amplitude limits; a first-order lag moves at most
  // 2 limit / T per second, a rate limit at most the rate.
  const double n_max = s.propeller.n_max_rpm;
  c.channel_min.push_back(-n_max);
  c.channel_max.push_back(n_max);
  c.channel_step_max.push_back(
      std::min(2.0 * n_max / s.propeller.time_constant, s.propeller.rate_limit_rpm_per_s.value_or(kInf)) * period);
  double settle = 40.0 * s.propeller.time_constant +
                  (s.propeller.rate_limit_rpm_per_s ? 2.0 * n_max / *s.propeller.rate_limit_rpm_per_s : 0.0);
  const double deg = 180.0 / 3.14159265358979323846;
  for (const FinSpec& f : s.fins) {
    c.channel_min.push_back(-f.max_angle * deg);
    c.channel_max.push_back(f.max_angle * deg);
    c.channel_step_max.push_back(std::min(2.0 * f.max_angle / f.time_constant, f.rate_limit.value_or(kInf)) * deg *
                                 period);
    settle = std::max(settle, 40.0 * f.time_constant + (f.rate_limit ? 2.0 * f.max_angle / *f.rate_limit : 0.0));
  }
  // The allocation residuals: no bound.
  for (int j = 0; j < 6; ++j) {
    c.channel_min.push_back(-kInf);
    c.channel_max.push_back(kInf);
    c.channel_step_max.push_back(kInf);
  }
  const Eigen::Matrix<double, 6, Eigen::Dynamic> B = k.B;
  const int m = k.num_inputs();
  c.channels_to_tau = [B, m](const double* ch) {
    Vector6 tau = Vector6::Zero();
    for (int i = 0; i < m; ++i) tau += B.col(i) * ch[i];
    return tau;
  };
  // A feasible tau is reproduced on the commanded DOFs; on the others (sway and heave always,
  // roll for a cross layout) the force is the fins' / propeller's by-product of the commanded
  // ones, which no allocation can choose: there the check is tau = B u (EveryAppliedForce...).
  for (int j = 0; j < 6; ++j) {
    if (a->actuated().has(j) && !a->commanded().has(j)) c.feasible_tolerance[j] = kInf;
  }
  c.settle_time = settle + 2 * period;
  c.tau_limits_are_hard = false;   // the by-product DOFs have zero pure-DOF limits but receive force
  c.allocation_is_exact = false;   // more inputs than commanded DOFs (lift and drag of each fin)
  c.states_are_inputs = false;     // the states are n and delta, not forces
  c.actuation = std::move(a);
  return c;
}

/// The case of any built actuation (a registered type the suite does not know yet fails here).
ActuationCase FromBuilt(const std::shared_ptr<const Actuation>& a, double period, const Vector6& nu_r) {
  if (auto gf = std::dynamic_pointer_cast<const GeneralizedForceActuation>(a)) return FromGeneralizedForce(gf);
  if (auto th = std::dynamic_pointer_cast<const ThrusterActuation>(a)) return FromThrusters(th, period);
  if (auto fp = std::dynamic_pointer_cast<const FinsPropellerActuation>(a)) return FromFinsPropeller(fp, period, nu_r);
  ADD_FAILURE() << "actuation type '" << a->type() << "': teach FromBuilt() its channel limits";
  return {};
}

ThrusterSpec Thruster(std::string name, Vector3 r, Vector3 e, double f_min, double f_max) {
  ThrusterSpec s;
  s.name = std::move(name);
  s.position = r;
  s.direction = e;
  s.f_min = f_min;
  s.f_max = f_max;
  return s;
}

// A fully actuated 6-thruster ROV (our own layout): two surge thrusters at y = +-0.2 m (X, N), one
// sway thruster at the origin (Y), three vertical thrusters in a triangle (Z, K, M). Asymmetric
// thrust box (reverse thrust weaker) and one thruster twice as expensive.
ThrusterParams SixThrusterRovWeighted() {
  ThrusterParams p;
  p.thrusters = {Thruster("surge_port", {0.0, -0.2, 0.0}, {1, 0, 0}, -40, 50),
                 Thruster("surge_stbd", {0.0, 0.2, 0.0}, {1, 0, 0}, -40, 50),
                 Thruster("sway", {0.0, 0.0, 0.0}, {0, 1, 0}, -40, 50),
                 Thruster("vert_fwd", {0.3, 0.0, 0.0}, {0, 0, 1}, -40, 50),
                 Thruster("vert_aft_port", {-0.2, -0.2, 0.0}, {0, 0, 1}, -40, 50),
                 Thruster("vert_aft_stbd", {-0.2, 0.2, 0.0}, {0, 0, 1}, -40, 50)};
  p.weights = {1.0, 1.0, 2.0, 1.0, 1.0, 1.0};
  p.saturation = ThrusterParams::Saturation::kScale;
  return p;
}

// Underactuated (X, Z, N only) with a deadband and clip saturation.
ThrusterParams ThreeThrusterUnderactuatedDeadband() {
  ThrusterParams p;
  p.thrusters = {Thruster("port", {-0.3, -0.15, 0.0}, {1, 0, 0}, -20, 25),
                 Thruster("stbd", {-0.3, 0.15, 0.0}, {1, 0, 0}, -20, 25),
                 Thruster("vert", {0.0, 0.0, 0.0}, {0, 0, 1}, -20, 25)};
  p.saturation = ThrusterParams::Saturation::kClip;
  p.deadband = 0.5;
  return p;
}

// The physical thruster models (docs/actuation.md §3.12) on the weighted 6-thruster ROV, with
// round TEST values (not the identification of any thruster). Without friction a held command is
// reproduced in steady state; `stiction_reversal` adds Coulomb + breakaway friction, viscous
// friction and a 2 N reversal gate: those cases only take part in the properties that do not
// depend on steady-state accuracy (limits, zero force from rest, determinism, no allocation).
ThrusterParams SixThrusterRovOneState(bool stiction_reversal = false) {
  ThrusterParams p = SixThrusterRovWeighted();
  p.dynamics = ThrusterParams::Dynamics::kOneState;
  p.thrust_coefficient = 0.01;   // N s^2/rad^2 (test value)
  p.rotor_inertia = 0.01;        // kg m^2 (test value)
  p.torque_coefficient = 0.001;  // N m s^2/rad^2 (test value)
  if (stiction_reversal) {
    p.coulomb_friction = 0.02;
    p.static_friction = 0.05;
    p.viscous_friction = 1e-4;
    p.reversal_threshold = 2.0;
  }
  return p;
}

ThrusterParams SixThrusterRovTwoState(bool stiction_reversal = false) {
  ThrusterParams p = SixThrusterRovWeighted();
  p.dynamics = ThrusterParams::Dynamics::kTwoState;
  p.rotor_inertia = 0.001;  // test values from here on
  p.fluid_density = 1000.0;
  p.blade_area = 0.01;
  p.section_radius = 0.07;
  p.blade_pitch = 0.35;
  p.lift_coefficient = 1.0;
  p.drag_coefficient = 0.1;
  p.fluid_mass = 2.0;
  p.fluid_drag = 31.0;
  if (stiction_reversal) {
    p.coulomb_friction = 0.002;
    p.static_friction = 0.005;
    p.viscous_friction = 1e-5;
    p.reversal_threshold = 2.0;
  }
  return p;
}

struct CaseFactory {
  std::string name;
  ActuationSpec spec;
  double period = 0.01;
  Vector6 nu_r = Vector6::Zero();
  ActuationCase Make() const { return FromBuilt(BuildActuation(spec, {.control_period = period}), period, nu_r); }
};

void PrintTo(const CaseFactory& c, std::ostream* os) { *os << c.name; }

// ---- the case list: every registered example, then the synthetic layouts ----
std::vector<CaseFactory> Cases() {
  std::vector<CaseFactory> cases;
  for (const ActuationExample& e : ActuationExamples()) cases.push_back({e.name, e.spec, e.control_period, e.nu_r});
  cases.push_back({"synthetic_six_thruster_rov_weighted", SixThrusterRovWeighted()});
  cases.push_back({"synthetic_three_thruster_underactuated_deadband", ThreeThrusterUnderactuatedDeadband()});
  cases.push_back({"synthetic_six_thruster_rov_one_state", SixThrusterRovOneState()});
  cases.push_back({"synthetic_six_thruster_rov_one_state_stiction_reversal", SixThrusterRovOneState(true)});
  cases.push_back({"synthetic_six_thruster_rov_two_state", SixThrusterRovTwoState()});
  cases.push_back({"synthetic_six_thruster_rov_two_state_stiction_reversal", SixThrusterRovTwoState(true)});
  return cases;
}

/// True when some input has a finite bound (the actuation can saturate at all).
bool HasFiniteBound(const ActuationConstraints& c) {
  for (int i = 0; i < c.num_inputs(); ++i) {
    if (std::isfinite(c.u_min[i]) || std::isfinite(c.u_max[i]) || std::isfinite(c.du_max[i])) return true;
  }
  return false;
}

// Drives one actuation state the way the simulator does: SetCommand at each controller sample
// (zero-order hold), then kSubsteps classic RK4 steps of the actuator states, with Evaluate in
// every stage. All buffers are allocated in the constructor so the loop itself is heap-free.
class Runner {
 public:
  Runner(const Actuation& a, double period, const Vector6& nu_r = Vector6::Zero())
      : a_(a),
        period_(period),
        nu_r_(nu_r),
        state_(a.CreateState()),
        n_(a.num_states()),
        x_(n_ + 1, 0.0),
        k_(4 * (n_ + 1), 0.0),
        tmp_(n_ + 1, 0.0) {
    a_.InitialStates(x_.data());
  }

  ActuationState& state() { return *state_; }
  const std::vector<double>& x() const { return x_; }

  void Command(double t, const Vector6& tau) { a_.SetCommand(t, tau, nu_r_, state_.get()); }

  void Advance() {
    const double h = period_ / kSubsteps;
    Vector6 tau;
    double* k1 = k_.data();
    double* k2 = k1 + n_ + 1;
    double* k3 = k2 + n_ + 1;
    double* k4 = k3 + n_ + 1;
    for (int s = 0; s < kSubsteps; ++s) {
      a_.Evaluate(x_.data(), *state_, nu_r_, k1, &tau, nullptr);
      for (int i = 0; i < n_; ++i) tmp_[i] = x_[i] + 0.5 * h * k1[i];
      a_.Evaluate(tmp_.data(), *state_, nu_r_, k2, &tau, nullptr);
      for (int i = 0; i < n_; ++i) tmp_[i] = x_[i] + 0.5 * h * k2[i];
      a_.Evaluate(tmp_.data(), *state_, nu_r_, k3, &tau, nullptr);
      for (int i = 0; i < n_; ++i) tmp_[i] = x_[i] + h * k3[i];
      a_.Evaluate(tmp_.data(), *state_, nu_r_, k4, &tau, nullptr);
      for (int i = 0; i < n_; ++i) x_[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
  }

  /// Overwrites the continuous actuator states (size num_states()).
  void SetStates(const double* x) { std::copy(x, x + n_, x_.begin()); }

  /// Applied tau and channel values at the current state.
  void Output(Vector6* tau, double* channels) {
    a_.Evaluate(x_.data(), *state_, nu_r_, tmp_.data(), tau, channels);
  }

 private:
  const Actuation& a_;
  double period_;
  Vector6 nu_r_;
  std::unique_ptr<ActuationState> state_;
  int n_;
  std::vector<double> x_, k_, tmp_;
};

// Random commands spanning about three times the limits (finite scale where a limit is absent),
// including the unactuated DOFs.
Vector6 RandomCommand(const Actuation& a, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector6 tau;
  for (int j = 0; j < 6; ++j) {
    double scale = std::max(std::abs(a.tau_min()[j]), std::abs(a.tau_max()[j]));
    if (!(scale > 0.0) || scale > 1e6) scale = 100.0;
    tau[j] = 3.0 * scale * u(*rng);
  }
  return tau;
}

class ActuationConformance : public ::testing::TestWithParam<CaseFactory> {
 protected:
  void SetUp() override { c_ = GetParam().Make(); }
  const Actuation& a() const { return *c_.actuation; }
  int num_channels() const { return static_cast<int>(a().channel_names().size()); }
  ActuationCase c_;
};

TEST_P(ActuationConformance, InterfaceIsConsistent) {
  ASSERT_EQ(static_cast<int>(c_.channel_min.size()), num_channels());
  EXPECT_GE(a().num_states(), 0);
  EXPECT_FALSE(a().type().empty());
  EXPECT_GT(a().actuated().count(), 0);
  for (int j = 0; j < 6; ++j) {
    if (!a().actuated().has(j)) continue;
    // Zero force must be allowed on every actuated DOF (the feasible set contains tau = 0).
    EXPECT_LE(a().tau_min()[j], 0.0) << kDofNames[j];
    EXPECT_GE(a().tau_max()[j], 0.0) << kDofNames[j];
  }
  for (const auto& name : a().channel_names()) EXPECT_FALSE(name.empty());
  // A fresh state applies no force; the initial states are inside the channel limits.
  Runner r(a(), c_.period, c_.nu_r);
  Vector6 tau;
  std::vector<double> ch(num_channels());
  r.Output(&tau, ch.data());
  EXPECT_EQ(tau.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_FALSE(r.state().saturated);
}

TEST_P(ActuationConformance, LimitsHoldForRandomCommands) {
  Runner r(a(), c_.period, c_.nu_r);
  std::mt19937_64 rng(20240611);
  const int nc = num_channels();
  std::vector<double> ch(nc), prev(nc, 0.0);
  Vector6 tau;
  int saturated_samples = 0;
  for (int k = 0; k < 1500; ++k) {
    // Hold each random command for 1..5 samples.
    const Vector6 cmd = RandomCommand(a(), &rng);
    const int hold = 1 + static_cast<int>(rng() % 5);
    for (int h = 0; h < hold; ++h) {
      r.Command(k * c_.period, cmd);
      saturated_samples += r.state().saturated ? 1 : 0;
      r.Advance();
      r.Output(&tau, ch.data());
      for (int i = 0; i < nc; ++i) {
        const double eps = 1e-9 * (1.0 + std::abs(c_.channel_max[i]) + std::abs(c_.channel_min[i]));
        ASSERT_GE(ch[i], c_.channel_min[i] - eps) << a().channel_names()[i] << " sample " << k;
        ASSERT_LE(ch[i], c_.channel_max[i] + eps) << a().channel_names()[i] << " sample " << k;
        ASSERT_LE(std::abs(ch[i] - prev[i]), c_.channel_step_max[i] * (1.0 + 1e-9) + eps)
            << a().channel_names()[i] << " sample " << k;
        prev[i] = ch[i];
      }
      const Vector6 from_channels = c_.channels_to_tau(ch.data());
      ASSERT_LT((from_channels - tau).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + tau.cwiseAbs().maxCoeff()));
      if (c_.tau_limits_are_hard) {
        for (int j = 0; j < 6; ++j) {
          ASSERT_GE(tau[j], a().tau_min()[j]) << kDofNames[j];
          ASSERT_LE(tau[j], a().tau_max()[j]) << kDofNames[j];
        }
      }
    }
  }
  if (HasFiniteBound(a().constraints())) {
    // Commands up to 3x the limits must have hit the limits (the flag is not stuck at false).
    EXPECT_GT(saturated_samples, 0);
  } else {
    // Nothing to saturate against: the flag must never be set (it is not stuck at true either).
    EXPECT_EQ(saturated_samples, 0);
  }
}

TEST_P(ActuationConformance, UnactuatedDofsGetZero) {
  const DofMask act = a().actuated();
  for (int j = 0; j < 6; ++j) {
    if (act.has(j)) continue;
    EXPECT_EQ(a().tau_min()[j], 0.0) << kDofNames[j];
    EXPECT_EQ(a().tau_max()[j], 0.0) << kDofNames[j];
  }
  Runner r(a(), c_.period, c_.nu_r);
  std::mt19937_64 rng(5);
  std::vector<double> ch(num_channels());
  Vector6 tau;
  for (int k = 0; k < 300; ++k) {
    r.Command(k * c_.period, RandomCommand(a(), &rng));
    r.Advance();
    r.Output(&tau, ch.data());
    for (int j = 0; j < 6; ++j) {
      if (!act.has(j)) {
        ASSERT_EQ(tau[j], 0.0) << kDofNames[j] << " sample " << k;
      }
    }
  }
}

TEST_P(ActuationConformance, FeasibleTauIsReproduced) {
  if (!c_.settles_on_command) GTEST_SKIP() << "shaft friction: the steady state is not the command";
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const DofMask act = a().actuated();
  const int settle_samples = static_cast<int>(std::ceil(c_.settle_time / c_.period));
  std::vector<double> ch(num_channels());
  for (int k = 0; k < 25; ++k) {
    // A point of the cross-polytope with vertices tau_max_j e_j and tau_min_j e_j (limits capped
    // at 1000 where absent), shrunk to 0.8, plus noise on the unactuated DOFs (must be ignored).
    Vector6 c = Vector6::Zero();
    for (int j = 0; j < 6; ++j) {
      if (act.has(j)) c[j] = u(rng);
    }
    c *= 0.8 / c.cwiseAbs().sum();
    Vector6 tau = Vector6::Zero(), cmd;
    for (int j = 0; j < 6; ++j) {
      if (!act.has(j)) continue;
      const double limit = c[j] > 0 ? a().tau_max()[j] : -a().tau_min()[j];
      tau[j] = c[j] * std::min(limit, 1000.0);
    }
    cmd = tau;
    for (int j = 0; j < 6; ++j) {
      if (!act.has(j)) cmd[j] = 50.0 * u(rng);
    }
    Runner r(a(), c_.period, c_.nu_r);
    Vector6 applied;
    for (int s = 0; s < settle_samples; ++s) {
      r.Command(s * c_.period, cmd);
      r.Advance();
    }
    r.Command(settle_samples * c_.period, cmd);
    EXPECT_FALSE(r.state().saturated) << "sample " << k << " tau = " << tau.transpose();
    r.Output(&applied, ch.data());
    for (int j = 0; j < 6; ++j) {
      EXPECT_NEAR(applied[j], tau[j], c_.feasible_tolerance[j] + 1e-9 * (1.0 + std::abs(tau[j])))
          << kDofNames[j] << " sample " << k;
    }
  }
}

TEST_P(ActuationConformance, DeterministicAndStatesAreIndependent) {
  const int nc = num_channels();
  const int samples = 400;
  auto run = [&](bool interleave) {
    Runner r(a(), c_.period, c_.nu_r), other(a(), c_.period, c_.nu_r);
    std::mt19937_64 rng(3), rng_other(4);
    std::vector<double> out;
    std::vector<double> ch(nc);
    Vector6 tau;
    for (int k = 0; k < samples; ++k) {
      r.Command(k * c_.period, RandomCommand(a(), &rng));
      if (interleave) {
        other.Command(k * c_.period, RandomCommand(a(), &rng_other));
        other.Advance();
      }
      r.Advance();
      r.Output(&tau, ch.data());
      out.insert(out.end(), tau.data(), tau.data() + 6);
      out.insert(out.end(), ch.begin(), ch.end());
      out.push_back(r.state().saturated ? 1.0 : 0.0);
    }
    return out;
  };
  const std::vector<double> a1 = run(false), a2 = run(false), a3 = run(true);
  ASSERT_EQ(a1.size(), a2.size());
  ASSERT_EQ(a1.size(), a3.size());
  EXPECT_EQ(std::memcmp(a1.data(), a2.data(), a1.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a1.data(), a3.data(), a1.size() * sizeof(double)), 0);
}

TEST_P(ActuationConformance, NoHeapAllocationInSetCommandOrEvaluate) {
  Runner r(a(), c_.period, c_.nu_r);
  std::mt19937_64 rng(17);
  std::vector<Vector6> commands;
  for (int k = 0; k < 500; ++k) commands.push_back(RandomCommand(a(), &rng));
  std::vector<double> ch(num_channels());
  Vector6 tau;
  double checksum = 0.0;
  std::uint64_t allocations = 0;
  {
    uvtrack::testing::AllocationGuard guard;
    for (int k = 0; k < 500; ++k) {
      r.Command(k * c_.period, commands[k]);
      r.Advance();
      r.Output(&tau, ch.data());
      checksum += tau.sum();
    }
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(std::isfinite(checksum));
}

// ---- the exported constraint set ----

// Rounding allowance of the constraint checks: the bounds are enforced by clamping (exact) and the
// rate limiter's held + dv (one rounding), so 4 ulp of the compared magnitudes; tau = B u is
// summed in another order than Evaluate's tau += t_i f_i, which errs by at most n ulp of
// sum_i |B_ji u_i| (16 ulp allowed).
constexpr double kUlp = std::numeric_limits<double>::epsilon();

TEST_P(ActuationConformance, ConstraintSetIsWellFormedAndMatchesTheChannels) {
  const ActuationConstraints& c = a().constraints();
  const int m = c.num_inputs();
  ASSERT_GT(m, 0);
  ASSERT_LE(m, num_channels());
  ASSERT_EQ(c.u_min.size(), m);
  ASSERT_EQ(c.u_max.size(), m);
  ASSERT_EQ(c.du_max.size(), m);
  for (int i = 0; i < m; ++i) {
    const std::string& name = a().channel_names()[i];
    EXPECT_LE(c.u_min[i], 0.0) << name;  // zero force is always applicable
    EXPECT_GE(c.u_max[i], 0.0) << name;
    EXPECT_LT(c.u_min[i], c.u_max[i]) << name;
    EXPECT_GT(c.du_max[i], 0.0) << name;
    // The inputs are the first m channels: same limits (1e300 = unlimited is exported as inf).
    auto same = [](double exported, double channel) {
      return exported == channel || (std::isinf(exported) && std::abs(channel) >= 1e300 && exported * channel > 0);
    };
    EXPECT_TRUE(same(c.u_min[i], c_.channel_min[i])) << name << ": " << c.u_min[i] << " vs " << c_.channel_min[i];
    EXPECT_TRUE(same(c.u_max[i], c_.channel_max[i])) << name << ": " << c.u_max[i] << " vs " << c_.channel_max[i];
    if (std::isfinite(c.du_max[i])) {
      EXPECT_EQ(c.du_max[i], c_.channel_step_max[i]) << name;
    }
    // Column i of B is the force of a unit value of channel i.
    std::vector<double> unit(num_channels(), 0.0);
    unit[i] = 1.0;
    EXPECT_EQ(Vector6(c.B.col(i)), c_.channels_to_tau(unit.data())) << name;
  }
  for (int j = 0; j < 6; ++j) {
    const double row = c.B.row(j).cwiseAbs().maxCoeff();
    if (a().actuated().has(j)) {
      EXPECT_GT(row, 0.0) << kDofNames[j];
    } else {
      EXPECT_EQ(row, 0.0) << kDofNames[j];
    }
  }
}

TEST_P(ActuationConformance, EveryAppliedForceSatisfiesTheConstraints) {
  const ActuationConstraints& c = a().constraints();
  const int m = c.num_inputs();
  Runner r(a(), c_.period, c_.nu_r);
  std::mt19937_64 rng(777);
  std::vector<double> ch(num_channels());
  Eigen::VectorXd u(m), u_prev = Eigen::VectorXd::Zero(m);
  Vector6 tau;
  for (int k = 0; k < 1500; ++k) {
    const Vector6 cmd = RandomCommand(a(), &rng);
    const int hold = 1 + static_cast<int>(rng() % 4);
    for (int h = 0; h < hold; ++h) {
      r.Command(k * c_.period, cmd);
      r.Advance();
      r.Output(&tau, ch.data());
      for (int i = 0; i < m; ++i) u[i] = ch[i];
      for (int i = 0; i < m; ++i) {
        const std::string& name = a().channel_names()[i];
        ASSERT_GE(u[i], c.u_min[i] - 4 * kUlp * std::abs(c.u_min[i])) << name << " sample " << k;
        ASSERT_LE(u[i], c.u_max[i] + 4 * kUlp * std::abs(c.u_max[i])) << name << " sample " << k;
        const double step = std::abs(u[i] - u_prev[i]);
        ASSERT_LE(step, c.du_max[i] + 4 * kUlp * std::max(std::abs(u[i]), std::abs(u_prev[i])))
            << name << " sample " << k;
      }
      const Vector6 Bu = c.B * u;
      const Vector6 size = c.B.cwiseAbs() * u.cwiseAbs();
      for (int j = 0; j < 6; ++j) {
        ASSERT_LE(std::abs(Bu[j] - tau[j]), 16 * kUlp * size[j]) << kDofNames[j] << " sample " << k;
      }
      u_prev = u;
    }
  }
}

TEST_P(ActuationConformance, SupportPointsOfTheConstraintSetAreOnTheBoundary) {
  const ActuationConstraints& c = a().constraints();
  const int m = c.num_inputs();
  const int settle_samples = static_cast<int>(std::ceil(c_.settle_time / c_.period));
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> ch(num_channels());
  int checked = 0;
  for (int k = 0; k < 40; ++k) {
    // A random direction w of force space; inputs whose needed bound is infinite are left out by
    // zeroing w on the DOFs they act on (only unlimited generalized-force DOFs).
    Vector6 w = Vector6::Zero();
    for (int j = 0; j < 6; ++j) {
      if (a().actuated().has(j)) w[j] = U(rng);
    }
    Eigen::VectorXd g = c.B.transpose() * w;
    for (int i = 0; i < m; ++i) {
      if ((g[i] > 0 && std::isinf(c.u_max[i])) || (g[i] < 0 && std::isinf(c.u_min[i]))) {
        for (int j = 0; j < 6; ++j) {
          if (c.B(j, i) != 0.0) w[j] = 0.0;
        }
      }
    }
    g = c.B.transpose() * w;
    // u* maximizes w' B u over the box: each input at the bound its coefficient points to.
    Eigen::VectorXd u_star = Eigen::VectorXd::Zero(m);
    for (int i = 0; i < m; ++i) u_star[i] = g[i] > 0 ? c.u_max[i] : (g[i] < 0 ? c.u_min[i] : 0.0);
    const Vector6 tau_star = c.B * u_star;
    const double support = w.dot(tau_star);
    if (!(support > 0.0) || !std::isfinite(support)) continue;
    ++checked;
    const std::string what = "direction " + std::to_string(k);

    // (i) tau* is a support point: no other input of the box gets further along w.
    for (int s = 0; s < 200; ++s) {
      Eigen::VectorXd u(m);
      for (int i = 0; i < m; ++i) {
        const double lo = std::max(c.u_min[i], -1e3), hi = std::min(c.u_max[i], 1e3);
        u[i] = lo + (hi - lo) * 0.5 * (1.0 + U(rng));
      }
      ASSERT_LE(w.dot(c.B * u), support * (1.0 + 1e-12)) << what;
    }

    // (ii) Just outside: every sample saturates and the applied force stays inside along w.
    {
      Runner r(a(), c_.period, c_.nu_r);
      Vector6 applied;
      for (int s = 0; s <= settle_samples; ++s) {
        r.Command(s * c_.period, (1.0 + 1e-3) * tau_star);
        ASSERT_TRUE(r.state().saturated) << what << " sample " << s;
        r.Advance();
        r.Output(&applied, ch.data());
        ASSERT_LE(w.dot(applied), support * (1.0 + 1e-9)) << what << " sample " << s;
      }
    }

    // (iii) Just inside, where the allocation is exact: reproduced without saturation.
    if (c_.allocation_is_exact && c_.settles_on_command) {
      Runner r(a(), c_.period, c_.nu_r);
      const Vector6 target = (1.0 - 1e-3) * tau_star;
      for (int s = 0; s < settle_samples; ++s) {
        r.Command(s * c_.period, target);
        r.Advance();
      }
      r.Command(settle_samples * c_.period, target);
      EXPECT_FALSE(r.state().saturated) << what;
      Vector6 applied;
      r.Output(&applied, ch.data());
      for (int j = 0; j < 6; ++j) {
        EXPECT_NEAR(applied[j], target[j], c_.feasible_tolerance[j] + 1e-9 * (1.0 + std::abs(target[j])))
            << what << " " << kDofNames[j];
      }
    }

    // (iv) With first-order thrusters the boundary is attained by the actuator: thrusts u* apply tau*.
    if (c_.states_are_inputs) {
      Runner r(a(), c_.period, c_.nu_r);
      r.SetStates(u_star.data());
      Vector6 applied;
      r.Output(&applied, ch.data());
      const Vector6 size = c.B.cwiseAbs() * u_star.cwiseAbs();
      for (int j = 0; j < 6; ++j) EXPECT_LE(std::abs(applied[j] - tau_star[j]), 16 * kUlp * size[j]) << what;
    }
  }
  if (HasFiniteBound(c)) {
    EXPECT_GT(checked, 20);
  } else {
    EXPECT_EQ(checked, 0);  // unbounded in every direction: no support point exists
  }
}

TEST_P(ActuationConformance, ZeroCommandGivesZeroForce) {
  const int nc = num_channels();
  const int settle_samples = static_cast<int>(std::ceil(c_.settle_time / c_.period));
  std::vector<double> ch(nc);
  Vector6 tau;
  // From rest: exactly zero force and channels at every sample, never saturated.
  {
    Runner r(a(), c_.period, c_.nu_r);
    for (int s = 0; s <= settle_samples; ++s) {
      r.Command(s * c_.period, Vector6::Zero());
      ASSERT_FALSE(r.state().saturated) << "sample " << s;
      r.Advance();
      r.Output(&tau, ch.data());
      ASSERT_EQ(tau.cwiseAbs().maxCoeff(), 0.0) << "sample " << s;
      for (int i = 0; i < nc; ++i) ASSERT_EQ(ch[i], 0.0) << a().channel_names()[i] << " sample " << s;
    }
  }
  // After random commands, a held zero command is reached once the actuator has settled: exactly
  // without actuator states (held command, rate limiter, reversal gate), within the e^-40 left of
  // a lag otherwise; and the zero command itself does not saturate.
  if (!c_.settles_on_command) return;  // shaft friction: spin-down ends in a stick-slip chatter
  std::mt19937_64 rng(2024);
  for (int trial = 0; trial < 10; ++trial) {
    Runner r(a(), c_.period, c_.nu_r);
    double scale = 0.0;
    for (int k = 0; k < 50; ++k) {
      r.Command(k * c_.period, RandomCommand(a(), &rng));
      r.Advance();
      r.Output(&tau, ch.data());
      scale = std::max(scale, tau.cwiseAbs().maxCoeff());
    }
    for (int s = 0; s <= settle_samples; ++s) {
      r.Command((50 + s) * c_.period, Vector6::Zero());
      r.Advance();
    }
    r.Command((51 + settle_samples) * c_.period, Vector6::Zero());
    EXPECT_FALSE(r.state().saturated) << "trial " << trial;
    r.Output(&tau, ch.data());
    const double tol = a().num_states() > 0 ? 1e-12 * (1.0 + scale) : 0.0;
    for (int j = 0; j < 6; ++j) {
      EXPECT_LE(std::abs(tau[j]), std::max(tol, c_.settled_force_tolerance[j]))
          << "trial " << trial << ": tau = " << tau.transpose();
    }
  }
}

// Scheduled faults (docs/faults.md §2) through ActuationState::faults: every actuation names its
// actuators (non-empty, unique); faults with effectiveness 1 change nothing, bit for bit; every
// actuator failed gives exactly zero force; a stuck actuator's state derivatives are zero where
// the actuation says it can stick, and a stuck position set by SetActuatorPosition is kept.
TEST_P(ActuationConformance, FaultsAreAppliedInTheActuationsOwnPhysics) {
  const auto& names = a().actuator_names();
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  std::mt19937_64 rng(7);
  Runner healthy(a(), c_.period, c_.nu_r), unit(a(), c_.period, c_.nu_r), failed(a(), c_.period, c_.nu_r);
  unit.state().faults.assign(names.size(), ActuatorFault{});
  failed.state().faults.assign(names.size(), ActuatorFault{0.0, false});
  Vector6 t_h, t_u, t_f;
  for (int k = 0; k < 20; ++k) {
    const Vector6 cmd = RandomCommand(a(), &rng);
    for (Runner* r : {&healthy, &unit, &failed}) {
      r->Command(k * c_.period, cmd);
      r->Advance();
    }
    healthy.Output(&t_h, nullptr);
    unit.Output(&t_u, nullptr);
    failed.Output(&t_f, nullptr);
    ASSERT_TRUE(t_u == t_h) << "sample " << k << ": " << t_u.transpose() << " vs " << t_h.transpose();
    ASSERT_EQ(t_f.cwiseAbs().maxCoeff(), 0.0) << "sample " << k << ": " << t_f.transpose();
  }
  for (int i = 0; i < static_cast<int>(names.size()); ++i) {
    if (!a().StuckRefusal(i, std::nullopt).empty()) continue;
    SCOPED_TRACE(names[static_cast<std::size_t>(i)]);
    auto state = a().CreateState();
    state->faults.assign(names.size(), ActuatorFault{});
    state->faults[static_cast<std::size_t>(i)].stuck = true;
    std::vector<double> x(static_cast<std::size_t>(a().num_states()) + 1, 0.0), xd(x.size(), 0.0), xd_free(x.size(), 0.0);
    a().InitialStates(x.data());
    a().SetCommand(0.0, 3.0 * a().tau_max(), c_.nu_r, state.get());
    auto free_state = a().CreateState();
    a().SetCommand(0.0, 3.0 * a().tau_max(), c_.nu_r, free_state.get());
    Vector6 tau;
    a().Evaluate(x.data(), *state, c_.nu_r, xd.data(), &tau, nullptr);
    a().Evaluate(x.data(), *free_state, c_.nu_r, xd_free.data(), &tau, nullptr);
    // The stuck actuator's own state stops; some state moved in the free run.
    double moved = 0.0;
    for (int j = 0; j < a().num_states(); ++j) moved += std::abs(xd_free[static_cast<std::size_t>(j)]);
    EXPECT_GT(moved, 0.0);
    int changed = 0;
    for (int j = 0; j < a().num_states(); ++j) {
      if (xd[static_cast<std::size_t>(j)] != xd_free[static_cast<std::size_t>(j)]) {
        ++changed;
        EXPECT_EQ(xd[static_cast<std::size_t>(j)], 0.0) << "state " << j;
      }
    }
    EXPECT_LE(changed, 1);
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, ActuationConformance, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<CaseFactory>& info) { return info.param.name; });

// ---- the registry itself ----

TEST(ActuationRegistry, EveryTypeHasExamplesThatBuildIntoItsType) {
  const auto types = ActuationTypes();
  ASSERT_EQ(types.size(), std::variant_size_v<ActuationSpec>);
  std::set<std::string> names;
  std::vector<int> per_type(types.size(), 0);
  for (const ActuationExample& e : ActuationExamples()) {
    SCOPED_TRACE(e.name);
    EXPECT_TRUE(names.insert(e.name).second) << "example name used twice";
    ++per_type[e.spec.index()];
    EXPECT_EQ(&TypeInfoOf(e.spec), &types[e.spec.index()]);
    const auto a = BuildActuation(e.spec, {.control_period = e.control_period});
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->type(), TypeInfoOf(e.spec).tag);
    EXPECT_NO_THROW(scenario::LoadVehicle(e.vehicle)) << "not a shipped vehicle: " << e.vehicle;
  }
  for (std::size_t i = 0; i < types.size(); ++i) {
    const ComponentTypeInfo& info = types[i];
    EXPECT_GT(per_type[i], 0) << info.tag << " has no example";
    EXPECT_FALSE(info.summary.empty()) << info.tag;
    EXPECT_EQ(FindActuationType(info.tag), &info);
    for (std::string_view alias : info.aliases) EXPECT_EQ(FindActuationType(alias), &info) << alias;
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(UVTRACK_SOURCE_DIR) / std::string(info.doc)))
        << info.tag << ": " << info.doc;
  }
  EXPECT_EQ(FindActuationType("no_such_actuation"), nullptr);
}

/// Everything that makes two actuations behave the same, as numbers (and the type and channels).
std::pair<std::string, std::vector<double>> Fingerprint(const Actuation& a) {
  std::string text(a.type());
  for (const auto& n : a.channel_names()) text.append(" ").append(n);
  std::vector<double> v = {static_cast<double>(a.num_states()), static_cast<double>(a.actuated().bits)};
  auto add = [&v](const auto& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) v.push_back(m.data()[i]);
  };
  add(a.tau_min());
  add(a.tau_max());
  add(a.constraints().B);
  add(a.constraints().u_min);
  add(a.constraints().u_max);
  add(a.constraints().du_max);
  if (const auto* th = dynamic_cast<const ThrusterActuation*>(&a)) {
    const ThrusterParams& p = th->params();
    text.append(" ").append(ToString(p.saturation)).append(" ").append(ToString(p.dynamics));
    v.insert(v.end(), {p.time_constant, p.deadband});
    for (int i = 0; i < th->num_thrusters(); ++i) {
      v.insert(v.end(), {th->weight(i), th->thrust_coefficient(i), th->reversal_threshold(i)});
    }
    add(th->allocation_matrix());
  }
  if (const auto* gf = dynamic_cast<const GeneralizedForceActuation*>(&a)) {
    add(gf->params().rate_limit);
    v.push_back(gf->control_period());
  }
  return {text, v};
}

TEST(ActuationRegistry, ExamplesAreTheShippedVehiclesDefaultActuations) {
  std::vector<std::pair<std::string, std::pair<std::string, std::vector<double>>>> examples;
  for (const ActuationExample& e : ActuationExamples()) {
    examples.emplace_back(e.name, Fingerprint(*BuildActuation(e.spec, {.control_period = e.control_period})));
    if (!e.vehicle_default) continue;
    SCOPED_TRACE(e.name);
    const scenario::VehicleInfo v = scenario::LoadVehicle(e.vehicle);
    ASSERT_NE(v.default_actuation, nullptr) << e.vehicle << " has no actuation";
    EXPECT_EQ(examples.back().second, Fingerprint(*v.default_actuation)) << "example differs from vehicles/"
                                                                         << e.vehicle << ".yaml";
  }
  // Every shipped vehicle's default actuation is one of the examples (so the battery covers it).
  for (const std::string& name : scenario::ListVehicles()) {
    const scenario::VehicleInfo v = scenario::LoadVehicle(name);
    if (!v.default_actuation) continue;
    const auto fp = Fingerprint(*v.default_actuation);
    const bool covered =
        std::any_of(examples.begin(), examples.end(), [&](const auto& ex) { return ex.second == fp; });
    EXPECT_TRUE(covered) << "no example of the registry is the default actuation of vehicles/" << name << ".yaml";
  }
}

struct BrokenSpec {
  std::string what;
  ActuationSpec spec;
  std::string key;      ///< the field Error::key() must name
  std::string message;  ///< part of Error::message()
  double period = 0.01;
};

std::vector<BrokenSpec> BrokenSpecs() {
  std::vector<BrokenSpec> out;
  auto gf = [](auto edit) {
    GeneralizedForceSpec s;
    s.dofs = {"surge", "pitch", "yaw"};
    edit(&s);
    return s;
  };
  out.push_back({"unknown DOF", gf([](GeneralizedForceSpec* s) { s->dofs = {"surge", "swey"}; }), "dofs[1]",
                 "unknown DOF 'swey'; use surge, sway, heave, roll, pitch or yaw"});
  out.push_back({"no DOF", gf([](GeneralizedForceSpec* s) { s->dofs.clear(); }), "dofs", "at least one actuated DOF"});
  out.push_back({"DOF twice", gf([](GeneralizedForceSpec* s) { s->dofs.push_back("pitch"); }), "dofs[3]",
                 "listed twice"});
  out.push_back({"limit on an unactuated DOF", gf([](GeneralizedForceSpec* s) { s->limits["roll"] = {-1, 1}; }),
                 "limits.roll", "which is not in dofs"});
  out.push_back({"inverted limit", gf([](GeneralizedForceSpec* s) { s->limits["yaw"] = {5, -5}; }), "limits.yaw",
                 "inverted limits"});
  out.push_back({"negative rate limit", gf([](GeneralizedForceSpec* s) { s->rate_limits["yaw"] = -1.0; }),
                 "rate_limits.yaw", "must be > 0"});
  out.push_back({"rate limit without a control period", gf([](GeneralizedForceSpec* s) { s->rate_limits["yaw"] = 5.0; }),
                 "rate_limits.yaw", "needs the controller period", 0.0});

  ThrusterParams base;
  for (const ActuationExample& e : ActuationExamples()) {
    if (e.name == "bluerov2_heavy") base = std::get<ThrusterParams>(e.spec);
  }
  auto th = [&base](auto edit) {
    ThrusterParams p = base;
    edit(&p);
    return p;
  };
  out.push_back({"no thrusters", th([](ThrusterParams* p) { p->thrusters.clear(); }), "thrusters",
                 "at least one thruster is required"});
  out.push_back({"zero direction", th([](ThrusterParams* p) { p->thrusters[2].direction.setZero(); }),
                 "thrusters[2].direction", "non-zero vector"});
  out.push_back({"inverted thrust limits",
                 th([](ThrusterParams* p) {
                   p->thrusters[0].f_min = 10;
                   p->thrusters[0].f_max = -10;
                 }),
                 "thrusters[0]", "inverted thrust limits: min must be < max"});
  out.push_back({"duplicate name", th([](ThrusterParams* p) { p->thrusters[3].name = "T1"; }), "thrusters[3].name",
                 "used twice"});
  out.push_back({"weights count", th([](ThrusterParams* p) { p->weights = {1.0, 2.0}; }), "weights",
                 "expected one weight per thruster (8), got 2"});
  out.push_back({"zero weight",
                 th([](ThrusterParams* p) {
                   p->weights.assign(8, 1.0);
                   p->weights[4] = 0.0;
                 }),
                 "weights[4]", "must be a positive finite number"});
  out.push_back({"no time constant", th([](ThrusterParams* p) { p->time_constant = 0.0; }), "time_constant",
                 "first_order dynamics need time_constant > 0 s"});
  out.push_back({"propeller speed without k",
                 th([](ThrusterParams* p) { p->dynamics = ThrusterParams::Dynamics::kPropellerSpeed; }),
                 "thrust_coefficient", "need thrust_coefficient > 0"});
  out.push_back({"one_state without rotor inertia",
                 th([](ThrusterParams* p) {
                   p->dynamics = ThrusterParams::Dynamics::kOneState;
                   p->thrust_coefficient = 0.01;
                   p->torque_coefficient = 0.001;
                 }),
                 "rotor_inertia", "one_state dynamics need rotor_inertia > 0"});
  out.push_back({"two_state without fluid drag",
                 th([](ThrusterParams* p) {
                   *p = SixThrusterRovTwoState();
                   p->fluid_drag.reset();
                 }),
                 "fluid_drag", "two_state dynamics need fluid_drag > 0"});
  out.push_back({"own negative reversal threshold",
                 th([](ThrusterParams* p) { p->thrusters[1].reversal_threshold = -1.0; }),
                 "thrusters[1].reversal_threshold", "must be >= 0 N"});
  out.push_back({"huge deadband", th([](ThrusterParams* p) { p->deadband = 31.0; }), "deadband",
                 "could never produce thrust"});
  out.push_back({"rank deficient", th([](ThrusterParams* p) { p->thrusters.resize(4); }), "thrusters",
                 "rank 3 < 5"});

  FinsPropellerSpec fins_base;
  for (const ActuationExample& e : ActuationExamples()) {
    if (e.name == "remus100_fins_cross") fins_base = std::get<FinsPropellerSpec>(e.spec);
  }
  auto fp = [&fins_base](auto edit) {
    FinsPropellerSpec s = fins_base;
    edit(&s);
    return s;
  };
  out.push_back({"zero propeller diameter", fp([](FinsPropellerSpec* s) { s->propeller.diameter = 0.0; }),
                 "propeller.diameter", "diameter must be a finite number > 0"});
  out.push_back({"negative fin area", fp([](FinsPropellerSpec* s) { s->fins[1].area = -0.01; }), "fins[1].area",
                 "area must be a finite number > 0"});
  out.push_back({"span axis along x", fp([](FinsPropellerSpec* s) { s->fins[0].span_axis = {2.0, 0.0, 0.0}; }),
                 "fins[0].span_axis", "must not be along the body x axis"});
  out.push_back({"x layout with two fins", fp([](FinsPropellerSpec* s) { s->layout = FinsPropellerSpec::Layout::kX; }),
                 "fins", "cannot command pitch, yaw, roll independently (rank 2 < 3)"});
  out.push_back({"floor above design speed", fp([](FinsPropellerSpec* s) { s->allocation_floor_speed = 3.0; }),
                 "allocation_floor_speed", "is above design_speed"});
  return out;
}

TEST(ActuationRegistry, BuildErrorsNameTheField) {
  std::vector<int> per_type(ActuationTypes().size(), 0);
  for (const BrokenSpec& b : BrokenSpecs()) {
    SCOPED_TRACE(b.what);
    ++per_type[b.spec.index()];
    try {
      BuildActuation(b.spec, {.control_period = b.period});
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.key(), b.key) << e.what();
      EXPECT_NE(e.message().find(b.message), std::string::npos) << e.message();
      EXPECT_EQ(std::string(e.what()), b.key + ": " + e.message());
    }
  }
  for (std::size_t i = 0; i < per_type.size(); ++i) {
    EXPECT_GT(per_type[i], 0) << ActuationTypes()[i].tag << ": add a broken spec of it to BrokenSpecs()";
  }
}

// ---- the allocation counter itself (otherwise the test above could not fail) ----

struct alignas(64) OverAligned {
  double d[8];
};

TEST(AllocationCounter, CountsEveryKindOfHeapAllocation) {
  volatile std::size_t n = 100;  // sizes the optimizer cannot see
  {
    uvtrack::testing::AllocationGuard g;
    int* volatile p = new int(3);
    delete p;
    EXPECT_EQ(g.count(), 1u);
  }
  {
    uvtrack::testing::AllocationGuard g;
    int* volatile p = new int[n];
    delete[] p;
    EXPECT_EQ(g.count(), 1u);
  }
  {
    uvtrack::testing::AllocationGuard g;
    OverAligned* volatile p = new OverAligned;
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % 64, 0u);
    delete p;
    EXPECT_EQ(g.count(), 1u);
  }
  {
    uvtrack::testing::AllocationGuard g;
    double* volatile p = new (std::nothrow) double;
    delete p;
    EXPECT_EQ(g.count(), 1u);
  }
  {
    uvtrack::testing::AllocationGuard g;
    std::vector<double> v(n, 1.0);
    volatile double s = v[n - 1];
    (void)s;
    EXPECT_GE(g.count(), 1u);
  }
  if (uvtrack::testing::MallocIsCounted()) {
    {
      uvtrack::testing::AllocationGuard g;
      void* volatile p = std::malloc(n);
      std::free(p);
      EXPECT_EQ(g.count(), 1u);
    }
    {
      // Eigen's dynamic storage goes through std::malloc, not operator new.
      uvtrack::testing::AllocationGuard g;
      Eigen::VectorXd v = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(n), 2.0);
      volatile double s = v.sum();
      (void)s;
      EXPECT_GE(g.count(), 1u);
    }
  }
}

TEST(AllocationCounter, FixedSizeEigenArithmeticDoesNotAllocate) {
  Matrix6 A = Matrix6::Identity() * 2.0;
  A(0, 3) = A(3, 0) = 0.5;
  Vector6 b = Vector6::LinSpaced(1.0, 6.0);
  uvtrack::testing::AllocationGuard g;
  const Vector6 x = A.ldlt().solve(b);
  volatile double s = x.sum();
  (void)s;
  EXPECT_EQ(g.count(), 0u);
}

TEST(AllocationCounter, AllocationCountIsCumulative) {
  const std::uint64_t before = uvtrack::testing::AllocationCount();
  std::vector<int>* volatile v = new std::vector<int>(10);
  delete v;
  EXPECT_GE(uvtrack::testing::AllocationCount(), before + 2);  // the vector object and its buffer
}

}  // namespace
}  // namespace uvtrack::actuation
