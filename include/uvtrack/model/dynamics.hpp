// Physics helpers: free functions over VehicleParams (Fossen 2021 ch. 3-4, 6).
#pragma once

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

/// d HullForce / d nu_r, exact (forward-mode dual numbers, docs/math_dual.md); where a term has
/// no derivative (the speed U_r at rest, alpha at u_r = w_r = 0) it is held constant.
Matrix6 HullForceJacobian(const HullTerms& h, const Matrix6& D_lin, const Vector6& nu_r);

/// d g / d delta for the body-frame rotation perturbation R_NB Exp(S(delta)), delta in B:
///   -[(W - B) S(R^T e3); S(W r_g - B r_b) S(R^T e3)]   (d(R^T e3) = S(R^T e3) delta).
Eigen::Matrix<double, 6, 3> RestoringForceJacobian(const VehicleParams& p, const Matrix3& R_NB);

}  // namespace uvtrack::model
