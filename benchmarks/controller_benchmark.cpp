// Controller benchmarks: one Compute() of each shipped controller on realistic inputs, plus the
// reference sample the simulator draws before each controller call.
//
//   BM_ControllerCompute/<example>  every example of every registered controller type
//                                   (control::ControllerExamples(): the configuration, the vehicle
//                                   and its default actuation), on the inputs of its vehicle:
//       bluerov2_heavy  the helix of scenarios/default.yaml (heading from velocity)
//       remus100, remus100_prestero  a straight line at 1.5 m/s and 10 m depth
//       seed3_auv       the seed-003 spiral (eq. 34)
//       seed4_auv       a 5 m/s helix on a 200 m radius
//       jhu_rov         RefTraj1 (seed 000 Table I)
//   BM_ReferenceSample/<trajectory> ReferenceGenerator::Update + Sample
//
// Inputs: kSamples reference samples along the trajectory (helix of scenarios/default.yaml for the
// ROV, a 45 deg line for the AUV), each paired with a measured state offset from the reference by
// a few centimetres / degrees and a velocity near the reference velocity. The loop cycles through
// them, so the controllers' integrators and branches see a moving, tracking-like input.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "bench_common.hpp"
#include "uvtrack/control/registry.hpp"
#include "uvtrack/reference/reference.hpp"
#include "uvtrack/reference/trajectories.hpp"

