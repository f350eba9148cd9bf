// Physics helpers: free functions over VehicleParams (Fossen 2021 ch. 3-4, 6).
#pragma once

#include <cstdint>

#include "uvtrack/model/vehicle_params.hpp"

namespace uvtrack::model {

/// M_RB about CO for a body with CG at r_g (Fossen 2021 eq. 3.44).
Matrix6 RigidBodyMassMatrix(double mass, const Matrix3& inertia_CO, const Vector3& r_g);

/// M_RB of the params (the override when set, else eq. 3.44).
Matrix6 RigidBodyMassMatrix(const VehicleParams& p);

/// C(nu) nu for the Coriolis-centripetal matrix derived from a symmetric 6x6 mass matrix by
/// Fossen 2021 Thm 3.2: C = [0, -S(M11 n1 + M12 n2); -S(M11 n1 + M12 n2), -S(M21 n1 + M22 n2)].
Vector6 CoriolisForce(const Matrix6& M, const Vector6& nu);
/// The matrix C(nu) of the same parametrization.
Matrix6 CoriolisMatrix(const Matrix6& M, const Vector6& nu);

/// C_A(nu_r) nu_r honouring params.added_mass_coriolis.
Vector6 AddedMassCoriolisForce(const VehicleParams& p, const Vector6& nu_r);

/// D(nu_r) nu_r: linear + quadratic (+ coupled) damping minus the right-hand-side hydrodynamic
/// derivative terms, i.e. the force that appears on the left-hand side of the equations of motion.
Vector6 DampingForce(const VehicleParams& p, const Vector6& nu_r);

/// The left-hand-side force of the optional hull terms alone (fade, lift/drag, cross-flow; see
/// HullTerms), part of DampingForce. D_lin is the vehicle's undamped linear damping matrix.
Vector6 HullForce(const HullTerms& h, const Matrix6& D_lin, const Vector6& nu_r);

/// The velocity-independent constants of a vehicle's hull terms (HullTerms with the diagonal of
/// its D_lin), computed once: VehicleModel keeps them for its accelerations and Jacobians. The
/// cross-flow strip sum is evaluated in closed form from the strip points' moments
/// sum x_i^p dx, p = 0..3 (exact integer sums; src/model/dynamics.cpp), for 1..1000 intervals.
struct HullConstants {
  /// The strip counts whose closed form uses exact integer moments (CheckVehicleParams' range);
  /// others are summed point by point.
  static constexpr int kMaxClosedFormIntervals = 1000;

  HullConstants() = default;
  HullConstants(const HullTerms& h, const Matrix6& D_lin);
  bool any() const { return fade || lift_drag || cross_flow; }

