// The shared control toolkit (docs/controllers/blocks.md): conditional integration, adaptation
// steps and their timing, switching functions, sliding surfaces, the pitch guard, validation
// messages, and the 5-DOF model of seeds 003/004 (include/uvtrack/model/five_dof_model.hpp).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "uvtrack/common/error.hpp"
#include "uvtrack/control/blocks/adaptation.hpp"
#include "uvtrack/control/blocks/conditional_integrator.hpp"
#include "uvtrack/control/blocks/pitch_guard.hpp"
#include "uvtrack/control/blocks/sliding_surface.hpp"
#include "uvtrack/control/blocks/switching.hpp"
#include "uvtrack/control/blocks/validation.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/model/five_dof_model.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack {
namespace {

namespace blocks = control::blocks;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// what() of the uvtrack::Error thrown by f ("" and a test failure when none is thrown).
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected uvtrack::Error";
  return "";
}

// ---------------------------------------------------------------- §1 conditional integration

TEST(ControlBlocks, ConditionalIntegratorIntegratesAndClamps) {
  // Backward rectangle: the step includes the current error; |z| <= z_limit.
  const blocks::ConditionalIntegrator plain;
  double z = 0.0;
  EXPECT_FALSE(plain.Step(&z, 2.0, 0.1, 0.0, 1.0));
  EXPECT_DOUBLE_EQ(z, 0.2);
  const blocks::ConditionalIntegrator clamped(0.5, -kInf, kInf);
  z = 0.45;
  clamped.Step(&z, 1.0, 0.1, 0.0, 1.0);
  EXPECT_EQ(z, 0.5);
  clamped.Step(&z, -20.0, 0.1, 0.0, 1.0);
  EXPECT_EQ(z, -0.5);
}

TEST(ControlBlocks, ConditionalIntegratorFreezesOnlyOutward) {
  // Command u = base + gain z with limits [-1, 1]. Positive gain: at base = 2 (saturated high)
  // a positive error (growing z, growing u) is frozen; a negative one unwinds.
  const blocks::ConditionalIntegrator ci(kInf, -1.0, 1.0);
  double z = 0.3;
  EXPECT_TRUE(ci.Step(&z, 1.0, 0.1, 2.0, 1.0));
  EXPECT_EQ(z, 0.3);
  EXPECT_FALSE(ci.Step(&z, -1.0, 0.1, 2.0, 1.0));
  EXPECT_DOUBLE_EQ(z, 0.2);
  // Saturated low: a decreasing command is frozen.
  EXPECT_TRUE(ci.Step(&z, -1.0, 0.1, -3.0, 1.0));
  EXPECT_DOUBLE_EQ(z, 0.2);
  // Negative gain (the torpedo's depth loop: theta_d = ... - ki z): a growing z lowers u, so at
  // u below the range a positive error is frozen and a negative one is not.
  z = 0.0;
  EXPECT_TRUE(ci.Step(&z, 1.0, 0.1, -2.0, -1.0));
  EXPECT_EQ(z, 0.0);
  EXPECT_FALSE(ci.Step(&z, -1.0, 0.1, -2.0, -1.0));
  EXPECT_DOUBLE_EQ(z, -0.1);
  // Inside the range nothing is frozen; conditional = false never freezes.
  EXPECT_FALSE(ci.Step(&z, 1.0, 0.1, 0.0, 1.0));
  const blocks::ConditionalIntegrator clamp_only(kInf, -1.0, 1.0, false);
  z = 0.0;
  EXPECT_FALSE(clamp_only.Step(&z, 1.0, 0.1, 5.0, 1.0));
  EXPECT_DOUBLE_EQ(z, 0.1);
}

TEST(ControlBlocks, ConditionalIntegrator6StepsActiveDofsAndCountsFrozen) {
  const Vector6 lim = Vector6::Constant(kInf);
  const blocks::ConditionalIntegrator6 ci(lim, Vector6::Constant(-1.0), Vector6::Constant(1.0));
  Vector6 z = Vector6::Zero();
  const Vector6 e = Vector6::Constant(1.0);
  Vector6 base = Vector6::Zero();
  base[1] = 5.0;  // saturated high: sway is frozen
  const DofMask active{0b000111u};
  EXPECT_EQ(ci.Step(&z, e, 0.5, base, Vector6::Constant(1.0), active), 1);
  EXPECT_EQ(z, (Vector6() << 0.5, 0.0, 0.5, 0.0, 0.0, 0.0).finished());
}

