// Seed 000 plant form (1), its parameter vectors and the conversion to the core Fossen model.
// docs/controllers/se3_adaptive.md §1-2.
#include "uvtrack/model/se3_rigid_body.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "uvtrack/common/error.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/math/se3.hpp"
#include "uvtrack/model/vehicle_model.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack {
namespace {

using model::Se3RigidBodyParams;

Vector6 RandVec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vector6 v;
  for (int i = 0; i < 6; ++i) v[i] = u(rng);
  return v;
}

Matrix6 RandMat(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Matrix6 A;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) A(i, j) = u(rng);
  }
  return A;
}

Matrix3 RandRotation(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  return math::So3Exp(Vector3(u(rng), u(rng), u(rng)));
}

/// A random fully coupled plant: M SPD with eigenvalues of order 50..600, every D_i = -(S_i S_i^T +
/// K_i) with K_i skew (so D_i + D_i^T <= 0: dissipative in uvtrack's per-matrix sense), g, b random.
Se3RigidBodyParams RandomCoupledPlant(unsigned seed) {
  std::mt19937 rng(seed);
  Se3RigidBodyParams p;
  const Matrix6 A = RandMat(rng, 6.0);
  p.M = A * A.transpose() + 50.0 * Matrix6::Identity();
  for (int i = 0; i < 6; ++i) {
    const Matrix6 S = RandMat(rng, 5.0);
    const Matrix6 K = RandMat(rng, 20.0);
    p.D[i] = -(S * S.transpose() + 0.5 * (K - K.transpose()));
  }
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  p.g = 10.0 * u(rng);
  p.b = Vector3(5.0 * u(rng), 5.0 * u(rng), 100.0 + 50.0 * u(rng));
  return p;
}

/// Max over random states of |eq.(1) - VehicleModel::Acceleration| / |eq.(1)|.
double MaxRelativeMismatch(const Se3RigidBodyParams& p, const model::VehicleModel& vm, unsigned seed) {
  std::mt19937 rng(seed);
  const model::Se3RigidBodyModel plant(p);
  double worst = 0.0;
  for (int n = 0; n < 200; ++n) {
    const Matrix3 R = RandRotation(rng);
    const Vector6 v = RandVec(rng, 2.0);
    const Vector6 u = RandVec(rng, 500.0);
    // Eq. (1) written out term by term (independently of Se3RigidBodyForce).
    Vector6 Dv = Vector6::Zero();
    for (int i = 0; i < 6; ++i) Dv += std::abs(v[i]) * p.D[i] * v;
    Vector6 G;
    G << p.g * R.transpose() * Vector3::UnitZ(), math::Skew(p.b) * R.transpose() * Vector3::UnitZ();
    const Vector6 rhs = math::Se3SmallAdjoint(v).transpose() * p.M * v + Dv + G + u;
    const Vector6 direct = p.M.ldlt().solve(rhs);
    const Vector6 core = vm.Acceleration(R, v, Vector6::Zero(), Vector6::Zero(), u);
    const Vector6 mine = plant.Acceleration(R, v, u);
    worst = std::max(worst, (direct - core).norm() / direct.norm());
    worst = std::max(worst, (direct - mine).norm() / direct.norm());
  }
  return worst;
}

TEST(Se3RigidBody, ShippedJhuRovIsTheSixteenParameterModelOfTheTables) {
  // vehicles/jhu_rov.yaml encodes Table V (m_i, d_i at t_f) and Table II "Init" (g, b).
  const model::VehicleParams vp = scenario::LoadVehicle("jhu_rov").params;
  const model::Theta16 th = model::ToTheta16(model::FromVehicleParams(vp));
  const double m[6] = {628, 791, 1043, 95.7, 145.3, 110.2};
  const double d[6] = {-1259, -1429, -3083, -727.1, -783.4, -465.6};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(th[model::Theta16Mass(i)], m[i], 1e-9) << i;
    EXPECT_NEAR(th[model::Theta16Drag(i)], d[i], 1e-9) << i;
  }
  // The yaml prints r_g to 6 significant digits and W, B to 0.01 N.
  EXPECT_NEAR(th[model::kTheta16G], 3.63, 1e-9);
  EXPECT_NEAR(th[model::Theta16B(0)], 1.017, 1e-3);
  EXPECT_NEAR(th[model::Theta16B(1)], 3.02, 1e-3);
  EXPECT_NEAR(th[model::Theta16B(2)], 300.0, 1e-3);
}

