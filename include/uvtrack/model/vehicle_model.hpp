// VehicleModel: immutable 6-DOF rigid body + hydrodynamics, built once from VehicleParams.
//
//   eta_dot = J(eta) nu
//   M_RB nu_dot + C_RB(nu) nu + M_A nu_r_dot + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau + tau_d
//
// with nu_r = nu - nu_c (Fossen 2021 eq. 10.x / 6.1). With no current this is the issue's
// M nu_dot + C(nu) nu + D(nu) nu + g(eta) = tau. Locked DOFs are removed exactly.
#pragma once

#include <string>
#include <vector>

#include "uvtrack/model/dynamics.hpp"
#include "uvtrack/model/vehicle_params.hpp"

namespace uvtrack::model {

/// A physically invalid parameter: which key (YAML path, relative to the vehicle) and what to change.
struct ParamIssue {
  std::string key;
  std::string message;
};

/// Physics checks (M_RB and M symmetric positive definite, mass > 0, W and B >= 0, damping
/// dissipative, inertia physical). Empty when valid.
std::vector<ParamIssue> CheckVehicleParams(const VehicleParams& p);

/// Whether a vehicle may be simulated in a non-zero ocean current.
struct CurrentSupport {
  bool supported = true;
  std::string reason;  ///< when not supported: why, and what to do instead
};

/// The plant applies M_RB and C_RB(nu) to the velocity over ground nu and only M_A, C_A(nu_r) and
/// D(nu_r) to the velocity relative to the water nu_r = nu - nu_c. A vehicle whose M_RB lumps
/// translational added mass (`includes_added_mass`) would therefore feel, in a current, inertial
/// forces and Munk moments that the water does not exert (a body drifting with a uniform current
/// is turned), so it is not supported; nor is an M_RB whose translational block is not m I (a
/// rigid body's always is, so such a matrix holds added mass even when it is not declared).
/// Added inertia in the angular-angular block alone does not need the flag: the current is
/// irrotational, omega_r = omega, and that block enters the equations identically from M_RB or
/// M_A (no linear-angular M_A coupling, C_A kept; see docs/conventions.md).
/// Called by scenario loading for the plant when the current is not identically zero.
CurrentSupport CheckCurrentSupport(const VehicleParams& p);

class VehicleModel {
 public:
  /// Throws uvtrack::Error when CheckVehicleParams reports an issue.
  explicit VehicleModel(VehicleParams params);

  const VehicleParams& params() const { return params_; }
  const Matrix6& M_RB() const { return M_RB_; }
  const Matrix6& M() const { return M_; }
  DofMask locked() const { return params_.locked; }

  /// nu_dot given attitude, body velocity, current (body frame) and its body-frame rate, and the
  /// total applied generalized force (control + disturbance). Locked DOF rows are zero.
  Vector6 Acceleration(const Matrix3& R_NB, const Vector6& nu, const Vector6& nu_c,
                       const Vector6& nu_c_dot, const Vector6& tau) const;

  /// The sum C_RB(nu) nu + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta) (left-hand side, no inertia).
  Vector6 BiasForce(const Matrix3& R_NB, const Vector6& nu, const Vector6& nu_r) const;

  /// Partial derivatives of Acceleration() at the same arguments (docs/vehicle_model.md):
  ///
  ///   J_nudot_nu  = d nu_dot / d nu  = -J_nudot_tau (dC_RB(nu)nu/dnu + d(C_A(nu_r) nu_r + D(nu_r) nu_r)/dnu_r)
  ///   J_nudot_tau = d nu_dot / d tau = M^-1 on the free DOFs: the inverse of the free block M_ff,
  ///                 zero in the rows and columns of locked DOFs (constant)
  ///
  /// at fixed attitude, current nu_c, current rate nu_c_dot and tau. Locked rows of both are zero,
  /// like Acceleration's locked accelerations; the locked *columns* of J_nudot_nu are the true
  /// partials (an MPC keeps locked velocities at zero and ignores them). Optional:
  ///
  ///   J_nudot_delta = d nu_dot / d delta for R_NB -> R_NB Exp(S(delta)), delta a rotation vector in
  ///                   B (6 x 3; only g(eta) depends on the attitude at fixed nu_c)
  ///
  /// |x| terms of the damping use d|x|/dx = sign(x), sign(0) = 0 at their kink. Any output pointer
  /// may be null. Allocation free.
  void AccelerationJacobians(const Matrix3& R_NB, const Vector6& nu, const Vector6& nu_c, const Vector6& nu_c_dot,
                             const Vector6& tau, Matrix6* J_nudot_nu, Matrix6* J_nudot_tau,
                             Eigen::Matrix<double, 6, 3>* J_nudot_delta = nullptr) const;

  /// d nu_dot / d tau (state independent): see AccelerationJacobians.
  const Matrix6& J_nudot_tau() const { return J_nudot_tau_; }

  /// Kinetic energy 1/2 nu' M nu of the free DOFs (no current).
  double KineticEnergy(const Vector6& nu) const { return 0.5 * nu.dot(M_ * nu); }

 private:
  VehicleParams params_;
  Matrix6 M_RB_;
  Matrix6 M_;
  Matrix6 M_reduced_inv_;  ///< inverse of M with locked rows/cols replaced by identity
  Matrix6 J_nudot_tau_;    ///< M_reduced_inv_ with locked rows/cols zero
  HullConstants hull_;     ///< the hull terms' velocity-independent constants (params_.hull)
};

}  // namespace uvtrack::model