// ---------------------------------------------------------------- §2 adaptation

TEST(ControlBlocks, EulerStepProjectsAndRejectsNonFiniteCandidates) {
  std::array<double, 3> th = {0.0, 1.0, 2.0};
  const std::array<double, 3> lo = {-1.0, 0.5, 0.0}, hi = {1.0, 1.5, 2.5};
  blocks::EulerStep(&th, std::array<double, 3>{3.0, -1.0, kNaN}, blocks::BoxProjection<std::array<double, 3>>{lo, hi});
  EXPECT_EQ(th[0], 1.0);  // clamped to the upper bound
  EXPECT_EQ(th[1], 0.5);  // clamped to the lower bound
  EXPECT_EQ(th[2], 2.0);  // NaN candidate rejected: held
  Eigen::Vector2d v(3.0, 4.0);
  blocks::EulerStep(&v, Eigen::Vector2d(3.0, 4.0), blocks::NormProjection{5.0});  // (6, 8), |.| = 10
  EXPECT_NEAR(v[0], 3.0, 1e-15);
  EXPECT_NEAR(v[1], 4.0, 1e-15);
  blocks::EulerStep(&v, Eigen::Vector2d(-3.0, -4.0), blocks::NormProjection{5.0});  // inside: kept
  EXPECT_EQ(v, Eigen::Vector2d::Zero());
  Eigen::Vector2d u(1.0, 1.0);
  blocks::EulerStep(&u, -Eigen::Vector2d(0.5, kInf), blocks::NoProjection{});
  EXPECT_EQ(u, Eigen::Vector2d(0.5, 1.0));
  blocks::EulerStep(&u, Eigen::Vector2d(10.0, -10.0), blocks::UniformBoxProjection{-2.0, 2.0});
  EXPECT_EQ(u, Eigen::Vector2d(2.0, -2.0));
}

TEST(ControlBlocks, EulerStepKeepsTheCallersOperationOrder) {
  // theta + (-(a b)) is bit-identical to theta - a b: a caller that forms delta = -(h k Y e)
  // reproduces an inline "theta - h k Y e" exactly.
  const double theta = 0.1234567891234, h = 0.01, k = 3.3, Y = 7.77, e = -0.123;
  std::array<double, 1> th = {theta};
  blocks::EulerStep(&th, std::array<double, 1>{-(h * k * Y * e)}, blocks::NoProjection{});
  EXPECT_EQ(th[0], theta - h * k * Y * e);
}

TEST(ControlBlocks, AdaptationTimingIsExplicit) {
  // Both calls are made around the use of the estimate; exactly one steps.
  for (const auto timing : {blocks::AdaptationTiming::kUpdateBeforeUse, blocks::AdaptationTiming::kUpdateAfterUse}) {
    const blocks::AdaptationLaw<> law{timing};
    std::array<double, 1> th = {1.0};
    const std::array<double, 1> delta = {0.5};
    law.StepBeforeUse(&th, delta);
    const double used = th[0];
    law.StepAfterUse(&th, delta);
    EXPECT_EQ(th[0], 1.5);
    EXPECT_EQ(used, timing == blocks::AdaptationTiming::kUpdateBeforeUse ? 1.5 : 1.0);
  }
}

TEST(ControlBlocks, UpdateBeforeUseMakesTheDiscreteLyapunovTermNegative) {
  // Scalar analogue of the argument in se3_adaptive.hpp: plant x_{k+1} = x_k + h w Delta_used
  // (Delta = theta_hat - theta), law theta_hat_dot = -g w x, V = x^2/2 + Delta^2/(2 g). Over one
  // sample Delta V = (x_{k+1} - x_k)^2/2 (the plant's own O(h^2) term) -+ h^2/2 g (w x)^2: the
  // adaptation's O(h^2) contribution is negative with update-before-use and positive with
  // update-after-use; the O(h) cross terms cancel in both.
  const double h = 0.1, g = 2.0, w = 1.5, theta = 1.0, x0 = 0.7;
  auto adaptation_term = [&](blocks::AdaptationTiming timing) {
    const blocks::AdaptationLaw<> law{timing};
    double x = x0;
    std::array<double, 1> th = {0.2};
    const double v0 = 0.5 * x * x + (th[0] - theta) * (th[0] - theta) / (2.0 * g);
    const std::array<double, 1> delta = {h * (-g * w * x)};
    law.StepBeforeUse(&th, delta);
    const double used = th[0];
    law.StepAfterUse(&th, delta);
    x += h * w * (used - theta);
    const double dv = 0.5 * x * x + (th[0] - theta) * (th[0] - theta) / (2.0 * g) - v0;
    return dv - 0.5 * (x - x0) * (x - x0);
  };
  const double q = 0.5 * h * h * g * (w * x0) * (w * x0);
  EXPECT_NEAR(adaptation_term(blocks::AdaptationTiming::kUpdateBeforeUse), -q, 1e-14);
  EXPECT_NEAR(adaptation_term(blocks::AdaptationTiming::kUpdateAfterUse), q, 1e-14);
}

