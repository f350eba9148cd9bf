// Seed 002 (issue 10): the inner/outer-loop tracking controllers of
//
//   F. S. Tabatabaee-Nasab, S. A. A. Moosavian, "Tracking Control of Underwater Vehicles Based on
//   Adaptive Nonlinear Robust Inner/Outer Loop Approach", AUT Journal of Mechanical Engineering
//   8(1) (2024) 53-66, doi:10.22060/ajme.2024.22757.6072.
//
// Outer (kinematic) loop, eqs. (14)-(16): PID on the position error producing the body-velocity
// command theta_c (the paper writes the body velocity nu as the symbol "vartheta"). Inner
// (kinetic) loops on the controller's nominal model M, C(nu), D(nu) (eqs. 2-4; the plant differs
// by the scenario's nominal-vs-plant perturbation):
//   FLC    (17)-(18)   tau = M theta_c_dot + C nu + D nu + M K eps,            eps = theta_c - nu
//   SMC    (23)-(24)   S = eps + K int eps, tau = FLC + (K_s S + W_s sw(S))    (sign: see the doc)
//   ATSMC  (28)-(32)   S = nu~ + lambda^ int sig(nu~)^(a/b) + kappa^ int nu~,  nu~ = nu - theta_c,
//                      adaptive lambda^, kappa^ and switching gain g0^ + g1^|nu| + g2^|nu|^2.
// Every reading of the garbled PDF extraction: docs/controllers/inner_outer.md.
//
// The outer loop commands the linear DOFs (surge, sway, heave) only: the paper has nine gains
// (three per position axis) and forces in x, y, z. The attitude is not controlled: the inner loops
// leave the rotational DOFs unforced (tau = 0) and predict their accelerations with the nominal
// model so that the linear error dynamics are the designed ones also with a coupled M.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "uvtrack/common/serialize.hpp"
#include "uvtrack/control/blocks/switching.hpp"
#include "uvtrack/control/controller.hpp"
#include "uvtrack/model/vehicle_model.hpp"

namespace uvtrack::control {

/// The switching function of the SMC and ATSMC reaching terms (blocks::Switch).
enum class SwitchingKind { kSign, kSat, kTanh };
constexpr std::array<NamedValue<SwitchingKind>, 3> NameTable(SwitchingKind) {
  return {{{SwitchingKind::kSign, "sign"}, {SwitchingKind::kSat, "sat"}, {SwitchingKind::kTanh, "tanh"}}};
}
constexpr std::string_view EnumNoun(SwitchingKind) { return "switching function"; }

/// Outer-loop gains, eq. (16): nine constants, (x, y, z) each. The paper tunes them by SQP and
/// prints none; the defaults are placeholders that are stable on remus100 (docs).
struct InnerOuterPidParams {
  Vector3 kp = Vector3::Constant(0.5);   ///< K_P, 1/s, >= 0
  Vector3 ki = Vector3::Constant(0.05);  ///< K_I, 1/s^2, >= 0
  Vector3 kd = Vector3::Constant(0.1);   ///< K_D, dimensionless, >= 0
  /// true: theta_c = J1(eta)^-1 (p_d_dot + PID), the reference velocity fed forward; false: the
  /// literal eq. (16) without feed-forward, theta_c = J1(eta)^-1 PID.
  bool feedforward = true;
  /// |int eps_eta| per axis is clamped to this, m s (> 0, .inf for no clamp).
  Vector3 integral_limit = Vector3::Constant(std::numeric_limits<double>::infinity());

