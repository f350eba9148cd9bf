// Closed-loop benchmarks: whole Simulator::Run calls, reported per plant step.
//
//   BM_DefaultScenarioRun/<controller>   scenarios/default.yaml (BlueROV2 Heavy, 8 thrusters with
//                                        first-order dynamics, 0.2 m/s current, helix, 200 s at
//                                        dt = 10 ms, controller at 50 Hz, log at 50 Hz: 20 000 steps)
//   BM_Pid6DofRun/log_every:<n>          the reference loop: 6-DOF PID + generalized-force
//                                        actuation + RK4 + logging, BlueROV2 Heavy on the same helix,
//                                        no current, dt = control period = 10 ms, 100 s (10 000
//                                        steps); log a row every n plant steps (1 = every step);
//                                        reuse:1 runs with Simulator::RunInto into the same result,
//                                        so the log's memory is reused (Monte Carlo sweeps)
//   BM_DefaultScenarioStreaming          the pid run of BM_DefaultScenarioRun with the log streamed
//                                        (Simulator::RunStreaming) to a sink that drops the rows
//   BM_DefaultScenarioRunAndWrite/mode   the pid run with log.csv and metrics written (below)
//   BM_TuneDefaultPid/threads            `uvtrack tune` of the pid's 9 position gains (below)
//
// Counters: `ns_per_step` = CPU time of the run / plant steps (each step = reference + controller
// when due + 4 RK4 derivative evaluations + log row when due), `steps` = plant steps per run.
// ns_per_step is computed by Google Benchmark itself: Counter(steps * 1e-9,
// kIsIterationInvariantRate | kInvert) = time / (iterations * steps) in ns.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include "bench_common.hpp"
#include "uvtrack/control/pid.hpp"
#include "uvtrack/reference/reference.hpp"
#include "uvtrack/reference/trajectories.hpp"
#include "uvtrack/output/csv.hpp"
#include "uvtrack/scenario/runner.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/tune/tuner.hpp"

#ifndef UVTRACK_SOURCE_DIR
#error "UVTRACK_SOURCE_DIR must point at the uvtrack source tree (set by benchmarks/CMakeLists.txt)"
#endif

