// Actuation benchmarks over the registry: every example of every registered actuation type
// (actuation::ActuationExamples(): the shipped vehicles' default actuations, the shipped layouts
// and their option variants), on the two calls of the simulation loop.
//
//   BM_ActuationSetCommand/<example>  Actuation::SetCommand, once per controller sample
//                                     (allocation, saturation, deadband, rate limit, reversal gate)
//   BM_ActuationEvaluate/<example>    Actuation::Evaluate, in every RK4 stage (actuator dynamics,
//                                     applied force, channel values)
//
// Inputs: SetCommand alternates a feasible and a saturating command (half and three times the
// example's pure-DOF limits tau_min/tau_max, 100 N or N m where a DOF is unlimited) so both
// branches of every limiter run; Evaluate runs on a held saturating command with the actuator
// states part-way to it. Both calls get the example's velocity nu_r (SetCommand as the sensed
// velocity; zero except for fins_propeller, whose allocation depends on it). The fixed-vehicle BM_ActuationSetCommand/{generalized_force,thrusters}
// of dynamics_benchmark.cpp stay as they were (their numbers are the history in README.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "uvtrack/actuation/registry.hpp"

namespace uvtrack::bench {
namespace {

/// s * (the example's limit on each actuated DOF), with a finite stand-in where it has none.
Vector6 ScaledCommand(const actuation::Actuation& a, double s) {
  Vector6 tau = Vector6::Zero();
  for (int j = 0; j < 6; ++j) {
    if (!a.actuated().has(j)) continue;
    double limit = std::min(a.tau_max()[j], -a.tau_min()[j]);
    if (!(limit > 0.0) || limit > 1e6) limit = 100.0;
    tau[j] = (j % 2 == 0 ? s : -s) * limit;  // alternate signs: a combined, not a pure-DOF command
  }
  return tau;
}

void BM_ActuationSetCommand(benchmark::State& state, const actuation::ActuationExample& e) {
  const auto act = actuation::BuildActuation(e.spec, {.control_period = e.control_period});
  auto act_state = act->CreateState();
  const Vector6 small = ScaledCommand(*act, 0.5), large = ScaledCommand(*act, 3.0);
  bool flip = false;
  for (auto _ : state) {
    act->SetCommand(0.0, flip ? large : small, e.nu_r, act_state.get());  // sensed = the example's velocity
    benchmark::DoNotOptimize(act_state.get());
    benchmark::ClobberMemory();
    flip = !flip;
  }
  state.counters["channels"] = static_cast<double>(act->channel_names().size());
}

void BM_ActuationEvaluate(benchmark::State& state, const actuation::ActuationExample& e) {
  const auto act = actuation::BuildActuation(e.spec, {.control_period = e.control_period});
  auto act_state = act->CreateState();
  act->SetCommand(0.0, ScaledCommand(*act, 3.0), e.nu_r, act_state.get());
  const int n = act->num_states();
  std::vector<double> x(static_cast<std::size_t>(n) + 1, 0.0), xdot(x.size(), 0.0);
  std::vector<double> channels(act->channel_names().size(), 0.0);
  // Part-way states: let Evaluate see non-trivial actuator states (thrust or propeller speed).
  if (n > 0) {
    act->InitialStates(x.data());
    Vector6 tau;
    act->Evaluate(x.data(), *act_state, e.nu_r, xdot.data(), &tau, nullptr);
    for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] += 0.5 * 0.05 * xdot[static_cast<std::size_t>(i)];
  }
  // The example's velocity (zero, or the fins' design speed) plus a small manoeuvre; the
  // speed-independent types ignore nu_r.
  const Vector6 nu_r = e.nu_r + (Vector6() << 0.3, -0.1, 0.05, 0.02, -0.03, 0.1).finished();
  Vector6 tau;
  for (auto _ : state) {
    act->Evaluate(x.data(), *act_state, nu_r, xdot.data(), &tau, channels.data());
    benchmark::DoNotOptimize(tau.data());
    benchmark::DoNotOptimize(xdot.data());
    benchmark::ClobberMemory();
  }
  state.counters["states"] = static_cast<double>(n);
}

/// One benchmark per example and call, registered before main() runs the benchmarks.
[[maybe_unused]] const bool kRegistered = [] {
  for (const actuation::ActuationExample& e : actuation::ActuationExamples()) {
    benchmark::RegisterBenchmark(("BM_ActuationSetCommand/" + e.name).c_str(), BM_ActuationSetCommand, e);
    benchmark::RegisterBenchmark(("BM_ActuationEvaluate/" + e.name).c_str(), BM_ActuationEvaluate, e);
  }
  return true;
}();

}  // namespace
}  // namespace uvtrack::bench