TEST(Se3RigidBody, EquationOneEqualsCoreModelForJhuRov) {
  const model::VehicleParams vp = scenario::LoadVehicle("jhu_rov").params;
  const Se3RigidBodyParams p = model::FromVehicleParams(vp);
  // The shipped file itself (diagonal D_quad, C_A none) and its round trip through ToVehicleParams
  // (coupled D_i, override M) are both eq. (1).
  EXPECT_LT(MaxRelativeMismatch(p, model::VehicleModel(vp), 1), 1e-10);
  EXPECT_LT(MaxRelativeMismatch(p, model::VehicleModel(model::ToVehicleParams(p)), 2), 1e-10);
}

TEST(Se3RigidBody, EquationOneEqualsCoreModelForRandomCoupledPlant) {
  for (unsigned seed : {3u, 4u, 5u}) {
    const Se3RigidBodyParams p = RandomCoupledPlant(seed);
    const model::VehicleParams vp = model::ToVehicleParams(p);
    EXPECT_TRUE(model::CheckVehicleParams(vp).empty());
    EXPECT_LT(MaxRelativeMismatch(p, model::VehicleModel(vp), seed), 1e-10) << seed;
    // Back conversion recovers the parameters (W, B split is irrelevant).
    const Se3RigidBodyParams q = model::FromVehicleParams(vp);
    EXPECT_LT((q.M - p.M).norm(), 1e-12 * p.M.norm());
    for (int i = 0; i < 6; ++i) EXPECT_LT((q.D[i] - p.D[i]).norm(), 1e-12 * p.D[i].norm());
    EXPECT_NEAR(q.g, p.g, 1e-9);
    EXPECT_LT((q.b - p.b).norm(), 1e-9);
  }
}

TEST(Se3RigidBody, AddedMassWithFullCoriolisIsEquationOne) {
  // M = M_RB + M_A with C_A from M_A (kFull): C_RB nu + C_A nu = -ad^T (M_RB + M_A) nu at zero current.
  model::VehicleParams vp;
  vp.name = "added_mass_body";
  vp.mass = 100.0;
  vp.inertia = Vector3(10.0, 20.0, 25.0).asDiagonal();
  vp.r_g = Vector3(0.01, -0.02, 0.1);
  vp.weight = 981.0;
  vp.buoyancy = 990.0;
  vp.r_b = Vector3(0.0, 0.01, -0.02);
  std::mt19937 rng(11);
  const Matrix6 A = RandMat(rng, 3.0);
  vp.M_A = A * A.transpose();
  vp.added_mass_coriolis = model::AddedMassCoriolis::kFull;
  vp.D_quad << 100, 200, 300, 10, 20, 30;
  const Se3RigidBodyParams p = model::FromVehicleParams(vp);
  EXPECT_NEAR(p.g, 981.0 - 990.0, 1e-12);
  EXPECT_LT(MaxRelativeMismatch(p, model::VehicleModel(vp), 12), 1e-10);
}

TEST(Se3RigidBody, GravityTermRestoresRollAndPitchForCgBelowCb) {
  // b = (0, 0, b3), b3 > 0: at roll phi the moment is b x R^T e3 = -b3 sin(phi) e_x (restoring),
  // at pitch theta it is -b3 sin(theta) e_y; the force is g R^T e3.
  const double b3 = 300.0, phi = 0.3, theta = -0.2;
  Vector6 G = model::Se3Gravity(3.63, Vector3(0, 0, b3), math::RotationFromEuler(phi, 0.0, 0.0));
  EXPECT_NEAR(G[3], -b3 * std::sin(phi), 1e-12);
  EXPECT_NEAR(G[4], 0.0, 1e-12);
  EXPECT_NEAR(G[2], 3.63 * std::cos(phi), 1e-12);
  EXPECT_NEAR(G[1], 3.63 * std::sin(phi), 1e-12);  // R^T e3 = (0, sin phi, cos phi)
  G = model::Se3Gravity(0.0, Vector3(0, 0, b3), math::RotationFromEuler(0.0, theta, 0.0));
  EXPECT_NEAR(G[4], -b3 * std::sin(theta), 1e-12);
  EXPECT_NEAR(G[3], 0.0, 1e-12);
}

