// model::HydrodynamicDerivatives at straight flight against the published coefficient tables and
// against derivatives worked out by hand from Fossen's model (docs/vehicle_model.md,
// "Stability derivatives"; the derivation is written out there).
#include <gtest/gtest.h>

#include <cmath>

#include "uvtrack/model/dynamics.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack {
namespace {

constexpr int kSurge = 0, kSway = 1, kHeave = 2, kPitch = 4, kYaw = 5;
constexpr double kPi = 3.14159265358979323846;

Vector6 Straight(double U) {
  Vector6 nu = Vector6::Zero();
  nu[kSurge] = U;
  return nu;
}

TEST(StabilityDerivatives, PresteroModelGivesItsPublishedCoefficientsTimesSpeed) {
  // T. Prestero (2001), Table B.1 as reproduced in vehicles/remus100_prestero.yaml: the force
  // terms Y_uv u v, Y_ur u r, ... are linear in v, r at straight flight; the cross-flow terms
  // Y_v|v| v|v| ... have zero slope there, and the file has no C_A (added_mass_coriolis: none,
  // Prestero's cross terms contain it).
  const model::VehicleParams p = scenario::LoadVehicle("remus100_prestero").params;
  for (const double U : {0.5, 1.5, 2.5}) {
    const Matrix6 H = model::HydrodynamicDerivatives(p, Straight(U));
    EXPECT_NEAR(H(kSway, kSway), -28.6 * U, 1e-12);   // Y_v = Y_uv U
    EXPECT_NEAR(H(kSway, kYaw), 5.22 * U, 1e-12);     // Y_r = Y_ur U
    EXPECT_NEAR(H(kYaw, kSway), -24.0 * U, 1e-12);    // N_v = N_uv U
    EXPECT_NEAR(H(kYaw, kYaw), -2.00 * U, 1e-12);     // N_r = N_ur U
    EXPECT_NEAR(H(kHeave, kHeave), -28.6 * U, 1e-12); // Z_w = Z_uw U
    EXPECT_NEAR(H(kHeave, kPitch), -5.22 * U, 1e-12); // Z_q = Z_uq U
    EXPECT_NEAR(H(kPitch, kHeave), 24.0 * U, 1e-12);  // M_w = M_uw U
    EXPECT_NEAR(H(kPitch, kPitch), -2.00 * U, 1e-12); // M_q = M_uq U
    EXPECT_NEAR(H(kSurge, kSurge), -2.0 * 1.62 * U, 1e-12);  // X_u = 2 X_u|u| U
  }
}

TEST(StabilityDerivatives, FossenModelHasOnlyDampingAndHeaveLiftAtStraightFlight) {
  // Hand derivation from PVS remus100.py (docs/vehicle_model.md, "Stability derivatives"): at
  // nu_r = (U, 0, ...) the no-Munk C_A has zero slope in v, w, q, r (every entry that would be
  // linear in u is one of the zeroed Munk entries), the cross-flow strip force is quadratic in
  // v + x r, and the hull lift/drag acts in the x-z plane with alpha = atan2(w, u):
  //   Z_w = -D33 - 1/2 rho S U (CL_alpha + CD_0), every other v, w, q, r slope is the linear damping
  //   (D22 faded by exp(-3 U)). Inputs: PVS (rho, L, D, Cd = 0.42) and the linear damping of
  //   docs/vehicles/remus100.md section 2.
  const double rho = 1026.0, L = 1.6, D = 0.19;
  const double S = 0.7 * L * D;
  const double AR = D * D / S;
  const double CL_alpha = kPi * AR / (1.0 + std::sqrt(1.0 + AR * AR / 4.0));
  const double CD0 = 0.42 * kPi * (D / 2.0) * (D / 2.0) / S;
  const double D22 = 3.02335, D33 = 3.02335, D55 = 10.7873, D66 = 7.45398;
  const model::VehicleParams p = scenario::LoadVehicle("remus100_full").params;
  for (const double U : {1.0, 2.5}) {
    const Matrix6 H = model::HydrodynamicDerivatives(p, Straight(U));
    const double tol = 2e-5;
    EXPECT_NEAR(H(kSway, kSway), -D22 * std::exp(-3.0 * U), tol);
    EXPECT_NEAR(H(kSway, kYaw), 0.0, 1e-12);
    EXPECT_NEAR(H(kYaw, kSway), 0.0, 1e-12);
    EXPECT_NEAR(H(kYaw, kYaw), -D66, tol);
    EXPECT_NEAR(H(kHeave, kHeave), -D33 - 0.5 * rho * S * U * (CL_alpha + CD0), 1e-4 * U);
    EXPECT_NEAR(H(kHeave, kPitch), 0.0, 1e-12);
    EXPECT_NEAR(H(kPitch, kHeave), 0.0, 1e-12);
    EXPECT_NEAR(H(kPitch, kPitch), -D55, tol);
  }
  // The constant-coefficient remus100 linearizes the same lift: Z_w = -D33 - 35.1468 U, the rest
  // as remus100_full but without the sway fade.
  const model::VehicleParams c = scenario::LoadVehicle("remus100").params;
  const Matrix6 H = model::HydrodynamicDerivatives(c, Straight(2.5));
  EXPECT_NEAR(H(kHeave, kHeave), -D33 - 35.1468 * 2.5, 1e-4);
  EXPECT_NEAR(H(kSway, kSway), -D22, 1e-5);
}

}  // namespace
}  // namespace uvtrack
