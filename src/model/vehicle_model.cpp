#include "uvtrack/model/vehicle_model.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/model/dynamics.hpp"

namespace uvtrack::model {

namespace {

bool IsSymmetric(const Matrix6& A, double rel_tol = 1e-9) {
  return (A - A.transpose()).cwiseAbs().maxCoeff() <= rel_tol * std::max(1.0, A.cwiseAbs().maxCoeff());
}

double MinEigenSym(const Matrix6& A) {
  Eigen::SelfAdjointEigenSolver<Matrix6> es(0.5 * (A + A.transpose()), Eigen::EigenvaluesOnly);
  return es.eigenvalues()[0];
}

// Submatrix over the free DOFs, locked rows/cols replaced by identity.
Matrix6 Reduced(const Matrix6& A, DofMask locked) {
  Matrix6 R = A;
  for (int i = 0; i < 6; ++i) {
    if (!locked.has(i)) continue;
    R.row(i).setZero();
    R.col(i).setZero();
    R(i, i) = 1.0;
  }
  return R;
}

}  // namespace

std::vector<ParamIssue> CheckVehicleParams(const VehicleParams& p) {
  std::vector<ParamIssue> issues;
  const bool rb_override = !p.M_RB_override.isZero(0.0);
  if (!std::isfinite(p.mass) || p.mass <= 0.0) {
    issues.push_back({"rigid_body.mass", "mass must be positive and finite (got " + FormatNumber(p.mass, 6) + " kg)"});
  }
  if (!rb_override) {
    if (!(p.inertia - p.inertia.transpose()).isZero(1e-9)) {
      issues.push_back({"rigid_body.inertia", "inertia tensor must be symmetric"});
    } else {
      Eigen::SelfAdjointEigenSolver<Matrix3> es(p.inertia, Eigen::EigenvaluesOnly);
      const Vector3 ev = es.eigenvalues();
      if (ev[0] <= 0.0) {
        issues.push_back({"rigid_body.inertia", "inertia tensor must be positive definite (smallest "
                                                "eigenvalue " + FormatNumber(ev[0], 6) + " kg m^2)"});
      } else if (ev[0] + ev[1] < ev[2] * (1.0 - 1e-9)) {
        // Triangle inequality of principal moments (any real mass distribution obeys it) -- but the
        // inertia here is about CO, which only adds m |r|^2-type terms, so it still holds.
        issues.push_back({"rigid_body.inertia", "principal moments violate the triangle inequality "
                                                "I1 + I2 >= I3; no real body has this inertia"});
      }
    }
  }
  if (!std::isfinite(p.weight) || p.weight < 0.0) {
    issues.push_back({"restoring.weight", "weight W must be >= 0 N (got " + FormatNumber(p.weight, 6) + ")"});
  }
  if (!std::isfinite(p.buoyancy) || p.buoyancy < 0.0) {
    issues.push_back({"restoring.buoyancy", "buoyancy B must be >= 0 N (got " + FormatNumber(p.buoyancy, 6) + ")"});
  }
  if (!p.M_A.allFinite() || !IsSymmetric(p.M_A)) {
    issues.push_back({"added_mass", "added-mass matrix M_A must be finite and symmetric"});
  }
  if (issues.empty()) {
    const Matrix6 M_RB = RigidBodyMassMatrix(p);
    if (rb_override && (!IsSymmetric(M_RB) || MinEigenSym(Reduced(M_RB, p.locked)) <= 0.0)) {
      issues.push_back({"rigid_body.mass_matrix", "rigid-body mass matrix must be symmetric positive definite"});
    }
    const Matrix6 M = M_RB + p.M_A;
    const double lmin = MinEigenSym(Reduced(M, p.locked));
    if (lmin <= 0.0) {
      issues.push_back({"added_mass", "total mass matrix M = M_RB + M_A is not positive definite "
                                      "(smallest eigenvalue " + FormatNumber(lmin, 6) +
                                      "); added-mass values are magnitudes (M_A = -[X_udot ...]), check their signs"});
    }
  }
  if (!p.D_lin.allFinite() || MinEigenSym(p.D_lin) < -1e-12) {
    issues.push_back({"damping.linear", "linear damping must be dissipative: D_lin + D_lin' must be positive "
                                        "semi-definite (values are magnitudes, e.g. -X_u)"});
  }
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(p.D_quad[i]) || p.D_quad[i] < 0.0) {
      issues.push_back({"damping.quadratic", "quadratic damping entry " + std::to_string(i + 1) +
                                                 " must be >= 0 (magnitude, e.g. -X_u|u|); got " +
                                                 FormatNumber(p.D_quad[i], 6)});
    }
  }
  if (p.has_coupled_quadratic) {
    for (int i = 0; i < 6; ++i) {
      if (!p.D_coupled[i].allFinite() || MinEigenSym(p.D_coupled[i]) < -1e-12) {
        issues.push_back({"damping.coupled_quadratic",
                          "coupled quadratic damping D_" + std::to_string(i + 1) +
                              " must be dissipative (D_i + D_i' positive semi-definite)"});
      }
    }
  }
  for (const HydroTerm& t : p.hydro_terms) {
    if (!std::isfinite(t.coeff)) issues.push_back({"damping.terms", "term " + t.name + " is not finite"});
  }
  // The optional hull terms (HullTerms): every number physical, the strip count usable.
  const HullTerms& h = p.hull;
  auto positive = [&](const char* key, double v) {
    if (!(std::isfinite(v) && v > 0.0)) {
      issues.push_back({std::string("damping.hull.") + key, "must be a finite number > 0 (got " + FormatNumber(v, 6) + ")"});
    }
  };
  if (h.fade_dofs.bits != 0u && !(std::isfinite(h.fade_rate) && h.fade_rate >= 0.0)) {
    issues.push_back({"damping.hull.linear_fade.rate", "must be a finite number >= 0 (1/(m/s); PVS uses 3)"});
  }
  if (h.lift_drag) {
    positive("lift_drag.density", h.ld_density);
    positive("lift_drag.span", h.ld_span);
    positive("lift_drag.area", h.ld_area);
    positive("lift_drag.oswald", h.ld_oswald);
    if (!(std::isfinite(h.ld_cd0) && h.ld_cd0 >= 0.0)) {
      issues.push_back({"damping.hull.lift_drag.cd0", "must be a finite number >= 0"});
    }
  }
  if (h.cross_flow) {
    positive("cross_flow.density", h.cf_density);
    positive("cross_flow.length", h.cf_length);
    positive("cross_flow.draft", h.cf_draft);
    positive("cross_flow.cd_2d", h.cf_cd2d);
    if (h.cf_intervals < 1 || h.cf_intervals > 1000) {
      issues.push_back({"damping.hull.cross_flow.intervals", "must be an integer in [1, 1000] (PVS uses 20)"});
    }
  }
  if (!p.r_g.allFinite() || !p.r_b.allFinite()) {
    issues.push_back({"restoring", "r_g and r_b must be finite"});
  }
  return issues;
}