namespace uvtrack::bench {
namespace {

void ReportPerStep(benchmark::State& state, std::size_t steps) {
  const double n = static_cast<double>(steps);
  state.counters["steps"] = n;
  state.counters["ns_per_step"] =
      benchmark::Counter(n * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

const scenario::Scenario& DefaultScenario() {
  static const scenario::Scenario s =
      scenario::Scenario::Load(std::filesystem::path(UVTRACK_SOURCE_DIR) / "scenarios" / "default.yaml");
  return s;
}

void BM_DefaultScenarioRun(benchmark::State& state) {
  const scenario::Scenario& s = DefaultScenario();
  const auto i = static_cast<std::size_t>(state.range(0));
  const scenario::RunSetup setup = s.Build(i);
  state.SetLabel(setup.controller_name);
  std::size_t steps = 0;
  for (auto _ : state) {
    sim::RunResult r = setup.simulator->Run(setup.initial_state, setup.seed);
    if (r.status != sim::RunStatus::kReachedEnd) {
      state.SkipWithError("default scenario run did not reach its end");
      break;
    }
    steps = r.steps;
    benchmark::DoNotOptimize(r.log.rows());
  }
  ReportPerStep(state, steps);
}
// Controller 0 = pid, 1 = computed_torque (order of scenarios/default.yaml).
BENCHMARK(BM_DefaultScenarioRun)->ArgName("controller")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// Counts the streamed rows and drops them (the simulator's own cost of streaming).
class CountingSink final : public sim::LogSink {
 public:
  bool Consume(const sim::Log& rows) override {
    rows_ += rows.rows();
    return true;
  }
  std::size_t rows_ = 0;
};

void BM_DefaultScenarioStreaming(benchmark::State& state) {
  const scenario::RunSetup setup = DefaultScenario().Build(0);
  std::size_t steps = 0;
  sim::RunResult r;
  for (auto _ : state) {
    CountingSink sink;
    setup.simulator->RunStreaming(setup.initial_state, setup.seed, &sink, &r);
    steps = r.steps;
    benchmark::DoNotOptimize(sink.rows_);
  }
  ReportPerStep(state, steps);
}
BENCHMARK(BM_DefaultScenarioStreaming)->Unit(benchmark::kMillisecond);

// `uvtrack run scenarios/default.yaml --no-plots` as the library does it, pid controller:
//   mode:0  the former pipeline: Run (whole log in memory), metrics, then WriteLogCsv;
//   mode:1  RunAndWrite: the log streamed to log.csv with the metrics folded in (plus
//           metrics.json, resolved_scenario.yaml and the staging folder's rename).
void BM_DefaultScenarioRunAndWrite(benchmark::State& state) {
  const scenario::Scenario& s = DefaultScenario();
  const bool streamed = state.range(0) != 0;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("uvtrack_bench_write_" + std::to_string(state.range(0)));
  std::filesystem::remove_all(dir);
  std::size_t steps = 0;
  for (auto _ : state) {
    if (streamed) {
      const scenario::RunSummary sum = scenario::RunAndWrite(s, 0, dir, scenario::RunOutputOptions{false, nullptr, nullptr});
      steps = sum.steps;
      benchmark::DoNotOptimize(sum.metrics.size());
    } else {
      const scenario::RunSetup setup = s.Build(0);
      const sim::RunResult r = setup.simulator->Run(setup.initial_state, setup.seed);
      const metrics::MetricSet m = scenario::ScenarioMetrics(s, r.log);
      std::filesystem::create_directories(dir);
      output::WriteLogCsv(r.log, dir / "log.csv");
      steps = r.steps;
      benchmark::DoNotOptimize(m.size());
    }
    state.PauseTiming();
    std::filesystem::remove_all(dir);
    state.ResumeTiming();
  }
  ReportPerStep(state, steps);
}
BENCHMARK(BM_DefaultScenarioRunAndWrite)->ArgName("mode")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// `uvtrack tune` of the default scenario's PID position gains (kp, ki, kd on x, y, z: 9
// parameters), 100 s at 100 Hz control per evaluation, SLSQP with at most 50 iterations, on
// `threads` worker threads. Wall time (UseRealTime): the parallel speed-up is the point.
void BM_TuneDefaultPid(benchmark::State& state) {
  const scenario::ScenarioSpec spec =
      scenario::Scenario::Load(std::filesystem::path(UVTRACK_SOURCE_DIR) / "scenarios" / "default.yaml",
                               {"simulation.duration=100", "simulation.control_period=0.01"})
          .spec();
  tune::TuneOptions o;
  for (const char* g : {"kp", "ki", "kd"}) {
    const double hi = std::string(g) == "ki" ? 30.0 : std::string(g) == "kp" ? 300.0 : 400.0;
    for (int i = 0; i < 3; ++i) {
      o.params.push_back({"controllers[0]." + std::string(g) + "[" + std::to_string(i) + "]", std::string(g) == "ki" ? 0.0 : 1.0, hi});
    }
  }
  o.threads = static_cast<unsigned>(state.range(0));
  o.minimize.max_iterations = 50;
  int evaluations = 0;
  for (auto _ : state) {
    const tune::TuneResult r = tune::Tune(spec, o);
    evaluations = r.run.evaluations;
    benchmark::DoNotOptimize(r.x.data());
  }
  state.counters["evaluations"] = evaluations;
}
BENCHMARK(BM_TuneDefaultPid)->ArgName("threads")->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

void BM_Pid6DofRun(benchmark::State& state) {
  const long log_every = state.range(0);
  const bool reuse = state.range(1) != 0;
  const scenario::VehicleInfo rov = Vehicle("bluerov2_heavy");
  auto plant = std::make_shared<sim::Plant>(std::make_shared<model::VehicleModel>(rov.params),
                                            GeneralizedForce6Dof(), std::make_shared<environment::Environment>());
  reference::HelixParams h;  // the default scenario's helix
  h.centre = Vector3(0.0, 0.0, 2.0);
  h.radius = 4.0;
  h.omega = 0.05;
  h.vertical_rate = 0.02;
  auto ref = std::make_shared<reference::ReferenceGenerator>(std::make_shared<reference::Helix>(h),
                                                             reference::AttitudeMode::kHeadingFromVelocity);
  sim::SimulationConfig cfg;
  cfg.dt = 0.01;
  cfg.control_period = 0.01;
  cfg.duration = 100.0;
  cfg.log_period = cfg.dt * static_cast<double>(log_every);

  control::PidParams p;  // gains of scenarios/default.yaml
  p.kp << 60, 60, 60, 20, 20, 20;
  p.ki << 6, 6, 6, 2, 2, 2;
  p.kd << 80, 80, 80, 8, 8, 8;
  p.integral_limit << 20, 20, 20, 5, 5, 5;
  control::ControlContext ctx;
  ctx.period = cfg.control_period;
  ctx.actuated = plant->actuation().actuated();
  ctx.tau_min = plant->actuation().tau_min();
  ctx.tau_max = plant->actuation().tau_max();
  auto pid = std::make_shared<control::PidController>(p, ctx);
  const sim::Simulator simulator(plant, ref, pid, cfg);

  sim::InitialState x0;
  x0.p_N = Vector3(4.0, -1.0, 0.0);
  x0.rpy = Vector3(0.0, 0.0, 1.2);
  std::size_t steps = 0;
  sim::RunResult r;
  for (auto _ : state) {
    if (reuse) {
      simulator.RunInto(x0, 1, &r);  // the log's memory is kept from the previous iteration
    } else {
      r = simulator.Run(x0, 1);
    }
    if (r.status != sim::RunStatus::kReachedEnd) {
      state.SkipWithError("6-DOF PID run did not reach its end");
      break;
    }
    steps = r.steps;
    benchmark::DoNotOptimize(r.log.rows());
  }
  ReportPerStep(state, steps);
}
BENCHMARK(BM_Pid6DofRun)
    ->ArgNames({"log_every", "reuse"})
    ->Args({1, 0})
    ->Args({100, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace uvtrack::bench