// ---------------------------------------------------------------- §3 switching functions

TEST(ControlBlocks, SwitchingFunctions) {
  EXPECT_EQ(blocks::Sign(2.0), 1.0);
  EXPECT_EQ(blocks::Sign(-1e-300), -1.0);
  EXPECT_EQ(blocks::Sign(0.0), 0.0);
  EXPECT_EQ(blocks::Sign(kNaN), 0.0);
  EXPECT_EQ(blocks::Sat(0.05, 0.1), 0.5);
  EXPECT_EQ(blocks::Sat(-3.0, 0.1), -1.0);
  EXPECT_EQ(blocks::SignedPower(-8.0, 1.0 / 3.0), -2.0);
  EXPECT_DOUBLE_EQ(blocks::SignedPower(4.0, 0.5), 2.0);
  EXPECT_EQ(blocks::SignedPower(0.0, 0.5), 0.0);
  const auto st = blocks::ScaledTanh(0.3, 0.5, 2.0);
  EXPECT_DOUBLE_EQ(st.value, 0.5 * std::tanh(1.2));
  const double e = 1e-6;
  EXPECT_NEAR(st.slope, (blocks::ScaledTanh(0.3 + e, 0.5, 2.0).value - blocks::ScaledTanh(0.3 - e, 0.5, 2.0).value) / (2 * e),
              1e-8);
  EXPECT_NEAR(st.curvature,
              (blocks::ScaledTanh(0.3 + e, 0.5, 2.0).slope - blocks::ScaledTanh(0.3 - e, 0.5, 2.0).slope) / (2 * e), 1e-8);
  EXPECT_LT(std::abs(blocks::ScaledTanh(1e3, 0.5, 2.0).value), 0.5 + 1e-15);
  using blocks::Switching;
  EXPECT_EQ(blocks::Switch(Switching::kSign, -0.2), -1.0);
  EXPECT_EQ(blocks::Switch(Switching::kSat, 0.05, 0.1), 0.5);
  EXPECT_EQ(blocks::Switch(Switching::kTanh, 0.7), std::tanh(0.7));  // phi = 1: tanh(x) exactly
  EXPECT_DOUBLE_EQ(blocks::Switch(Switching::kTanh, 0.7, 0.5), std::tanh(1.4));
  EXPECT_EQ(blocks::Switch(Switching::kLinear, 0.7), 0.7);
}

// ---------------------------------------------------------------- §4 sliding surfaces

TEST(ControlBlocks, SlidingSurfaces) {
  EXPECT_EQ(blocks::IntegralSurface(0.5, 2.0, 0.25), 1.0);
  const Vector3 S = blocks::IntegralSurface(Vector3(1, 2, 3), Vector3(0, 1, 2), Vector3(5, 5, 5));
  EXPECT_EQ(S, Vector3(1, 7, 13));
  EXPECT_EQ(blocks::IntegralTerminalSurface(0.1, -4.0, 0.5, 0.5), 0.1 - 1.0);
  EXPECT_EQ(blocks::NonsingularTerminalSurface(0.2, 4.0, 0.5, 0.5), 1.2);
  // On the NTSM surface S = e + lambda sig(e_dot)^b, e_ddot = equivalent + v gives
  // S_dot = lambda b |e_dot|^(b-1) v: check with v = 0 (S_dot = 0) by a finite difference.
  const double lambda = 0.3, b = 1.5, h = 1e-7;
  double e = 0.4, ed = -0.8;
  const double s0 = blocks::NonsingularTerminalSurface(e, ed, lambda, b);
  const double edd = blocks::NonsingularTerminalEquivalent(ed, lambda, b);
  e += h * ed;
  ed += h * edd;
  EXPECT_NEAR((blocks::NonsingularTerminalSurface(e, ed, lambda, b) - s0) / h, 0.0, 1e-6);
  blocks::SurfaceIntegral integral;
  integral.Advance(2.0, 0.1);
  integral.Advance(kNaN, 0.1);
  EXPECT_DOUBLE_EQ(integral.value, 0.2);
  blocks::InitialSurfaceOffset offset;
  EXPECT_EQ(offset.Apply(3.0), 0.0);
  EXPECT_EQ(offset.Apply(4.5), 1.5);
}