CurrentSupport CheckCurrentSupport(const VehicleParams& p) {
  CurrentSupport s;
  const std::string what_to_do =
      ". uvtrack applies M_RB and C_RB to the velocity over ground and only M_A, C_A and damping to the "
      "velocity relative to the water, so in a current the lumped added mass would act on the wrong velocity "
      "(even a vehicle drifting with the water would feel a Munk moment and turn). Run it without a current "
      "(environment.current: {type: none}), or use a vehicle file that separates the added mass: rigid_body "
      "from the body's own mass, the rest in added_mass (docs/vehicle_format.md)";
  if (p.includes_added_mass) {
    s.supported = false;
    s.reason = "vehicle '" + p.name +
               "' cannot be simulated in a current: its rigid-body mass matrix includes the hydrodynamic added "
               "mass (rigid_body.includes_added_mass: true)" + what_to_do;
    return s;
  }
  // A rigid body's translational block is m I whatever its origin; anything else holds added mass.
  const Matrix3 M11 = RigidBodyMassMatrix(p).topLeftCorner<3, 3>();
  const double m = M11.trace() / 3.0;
  if ((M11 - m * Matrix3::Identity()).cwiseAbs().maxCoeff() > 1e-9 * std::abs(m)) {
    s.supported = false;
    s.reason = "vehicle '" + p.name +
               "' cannot be simulated in a current: the translational block of rigid_body.mass_matrix is not m I "
               "(diagonal " + FormatNumber(M11(0, 0), 6) + ", " + FormatNumber(M11(1, 1), 6) + ", " + FormatNumber(M11(2, 2), 6) +
               " kg), so it includes hydrodynamic added mass" + what_to_do;
  }
  return s;
}