  template <class A>
  void Serialize(A* a) {
    a->Visit("kp", &kp);
    a->Visit("ki", &ki);
    a->Visit("kd", &kd);
    a->Visit("feedforward", &feedforward);
    a->Visit("integral_limit", &integral_limit);
  }
};

/// Eq. (16) with eps_eta = eta_d - eta = -eta~ (eq. 15) on the position, J1(eta) = R_NB:
///   c       = [p_d_dot] + K_P eps + K_I int eps + K_D eps_dot,   eps_dot = p_d_dot - R_NB nu_1
///   theta_c = (R_NB^T c, 0, 0, 0)
/// theta_c depends on the measured nu_1 through the K_D term: VirtualControl::dnu_d_dnu carries
/// d theta_c / d nu_1 = -R^T K_D R, and nu_d_dot is the derivative with nu_1_dot = 0. Commanded DOFs:
/// surge, sway, heave. Telemetry: e.x, e.y, e.z (eta~ = eta - eta_d, m), ie.x, ie.y, ie.z (the
/// integral of eps_eta, m s).
class InnerOuterPidLoop final : public KinematicLoop {
 public:
  /// Throws uvtrack::Error on negative or non-finite gains or a non-positive integral limit.
  InnerOuterPidLoop(InnerOuterPidParams p, double period);
  std::string_view type() const override { return "inner_outer_pid"; }
  const std::vector<std::string>& telemetry_names() const override { return names_; }
  std::unique_ptr<ControllerState> CreateState() const override;
  void Compute(const ControlInput& in, ControllerState* state, VirtualControl* out,
               std::span<double> telemetry) const override;
  const InnerOuterPidParams& params() const { return p_; }

 private:
  InnerOuterPidParams p_;
  double period_;
  std::vector<std::string> names_;
};

/// FLC gains, eq. (18). K per DOF (only the controlled DOFs are used).
struct InnerOuterFlcGains {
  Vector6 k = Vector6::Constant(2.0);  ///< K of eq. (18) (and of the SMC surface (23)), 1/s, > 0 on controlled DOFs
  template <class A>
  void Serialize(A* a) {
    a->Visit("k", &k);
  }
};

/// SMC gains, eqs. (23)-(24).
struct InnerOuterSmcGains {
  Vector6 k = Vector6::Constant(2.0);    ///< K of (23) and (24), 1/s, > 0
  Vector6 ks = Vector6::Constant(20.0);  ///< K_s, N s/m (or 1/s with scale_by_inertia), >= 0
  Vector6 ws = Vector6::Constant(2.0);   ///< W_s, N (or m/s^2 with scale_by_inertia), >= 0
  SwitchingKind switching = SwitchingKind::kSign;  ///< sgn (literal), sat or tanh
  double boundary_layer = 0.05;  ///< phi of sat / tanh, m/s, > 0
  /// false: K_s S + W_s sw(S) is a force, as printed in (24); true: it is premultiplied by M
  /// (then S_dot = -K_s S - W_s sw(S) exactly, the form eq. (27) states).
  bool scale_by_inertia = false;
  template <class A>
  void Serialize(A* a) {
    a->Visit("k", &k);
    a->Visit("ks", &ks);
    a->Visit("ws", &ws);
    a->Visit("switching", &switching);
    a->Visit("boundary_layer", &boundary_layer);
    a->Visit("scale_by_inertia", &scale_by_inertia);
  }
};

/// Adaptive integral terminal SMC gains, eqs. (28)-(32).
struct InnerOuterAtsmcGains {
  int a = 3;  ///< numerator of the power a/b, positive odd integer
  int b = 5;  ///< denominator, positive odd integer, a < b
  Vector6 lambda0 = Vector6::Constant(1.0);  ///< lambda^(0), > 0
  Vector6 kappa0 = Vector6::Constant(0.5);   ///< kappa^(0), > 0
  /// Rates of the lambda^, kappa^ laws (31), which the paper prints with unit rate. >= 0.
  double rate_lambda = 1.0;
  double rate_kappa = 1.0;
  /// Box of lambda^, kappa^ (the surface needs them positive; the paper gives none). 0 < min <= max.
  double gain_min = 0.05;
  double gain_max = 20.0;
  Vector3 gamma0 = Vector3(0.05, 0.0, 0.0);  ///< (g0^, g1^, g2^) at t = 0, m/s^2, 1/s, 1/m; >= 0
  Vector3 beta = Vector3(0.05, 0.01, 0.005);  ///< adaptation rates beta0, beta1, beta2 of (31), >= 0
  double gamma_max = 50.0;                   ///< each g_j^ is kept in [0, gamma_max], > 0
  SwitchingKind switching = SwitchingKind::kSign;  ///< sgn (literal), sat or tanh
  double boundary_layer = 0.05;  ///< phi of sat / tanh, m/s, > 0
  /// Include the printed term lambda^ nu~ (a/b) int |nu~|^(a/b-1) dt sign(nu~) of eq. (30) (read
  /// as the sign inside: see the doc). Its integrand is guarded: |nu~| is floored at singular_floor.
  bool singular_term = false;
  double singular_floor = 1e-3;  ///< m/s, > 0
  template <class A>
  void Serialize(A* ar) {
    ar->Visit("a", &a);
    ar->Visit("b", &b);
    ar->Visit("lambda0", &lambda0);
    ar->Visit("kappa0", &kappa0);
    ar->Visit("rate_lambda", &rate_lambda);
    ar->Visit("rate_kappa", &rate_kappa);
    ar->Visit("gain_min", &gain_min);
    ar->Visit("gain_max", &gain_max);
    ar->Visit("gamma0", &gamma0);
    ar->Visit("beta", &beta);
    ar->Visit("gamma_max", &gamma_max);
    ar->Visit("switching", &switching);
    ar->Visit("boundary_layer", &boundary_layer);
    ar->Visit("singular_term", &singular_term);
    ar->Visit("singular_floor", &singular_floor);
  }
};

enum class InnerOuterLaw { kFlc, kSmc, kAtsmc };

/// One inner loop of the family. Controlled DOFs: actuated, commanded by the outer loop, not
/// locked in the nominal model. Telemetry (per DOF u, v, w, p, q, r, zero on DOFs not controlled):
///   FLC:   eps.<dof>
///   SMC:   eps.<dof>, S.<dof>
///   ATSMC: eps.<dof> (= theta_c - nu = -nu~), S.<dof>, lambda_hat.<dof>, kappa_hat.<dof>, then
///          gamma0_hat, gamma1_hat, gamma2_hat, V (eq. 33 with gamma = 0: 1/2 sum g_j^2 / beta_j + 1/2 sum S^2)
class InnerOuterLoop final : public DynamicLoop {
 public:
  /// Throws uvtrack::Error (key = the field) on invalid gains, context or nominal vehicle.
  InnerOuterLoop(InnerOuterLaw law, InnerOuterFlcGains flc, InnerOuterSmcGains smc, InnerOuterAtsmcGains atsmc,
                 ControlContext ctx, model::VehicleParams nominal);
  std::string_view type() const override;
  const std::vector<std::string>& telemetry_names() const override { return names_; }
  std::unique_ptr<ControllerState> CreateState() const override;
  void Compute(const ControlInput& in, const VirtualControl& virtual_control, ControllerState* state, Vector6* tau,
               std::span<double> telemetry) const override;
  const model::VehicleModel& nominal_model() const { return model_; }