TEST(Se3RigidBody, ParameterVectorLayoutsRoundTrip) {
  EXPECT_EQ(model::Theta16Names().size(), 16u);
  EXPECT_EQ(model::Theta241Names().size(), 241u);
  const std::set<std::string> unique(model::Theta241Names().begin(), model::Theta241Names().end());
  EXPECT_EQ(unique.size(), 241u);
  EXPECT_EQ(model::Theta241Names()[model::Theta241Mass(0, 0)], "M11");
  EXPECT_EQ(model::Theta241Names()[model::Theta241Mass(5, 4)], "M56");
  EXPECT_EQ(model::Theta241Names()[20], "M66");
  EXPECT_EQ(model::Theta241Names()[model::Theta241Drag(2, 3, 4)], "D3_45");
  EXPECT_EQ(model::Theta241Names()[236], "D6_66");
  EXPECT_EQ(model::Theta241Names()[model::kTheta241G], "g");
  EXPECT_EQ(model::Theta241Names()[240], "b3");
  EXPECT_EQ(model::Theta16Names()[model::Theta16Drag(0)], "d1");
  EXPECT_EQ(model::Theta16Names()[model::Theta16B(2)], "b3");
  // Every upper-triangular pair has a distinct index in 0..20.
  std::set<int> idx;
  for (int j = 0; j < 6; ++j) {
    for (int k = 0; k < 6; ++k) {
      EXPECT_EQ(model::Theta241Mass(j, k), model::Theta241Mass(k, j));
      idx.insert(model::Theta241Mass(j, k));
    }
  }
  EXPECT_EQ(idx.size(), 21u);
  EXPECT_EQ(*idx.rbegin(), 20);

  const Se3RigidBodyParams p = RandomCoupledPlant(7);
  const Se3RigidBodyParams q = model::FromTheta241(model::ToTheta241(p));
  EXPECT_EQ(q.M, p.M);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(q.D[i], p.D[i]);
  EXPECT_EQ(q.g, p.g);
  EXPECT_EQ(q.b, p.b);
  EXPECT_THROW(model::ToTheta16(p), Error);  // coupled: not representable

  model::Theta16 th;
  for (int i = 0; i < 16; ++i) th[i] = 1.0 + i;
  EXPECT_EQ(model::ToTheta16(model::FromTheta16(th)), th);
  EXPECT_EQ(model::ToTheta241(model::FromTheta16(th)), model::EmbedTheta16(th));
}

TEST(Se3RigidBody, RejectsWhatEquationOneCannotRepresent) {
  model::VehicleParams vp = scenario::LoadVehicle("jhu_rov").params;
  {
    model::VehicleParams bad = vp;
    bad.D_lin(0, 0) = 10.0;
    EXPECT_THROW(model::FromVehicleParams(bad), Error);
  }
  {
    model::VehicleParams bad = vp;
    bad.locked.set(3);
    EXPECT_THROW(model::FromVehicleParams(bad), Error);
  }
  {
    model::VehicleParams bad = vp;
    bad.M_A(0, 0) = 10.0;
    bad.added_mass_coriolis = model::AddedMassCoriolis::kNone;
    EXPECT_THROW(model::FromVehicleParams(bad), Error);
  }
  Se3RigidBodyParams p = model::FromVehicleParams(vp);
  p.M(0, 1) = 1.0;  // not symmetric
  EXPECT_THROW(model::Se3RigidBodyModel{p}, Error);
  p.M(1, 0) = 1.0;
  EXPECT_NO_THROW(model::Se3RigidBodyModel{p});
  p.M(2, 2) = -5.0;  // not positive definite
  EXPECT_THROW(model::ToVehicleParams(p), Error);
  Se3RigidBodyParams heavy_buoyant = model::FromVehicleParams(vp);
  heavy_buoyant.g = -1e6;  // W = B + g < 0 for the default B
  EXPECT_THROW(model::ToVehicleParams(heavy_buoyant), Error);
  EXPECT_NO_THROW(model::ToVehicleParams(heavy_buoyant, {.buoyancy = 2e6}));
}

}  // namespace
}  // namespace uvtrack
