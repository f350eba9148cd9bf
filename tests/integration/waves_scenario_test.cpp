// scenarios/remus100_waves.yaml (docs/environment.md §3.3) in closed loop: the `waves` entry is
// read from YAML, the runs reach their end, the sea loads the hull on every DOF a bow-quartering
// sea excites, less at 10 m than at 3 m, and the sea is one realisation per seed.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "test_utilities/cli_runner.hpp"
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

}  // namespace
}  // namespace uvtrack
