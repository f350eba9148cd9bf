// scenarios/remus100_waves.yaml (docs/environment.md §3.3) in closed loop: the `waves` entry is
// read from YAML, the runs reach their end, the sea loads the hull on every DOF a bow-quartering
// sea excites, less at 10 m than at 3 m, and the sea is one realisation per seed. And a physics
// check through the whole plant: an uncontrolled, neutrally buoyant hull at rest moves with the
// water particles, by the ratio of its excitation to its mass plus added mass.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "test_utilities/cli_runner.hpp"
#include "uvtrack/environment/environment.hpp"
#include "uvtrack/scenario/runner.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack {
namespace {

double Rms(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

sim::RunResult RunWaves(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"simulation.duration=60", "metrics.t_from=0"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  const scenario::Scenario s = scenario::Scenario::Load(testing::SourceDir() / "scenarios" / "remus100_waves.yaml", sets);
  return scenario::Simulate(s, 0);
}

TEST(WavesScenario, RunsAndTheSeaLoadsTheHullLessAtDepth) {
  const sim::RunResult shallow = RunWaves();
  ASSERT_EQ(shallow.status, sim::RunStatus::kReachedEnd) << shallow.reason;
  const double heave3 = Rms(shallow.log.column("tau_d.Z"));
  // Bow-quartering seas: every DOF but roll is excited (the spheroid is centred on the axis, so
  // its roll moment is zero).
  for (const char* c : {"tau_d.X", "tau_d.Y", "tau_d.Z", "tau_d.M", "tau_d.N"}) {
    EXPECT_GT(Rms(shallow.log.column(c)), 0.1) << c;
  }
  EXPECT_EQ(Rms(shallow.log.column("tau_d.K")), 0.0);
  const sim::RunResult deep =
      RunWaves({"reference.trajectory.start=[0,0,10]", "initial_state.position=[0,0,10]"});
  ASSERT_EQ(deep.status, sim::RunStatus::kReachedEnd) << deep.reason;
  const double heave10 = Rms(deep.log.column("tau_d.Z"));
  // 7 m deeper the peak harmonic (T_p = 7 s, k_p = 0.082 rad/m) is attenuated by exp(-k_p 7) =
  // 0.56 and the shorter ones more; the longer ones less.
  EXPECT_LT(heave10, 0.8 * heave3);
  EXPECT_GT(heave10, 0.25 * heave3);
}

TEST(WavesScenario, OneSeaPerSeed) {
  const sim::RunResult a = RunWaves({"simulation.duration=10"});
  const sim::RunResult b = RunWaves({"simulation.duration=10"});
  const sim::RunResult c = RunWaves({"simulation.duration=10", "seed=2"});
  EXPECT_EQ(a.log.column("tau_d.Z"), b.log.column("tau_d.Z"));
  EXPECT_NE(a.log.column("tau_d.Z"), c.log.column("tau_d.Z"));
}

/// x minus its least-squares line over the samples (the hull drifts slowly: it starts at rest
/// while the water moves, and nothing holds its position).
std::vector<double> Detrended(const std::vector<double>& t, const std::vector<double>& x) {
  const double n = static_cast<double>(t.size());
  double st = 0, sx = 0, stt = 0, stx = 0;
  for (std::size_t i = 0; i < t.size(); ++i) st += t[i], sx += x[i], stt += t[i] * t[i], stx += t[i] * x[i];
  const double slope = (n * stx - st * sx) / (n * stt - st * st), icpt = (sx - slope * st) / n;
  std::vector<double> out(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) out[i] = x[i] - icpt - slope * t[i];
  return out;
}

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ab += a[i] * b[i], aa += a[i] * a[i], bb += b[i] * b[i];
  return ab / std::sqrt(aa * bb);
}

TEST(WavesScenario, ANeutrallyBuoyantHullAtRestMovesWithTheWaterParticles) {
  // The REMUS 100 hull (neutrally buoyant, m = 31.03 kg = rho V at rho = 1026), no control, at
  // rest at 5 m in head seas. Long waves against the hull (k_p a = 0.05): its heave excitation is
  // rho V C_M times the water's acceleration with C_M = 2, its heave inertia m + Z_wdot = 31.03 +
  // 29.44 kg, so it heaves with 2 rho V / (m + Z_wdot) = 1.026 times the particles' vertical
  // velocity; in surge the excitation is rho V times it (Froude-Krylov only) on m + X_udot =
  // 31.87 kg: 0.973 times. Heave and surge have no restoring force and only weak linear damping
  // (time constant 20 s). Predictions and tolerances were written before the first run; that run
  // compared displacements, which the slow wander described below spoils.
  const std::string yaml =
      "name: hull_at_rest\n"
      "vehicle: remus100\n"
      "environment:\n"
      "  disturbances:\n"
      "    - {type: waves, significant_height: 1.0, peak_period: 8.0, direction: 0.0, length: 1.6, diameter: 0.19}\n"
      "reference: {trajectory: {type: constant, position: [0, 0, 5]}}\n"
      "controllers: [{name: none, type: open_loop, terms: []}]\n"
      "simulation: {dt: 0.01, control_period: 0.02, duration: 400, log_period: 0.1}\n"
      "initial_state: {position: [0, 0, 5]}\n"
      "seed: 3\n";
  const scenario::Scenario s = scenario::Scenario::FromText(yaml, "hull_at_rest.yaml", testing::SourceDir());
  const sim::RunResult r = scenario::Simulate(s, 0);
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd) << r.reason;
  // The sea of this run: the same model and the seed Environment::CreateState gives entry 0.
  const auto* spec = std::get_if<environment::WaveDisturbanceParams>(&s.spec().environment.disturbances.at(0).spec);
  ASSERT_NE(spec, nullptr);
  const environment::WaveDisturbance model(*spec);
  const auto state = model.CreateState(environment::DisturbanceSeed(s.spec().seed, 0));
  const auto& sea = *static_cast<const environment::WaveDisturbance::State*>(state.get());
  std::vector<double> t, vx, vz, px, pz;
  const auto& lt = r.log.column("t");
  const auto& lx = r.log.column("x");
  const auto& lz = r.log.column("z");
  const auto& lu = r.log.column("u");
  const auto& lw = r.log.column("w");
  const auto& lth = r.log.column("theta");
  for (std::size_t j = 0; j < lt.size(); ++j) {
    if (lt[j] < 150.0) continue;  // the start-up transient (the hull starts at rest) has decayed
    // The particle velocity at the hull's centre: zeta omega e^{-k d} (cos theta, 0, -sin theta).
    double ux = 0.0, uz = 0.0;
    for (std::size_t i = 0; i < sea.omega.size(); ++i) {
      const double th = sea.k[i] * lx[j] - sea.omega[i] * lt[j] + sea.phase[i];
      const double a = sea.amplitude[i] * sea.omega[i] * std::exp(-sea.k[i] * lz[j]);
      ux += a * std::cos(th);
      uz -= a * std::sin(th);
    }
    t.push_back(lt[j]);
    // The hull's velocity in NED (head seas: no sway, roll or yaw; pitch is a fraction of a degree).
    vx.push_back(lu[j] * std::cos(lth[j]) + lw[j] * std::sin(lth[j]));
    vz.push_back(-lu[j] * std::sin(lth[j]) + lw[j] * std::cos(lth[j]));
    px.push_back(ux);
    pz.push_back(uz);
  }
  // Velocities, not displacements: the hull has no restoring force in heave or surge, so the slow
  // second-order forces of an irregular sea (the convective acceleration's difference-frequency
  // part) make it wander by metres over minutes, which a linear displacement cannot follow.
  const auto hz = Detrended(t, vz), qz = Detrended(t, pz), hx = Detrended(t, vx), qx = Detrended(t, px);
  const double heave_ratio = Rms(hz) / Rms(qz), surge_ratio = Rms(hx) / Rms(qx);
  EXPECT_GT(Rms(qz), 0.05) << "the particles move";
  EXPECT_GT(Correlation(hz, qz), 0.97);
  EXPECT_GT(Correlation(hx, qx), 0.97);
  EXPECT_NEAR(heave_ratio, 1.026, 0.04);
  EXPECT_NEAR(surge_ratio, 0.973, 0.04);
  // The hull must not sink or rise on average. A body that moves with the particles, excited by
  // du/dt at its displaced position alone, would get a spurious downward mean force of
  // rho V C_M sum_i k_i omega_i^2 zeta_i^2 e^{-2 k_i d} (the displacement times the gradient of
  // du/dt, averaged); the convective acceleration (u . grad) u cancels it (docs/environment.md
  // §3.3). Without that term this run's mean was 0.098 N, against the formula's 0.091 N at its
  // mean depth (9.3 m: the hull sank from 5 m); with it, -0.007 N.
  double mean_fz = 0.0, mean_z = 0.0;
  std::size_t n_fz = 0;
  for (std::size_t j = 0; j < lt.size(); ++j) {
    if (lt[j] >= 150.0) mean_fz += r.log.column("tau_d.Z")[j], mean_z += lz[j], ++n_fz;
  }
  mean_fz /= static_cast<double>(n_fz);
  mean_z /= static_cast<double>(n_fz);
  double spurious = 0.0;
  for (std::size_t i = 0; i < sea.omega.size(); ++i) {
    spurious += sea.k[i] * std::pow(sea.omega[i] * sea.amplitude[i], 2) * std::exp(-2.0 * sea.k[i] * mean_z);
  }
  spurious *= spec->density * 4.0 / 3.0 * std::numbers::pi * 0.8 * 0.095 * 0.095 * spec->inertia_coefficient;
  EXPECT_LT(std::abs(mean_fz), 0.25 * spurious) << "mean heave force " << mean_fz << " N at a mean depth of " << mean_z
                                                 << " m; the uncancelled second-order mean would be " << spurious << " N";
  RecordProperty("heave_ratio", std::to_string(heave_ratio));
  RecordProperty("surge_ratio", std::to_string(surge_ratio));
  RecordProperty("mean_heave_force", std::to_string(mean_fz));
}

}  // namespace
}  // namespace uvtrack
