// Seed 000 regressor W of eq. (7) for the 16- and 241-parameter models.
#include "uvtrack/control/se3_regressor.hpp"

#include <gtest/gtest.h>

#include <random>

#include "test_utilities/alloc_counter.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/math/se3.hpp"

namespace uvtrack {
namespace {

using control::Regressor16;
using control::Regressor241;
using model::Se3RigidBodyParams;

struct RegressorArgs {
  Vector6 a, dv, vd;
  Matrix3 R;
};

Vector6 RandVec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vector6 v;
  for (int i = 0; i < 6; ++i) v[i] = u(rng);
  return v;
}

RegressorArgs RandArgs(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  return {RandVec(rng, 1.0), RandVec(rng, 0.5), RandVec(rng, 1.5), math::So3Exp(Vector3(u(rng), u(rng), u(rng)))};
}

/// Eq. (7) written out term by term: M a - M ad_{dv} v_d - ad_{v_a}^T M v_a - D(v_a) - G(R).
Vector6 Eq7(const Se3RigidBodyParams& p, const RegressorArgs& x) {
  const Vector6 va = x.dv + x.vd;
  Vector6 D = Vector6::Zero();
  for (int i = 0; i < 6; ++i) D += std::abs(va[i]) * p.D[i] * va;
  const Vector3 z = x.R.transpose() * Vector3::UnitZ();
  Vector6 G;
  G << p.g * z, p.b.cross(z);
  return p.M * x.a - p.M * math::Se3SmallAdjoint(x.dv) * x.vd - math::Se3SmallAdjoint(va).transpose() * p.M * va - D - G;
}

Se3RigidBodyParams RandomParams(std::mt19937& rng, bool coupled) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Se3RigidBodyParams p;
  for (int j = 0; j < 6; ++j) {
    for (int k = j; k < 6; ++k) {
      p.M(j, k) = p.M(k, j) = j == k ? 100.0 + 50.0 * u(rng) : (coupled ? 10.0 * u(rng) : 0.0);
    }
  }
  for (int i = 0; i < 6; ++i) {
    p.D[i].setZero();
    for (int j = 0; j < 6; ++j) {
      for (int k = 0; k < 6; ++k) {
        if (coupled || (i == j && j == k)) p.D[i](j, k) = 100.0 * u(rng);
      }
    }
  }
  p.g = 5.0 * u(rng);
  p.b = Vector3(u(rng), u(rng), 100.0 * u(rng));
  return p;
}

TEST(Se3Regressor, SixteenParameterProductIsEquationSeven) {
  std::mt19937 rng(21);
  for (int n = 0; n < 200; ++n) {
    const Se3RigidBodyParams p = RandomParams(rng, false);
    const RegressorArgs x = RandArgs(rng);
    Regressor16 W;
    control::Se3Regressor16(x.a, x.dv, x.vd, x.R, &W);
    const Vector6 ref = Eq7(p, x);
    EXPECT_LT((W * model::ToTheta16(p) - ref).norm(), 1e-12 * (1.0 + ref.norm())) << n;
    const Vector6 ff = control::Se3ModelFeedforward(p, x.a, x.dv, x.vd, x.R);
    EXPECT_LT((ff - ref).norm(), 1e-12 * (1.0 + ref.norm())) << n;
  }
}

TEST(Se3Regressor, CoupledProductIsEquationSeven) {
  std::mt19937 rng(22);
  for (int n = 0; n < 200; ++n) {
    const Se3RigidBodyParams p = RandomParams(rng, true);
    const RegressorArgs x = RandArgs(rng);
    Regressor241 W;
    control::Se3Regressor241(x.a, x.dv, x.vd, x.R, &W);
    const Vector6 ref = Eq7(p, x);
    EXPECT_LT((W * model::ToTheta241(p) - ref).norm(), 1e-12 * (1.0 + ref.norm())) << n;
    const Vector6 ff = control::Se3ModelFeedforward(p, x.a, x.dv, x.vd, x.R);
    EXPECT_LT((ff - ref).norm(), 1e-12 * (1.0 + ref.norm())) << n;
  }
}

TEST(Se3Regressor, SixteenModelIsCoupledModelRestrictedToUncoupledEntries) {
  std::mt19937 rng(23);
  for (int n = 0; n < 50; ++n) {
    const RegressorArgs x = RandArgs(rng);
    Regressor16 W16;
    Regressor241 W241;
    control::Se3Regressor16(x.a, x.dv, x.vd, x.R, &W16);
    control::Se3Regressor241(x.a, x.dv, x.vd, x.R, &W241);
    // Column by column: m_i <-> M_ii, d_i <-> (D_i)_ii, g, b.
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(W16.col(model::Theta16Mass(i)), W241.col(model::Theta241Mass(i, i))) << i;
      EXPECT_EQ(W16.col(model::Theta16Drag(i)), W241.col(model::Theta241Drag(i, i, i))) << i;
    }
    EXPECT_EQ(W16.col(model::kTheta16G), W241.col(model::kTheta241G));
    for (int l = 0; l < 3; ++l) EXPECT_EQ(W16.col(model::Theta16B(l)), W241.col(model::Theta241B(l)));
    model::Theta16 th = model::ToTheta16(RandomParams(rng, false));
    EXPECT_LT((W16 * th - W241 * model::EmbedTheta16(th)).norm(), 1e-12 * (W16 * th).norm());
  }
}

TEST(Se3Regressor, EveryColumnIsTheResponseToItsParameter) {
  // Linearity check independent of the product: column i of W equals (7) for the unit parameter
  // vector e_i (built through FromTheta241, so the basis of M_jk is e_j e_k^T + e_k e_j^T).
  std::mt19937 rng(24);
  const RegressorArgs x = RandArgs(rng);
  Regressor241 W;
  control::Se3Regressor241(x.a, x.dv, x.vd, x.R, &W);
  for (int i = 0; i < model::kTheta241Size; ++i) {
    model::Theta241 e = model::Theta241::Zero();
    e[i] = 1.0;
    EXPECT_LT((W.col(i) - Eq7(model::FromTheta241(e), x)).norm(), 1e-13) << model::Theta241Names()[i];
  }
}

TEST(Se3Regressor, DoesNotAllocate) {
  std::mt19937 rng(25);
  const RegressorArgs x = RandArgs(rng);
  const Se3RigidBodyParams p = RandomParams(rng, true);
  auto W16 = std::make_unique<Regressor16>();
  auto W241 = std::make_unique<Regressor241>();
  Vector6 sink;
  testing::AllocationGuard guard;
  control::Se3Regressor16(x.a, x.dv, x.vd, x.R, W16.get());
  control::Se3Regressor241(x.a, x.dv, x.vd, x.R, W241.get());
  sink = control::Se3ModelFeedforward(p, x.a, x.dv, x.vd, x.R);
  const std::uint64_t n = guard.count();
  EXPECT_EQ(n, 0u);
  EXPECT_TRUE(sink.allFinite());
}

}  // namespace
}  // namespace uvtrack
