// The seed-001 controller (control/state_transform_mpc.hpp, docs/controllers/state_transform_mpc.md):
//
//   BM_StateTransformMpcStep/<stage>/<N_p>  one control step with the controller period equal to
//       the MPC sample time T = 0.1 s, so every step linearizes, condenses, builds and solves the
//       QP (warm-started from the previous sample) and runs the sliding-mode velocity loop.
//       stage: searching (5-DOF MPC, n = 5 N_p) or diving (3-DOF MPC, n = 3 N_p).
//   BM_StateTransformMpcClosedLoop  a 100 s closed-loop run of the proposed controller (state
//       transform, 3-DOF then 5-DOF) on remus100_prestero diving to 5 m along a line, dt = 0.01 s,
//       controller period 0.02 s, MPC every 0.1 s.
//
// Inputs of the step benchmark: consecutive samples 0.1 s apart along a 1.5 m/s line descending
// at 0.2 m/s, the measured pose a few centimetres / degrees off the reference, the velocity near
// the reference's, cycling through 400 samples.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "bench_common.hpp"
#include "uvtrack/control/registry.hpp"
#include "uvtrack/control/state_transform_mpc.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/reference/trajectories.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::bench {
namespace {

constexpr DofMask kFiveDof{0b110111u};

struct StepInput {
  double t = 0.0;
  control::MeasuredState x;
  reference::ReferenceSample ref;
  std::vector<reference::ReferenceSample> preview;
};

std::vector<StepInput> LineInputs(const control::PreviewRequest& preview) {
  reference::StraightLineParams l;
  l.start = Vector3(0.0, 0.0, 2.0);
  l.velocity = Vector3(1.5, 0.0, 0.2);
  const reference::ReferenceGenerator gen(std::make_shared<reference::StraightLine>(l),
                                          reference::AttitudeMode::kFromVelocity);
  const reference::ReferenceState rs = gen.CreateState();
  std::vector<StepInput> in(400);
  for (std::size_t k = 0; k < in.size(); ++k) {
    StepInput& s = in[k];
    s.t = 0.1 * static_cast<double>(k);
    gen.Sample(s.t, rs, &s.ref);
    s.preview.resize(static_cast<std::size_t>(preview.samples));
    for (int j = 0; j < preview.samples; ++j) gen.Sample(s.t + (j + 1) * preview.spacing, rs, &s.preview[j]);
    const double a = 0.37 * static_cast<double>(k);
    s.x.p_N = s.ref.eta.head<3>() + Vector3(0.05 * std::sin(a), 0.04 * std::cos(1.3 * a), 0.03 * std::sin(0.7 * a));
    s.x.rpy = Vector3(0.0, s.ref.eta[4] + 0.015 * std::sin(1.1 * a), s.ref.eta[5] + 0.04 * std::sin(0.9 * a));
    s.x.q_NB = math::QuaternionFromEuler(s.x.rpy);
    s.x.R_NB = s.x.q_NB.toRotationMatrix();
    s.x.nu = s.ref.nu;
    s.x.nu[3] = 0.0;
  }
  return in;
}

void BM_StateTransformMpcStep(benchmark::State& state) {
  const bool diving = state.range(0) == 1;
  const int horizon = static_cast<int>(state.range(1));
  control::StateTransformMpcParams p;
  p.guidance.searching.horizon = horizon;
  p.guidance.diving.horizon = horizon;
  p.guidance.transform = diving;
  p.guidance.target_depth = 1000.0;  // diving: never reached, the 3-DOF stage throughout
  control::ControllerBuildContext b;
  b.control.period = 0.1;
  model::VehicleParams v = scenario::LoadVehicle("remus100_prestero").params;
  v.locked.set(3);
  b.control.actuated = kFiveDof;
  b.nominal = v;
  const auto ctrl = control::BuildController(p, b);
  const auto inputs = LineInputs(ctrl->preview());
  auto cs = ctrl->CreateState();
  std::vector<double> telemetry(ctrl->telemetry_names().size(), 0.0);
  control::ControlOutput out;
  out.telemetry = std::span<double>(telemetry);
  std::size_t k = 0;
  for (auto _ : state) {
    const StepInput& s = inputs[k];
    const control::ControlInput in{s.t, &s.x, &s.ref, s.preview};
    ctrl->Compute(in, cs.get(), &out);
    benchmark::DoNotOptimize(out.tau.data());
    benchmark::ClobberMemory();
    k = (k + 1) % inputs.size();
  }
  state.SetLabel(diving ? "diving (3-DOF)" : "searching (5-DOF)");
  state.counters["n"] = static_cast<double>(horizon * (diving ? 3 : 5));
}
BENCHMARK(BM_StateTransformMpcStep)
    ->ArgNames({"diving", "Np"})
    ->ArgsProduct({{0, 1}, {5, 10, 20, 40}})
    ->Unit(benchmark::kMicrosecond);

const char* kClosedLoop = R"(
name: mpc_bench
vehicle: remus100_prestero
locked_dofs: [roll]
actuation: {type: generalized_force, dofs: [surge, sway, heave, pitch, yaw]}
reference:
  attitude: from_velocity
  trajectory: {type: straight_line, start: [0, 0, 0], velocity: [1.5, 0, 0.1]}
initial_state: {position: [0.5, 0, 0]}
controllers:
  - {name: proposed, type: state_transform_mpc, target_depth: 5}
simulation: {dt: 0.01, control_period: 0.02, duration: 100}
)";

void BM_StateTransformMpcClosedLoop(benchmark::State& state) {
  const scenario::Scenario s = scenario::Scenario::FromText(kClosedLoop, "mpc_bench.yaml", ".");
  const scenario::RunSetup r = s.Build(0);
  for (auto _ : state) {
    sim::RunResult res = r.simulator->Run(r.initial_state, r.seed);
    if (res.status != sim::RunStatus::kReachedEnd) {
      state.SkipWithError("the closed-loop run did not reach its end");
      break;
    }
    benchmark::DoNotOptimize(res.log.rows());
  }
}
BENCHMARK(BM_StateTransformMpcClosedLoop)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace uvtrack::bench