// ---------------------------------------------------------------- §5 pitch guard

TEST(ControlBlocks, PitchGuardClampsAndReports) {
  const blocks::PitchGuard g(1.4, "ctl", "theta_max");
  EXPECT_EQ(g.Apply(0.3).theta, 0.3);
  EXPECT_FALSE(g.Apply(0.3).acted);
  EXPECT_FALSE(g.Apply(-1.4).acted);
  EXPECT_EQ(g.Apply(1.5).theta, 1.4);
  EXPECT_TRUE(g.Apply(1.5).acted);
  EXPECT_EQ(g.Apply(-2.0).theta, -1.4);
  EXPECT_EQ(g.Apply(kNaN).theta, 0.0);
  EXPECT_TRUE(g.Apply(kNaN).acted);
  EXPECT_EQ(g.Apply(kInf).theta, 0.0);
  const std::string m = ErrorOf([] { blocks::PitchGuard bad(std::numbers::pi / 2, "ctl", "theta_max"); });
  EXPECT_EQ(m.rfind("ctl: theta_max: must lie in (0, 1.5708)", 0), 0u) << m;
  ErrorOf([] { blocks::PitchGuard bad(0.0, "ctl", "theta_max"); });
  ErrorOf([] { blocks::PitchGuard bad(kNaN, "ctl", "theta_max"); });
}

// ---------------------------------------------------------------- §7 validation

TEST(ControlBlocks, ValidationMessagesNameWhoAndKey) {
  EXPECT_EQ(ErrorOf([] { blocks::RequirePositive(0.0, "pid controller", "kp_z"); }),
            "pid controller: kp_z: must be finite and > 0 (got 0)");
  EXPECT_EQ(ErrorOf([] { blocks::RequireNonNegative(-1.5, "c", "ki"); }), "c: ki: must be finite and >= 0 (got -1.5)");
  EXPECT_EQ(ErrorOf([] { blocks::RequireFinite(kInf, "c", "x"); }), "c: x: must be finite (got inf)");
  EXPECT_EQ(ErrorOf([] { blocks::RequirePositiveLimit(kNaN, "c", "limit"); }),
            "c: limit: must be > 0 (use .inf for no clamp) (got nan)");
  EXPECT_NO_THROW(blocks::RequirePositiveLimit(kInf, "c", "limit"));
  EXPECT_NO_THROW(blocks::RequireNonNegative(0.0, "c", "ki"));
  EXPECT_EQ(ErrorOf([] { blocks::RequireOpenInterval(1.0, 0.0, 1.0, "c", "delta1"); }),
            "c: delta1: must lie in (0, 1) (got 1)");
  Vector6 v = Vector6::Ones();
  v[4] = -2.0;
  EXPECT_EQ(ErrorOf([&] { blocks::RequireNonNegative(v, "c", "kd"); }), "c: kd.pitch: must be finite and >= 0 (got -2)");
  EXPECT_EQ(ErrorOf([] { blocks::RequirePositive(Vector3(1, 0, 1), "c", "alpha"); }),
            "c: alpha[1]: must be finite and > 0 (got 0)");
  EXPECT_NE(ErrorOf([] { blocks::FailParameter("who", "key", "message"); }).find("who: key: message"),
            std::string::npos);
}

// ---------------------------------------------------------------- §6 the 5-DOF model