 private:
  InnerOuterLaw law_;
  InnerOuterFlcGains flc_;
  InnerOuterSmcGains smc_;
  InnerOuterAtsmcGains atsmc_;
  ControlContext ctx_;
  model::VehicleModel model_;
  std::vector<std::string> names_;
};

/// The registered controllers: the outer PID composed with one inner loop.
struct InnerOuterFlcParams {
  static constexpr std::string_view kType = "io_flc";
  InnerOuterPidParams outer;
  InnerOuterFlcGains inner;
  template <class A>
  void Serialize(A* a) {
    a->Visit("outer", &outer);
    inner.Serialize(a);
  }
};
struct InnerOuterSmcParams {
  static constexpr std::string_view kType = "io_smc";
  InnerOuterPidParams outer;
  InnerOuterSmcGains inner;
  template <class A>
  void Serialize(A* a) {
    a->Visit("outer", &outer);
    inner.Serialize(a);
  }
};
struct InnerOuterAtsmcParams {
  static constexpr std::string_view kType = "io_atsmc";
  InnerOuterPidParams outer;
  InnerOuterAtsmcGains inner;
  template <class A>
  void Serialize(A* a) {
    a->Visit("outer", &outer);
    inner.Serialize(a);
  }
};

std::shared_ptr<CascadeController> MakeInnerOuter(const InnerOuterFlcParams& p, const ControlContext& ctx,
                                                  const model::VehicleParams& nominal);
std::shared_ptr<CascadeController> MakeInnerOuter(const InnerOuterSmcParams& p, const ControlContext& ctx,
                                                  const model::VehicleParams& nominal);
std::shared_ptr<CascadeController> MakeInnerOuter(const InnerOuterAtsmcParams& p, const ControlContext& ctx,
                                                  const model::VehicleParams& nominal);

}  // namespace uvtrack::control