namespace uvtrack::bench {
namespace {

constexpr int kSamples = 256;

struct Input {
  control::MeasuredState x;
  reference::ReferenceSample ref;
  std::vector<reference::ReferenceSample> preview;  ///< the reference at t + l h, when the controller asks
  double t = 0.0;
};

/// The default scenario's helix (radius 4 m, omega 0.05 rad/s, 0.02 m/s descent), heading along it.
std::shared_ptr<const reference::ReferenceGenerator> DefaultHelix() {
  reference::HelixParams h;
  h.centre = Vector3(0.0, 0.0, 2.0);
  h.radius = 4.0;
  h.omega = 0.05;
  h.vertical_rate = 0.02;
  return std::make_shared<reference::ReferenceGenerator>(std::make_shared<reference::Helix>(h),
                                                         reference::AttitudeMode::kHeadingFromVelocity);
}

/// A 1.5 m/s line on a 45 deg course at 10 m depth, attitude from the velocity direction.
std::shared_ptr<const reference::ReferenceGenerator> TorpedoLine() {
  reference::StraightLineParams l;
  l.start = Vector3(0.0, 0.0, 10.0);
  l.velocity = Vector3(1.5 * std::cos(0.25 * 3.14159265358979323846), 1.5 * std::sin(0.25 * 3.14159265358979323846), 0.0);
  return std::make_shared<reference::ReferenceGenerator>(std::make_shared<reference::StraightLine>(l),
                                                         reference::AttitudeMode::kFromVelocity);
}

/// kSamples (measurement, reference) pairs over [0, duration] with small deterministic offsets.
std::vector<Input> TrackingInputs(const reference::ReferenceGenerator& gen, double duration,
                                  control::PreviewRequest preview = {}) {
  std::vector<Input> in(kSamples);
  const reference::ReferenceState rs = gen.CreateState();
  for (int k = 0; k < kSamples; ++k) {
    Input& s = in[static_cast<std::size_t>(k)];
    s.t = duration * k / kSamples;
    gen.Sample(s.t, rs, &s.ref);
    s.preview.resize(static_cast<std::size_t>(preview.samples));
    for (int l = 0; l < preview.samples; ++l) gen.Sample(s.t + (l + 1) * preview.spacing, rs, &s.preview[l]);
    const double a = 0.37 * k;  // pseudo-random phase
    Vector3 dp(0.05 * std::sin(a), 0.04 * std::cos(1.3 * a), 0.03 * std::sin(0.7 * a));
    Vector3 drpy(0.02 * std::cos(a), 0.015 * std::sin(1.1 * a), 0.04 * std::sin(0.9 * a));
    s.x.p_N = s.ref.eta.head<3>() + dp;
    s.x.rpy = s.ref.eta.tail<3>() + drpy;
    s.x.q_NB = math::QuaternionFromEuler(s.x.rpy);
    s.x.R_NB = s.x.q_NB.toRotationMatrix();
    s.x.nu = s.ref.nu;
    s.x.nu.head<3>() += 0.5 * dp;
    s.x.nu.tail<3>() += 0.5 * drpy;
  }
  return in;
}

void RunCompute(benchmark::State& state, const control::Controller& ctrl, const std::vector<Input>& inputs) {
  auto cs = ctrl.CreateState();
  std::vector<double> telemetry(ctrl.telemetry_names().size(), 0.0);
  control::ControlOutput out;
  out.telemetry = std::span<double>(telemetry);
  std::size_t k = 0;
  for (auto _ : state) {
    const Input& s = inputs[k];
    const control::ControlInput in{s.t, &s.x, &s.ref, s.preview};
    ctrl.Compute(in, cs.get(), &out);
    benchmark::DoNotOptimize(out.tau.data());
    benchmark::ClobberMemory();
    k = (k + 1) % inputs.size();
  }
  state.counters["telemetry"] = static_cast<double>(telemetry.size());
}

/// Seed 003's spiral, eq. (34): x = 100 sin(0.01 t), y = 100 cos(0.01 t), z = 0.1 t.
std::shared_ptr<const reference::ReferenceGenerator> Seed3Spiral() {
  reference::HelixParams h;
  h.radius = 100.0;
  h.omega = -0.01;
  h.phase = 0.5 * 3.14159265358979323846;
  h.vertical_rate = 0.1;
  return std::make_shared<reference::ReferenceGenerator>(std::make_shared<reference::Helix>(h),
                                                         reference::AttitudeMode::kFromVelocity);
}

/// A 5 m/s helix on a 200 m radius, climbing 0.5 m/s (seed4_auv).
std::shared_ptr<const reference::ReferenceGenerator> Seed4Helix() {
  reference::HelixParams h;
  h.centre = Vector3(0.0, 0.0, -20.0);
  h.radius = 200.0;
  h.omega = 0.025;
  h.vertical_rate = -0.5;
  return std::make_shared<reference::ReferenceGenerator>(std::make_shared<reference::Helix>(h),
                                                         reference::AttitudeMode::kFromVelocity);
}

/// Seed 000 Table I RefTraj1 (every DOF a cosine), 2 m depth offset.
std::shared_ptr<const reference::ReferenceGenerator> RefTraj1() {
  reference::SumOfSinusoidsParams p;
  const double c = 0.5 * 3.14159265358979323846, deg = 3.14159265358979323846 / 180.0;
  const double amp[6] = {0.5, 0.5, 0.3, 6.9 * deg, 8.6 * deg, 135.0 * deg};
  const double w[6] = {0.242, 0.210, 0.185, 0.5, 0.6, 0.210};
  for (int i = 0; i < 6; ++i) p.dof[static_cast<std::size_t>(i)].terms = {{amp[i], w[i], c}};
  p.dof[2].offset = 2.0;
  return std::make_shared<reference::ReferenceGenerator>(std::make_shared<reference::SumOfSinusoids>(p),
                                                         reference::AttitudeMode::kTrajectory);
}

/// The tracking inputs of an example's vehicle (see the table at the top).
std::vector<Input> InputsFor(const std::string& vehicle, control::PreviewRequest preview) {
  if (vehicle == "remus100" || vehicle == "remus100_prestero") return TrackingInputs(*TorpedoLine(), 200.0, preview);
  if (vehicle == "seed3_auv") return TrackingInputs(*Seed3Spiral(), 150.0, preview);
  if (vehicle == "seed4_auv") return TrackingInputs(*Seed4Helix(), 600.0, preview);
  if (vehicle == "jhu_rov") return TrackingInputs(*RefTraj1(), 600.0, preview);
  return TrackingInputs(*DefaultHelix(), 200.0, preview);
}

/// One benchmark per example of every registered controller type (control/registry.hpp).
const bool kControllersRegistered = [] {
  for (const control::ControllerExample& e : control::ControllerExamples()) {
    benchmark::RegisterBenchmark(("BM_ControllerCompute/" + e.name).c_str(), [e](benchmark::State& state) {
      const scenario::VehicleInfo v = Vehicle(e.vehicle);
      control::ControllerBuildContext b;
      b.control.period = e.period;
      b.control.actuated = DofMask{e.actuated.bits & ~v.params.locked.bits};
      if (v.default_actuation) {
        b.control.actuated.bits &= v.default_actuation->actuated().bits;
        b.control.tau_min = v.default_actuation->tau_min();
        b.control.tau_max = v.default_actuation->tau_max();
      }
      b.nominal = v.params;
      const auto ctrl = control::BuildController(e.spec, b);
      RunCompute(state, *ctrl, InputsFor(e.vehicle, ctrl->preview()));
    });
  }
  return true;
}();

void BM_ReferenceSample(benchmark::State& state, bool helix) {
  const auto gen = helix ? DefaultHelix() : TorpedoLine();
  reference::ReferenceState rs = gen->CreateState();
  reference::ReferenceSample out;
  const Vector3 p(1.0, 2.0, 3.0);
  double t = 0.0;
  for (auto _ : state) {
    gen->Update(t, p, &rs);
    gen->Sample(t, rs, &out);
    benchmark::DoNotOptimize(out.nu.data());
    benchmark::ClobberMemory();
    t += 0.02;
  }
}
BENCHMARK_CAPTURE(BM_ReferenceSample, helix_heading_from_velocity, true);
BENCHMARK_CAPTURE(BM_ReferenceSample, line_from_velocity, false);

}  // namespace
}  // namespace uvtrack::bench
