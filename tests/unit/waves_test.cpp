// The `waves` disturbance (docs/environment.md §3.3): the JONSWAP spectrum against its known
// integral, the realised sea against the spectrum, and the excitation force against independent
// computations of the same model — the long-wave limit (rho V C_M times the fluid's material
// acceleration at the centre) and a direct quadrature of the strip integral along the axis plus
// the convective term by finite differences — plus the symmetries of head and beam seas.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "uvtrack/environment/environment.hpp"
#include "uvtrack/math/rotations.hpp"

namespace uvtrack::environment {
namespace {

constexpr double kPi = std::numbers::pi;

/// Trapezoidal integral of the spectrum over [lo, hi] with n intervals.
double SpectrumIntegral(double lo, double hi, int n, double hs, double wp, double gamma) {
  const double h = (hi - lo) / n;
  double sum = 0.5 * (JonswapSpectrum(lo, hs, wp, gamma) + JonswapSpectrum(hi, hs, wp, gamma));
  for (int i = 1; i < n; ++i) sum += JonswapSpectrum(lo + i * h, hs, wp, gamma);
  return sum * h;
}

WaveDisturbanceParams Remus(double hs = 1.5, double tp = 7.0) {
  WaveDisturbanceParams p;
  p.significant_height = hs;
  p.peak_period = tp;
  p.direction = 0.6;
  p.length = 1.6;
  p.diameter = 0.19;
  return p;
}

const WaveDisturbance::State& StateOf(const std::unique_ptr<DisturbanceState>& s) {
  return *static_cast<const WaveDisturbance::State*>(s.get());
}

/// The incident flow's velocity and local acceleration du/dt at a NED point (linear deep-water
/// waves, summed over the harmonics; the potential's gradient written out independently of
/// WaveDisturbance::Force).
struct Kinematics {
  Vector3 velocity = Vector3::Zero();
  Vector3 acceleration = Vector3::Zero();
};
Kinematics Fluid(const WaveDisturbanceParams& p, const WaveDisturbance::State& s, double t, const Vector3& x) {
  const double cb = std::cos(p.direction), sb = std::sin(p.direction);
  Kinematics f;
  for (std::size_t i = 0; i < s.omega.size(); ++i) {
    const double w = s.omega[i], k = s.k[i];
    const double theta = k * (x.x() * cb + x.y() * sb) - w * t + s.phase[i];
    const double amp = s.amplitude[i] * w * std::exp(-k * x.z());
    f.velocity += amp * Vector3(std::cos(theta) * cb, std::cos(theta) * sb, -std::sin(theta));
    f.acceleration += amp * w * Vector3(std::sin(theta) * cb, std::sin(theta) * sb, std::cos(theta));
  }
  return f;
}
Vector3 FluidAcceleration(const WaveDisturbanceParams& p, const WaveDisturbance::State& s, double t, const Vector3& x) {
  return Fluid(p, s, t, x).acceleration;
}
Vector3 FluidVelocity(const WaveDisturbanceParams& p, const WaveDisturbance::State& s, double t, const Vector3& x) {
  return Fluid(p, s, t, x).velocity;
}

/// The convective acceleration (u . grad) u = grad |u|^2 / 2 (irrotational flow) by central
/// differences of |u|^2 (independent of the model's closed form).
Vector3 ConvectiveAcceleration(const WaveDisturbanceParams& p, const WaveDisturbance::State& s, double t,
                               const Vector3& x) {
  const double h = 1e-4;
  Vector3 g;
  for (int j = 0; j < 3; ++j) {
    const Vector3 d = h * Vector3::Unit(j);
    g[j] = (FluidVelocity(p, s, t, x + d).squaredNorm() - FluidVelocity(p, s, t, x - d).squaredNorm()) / (4.0 * h);
  }
  return g;
}

/// The strip integral of the model by composite Simpson quadrature along the axis (n even), plus
/// the convective term rho V C R^T (u . grad) u at the centre.
Vector6 StripQuadrature(const WaveDisturbanceParams& p, const WaveDisturbance::State& s, const DisturbanceInput& in,
                        int n) {
  const double a = 0.5 * p.length, b = 0.5 * p.diameter;
  const Vector3 cm(1.0, p.inertia_coefficient, p.inertia_coefficient);
  Vector6 f = Vector6::Zero();
  const double h = 2.0 * a / n;
  for (int j = 0; j <= n; ++j) {
    const double x = -a + j * h;
    const double w = (j == 0 || j == n) ? 1.0 : (j % 2 == 1 ? 4.0 : 2.0);
    const Vector3 r_B = p.center + x * Vector3::UnitX();
    const Vector3 point = in.p_N + in.R_NB * r_B;
    const double area = p.density * kPi * b * b * (1.0 - x * x / (a * a));
    const Vector3 dF = area * cm.cwiseProduct(in.R_NB.transpose() * FluidAcceleration(p, s, in.t, point));
    f.head<3>() += w * dF;
    f.tail<3>() += w * r_B.cross(dF);
  }
  f *= h / 3.0;
  const double volume = 4.0 / 3.0 * kPi * a * b * b;
  const Vector3 c_N = in.p_N + in.R_NB * p.center;
  const Vector3 conv = p.density * volume * cm.cwiseProduct(in.R_NB.transpose() * ConvectiveAcceleration(p, s, in.t, c_N));
  f.head<3>() += conv;
  f.tail<3>() += p.center.cross(conv);
  return f;
}

TEST(WaveSpectrum, PiersonMoskowitzIntegratesToHsSquaredOver16) {
  for (const double tp : {5.0, 8.0, 14.0}) {
    const double wp = 2.0 * kPi / tp, hs = 2.5;
    // The exact m0 of S_PM is H_s^2 / 16; the part above 40 omega_p is 5/64 H_s^2 / 40^4 (~3e-8 of it).
    const double m0 = SpectrumIntegral(1e-3, 40.0 * wp, 400000, hs, wp, 1.0);
    EXPECT_NEAR(m0 / (hs * hs / 16.0), 1.0, 1e-5) << "T_p " << tp;
  }
}

TEST(WaveSpectrum, JonswapNormalisationAndPeak) {
  const double wp = 2.0 * kPi / 9.0, hs = 3.0;
  for (const double gamma : {1.0, 2.0, 3.3, 5.0, 7.0}) {
    // DNV-RP-C205's A_gamma = 1 - 0.287 ln(gamma) approximates the exact normalisation: measured
    // m0 / (H_s^2/16) = 1, 0.9978, 1.0024, 1.0000, 0.9825 for gamma = 1, 2, 3.3, 5, 7 (H_s 3 m,
    // T_p 9 s); 2 % still catches a wrong exponent, sigma or A_gamma.
    const double m0 = SpectrumIntegral(1e-3, 40.0 * wp, 400000, hs, wp, gamma);
    EXPECT_NEAR(m0 / (hs * hs / 16.0), 1.0, 0.02) << "gamma " << gamma << ": m0 ratio " << m0 / (hs * hs / 16.0);
    // The peak is at omega_p.
    double best = 0.0, at = 0.0;
    for (int i = 1; i < 20000; ++i) {
      const double w = wp * (0.5 + i * 1e-4);
      const double s = JonswapSpectrum(w, hs, wp, gamma);
      if (s > best) best = s, at = w;
    }
    EXPECT_NEAR(at / wp, 1.0, 2e-4) << "gamma " << gamma;
  }
  // The peak enhancement: S(omega_p) is gamma A_gamma times the PM value.
  const double pm = JonswapSpectrum(wp, hs, wp, 1.0);
  EXPECT_NEAR(JonswapSpectrum(wp, hs, wp, 3.3) / pm, 3.3 * (1.0 - 0.287 * std::log(3.3)), 1e-12);
  EXPECT_EQ(JonswapSpectrum(0.0, hs, wp, 3.3), 0.0);
  EXPECT_EQ(JonswapSpectrum(-1.0, hs, wp, 3.3), 0.0);
}

TEST(WaveDisturbance, TheRealisedSeaHasTheSpectrumsVariance) {
  const WaveDisturbanceParams p = Remus(2.0, 8.0);
  const WaveDisturbance model(p);
  const double wp = 2.0 * kPi / p.peak_period;
  const double m0_band = SpectrumIntegral(model.omega_min(), model.omega_max(), 200000, 2.0, wp, p.gamma);
  for (const std::uint64_t seed : {1ull, 2ull, 3ull}) {
    const auto state = model.CreateState(seed);
    const auto& s = StateOf(state);
    ASSERT_EQ(s.omega.size(), 40u);
    double var = 0.0;
    for (std::size_t i = 0; i < s.omega.size(); ++i) {
      const double dw = (model.omega_max() - model.omega_min()) / 40.0;
      EXPECT_GE(s.omega[i], model.omega_min() + i * dw);
      EXPECT_LT(s.omega[i], model.omega_min() + (i + 1) * dw);
      EXPECT_DOUBLE_EQ(s.k[i], s.omega[i] * s.omega[i] / p.gravity);
      var += 0.5 * s.amplitude[i] * s.amplitude[i];
    }
    // 40 bins with a random frequency in each: a rectangle rule of the band's integral, within
    // a few per cent of it, and the band holds all but ~1.5 % of H_s^2/16.
    EXPECT_NEAR(var / m0_band, 1.0, 0.05) << "seed " << seed;
    EXPECT_NEAR(m0_band / (4.0 / 16.0), 1.0, 0.03);
    // The elevation at a fixed point, sampled over a long time, has that variance.
    double sum2 = 0.0;
    const int n = 400000;
    for (int j = 0; j < n; ++j) {
      const double z = model.Elevation(0.05 * j, 3.0, -4.0, s);
      sum2 += z * z;
    }
    EXPECT_NEAR(sum2 / n / var, 1.0, 0.03) << "seed " << seed;
  }
}

TEST(WaveDisturbance, SmallBodyFeelsRhoVolumeCmTimesTheFluidsMaterialAcceleration) {
  for (const double cm : {1.0, 2.0}) {
    WaveDisturbanceParams p = Remus();
    p.length = 0.02;
    p.diameter = 0.004;
    p.inertia_coefficient = cm;
    const WaveDisturbance model(p);
    const auto state = model.CreateState(7);
    const double volume = 4.0 / 3.0 * kPi * (0.5 * p.length) * std::pow(0.5 * p.diameter, 2);
    for (int j = 0; j < 20; ++j) {
      DisturbanceInput in;
      in.t = 3.7 * j;
      in.p_N = Vector3(1.0 + j, -2.0 * j, 1.5 + 0.2 * j);
      in.R_NB = math::RotationFromEuler(0.1 * j, 0.3 - 0.05 * j, 0.4 * j);
      const Vector6 f = model.Force(in, state.get());
      const Vector3 a_B = in.R_NB.transpose() * (FluidAcceleration(p, StateOf(state), in.t, in.p_N) +
                                                 ConvectiveAcceleration(p, StateOf(state), in.t, in.p_N));
      const Vector3 expect = p.density * volume * Vector3(1.0, cm, cm).cwiseProduct(a_B);
      EXPECT_LT((f.head<3>() - expect).norm(), 1e-3 * expect.norm()) << "C_M " << cm << " sample " << j;
      // The moment of a tiny body about its own centre vanishes with its length.
      EXPECT_LT(f.tail<3>().norm(), 1e-3 * expect.norm() * p.length) << "sample " << j;
    }
  }
}

TEST(WaveDisturbance, ForceAndMomentAreTheStripIntegralAlongTheAxis) {
  // Both branches of the closed form (|k a| below and above 0.05) occur among the 40 harmonics of
  // a REMUS hull (k a from 0.02 to 0.45) and a 3 m body in short waves.
  WaveDisturbanceParams remus = Remus();
  remus.center = Vector3(0.12, -0.01, 0.03);
  WaveDisturbanceParams longer = Remus(1.0, 4.0);
  longer.length = 3.0;
  longer.diameter = 0.3;
  longer.inertia_coefficient = 1.4;
  longer.omega_max = 6.0;
  for (const auto& p : {remus, longer}) {
    const WaveDisturbance model(p);
    const auto state = model.CreateState(42);
    for (int j = 0; j < 12; ++j) {
      DisturbanceInput in;
      in.t = 1.3 * j;
      in.p_N = Vector3(5.0 * j, 2.0 - j, 1.2 + 0.5 * j);
      in.R_NB = math::RotationFromEuler(0.2 * std::sin(j), 0.5 * std::cos(1.7 * j), 0.9 * j);
      const Vector6 f = model.Force(in, state.get());
      const Vector6 q = StripQuadrature(p, StateOf(state), in, 4000);
      EXPECT_LT((f.head<3>() - q.head<3>()).norm(), 1e-7 * q.head<3>().norm() + 1e-12) << "sample " << j;
      EXPECT_LT((f.tail<3>() - q.tail<3>()).norm(), 1e-7 * q.tail<3>().norm() + 1e-12) << "sample " << j;
    }
  }
}

TEST(WaveDisturbance, HeadAndBeamSeasExciteOnlyTheirPlaneOfSymmetry) {
  WaveDisturbanceParams p = Remus();
  const WaveDisturbance model(p);
  const auto state = model.CreateState(3);
  for (int j = 0; j < 10; ++j) {
    DisturbanceInput in;
    in.t = 2.1 * j;
    in.p_N = Vector3(j, 2.0 * j, 2.0);
    // Head (or following) seas: the axis along the propagation direction, level.
    in.R_NB = math::RotationFromEuler(0.0, 0.0, p.direction);
    const Vector6 head = model.Force(in, state.get());
    const double scale = head.head<3>().norm();
    ASSERT_GT(scale, 1.0);
    EXPECT_LT(std::abs(head[1]), 1e-12 * scale) << "sway, head seas";
    EXPECT_LT(std::abs(head[3]), 1e-12 * scale) << "roll, head seas";
    EXPECT_LT(std::abs(head[5]), 1e-12 * scale) << "yaw, head seas";
    // Beam seas: the axis across the propagation direction, level: no surge, no pitch (the
    // section forces are in phase along the axis and symmetric about the centre).
    in.R_NB = math::RotationFromEuler(0.0, 0.0, p.direction + kPi / 2.0);
    const Vector6 beam = model.Force(in, state.get());
    EXPECT_LT(std::abs(beam[0]), 1e-12 * scale) << "surge, beam seas";
    EXPECT_LT(std::abs(beam[4]), 1e-12 * scale) << "pitch, beam seas";
    EXPECT_LT(std::abs(beam[5]), 1e-12 * scale) << "yaw, beam seas";
  }
}

TEST(WaveDisturbance, DecaysWithDepthAndIsZeroOutsideItsWindow) {
  WaveDisturbanceParams p = Remus();
  p.t_start = 10.0;
  p.t_end = 20.0;
  const WaveDisturbance model(p);
  const auto state = model.CreateState(5);
  DisturbanceInput in;
  in.t = 5.0;
  in.p_N = Vector3(0.0, 0.0, 2.0);
  EXPECT_EQ(model.Force(in, state.get()), Vector6::Zero());
  in.t = 20.0;
  EXPECT_EQ(model.Force(in, state.get()), Vector6::Zero());
  // RMS heave force over time at 2 m and at 30 m: the deepest harmonics decay least, so the ratio
  // is above the peak harmonic's exp(-k_p 28) and far below 1.
  auto rms_heave = [&](double depth) {
    double sum = 0.0;
    for (int j = 0; j < 2000; ++j) {
      in.t = 10.0 + 0.005 * j;
      in.p_N = Vector3(0.0, 0.0, depth);
      sum += std::pow(model.Force(in, state.get())[2], 2);
    }
    return std::sqrt(sum / 2000);
  };
  const double kp = std::pow(2.0 * kPi / p.peak_period, 2) / p.gravity;
  const double ratio = rms_heave(30.0) / rms_heave(2.0);
  EXPECT_GT(ratio, std::exp(-kp * 28.0) * 0.5);
  EXPECT_LT(ratio, 0.5);
}

}  // namespace
}  // namespace uvtrack::environment
