#include "uvtrack/control/se3_regressor.hpp"

#include <cmath>

#include "uvtrack/math/se3.hpp"

namespace uvtrack::control {

namespace {

// Shared pieces of (7): a_eff = ^a vdot_d - ad_{dv} ^a v_d (multiplies M), v = ^a v_a, A = ad_v^T,
// z = R^T e3.
struct RegressorTerms {
  Vector6 a_eff;
  Vector6 v;
  Matrix6 A;
  Vector3 z;
};

RegressorTerms Terms(const Vector6& vdot_d_a, const Vector6& delta_v, const Vector6& v_d_a, const Matrix3& R) {
  RegressorTerms t;
  t.a_eff = vdot_d_a - math::Se3SmallAdjoint(delta_v) * v_d_a;
  t.v = delta_v + v_d_a;
  t.A = math::Se3SmallAdjoint(t.v).transpose();
  t.z = R.transpose().col(2);
  return t;
}

// Columns of -G(R): g -> -[z; 0]; b_l -> -[0; e_l x z] = [0; z x e_l] = [0; Skew(z) e_l].
template <class Block>
void GravityColumns(const Vector3& z, Block&& Wg) {
  Wg.setZero();
  Wg.template block<3, 1>(0, 0) = -z;
  Wg(4, 1) = z[2];   // b_1
  Wg(5, 1) = -z[1];
  Wg(3, 2) = -z[2];  // b_2
  Wg(5, 2) = z[0];
  Wg(3, 3) = z[1];   // b_3
  Wg(4, 3) = -z[0];
}

}  // namespace

void Se3Regressor16(const Vector6& vdot_d_a, const Vector6& delta_v, const Vector6& v_d_a, const Matrix3& R,
                    Regressor16* W) noexcept {
  const RegressorTerms t = Terms(vdot_d_a, delta_v, v_d_a, R);
  W->setZero();
  for (int i = 0; i < 6; ++i) {
    // m_i: M = m_i e_i e_i^T -> m_i (a_eff_i e_i - v_i A e_i)
    W->col(model::Theta16Mass(i)) = -t.v[i] * t.A.col(i);
    (*W)(i, model::Theta16Mass(i)) += t.a_eff[i];
    // d_i: -|v_i| d_i v_i e_i
    (*W)(i, model::Theta16Drag(i)) = -std::abs(t.v[i]) * t.v[i];
  }
  GravityColumns(t.z, W->block<6, 4>(0, model::kTheta16G));
}

void Se3Regressor241(const Vector6& vdot_d_a, const Vector6& delta_v, const Vector6& v_d_a, const Matrix3& R,
                     Regressor241* W) noexcept {
  const RegressorTerms t = Terms(vdot_d_a, delta_v, v_d_a, R);
  W->setZero();
  for (int j = 0; j < 6; ++j) {
    // Diagonal M_jj: basis e_j e_j^T.
    auto cjj = W->col(model::Theta241Mass(j, j));
    cjj = -t.v[j] * t.A.col(j);
    cjj[j] += t.a_eff[j];
    // Off-diagonal M_jk = M_kj: basis e_j e_k^T + e_k e_j^T.
    for (int k = j + 1; k < 6; ++k) {
      auto c = W->col(model::Theta241Mass(j, k));
      c = -t.v[k] * t.A.col(j) - t.v[j] * t.A.col(k);
      c[j] += t.a_eff[k];
      c[k] += t.a_eff[j];
    }
  }
  // (D_i)_jk: -|v_i| v_k e_j.
  for (int i = 0; i < 6; ++i) {
    const double ai = std::abs(t.v[i]);
    for (int j = 0; j < 6; ++j) {
      for (int k = 0; k < 6; ++k) (*W)(j, model::Theta241Drag(i, j, k)) = -ai * t.v[k];
    }
  }
  GravityColumns(t.z, W->block<6, 4>(0, model::kTheta241G));
}

Vector6 Se3ModelFeedforward(const model::Se3RigidBodyParams& p, const Vector6& vdot_d_a, const Vector6& delta_v,
                            const Vector6& v_d_a, const Matrix3& R) noexcept {
  const Vector6 a_eff = vdot_d_a - math::Se3SmallAdjoint(delta_v) * v_d_a;
  const Vector6 v_a = delta_v + v_d_a;
  Vector6 f = p.M * a_eff;
  f -= model::Se3RigidBodyForce(p, R, v_a);  // ad^T M v + D(v) + G(R)
  return f;
}

}  // namespace uvtrack::control