TEST(ControlBlocks, FiveDofModelFromTheSeedVehicles) {
  // seed4_auv: diag(M) = (1116, 2133, 2133, 36.7, 4061, 4061), D_lin diag (25.5, 138, 138, 10,
  // 490, 490), D_quad (0, 920.1, 920.1, 0, 0, 0), z_g W - z_b B = 0.00649335 * 10690.9 N m.
  const model::FiveDofModel m = model::FiveDofModelOf(scenario::LoadVehicle("seed4_auv").params, "t");
  EXPECT_EQ(m.m1, 1116.0);
  EXPECT_EQ(m.m2, 2133.0);
  EXPECT_EQ(m.m3, 2133.0);
  EXPECT_EQ(m.m5, 4061.0);
  EXPECT_EQ(m.m6, 4061.0);
  EXPECT_EQ(m.d_lin, (Vector6() << 25.5, 138, 138, 10, 490, 490).finished());
  EXPECT_EQ(m.d_quad[1], 920.1);
  EXPECT_EQ(m.zhW, 0.00649335 * 10690.9);
  EXPECT_DOUBLE_EQ(m.d(1, -0.5), 138.0 + 920.1 * 0.5);
  EXPECT_DOUBLE_EQ(m.d_prime(1, -0.5), 138.0 + 2.0 * 920.1 * 0.5);
  EXPECT_NO_THROW(model::CheckFiveDofModel(m, "t"));
  const model::FiveDofModel m3 = model::FiveDofModelOf(scenario::LoadVehicle("seed3_auv").params, "t");
  EXPECT_GT(m3.m1, 0.0);
  EXPECT_GT(m3.zhW, 0.0);
}

TEST(ControlBlocks, FiveDofModelRejectsCoupledOrInvalidModels) {
  model::VehicleParams p = scenario::LoadVehicle("seed4_auv").params;
  p.M_RB_override(0, 4) = p.M_RB_override(4, 0) = 10.0;
  const std::string m = ErrorOf([&] { model::FiveDofModelOf(p, "seed9"); });
  EXPECT_EQ(m.rfind("seed9: the 5-DOF model of eq. (2) has a diagonal mass matrix", 0), 0u) << m;
  EXPECT_NE(m.find("nominal_overrides: {rigid_body: {mass_matrix: "), std::string::npos) << m;  // the fix
  EXPECT_NE(m.find("(surge, pitch)"), std::string::npos) << m;
  ErrorOf([] { model::FiveDofModelOf(model::VehicleParams{}, "seed9"); });  // not physical
  model::FiveDofModel f = model::FiveDofModelOf(scenario::LoadVehicle("seed4_auv").params, "t");
  f.m5 = 0.0;
  EXPECT_NE(ErrorOf([&] { model::CheckFiveDofModel(f, "vv"); }).find("vv: m5: must be finite and > 0"), std::string::npos);
  f.m5 = 1.0;
  f.d_lin[2] = -1.0;
  EXPECT_NE(ErrorOf([&] { model::CheckFiveDofModel(f, "vv"); }).find("vv: d_lin.heave"), std::string::npos);
  f.d_lin[2] = 0.0;
  f.zhW = kNaN;
  EXPECT_NE(ErrorOf([&] { model::CheckFiveDofModel(f, "vv"); }).find("vv: zhW"), std::string::npos);
  EXPECT_NO_THROW(model::CheckFiveDofModel(model::FiveDofModel{1, 1, 1, 1, 1, Vector6::Zero(), Vector6::Zero(), 0}, "vv"));
}

TEST(ControlBlocks, PitchYawRotationAndPartials) {
  const double th = 0.3, ps = -1.1, e = 1e-6;
  const auto r = model::PitchYawRotation::At(th, ps);
  EXPECT_LT((r.J - math::RotationFromEuler(0.0, th, ps)).norm(), 1e-15);
  const Matrix3 fd_th = (model::PitchYawRotation::At(th + e, ps).J - model::PitchYawRotation::At(th - e, ps).J) / (2 * e);
  const Matrix3 fd_ps = (model::PitchYawRotation::At(th, ps + e).J - model::PitchYawRotation::At(th, ps - e).J) / (2 * e);
  EXPECT_LT((fd_th - r.J_theta).norm(), 1e-9);
  EXPECT_LT((fd_ps - r.J_psi).norm(), 1e-9);
  auto at = [](double a, double b) { return model::PitchYawRotation::At(a, b); };
  EXPECT_LT(((at(th + e, ps).J_theta - at(th - e, ps).J_theta) / (2 * e) - r.J_theta_theta).norm(), 1e-9);
  EXPECT_LT(((at(th, ps + e).J_theta - at(th, ps - e).J_theta) / (2 * e) - r.J_theta_psi).norm(), 1e-9);
  EXPECT_LT(((at(th + e, ps).J_psi - at(th - e, ps).J_psi) / (2 * e) - r.J_theta_psi).norm(), 1e-9);
  EXPECT_LT(((at(th, ps + e).J_psi - at(th, ps - e).J_psi) / (2 * e) - r.J_psi_psi).norm(), 1e-9);
}

}  // namespace
}  // namespace uvtrack