VehicleModel::VehicleModel(VehicleParams params) : params_(std::move(params)) {
  const auto issues = CheckVehicleParams(params_);
  if (!issues.empty()) {
    std::string msg = "vehicle '" + params_.name + "' is not physical:";
    for (const auto& i : issues) msg += "\n  " + i.key + ": " + i.message;
    throw Error(msg);
  }
  M_RB_ = RigidBodyMassMatrix(params_);
  hull_ = HullConstants(params_.hull, params_.D_lin);
  M_ = M_RB_ + params_.M_A;
  M_reduced_inv_ = Reduced(M_, params_.locked).inverse();
  // Acceleration zeroes the locked entries of rhs and of nu_dot: tau -> nu_dot is M_reduced_inv_
  // with the locked rows and columns removed.
  J_nudot_tau_ = M_reduced_inv_;
  for (int i = 0; i < 6; ++i) {
    if (!params_.locked.has(i)) continue;
    J_nudot_tau_.row(i).setZero();
    J_nudot_tau_.col(i).setZero();
  }
}

Vector6 VehicleModel::BiasForce(const Matrix3& R_NB, const Vector6& nu, const Vector6& nu_r) const {
  return CoriolisForce(M_RB_, nu) + AddedMassCoriolisForce(params_, nu_r) + DampingForce(params_, hull_, nu_r) +
         RestoringForce(params_, R_NB);
}

Vector6 VehicleModel::Acceleration(const Matrix3& R_NB, const Vector6& nu, const Vector6& nu_c,
                                   const Vector6& nu_c_dot, const Vector6& tau) const {
  const Vector6 nu_r = nu - nu_c;
  // In still water (nu_r == nu) with the full C_A, C_RB(nu) nu + C_A(nu) nu = C_M(nu) nu for
  // M = M_RB + M_A, because the parametrisation of Fossen (2021) Thm 3.2 is linear in the mass
  // matrix: the plant evaluates it once instead of twice (the public BiasForce, which controllers
  // use for their nominal models, keeps the two terms). A vehicle whose papers print only total
  // inertias then simulates the same numbers whether its added mass is split out or not.
  const bool merged = params_.added_mass_coriolis == AddedMassCoriolis::kFull && nu_r == nu;
  const Vector6 bias = merged ? Vector6(CoriolisForce(M_, nu) + DampingForce(params_, hull_, nu_r) + RestoringForce(params_, R_NB))
                              : BiasForce(R_NB, nu, nu_r);
  // M nu_r_dot = tau - M_RB nu_c_dot - bias   (nu_dot = nu_r_dot + nu_c_dot)
  Vector6 rhs = tau - bias;
  rhs.noalias() -= M_RB_ * nu_c_dot;
  for (int i = 0; i < 6; ++i) {
    if (params_.locked.has(i)) rhs[i] = 0.0;
  }
  Vector6 nu_dot = M_reduced_inv_ * rhs + nu_c_dot;
  for (int i = 0; i < 6; ++i) {
    if (params_.locked.has(i)) nu_dot[i] = 0.0;
  }
  return nu_dot;
}

void VehicleModel::AccelerationJacobians(const Matrix3& R_NB, const Vector6& nu, const Vector6& nu_c,
                                         const Vector6& /*nu_c_dot*/, const Vector6& /*tau*/, Matrix6* J_nudot_nu,
                                         Matrix6* J_nudot_tau, Eigen::Matrix<double, 6, 3>* J_nudot_delta) const {
  // nu_dot = J_tau (tau - bias(R, nu, nu - nu_c) - M_RB nu_c_dot) + nu_c_dot on the free rows
  // (Acceleration): tau and nu_c_dot enter linearly, so neither Jacobian depends on them.
  if (J_nudot_nu) {
    const Vector6 nu_r = nu - nu_c;
    Matrix6 dbias_dnu = CoriolisForceJacobian(M_RB_, nu);
    dbias_dnu += AddedMassCoriolisForceJacobian(params_, nu_r);
    dbias_dnu += DampingForceJacobian(params_, hull_, nu_r);
    J_nudot_nu->noalias() = -J_nudot_tau_ * dbias_dnu;
  }
  if (J_nudot_tau) *J_nudot_tau = J_nudot_tau_;
  if (J_nudot_delta) J_nudot_delta->noalias() = -J_nudot_tau_ * RestoringForceJacobian(params_, R_NB);
}

}  // namespace uvtrack::model
