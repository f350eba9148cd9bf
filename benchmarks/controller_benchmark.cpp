// Controller benchmarks: one Compute() of each shipped controller on realistic inputs, plus the
// reference sample the simulator draws before each controller call.
//
//   BM_ControllerCompute/pid                BlueROV2 Heavy, default-scenario gains, restoring compensation
//   BM_ControllerCompute/computed_torque    BlueROV2 Heavy, default-scenario gains, nominal model
//   BM_ControllerCompute/torpedo_autopilot  REMUS 100 on a straight line at 1.5 m/s and 10 m depth (LOS)
//   BM_ControllerCompute/seed3_ntsmc        seed3_auv on the seed-003 spiral (eq. 34), paper's gains
//   BM_ControllerCompute/seed4_backstepping seed4_auv on a 5 m/s helix, default gains, 19 estimates
//   BM_ControllerCompute/se3_pd             JHU ROV on RefTraj1 (seed 000 Table I), k_p 300, k_d 100
//   BM_ControllerCompute/se3_ambc16         same, AMBC with the 16-parameter model, Sec. III-C gains
//   BM_ControllerCompute/se3_ambc241        same, AMBC with the 241-parameter model (diagonal K_theta)
//   BM_ReferenceSample/<trajectory>         ReferenceGenerator::Update + Sample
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
#include "uvtrack/control/computed_torque.hpp"
#include "uvtrack/control/pid.hpp"
#include "uvtrack/control/se3_adaptive.hpp"
#include "uvtrack/control/seed3_ntsmc.hpp"
#include "uvtrack/control/seed4_backstepping.hpp"
#include "uvtrack/model/se3_rigid_body.hpp"
#include "uvtrack/control/torpedo_autopilot.hpp"
#include "uvtrack/reference/reference.hpp"
#include "uvtrack/reference/trajectories.hpp"

