// Sensor models (include/uvtrack/sensors/sensors.hpp; seed 000 §III-A): sample grids and
// zero-order hold exactly, noise statistics within sample-size bounds, determinism per seed,
// validation, and the simulator integration (controller sees the measured state, the log keeps
// the true state, off by default leaves the log unchanged).
#include "uvtrack/sensors/sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "test_utilities/alloc_counter.hpp"
#include "test_utilities/simple_controllers.hpp"
#include "uvtrack/actuation/generalized_force.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/reference/trajectories.hpp"
#include "uvtrack/sim/simulator.hpp"

namespace uvtrack::sensors {
namespace {

// A true state that changes at every step, so that a held value identifies its sample time.
TrueState Ramp(double t) {
  TrueState x;
  x.p_N = Vector3(t, 2.0 * t, 3.0 * t);
  x.rpy = Vector3(0.01 * t, 0.02 * t, 0.03 * t);
  x.nu << 1.0 + t, 2.0 + t, 3.0 + t, 0.1 * t, 0.2 * t, 0.3 * t;
  return x;
}

SensorParams Exact() {
  SensorParams p;
  p.enabled = true;
  p.attitude.sigma_roll = p.attitude.sigma_pitch = p.attitude.sigma_heading = 0.0;
  p.angular_rate.sigma = 0.0;
  p.linear_velocity.relative_sigma = 0.0;
  return p;
}

TEST(Sensors, DefaultsAreThePaperValuesAndOff) {
  const SensorParams p;
  EXPECT_FALSE(p.enabled);
  EXPECT_EQ(p.attitude.rate, 10.0);
  EXPECT_EQ(p.angular_rate.rate, 10.0);
  EXPECT_EQ(p.linear_velocity.rate, 6.0);
  EXPECT_DOUBLE_EQ(p.attitude.sigma_roll, 0.01 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(p.attitude.sigma_pitch, 0.01 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(p.attitude.sigma_heading, 0.13 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(p.angular_rate.sigma, 0.01 * M_PI / 180.0);
  EXPECT_EQ(p.linear_velocity.relative_sigma, 0.003);
  EXPECT_EQ(p.linear_velocity.bias, Vector3::Zero());
  EXPECT_EQ(p.position.sigma_horizontal, 0.0);
  EXPECT_EQ(p.position.sigma_depth, 0.0);
}

TEST(Sensors, EachGroupIsSampledOnItsGridAndHeldInBetween) {
  // dt = 0.01 s. 10 Hz groups sample at steps k = 10 j; the 6 Hz Doppler at the first step with
  // k dt >= j / 6, i.e. k_j = ceil(100 j / 6) = (100 j + 5) / 6 in integers; position at 4 Hz
  // (k = 25 j); rate 0 = every step. Between samples the value is held exactly.
  SensorParams p = Exact();
  p.position.rate = 4.0;
  p.angular_rate.rate = 0.0;
  const SensorSuite suite(p);
  auto s = suite.CreateState(1);
  auto last_sample = [](long k, long num, long den) {  // largest k_j <= k with k_j = ceil(num j / den)
    long j = 0;
    while ((num * (j + 1) + den - 1) / den <= k) ++j;
    return (num * j + den - 1) / den;
  };
  for (long k = 0; k <= 300; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    suite.Sample(t, Ramp(t), s.get());
    const double t_att = 0.01 * static_cast<double>(last_sample(k, 10, 1));
    const double t_dvl = 0.01 * static_cast<double>(last_sample(k, 100, 6));
    const double t_pos = 0.01 * static_cast<double>(last_sample(k, 25, 1));
    const TrueState a = Ramp(t_att), v = Ramp(t_dvl), q = Ramp(t_pos), now = Ramp(t);
    ASSERT_EQ(s->held.rpy, a.rpy) << "k = " << k;
    ASSERT_EQ(s->held.nu.head<3>(), v.nu.head<3>()) << "k = " << k;
    ASSERT_EQ(s->held.nu.tail<3>(), now.nu.tail<3>()) << "k = " << k;
    ASSERT_EQ(s->held.p_N, q.p_N) << "k = " << k;
    // The rotation follows the held Euler angles.
    ASSERT_LT((s->held.R_NB - math::RotationFromEuler(a.rpy)).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(Sensors, NoiseHasThePaperStandardDeviations) {
  // N samples of a constant state (every group at every step). For Gaussian noise the sample mean
  // has standard error sigma / sqrt(N) and the sample standard deviation sigma / sqrt(2 N); the
  // bounds are 5 standard errors (a false failure has probability < 1e-6 per check).
  SensorParams p;
  p.enabled = true;
  p.attitude.rate = p.angular_rate.rate = p.linear_velocity.rate = p.position.rate = 0.0;
  p.position.sigma_horizontal = 0.02;
  p.position.sigma_depth = 0.005;
  const SensorSuite suite(p);
  auto s = suite.CreateState(42);
  TrueState x;
  x.p_N = Vector3(1.0, -2.0, 3.0);
  x.rpy = Vector3(0.1, -0.2, 0.3);
  x.nu << 0.5, -1.0, 2.0, 0.01, -0.02, 0.03;
  const int N = 40000;
  // Noise channels: roll pitch heading, p q r, u v w, n e d.
  std::vector<double> sum(12, 0.0), sum_sq(12, 0.0);
  for (int k = 0; k < N; ++k) {
    suite.Sample(0.01 * k, x, s.get());
    const control::MeasuredState& m = s->held;
    const double e[12] = {m.rpy[0] - x.rpy[0], m.rpy[1] - x.rpy[1], m.rpy[2] - x.rpy[2],
                          m.nu[3] - x.nu[3],   m.nu[4] - x.nu[4],   m.nu[5] - x.nu[5],
                          m.nu[0] - x.nu[0],   m.nu[1] - x.nu[1],   m.nu[2] - x.nu[2],
                          m.p_N[0] - x.p_N[0], m.p_N[1] - x.p_N[1], m.p_N[2] - x.p_N[2]};
    for (int i = 0; i < 12; ++i) {
      sum[i] += e[i];
      sum_sq[i] += e[i] * e[i];
    }
  }
  const double deg = M_PI / 180.0;
  const double sigma[12] = {0.01 * deg, 0.01 * deg, 0.13 * deg, 0.01 * deg, 0.01 * deg, 0.01 * deg,
                            0.003 * 0.5, 0.003 * 1.0, 0.003 * 2.0, 0.02, 0.02, 0.005};
  for (int i = 0; i < 12; ++i) {
    const double mean = sum[i] / N;
    const double sd = std::sqrt(sum_sq[i] / N - mean * mean);
    EXPECT_LT(std::abs(mean), 5.0 * sigma[i] / std::sqrt(N)) << "channel " << i;
    EXPECT_LT(std::abs(sd - sigma[i]), 5.0 * sigma[i] / std::sqrt(2.0 * N)) << "channel " << i;
  }
}

TEST(Sensors, SameSeedSameSamplesDifferentSeedDifferentSamples) {
  const SensorSuite suite{SensorParams{true, {}, {}, {}, {0.0, 0.01, 0.01, 0.0}}};
  auto run = [&](std::uint64_t seed) {
    auto s = suite.CreateState(seed);
    std::vector<double> out;
    for (int k = 0; k < 500; ++k) {
      const double t = 0.01 * k;
      suite.Sample(t, Ramp(t), s.get());
      out.insert(out.end(), s->held.rpy.data(), s->held.rpy.data() + 3);
      out.insert(out.end(), s->held.nu.data(), s->held.nu.data() + 6);
      out.insert(out.end(), s->held.p_N.data(), s->held.p_N.data() + 3);
    }
    return out;
  };
  const auto a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0);
}

TEST(Sensors, BadParametersThrow) {
  auto msg = [](SensorParams p) -> std::string {
    try {
      SensorSuite s(p);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  SensorParams p;
  p.linear_velocity.rate = -1.0;
  EXPECT_NE(msg(p).find("sensors.linear_velocity.rate must be a finite number >= 0 Hz"), std::string::npos);
  p = {};
  p.attitude.sigma_heading = -0.1;
  EXPECT_NE(msg(p).find("sensors.attitude.sigma_heading"), std::string::npos);
  p = {};
  p.linear_velocity.relative_sigma = 1.5;
  EXPECT_NE(msg(p).find("relative_sigma must be in [0, 1)"), std::string::npos);
  p = {};
  p.position.sigma_depth = std::numeric_limits<double>::infinity();
  EXPECT_NE(msg(p).find("sensors.position.sigma_depth"), std::string::npos);
  EXPECT_EQ(msg(SensorParams{}), "");
  p = {};
  p.position.latency = -0.1;
  EXPECT_NE(msg(p).find("sensors.position.latency must be a finite number of seconds"), std::string::npos) << msg(p);
  p = {};
  p.angular_rate.rate = 0.0;
  p.angular_rate.latency = 0.05;
  EXPECT_NE(msg(p).find("sensors.angular_rate.latency needs a sampling rate > 0"), std::string::npos) << msg(p);
}

// Latency (issue 13): the sample taken at t_j reaches the controller at the first step at or after
// t_j + L, exactly; before the first release the t = 0 sample is held.
TEST(Sensors, LatencyDelaysEachGroupBySamplesTakenAtTheGridTimes) {
  SensorParams p = Exact();
  p.attitude.latency = 0.25;        // 10 Hz, 2.5 samples late
  p.linear_velocity.latency = 0.1;  // 6 Hz
  p.position.rate = 4.0;
  p.position.latency = 0.5;         // exactly two samples late
  const SensorSuite suite(p);
  auto s = suite.CreateState(1);
  for (long k = 0; k <= 400; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    suite.Sample(t, Ramp(t), s.get());
    // The latest grid time t_j (sampled at step ceil(100 j / rate)) whose release t_j' + L <= t.
    auto released = [t](double rate, double latency) {
      double last = 0.0;
      for (long j = 0;; ++j) {
        const double tj = 0.01 * std::ceil(100.0 * static_cast<double>(j) / rate - 1e-9);
        if (tj + latency > t + 1e-9) break;
        last = tj;
      }
      return last;
    };
    const TrueState a = Ramp(released(10.0, 0.25)), v = Ramp(released(6.0, 0.1)), q = Ramp(released(4.0, 0.5));
    ASSERT_EQ(s->held.rpy, a.rpy) << "k = " << k;
    ASSERT_EQ(s->held.nu.head<3>(), v.nu.head<3>()) << "k = " << k;
    ASSERT_EQ(s->held.p_N, q.p_N) << "k = " << k;
    ASSERT_EQ(s->held.nu.tail<3>(), Ramp(0.01 * static_cast<double>(10 * (k / 10))).nu.tail<3>())
        << "the group without latency is unchanged, k = " << k;
  }
}

TEST(Sensors, LatencyKeepsTheNoiseStreamAndDoesNotAllocate) {
  // With noise, the delayed group's values are the undelayed ones, shifted: the draws happen at
  // sampling time, so latency changes when a value is seen, not which value.
  SensorParams p;
  p.enabled = true;
  SensorParams d = p;
  d.linear_velocity.latency = 1.0 / 6.0 * 3.0;  // three Doppler samples
  const SensorSuite a(p), b(d);
  auto sa = a.CreateState(5), sb = b.CreateState(5);
  std::vector<Vector3> undelayed, delayed;
  for (long k = 0; k <= 600; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    a.Sample(t, Ramp(t), sa.get());
    b.Sample(t, Ramp(t), sb.get());
    if (undelayed.empty() || undelayed.back() != sa->held.nu.head<3>()) undelayed.push_back(sa->held.nu.head<3>());
    if (delayed.empty() || delayed.back() != sb->held.nu.head<3>()) delayed.push_back(sb->held.nu.head<3>());
    EXPECT_EQ(sa->held.rpy, sb->held.rpy) << "other groups unchanged, k = " << k;
  }
  ASSERT_GT(undelayed.size(), 30u);
  ASSERT_GE(delayed.size(), undelayed.size() - 3);
  for (std::size_t j = 0; j < delayed.size(); ++j) EXPECT_EQ(delayed[j], undelayed[j]) << j;
  // Sample() with latency does not allocate: the ring's capacity was fixed by CreateState.
  const std::size_t capacity = sb->pending[2].ring.size();
  std::size_t allocations = 0;
  {
    uvtrack::testing::AllocationGuard guard;
    for (long k = 601; k <= 1200; ++k) {
      const double t = 0.01 * static_cast<double>(k);
      b.Sample(t, Ramp(t), sb.get());
    }
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(sb->pending[2].ring.size(), capacity);
}

// ---- simulator integration ----

/// Zero force; telemetry = the measured state the controller received.
class EchoController final : public control::Controller {
 public:
  std::string_view type() const override { return "echo"; }
  const std::vector<std::string>& telemetry_names() const override { return names_; }
  std::unique_ptr<control::ControllerState> CreateState() const override {
    return std::make_unique<control::ControllerState>();
  }
  void Compute(const control::ControlInput& in, control::ControllerState*, control::ControlOutput* out) const override {
    out->tau.setZero();
    const Vector6 eta = in.x->eta();
    for (int i = 0; i < 6; ++i) {
      out->telemetry[i] = eta[i];
      out->telemetry[6 + i] = in.x->nu[i];
    }
  }

 private:
  std::vector<std::string> names_ = {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"};
};

sim::RunResult RunDrifting(const SensorParams& sp, std::uint64_t seed) {
  // A body drifting with an initial velocity and rotation under damping: every state changes.
  model::VehicleParams p;
  p.name = "box";
  p.mass = 50.0;
  p.inertia = Vector3(2.0, 3.0, 4.0).asDiagonal();
  p.D_lin = Vector6(10, 10, 10, 1, 1, 1).asDiagonal();
  auto act = std::make_shared<actuation::GeneralizedForceActuation>(actuation::GeneralizedForceParams{});
  auto plant = std::make_shared<sim::Plant>(std::make_shared<model::VehicleModel>(p), act,
                                            std::make_shared<environment::Environment>());
  auto ref = std::make_shared<reference::ReferenceGenerator>(
      std::make_shared<reference::Constant>(reference::ConstantParams{}));
  sim::SimulationConfig cfg;
  cfg.dt = 0.01;
  cfg.control_period = 0.02;
  cfg.log_period = 0.01;
  cfg.duration = 2.0;
  cfg.sensors = sp;
  const sim::Simulator s(plant, ref, std::make_shared<EchoController>(), cfg);
  sim::InitialState x0;
  x0.nu << 0.5, -0.3, 0.2, 0.1, -0.05, 0.2;
  x0.rpy = Vector3(0.05, -0.1, 0.4);
  return s.Run(x0, seed);
}

bool SameDeterministicColumns(const sim::Log& a, const sim::Log& b) {
  if (a.names() != b.names() || a.rows() != b.rows()) return false;
  for (int c = 0; c < a.num_columns(); ++c) {
    if (!a.deterministic(c)) continue;
    if (std::memcmp(a.column(c).data(), b.column(c).data(), a.rows() * sizeof(double)) != 0) return false;
  }
  return true;
}

TEST(SensorsInSimulator, OffByDefaultTheControllerSeesTheTrueStateAndTheLogIsUnchanged) {
  SensorParams off_but_odd;  // disabled: the other fields must not matter
  off_but_odd.attitude.rate = 1.0;
  off_but_odd.linear_velocity.relative_sigma = 0.5;
  const auto a = RunDrifting(SensorParams{}, 3), b = RunDrifting(off_but_odd, 3), c = RunDrifting(SensorParams{}, 4);
  ASSERT_EQ(a.status, sim::RunStatus::kReachedEnd);
  EXPECT_TRUE(SameDeterministicColumns(a.log, b.log));
  EXPECT_TRUE(SameDeterministicColumns(a.log, c.log));  // nothing random without sensors
  for (const auto& n : a.log.names()) EXPECT_NE(n.rfind("meas.", 0), 0u) << n;
  // At every controller sample the controller received exactly the logged true state.
  const auto& t = a.log.column("t");
  for (std::size_t k = 0; k < t.size(); k += 2) {
    for (const char* s : {"x", "psi", "u", "r"}) {
      EXPECT_EQ(a.log.column(std::string("tel.") + s)[k], a.log.column(s)[k]) << s << " t = " << t[k];
    }
  }
}

TEST(SensorsInSimulator, ControllerSeesTheHeldNoisyMeasurementAndTheLogKeepsTheTruth) {
  SensorParams sp;
  sp.enabled = true;
  const auto a = RunDrifting(sp, 11), b = RunDrifting(sp, 11), c = RunDrifting(sp, 12);
  ASSERT_EQ(a.status, sim::RunStatus::kReachedEnd);
  EXPECT_TRUE(SameDeterministicColumns(a.log, b.log)) << "same seed, bit-identical log";
  EXPECT_FALSE(SameDeterministicColumns(a.log, c.log)) << "another seed, other noise";
  const auto& log = a.log;
  const auto& t = log.column("t");
  // The true state of an exact-sensor-free run is unaffected (zero force: the controller's input
  // does not act on the plant), so the true columns equal those of the run without sensors.
  const auto truth = RunDrifting(SensorParams{}, 11);
  for (const char* s : {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"}) {
    EXPECT_EQ(log.column(s), truth.log.column(s)) << s;
  }
  const double deg = M_PI / 180.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const long step = std::lround(t[k] / 0.01);
    // Doppler at 6 Hz: the held u is the true u of the last 6 Hz sample step, within 5 sigma.
    long j = 0;
    while ((100 * (j + 1) + 5) / 6 <= step) ++j;
    const std::size_t k_dvl = static_cast<std::size_t>((100 * j + 5) / 6);
    const double u_true = log.column("u")[k_dvl];
    EXPECT_NEAR(log.column("meas.u")[k], u_true, 5 * 0.003 * std::abs(u_true) + 1e-15) << "t = " << t[k];
    // Attitude at 10 Hz: held from step 10 floor(step / 10).
    const std::size_t k_att = static_cast<std::size_t>(10 * (step / 10));
    EXPECT_NEAR(log.column("meas.psi")[k], log.column("psi")[k_att], 5 * 0.13 * deg) << "t = " << t[k];
    // Position: exact by default (held at 10 Hz).
    EXPECT_EQ(log.column("meas.x")[k], log.column("x")[k_att]) << "t = " << t[k];
    // The controller (every 2nd row) received the measured state.
    if (step % 2 == 0) {
      for (const char* s : {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"}) {
        EXPECT_EQ(log.column(std::string("tel.") + s)[k], log.column(std::string("meas.") + s)[k]) << s;
      }
    }
  }
  // The noise is really there: some held heading differs from the truth.
  double max_dev = 0.0;
  for (std::size_t k = 0; k < t.size(); k += 10) {
    max_dev = std::max(max_dev, std::abs(log.column("meas.psi")[k] - log.column("psi")[k]));
  }
  EXPECT_GT(max_dev, 0.0);
}

}  // namespace
}  // namespace uvtrack::sensors
