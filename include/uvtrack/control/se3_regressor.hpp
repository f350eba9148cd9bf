// The regressor W of the JHU ROV paper (seed 000, eqs. (7) and (11)): eq. (7) is linear in the
// plant parameters theta, so
//
//   W(a, dv, v_d, R) theta = M a - M ad_{dv} v_d - ad_{v_a}^T M v_a - D(v_a) - G(R),   v_a = dv + v_d
//
// with a = ^a vdot_d = Ad_{dH^-1} ^d vdot_d (math::DesiredAccelerationInActualFrame), dv = Δv,
// v_d = ^a v_d, R the rotation of the pose argument (only R enters: G(R)). The first two terms are
// M d/dt(^a v_d) (docs/math_se3.md, reading 4). Layouts of theta: model/se3_rigid_body.hpp
// (Theta16*, Theta241*). Everything here is fixed-size and allocation free. docs/controllers/se3_adaptive.md.
#pragma once

#include "uvtrack/common/types.hpp"
#include "uvtrack/model/se3_rigid_body.hpp"

namespace uvtrack::control {

using Regressor16 = Eigen::Matrix<double, 6, model::kTheta16Size>;
using Regressor241 = Eigen::Matrix<double, 6, model::kTheta241Size>;

/// W for the uncoupled 16-parameter model (m_i, d_i, g, b): W theta16 = (7) with M = diag(m),
/// D_i = d_i e_i e_i^T.
void Se3Regressor16(const Vector6& vdot_d_a, const Vector6& delta_v, const Vector6& v_d_a, const Matrix3& R,
                    Regressor16* W) noexcept;

/// W for the fully coupled 241-parameter model (upper triangle of M, D_1..D_6, g, b).
void Se3Regressor241(const Vector6& vdot_d_a, const Vector6& delta_v, const Vector6& v_d_a, const Matrix3& R,
                     Regressor241* W) noexcept;

/// Eq. (7) evaluated directly from the parameters (no regressor): the model-based feedforward of
/// the MBC (6), equal to W theta for either layout.
Vector6 Se3ModelFeedforward(const model::Se3RigidBodyParams& p, const Vector6& vdot_d_a, const Vector6& delta_v,
                            const Vector6& v_d_a, const Matrix3& R) noexcept;

}  // namespace uvtrack::control
