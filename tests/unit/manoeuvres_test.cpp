// Manoeuvring-test measures (src/metrics/manoeuvres.cpp) on synthetic tracks with known answers,
// and the zigzag controller's switching law.
#include <gtest/gtest.h>

#include <cmath>

#include "uvtrack/common/error.hpp"
#include "uvtrack/control/zigzag.hpp"
#include "uvtrack/metrics/manoeuvres.hpp"

namespace uvtrack {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(ManoeuvreMeasures, TurningCircleOfAnExactCircle) {
  // North at U = 2 m/s until t_e = 10 s, then a circle of radius R = 20 m to starboard (port for
  // side = -1), heading wrapped to (-pi, pi] as the log has it.
  for (double side : {1.0, -1.0}) {
    const double U = 2.0, R = 20.0, te = 10.0, psi0 = 0.3;
    std::vector<double> t, n, e, psi, speed, r;
    for (int k = 0; k <= 10000; ++k) {
      const double tk = 0.01 * k;
      double along = 0, across = 0, turn = 0;
      if (tk <= te) {
        along = U * (tk - te);
      } else {
        turn = U * (tk - te) / R;
        along = R * std::sin(turn);
        across = R * (1 - std::cos(turn));
      }
      const double a = side * across;  // to starboard of the course for side = +1
      t.push_back(tk);
      n.push_back(5.0 + std::cos(psi0) * along - std::sin(psi0) * a);
      e.push_back(-3.0 + std::sin(psi0) * along + std::cos(psi0) * a);
      psi.push_back(std::remainder(psi0 + side * turn, 2 * kPi));
      speed.push_back(U);
      r.push_back(tk > te ? side * U / R : 0.0);
    }
    const metrics::TurningCircle c = metrics::MeasureTurningCircle(t, n, e, psi, speed, r, te, 20.0);
    ASSERT_TRUE(c.reached_90);
    ASSERT_TRUE(c.reached_180);
    EXPECT_NEAR(c.advance, R, 1e-3);
    EXPECT_NEAR(c.transfer, R, 1e-3);
    EXPECT_NEAR(c.tactical_diameter, 2 * R, 1e-3);
    EXPECT_NEAR(c.steady_radius, R, 1e-9);
    EXPECT_NEAR(c.speed_loss, 0.0, 1e-12);
    EXPECT_NEAR(c.steady_yaw_rate, side * U / R, 1e-12);
  }
}

TEST(ManoeuvreMeasures, TurningCircleNotReachedIsNaNAndBadInputThrows) {
  std::vector<double> t = {0, 1, 2, 3}, z = {0, 0, 0, 0}, one = {1, 1, 1, 1};
  const metrics::TurningCircle c = metrics::MeasureTurningCircle(t, z, z, z, one, z, 1.0, 1.0);
  EXPECT_FALSE(c.reached_90);
  EXPECT_TRUE(std::isnan(c.advance));
  EXPECT_TRUE(std::isnan(c.tactical_diameter));
  EXPECT_THROW(metrics::MeasureTurningCircle(t, z, z, z, one, {0, 0}, 1.0, 1.0), Error);
  EXPECT_THROW(metrics::MeasureTurningCircle(t, z, z, z, one, z, 5.0, 1.0), Error);
}

TEST(ManoeuvreMeasures, ZigZagOvershootsAndPeriod) {
  // A triangle wave of deviation with reversals of the sign at +-0.2 and extremes 0.3 / -0.35.
  std::vector<double> t, dev, sign;
  auto push = [&](double tk, double d, double s) {
    t.push_back(tk);
    dev.push_back(d);
    sign.push_back(s);
  };
  push(0, 0, 0);
  push(1, 0, 1);
  push(2, 0.2, -1);   // 1st reversal at t = 2
  push(3, 0.3, -1);   // first overshoot 0.1
  push(4, 0.0, -1);
  push(5, -0.2, 1);   // 2nd reversal at t = 5
  push(6, -0.35, 1);  // second overshoot 0.15
  push(7, 0.0, 1);
  push(8, 0.2, -1);   // 3rd reversal at t = 8
  push(9, 0.25, -1);
  const metrics::ZigZag z = metrics::MeasureZigZag(t, dev, sign, 0.2);
  EXPECT_EQ(z.reversals, 3);
  EXPECT_NEAR(z.first_overshoot, 0.1, 1e-12);
  EXPECT_NEAR(z.second_overshoot, 0.15, 1e-12);
  EXPECT_NEAR(z.period, 6.0, 1e-12);
  EXPECT_NEAR(z.time_to_first_switch, 1.0, 1e-12);
  const metrics::ZigZag few = metrics::MeasureZigZag({0, 1, 2}, {0, 0.1, 0.2}, {0, 1, 1}, 0.2);
  EXPECT_EQ(few.reversals, 0);
  EXPECT_TRUE(std::isnan(few.first_overshoot));
  EXPECT_TRUE(std::isnan(few.period));
}

TEST(ManoeuvreMeasures, StepResponseOfAFirstOrderLagAndAnOvershoot) {
  // y = y0 + A (1 - exp(-(t - ts)/tau)) after ts: rise time tau ln 9, no overshoot, settling into
  // band b at tau ln(|A| / b); a step down (A < 0) gives the same times.
  const double tau = 4.0, ts = 10.0, b = 0.2;
  for (const double A : {10.0, -10.0}) {
    std::vector<double> t, y;
    for (int k = 0; k <= 200000; ++k) {
      const double tk = 0.001 * k;
      t.push_back(tk);
      y.push_back(5.0 + (tk < ts ? 0.0 : A * (1.0 - std::exp(-(tk - ts) / tau))));
    }
    const metrics::StepResponse r = metrics::MeasureStepResponse(t, y, ts, 5.0, 5.0 + A, b);
    EXPECT_NEAR(r.rise_time, tau * std::log(9.0), 1e-5);
    EXPECT_EQ(r.overshoot, 0.0);
    EXPECT_NEAR(r.settling_time, tau * std::log(std::abs(A) / b), 1e-5);
    EXPECT_NEAR(r.final_error, A * std::exp(-(200.0 - ts) / tau), 1e-12);
  }
  // A peak 1.25 times the step, then settled: overshoot 0.25 |A|.
  const std::vector<double> t = {0, 1, 2, 3, 4, 5}, y = {0, 0, 6, 10, 8, 8};
  const metrics::StepResponse o = metrics::MeasureStepResponse(t, y, 1.0, 0.0, 8.0, 0.5);
  EXPECT_DOUBLE_EQ(o.overshoot, 2.0);
  EXPECT_NEAR(o.settling_time, 3.0 + 1.5 / 2.0 - 1.0, 1e-12);  // |y - 8| falls from 2 to 0 between 3 and 4 s
  // Never reaching 90 %: rise time NaN; outside the band at the end: settling NaN.
  const metrics::StepResponse n = metrics::MeasureStepResponse(t, {0, 0, 2, 3, 4, 5}, 1.0, 0.0, 8.0, 0.5);
  EXPECT_TRUE(std::isnan(n.rise_time));
  EXPECT_TRUE(std::isnan(n.settling_time));
  EXPECT_THROW(metrics::MeasureStepResponse(t, y, 1.0, 8.0, 8.0, 0.5), Error);
  EXPECT_THROW(metrics::MeasureStepResponse(t, y, 9.0, 0.0, 8.0, 0.5), Error);
  EXPECT_THROW(metrics::MeasureStepResponse(t, y, 1.0, 0.0, 8.0, 0.0), Error);
}

TEST(ZigZagController, SwitchesAtTheAngleAndHoldsTheSurgeForce) {
  control::ZigZagParams p;
  p.command = 3.0;
  p.switch_angle = 0.2;
  p.t_start = 1.0;
  p.surge_force = 10.0;
  control::ControlContext ctx;
  const control::ZigZagController c(p, ctx);
  auto st = c.CreateState();
  std::vector<double> tel(2);
  control::MeasuredState x;
  reference::ReferenceSample ref;
  auto step = [&](double t, double psi) {
    x.rpy[2] = psi;
    control::ControlInput in{t, &x, &ref, {}};
    control::ControlOutput out;
    out.telemetry = tel;
    c.Compute(in, st.get(), &out);
    return out.tau;
  };
  EXPECT_EQ(step(0.5, 3.0)[5], 0.0);           // before the execute
  EXPECT_EQ(step(0.5, 3.0)[0], 10.0);
  EXPECT_EQ(step(1.0, 3.0)[5], 3.0);           // psi_0 = 3.0 rad
  EXPECT_EQ(step(1.1, 3.1)[5], 3.0);
  EXPECT_EQ(step(1.2, -3.08)[5], -3.0);      // 3.0 + 0.2 wrapped: deviation 0.2 -> reverse
  EXPECT_EQ(step(1.3, 3.0)[5], -3.0);
  EXPECT_EQ(step(1.4, 2.79)[5], 3.0);          // deviation -0.21 -> reverse again
  EXPECT_NEAR(tel[1], -0.21, 1e-12);
  EXPECT_EQ(tel[0], 1.0);
  p.dof = Dof::kRoll;
  EXPECT_THROW(control::ZigZagController(p, ctx), Error);
  p.dof = Dof::kYaw;
  p.switch_angle = 0.0;
  EXPECT_THROW(control::ZigZagController(p, ctx), Error);
}

}  // namespace
}  // namespace uvtrack