  bool fade = false;
  int faded[6] = {0, 0, 0, 0, 0, 0};  ///< the DOFs of HullTerms::fade_dofs, num_faded of them
  int num_faded = 0;
  double fade_rate = 0.0;
  double fade_D[6] = {0, 0, 0, 0, 0, 0};  ///< D_lin(i, i)
  bool lift_drag = false;
  double cl_alpha = 0.0;    ///< pi AR / (1 + sqrt(1 + (AR/2)^2))
  double cd_induced = 0.0;  ///< 1 / (pi e AR)
  double ld_cd0 = 0.0;
  double ld_qS = 0.0;       ///< 1/2 gain rho S (times U_r^2: the dynamic pressure force)
  bool cross_flow = false;
  bool cf_closed_form = false;
  int cf_intervals = 0;
  double cf_length = 0.0, cf_dx = 0.0;
  double cf_c = 0.0;                           ///< 1/2 gain rho T Cd_2D
  std::int64_t cf_total[4] = {0, 0, 0, 0};     ///< sum over all points of (2 i - n)^p
  double cf_weight[4] = {0, 0, 0, 0};          ///< dx (dx/2)^p
};

/// HullForce from precomputed constants (the same force).
Vector6 HullForce(const HullConstants& h, const Vector6& nu_r);
/// DampingForce with the hull terms from precomputed constants of p.hull and p.D_lin.
Vector6 DampingForce(const VehicleParams& p, const HullConstants& hull, const Vector6& nu_r);

/// g(eta) from W, B, r_g, r_b for attitude R_NB (Fossen 2021 eq. 4.6).
Vector6 RestoringForce(const VehicleParams& p, const Matrix3& R_NB);

// ---- Jacobians of the force terms (docs/vehicle_model.md). Fixed size, allocation free. ----
//
// |x| has a kink at x = 0; its derivative is taken as sign(x) with sign(0) = 0 (the limit of the
// central difference there). Everywhere else these are the exact partial derivatives.

/// d(C(nu) nu)/d nu of CoriolisForce: C(nu) + [S(n2) 0; S(n1) S(n2)] M  (C(nu) nu is
/// [S(n2) a; S(n1) a + S(n2) b] with [a; b] = M nu).
Matrix6 CoriolisForceJacobian(const Matrix6& M, const Vector6& nu);

/// d(C_A(nu_r) nu_r)/d nu_r of AddedMassCoriolisForce (full, no_munk or none). With no_munk,
/// C~(nu) is linear in nu, so the Jacobian is C~(nu_r) + [C~(e_1) nu_r ... C~(e_6) nu_r]
/// (computed as the full Jacobian minus that of the eight Munk entries).
Matrix6 AddedMassCoriolisForceJacobian(const VehicleParams& p, const Vector6& nu_r);

/// d(D(nu_r) nu_r)/d nu_r of DampingForce:
///   D_lin + diag(2 D_quad_i |nu_i|) + sum_i (|nu_i| D_i + sign(nu_i) (D_i nu) e_i^T)
///   - sum_terms coeff * d(prod_k f_k)/d nu   (f_k = nu_j: 1; f_k = |nu_j|: sign(nu_j)).
Matrix6 DampingForceJacobian(const VehicleParams& p, const Vector6& nu_r);
/// DampingForceJacobian with the hull terms from precomputed constants of p.hull and p.D_lin.
Matrix6 DampingForceJacobian(const VehicleParams& p, const HullConstants& hull, const Vector6& nu_r);

/// d HullForce / d nu_r, exact (forward-mode dual numbers, docs/math_dual.md); where a term has
/// no derivative (the speed U_r at rest, alpha at u_r = w_r = 0) it is held constant.
Matrix6 HullForceJacobian(const HullTerms& h, const Matrix6& D_lin, const Vector6& nu_r);
/// HullForceJacobian from precomputed constants.
Matrix6 HullForceJacobian(const HullConstants& h, const Vector6& nu_r);

/// Hydrodynamic derivatives at nu_r: dF/dnu_r of F = -(C_A(nu_r) nu_r + D(nu_r) nu_r), the added-mass
/// Coriolis, damping and hull force on the right-hand side of the equations of motion (SNAME sign:
/// F_sway = Y_v v + Y_r r + ... near nu_r). At straight flight nu_r = (U, 0, 0, 0, 0, 0) the entries
/// are the linearized "stability derivatives" of coefficient tables (Prestero 2001; Fossen 2021
/// section 7.1): row sway, column sway is Y_v, (sway, yaw) Y_r, (yaw, sway) N_v, (heave, heave)
/// Z_w, ... (0-based rows and columns surge, sway, heave, roll, pitch, yaw). Rigid-body terms
/// (C_RB, M_RB) and the restoring force are not included, as in those tables; the actuation's
/// forces (fins) are not either. |x| terms differentiate with sign(0) = 0 (DampingForceJacobian).
/// docs/vehicle_model.md, "Stability derivatives".
Matrix6 HydrodynamicDerivatives(const VehicleParams& p, const Vector6& nu_r);

/// d g / d delta for the body-frame rotation perturbation R_NB Exp(S(delta)), delta in B:
///   -[(W - B) S(R^T e3); S(W r_g - B r_b) S(R^T e3)]   (d(R^T e3) = S(R^T e3) delta).
Eigen::Matrix<double, 6, 3> RestoringForceJacobian(const VehicleParams& p, const Matrix3& R_NB);

}  // namespace uvtrack::model