namespace uvtrack::bench {
namespace {

constexpr int kSamples = 256;

struct Input {
  control::MeasuredState x;
  reference::ReferenceSample ref;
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
std::vector<Input> TrackingInputs(const reference::ReferenceGenerator& gen, double duration) {
  std::vector<Input> in(kSamples);
  const reference::ReferenceState rs = gen.CreateState();
  for (int k = 0; k < kSamples; ++k) {
    Input& s = in[static_cast<std::size_t>(k)];
    s.t = duration * k / kSamples;
    gen.Sample(s.t, rs, &s.ref);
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

control::ControlContext ContextOf(const actuation::Actuation& act, double period) {
  control::ControlContext c;
  c.period = period;
  c.actuated = act.actuated();
  c.tau_min = act.tau_min();
  c.tau_max = act.tau_max();
  return c;
}

void RunCompute(benchmark::State& state, const control::Controller& ctrl, const std::vector<Input>& inputs) {
  auto cs = ctrl.CreateState();
  std::vector<double> telemetry(ctrl.telemetry_names().size(), 0.0);
  control::ControlOutput out;
  out.telemetry = std::span<double>(telemetry);
  std::size_t k = 0;
  for (auto _ : state) {
    const Input& s = inputs[k];
    const control::ControlInput in{s.t, &s.x, &s.ref};
    ctrl.Compute(in, cs.get(), &out);
    benchmark::DoNotOptimize(out.tau.data());
    benchmark::ClobberMemory();
    k = (k + 1) % inputs.size();
  }
  state.counters["telemetry"] = static_cast<double>(telemetry.size());
}

void BM_ControllerCompute_Pid(benchmark::State& state) {
  const scenario::VehicleInfo rov = Vehicle("bluerov2_heavy");
  control::PidParams p;  // gains of scenarios/default.yaml
  p.kp << 60, 60, 60, 20, 20, 20;
  p.ki << 6, 6, 6, 2, 2, 2;
  p.kd << 80, 80, 80, 8, 8, 8;
  p.integral_limit << 2, 2, 2, 1, 1, 1;
  p.restoring_compensation = true;
  const control::PidController ctrl(p, ContextOf(*rov.default_actuation, 0.02), rov.params);
  RunCompute(state, ctrl, TrackingInputs(*DefaultHelix(), 200.0));
}
BENCHMARK(BM_ControllerCompute_Pid)->Name("BM_ControllerCompute/pid");

void BM_ControllerCompute_ComputedTorque(benchmark::State& state) {
  const scenario::VehicleInfo rov = Vehicle("bluerov2_heavy");
  control::ComputedTorqueParams p;  // gains of scenarios/default.yaml
  p.kp << 1.0, 1.0, 1.0, 4.0, 4.0, 4.0;
  p.kd << 2.0, 2.0, 2.0, 4.0, 4.0, 4.0;
  const control::ComputedTorqueController ctrl(p, ContextOf(*rov.default_actuation, 0.02), rov.params);
  RunCompute(state, ctrl, TrackingInputs(*DefaultHelix(), 200.0));
}
BENCHMARK(BM_ControllerCompute_ComputedTorque)->Name("BM_ControllerCompute/computed_torque");

void BM_ControllerCompute_TorpedoAutopilot(benchmark::State& state) {
  const scenario::VehicleInfo auv = Vehicle("remus100");
  control::TorpedoAutopilotParams p;
  p.lookahead = 10.0;
  p.along_track_gain = 0.1;
  const control::TorpedoAutopilot ctrl(p, ContextOf(*auv.default_actuation, 0.02));
  RunCompute(state, ctrl, TrackingInputs(*TorpedoLine(), 200.0));
}
BENCHMARK(BM_ControllerCompute_TorpedoAutopilot)->Name("BM_ControllerCompute/torpedo_autopilot");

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

void BM_ControllerCompute_Seed3Ntsmc(benchmark::State& state) {
  const scenario::VehicleInfo auv = Vehicle("seed3_auv");
  const auto ctrl = control::MakeSeed3Controller({}, ContextOf(*auv.default_actuation, 0.01), auv.params);
  RunCompute(state, *ctrl, TrackingInputs(*Seed3Spiral(), 150.0));
}
BENCHMARK(BM_ControllerCompute_Seed3Ntsmc)->Name("BM_ControllerCompute/seed3_ntsmc");

void BM_ControllerCompute_Seed4Backstepping(benchmark::State& state) {
  const scenario::VehicleInfo auv = Vehicle("seed4_auv");
  reference::HelixParams h;  // 5 m/s on a 200 m radius, climbing 0.5 m/s
  h.centre = Vector3(0.0, 0.0, -20.0);
  h.radius = 200.0;
  h.omega = 0.025;
  h.vertical_rate = -0.5;
  const reference::ReferenceGenerator gen(std::make_shared<reference::Helix>(h), reference::AttitudeMode::kFromVelocity);
  control::Seed4BacksteppingParams p;
  control::SetSeed4EstimatesFromNominal(control::Seed4ParamsOf(auv.params), 0.3, 0.1, 3.0, &p);
  const control::Seed4Backstepping ctrl(p, ContextOf(*auv.default_actuation, 0.01));
  RunCompute(state, ctrl, TrackingInputs(gen, 600.0));
}
BENCHMARK(BM_ControllerCompute_Seed4Backstepping)->Name("BM_ControllerCompute/seed4_backstepping");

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

void BM_ControllerCompute_Se3Pd(benchmark::State& state) {
  const control::Se3PdController ctrl(control::Se3PdGains{}, ContextOf(actuation::GeneralizedForceActuation(actuation::GeneralizedForceParams{}), 0.01));
  RunCompute(state, ctrl, TrackingInputs(*RefTraj1(), 600.0));
}
BENCHMARK(BM_ControllerCompute_Se3Pd)->Name("BM_ControllerCompute/se3_pd");

void BM_ControllerCompute_Se3Ambc(benchmark::State& state, bool coupled) {
  const model::Se3RigidBodyParams truth = model::FromVehicleParams(Vehicle("jhu_rov").params);
  control::Se3AdaptiveParams p;
  p.epsilon = 0.05;
  const Eigen::VectorXd g16 =
      control::Se3Gains16(Vector6::Constant(1000.0), Vector6::Constant(5000.0), 0.5, Vector3(0.5, 0.5, 10.0));
  if (coupled) {
    p.model = model::Se3ParamModel::kCoupled241;
    p.theta0 = model::ToTheta241(truth);
    p.gain_diag = Eigen::VectorXd::Constant(model::kTheta241Size, 100.0);
  } else {
    p.theta0 = model::ToTheta16(truth);
    p.gain_diag = g16;
  }
  const control::Se3AdaptiveController ctrl(p, ContextOf(actuation::GeneralizedForceActuation(actuation::GeneralizedForceParams{}), 0.01));
  RunCompute(state, ctrl, TrackingInputs(*RefTraj1(), 600.0));
}
BENCHMARK_CAPTURE(BM_ControllerCompute_Se3Ambc, 16, false)->Name("BM_ControllerCompute/se3_ambc16");
BENCHMARK_CAPTURE(BM_ControllerCompute_Se3Ambc, 241, true)->Name("BM_ControllerCompute/se3_ambc241");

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
