// Controller conformance suite (architecture.md §8): one battery of interface-level checks run over
// every shipped controller in a factory list. A new controller gets the whole battery by adding one
// line to Factories(). Also: constructor validation and analytic checks of the control laws.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "test_utilities/alloc_counter.hpp"
#include "test_utilities/test_vehicles.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/control/computed_torque.hpp"
#include "uvtrack/control/controller.hpp"
#include "uvtrack/control/pid.hpp"
#include "uvtrack/control/registry.hpp"
#include "uvtrack/control/ntsmc_backstepping.hpp"
#include "uvtrack/control/saturated_adaptive_backstepping.hpp"
#include "uvtrack/control/torpedo_autopilot.hpp"
#include "uvtrack/math/rotations.hpp"
#include "uvtrack/model/dynamics.hpp"
#include "uvtrack/model/vehicle_model.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::control {
namespace {

using testing::BlueRov2Heavy;
using testing::BlueRov2HeavyActuation;
using testing::Remus100Actuation;
using testing::Remus100Fossen;

ControlContext ContextOf(const actuation::GeneralizedForceParams& a, double period = 0.02) {
  ControlContext c;
  c.period = period;
  c.actuated = a.actuated;
  c.tau_min = a.tau_min;
  c.tau_max = a.tau_max;
  return c;
}

// ---- a trivial kinematic/dynamic pair, to run CascadeController through the battery ----

/// nu_d = R_BD nu_ref + K e (body-frame pose error), nu_d_dot = a_d^B.
class TestKinematicLoop final : public KinematicLoop {
 public:
  explicit TestKinematicLoop(Vector6 k) : k_(k) {}
  std::string_view type() const override { return "test_kinematic"; }
  const std::vector<std::string>& telemetry_names() const override { return names_; }
  std::unique_ptr<ControllerState> CreateState() const override { return std::make_unique<ControllerState>(); }
  void Compute(const ControlInput& in, ControllerState*, VirtualControl* out, std::span<double> tel) const override {
    TrackingErrorB err;
    ComputeTrackingErrorB(*in.x, *in.ref, &err);
    *out = VirtualControl{};
    out->nu_d = err.nu_d_B + k_.cwiseProduct(err.e);
    out->nu_d_dot = err.a_d_B;
    tel[0] = err.e.head<3>().norm();
  }

 private:
  Vector6 k_;
  std::vector<std::string> names_{"e_pos"};
};

/// tau = M (nu_d_dot + K (nu_d - nu)) + bias on the actuated DOFs, with a first-order filtered
/// velocity error as per-run state (so reset behaviour is exercised).
class TestDynamicLoop final : public DynamicLoop {
 public:
  TestDynamicLoop(Vector6 k, model::VehicleParams nominal, DofMask actuated)
      : k_(k), model_(std::move(nominal)), actuated_(actuated) {}
  std::string_view type() const override { return "test_dynamic"; }
  const std::vector<std::string>& telemetry_names() const override { return names_; }
  struct State final : ControllerState {
    Vector6 filtered = Vector6::Zero();
  };
  std::unique_ptr<ControllerState> CreateState() const override { return std::make_unique<State>(); }
  void Compute(const ControlInput& in, const VirtualControl& vc, ControllerState* state, Vector6* tau,
               std::span<double> tel) const override {
    const Vector6& nu_d = vc.nu_d;
    const Vector6& nu_d_dot = vc.nu_d_dot;
    auto* s = static_cast<State*>(state);
    s->filtered = 0.9 * s->filtered + 0.1 * (nu_d - in.x->nu);
    Vector6 t = model_.M() * (nu_d_dot + k_.cwiseProduct(nu_d - in.x->nu)) +
                model_.BiasForce(in.x->R_NB, in.x->nu, in.x->nu);
    for (int i = 0; i < 6; ++i) {
      if (!actuated_.has(i)) t[i] = 0.0;
    }
    *tau = t;
    tel[0] = s->filtered.norm();
  }

 private:
  Vector6 k_;
  model::VehicleModel model_;
  DofMask actuated_;
  std::vector<std::string> names_{"ev_filtered"};
};

// ---- the factory list: every example of every registered controller type, plus a cascade ----

struct Case {
  std::string name;
  ControlContext ctx;
  std::shared_ptr<const Controller> controller;
};

PidParams RovPid() {
  PidParams p;
  p.kp << 20.0, 20.0, 32.0, 2.0, 2.0, 2.4;
  p.ki << 2.0, 2.0, 3.0, 0.2, 0.2, 0.2;
  p.kd << 26.0, 40.0, 31.0, 1.8, 1.5, 2.4;
  p.integral_limit << 20.0, 20.0, 20.0, 2.0, 2.0, 2.0;
  return p;
}

ComputedTorqueParams CtGains() {
  ComputedTorqueParams p;
  p.kp = Vector6::Constant(4.0);
  p.kd = Vector6::Constant(4.0);
  return p;
}

/// The context an example is built into: its period and DOFs, restricted to (and limited by) the
/// vehicle's default actuation when it has one.
ControlContext ExampleContext(const ControllerExample& e, const scenario::VehicleInfo& v) {
  ControlContext c;
  c.period = e.period;
  c.actuated = DofMask{e.actuated.bits & ~v.params.locked.bits};
  if (v.default_actuation) {
    c.actuated.bits &= v.default_actuation->actuated().bits;
    c.tau_min = v.default_actuation->tau_min();
    c.tau_max = v.default_actuation->tau_max();
  }
  return c;
}

std::vector<Case> Factories() {
  std::vector<Case> cases;
  for (const ControllerExample& e : ControllerExamples()) {
    const scenario::VehicleInfo v = scenario::LoadVehicle(e.vehicle);
    ControllerBuildContext b;
    b.control = ExampleContext(e, v);
    b.nominal = v.params;
    cases.push_back({e.name, b.control, BuildController(e.spec, b)});
  }
  // CascadeController itself, with two trivial loops.
  ControlContext rov4 = ContextOf(BlueRov2HeavyActuation());  // surge, sway, heave, yaw
  rov4.actuated = DofMask{0b100111u};
  const Vector6 k_outer = Vector6::Constant(0.5), k_inner = Vector6::Constant(2.0);
  cases.push_back({"cascade_test_loops", rov4,
                   std::make_shared<CascadeController>(std::make_shared<TestKinematicLoop>(k_outer),
                                                       std::make_shared<TestDynamicLoop>(k_inner, BlueRov2Heavy(),
                                                                                         rov4.actuated))});
  return cases;
}

TEST(ControllerRegistry, EveryRegisteredTypeHasAnExampleInTheBattery) {
  const auto types = ControllerTypes();
  std::vector<int> count(types.size(), 0);
  for (const ControllerExample& e : ControllerExamples()) ++count[e.spec.index()];
  for (std::size_t i = 0; i < types.size(); ++i) {
    EXPECT_GT(count[i], 0) << "registered controller type " << types[i].tag << " has no example";
  }
  EXPECT_EQ(types.size(), std::variant_size_v<ControllerSpec>);
}

TEST(ControllerRegistry, TagsAliasesAndBuiltTypesAgree) {
  std::set<std::string> seen;
  for (const auto& info : ControllerTypes()) {
    EXPECT_TRUE(seen.insert(std::string(info.tag)).second) << "duplicate tag " << info.tag;
    for (std::string_view a : info.aliases) EXPECT_TRUE(seen.insert(std::string(a)).second) << "duplicate alias " << a;
    EXPECT_EQ(FindControllerType(info.tag), &info);
    for (std::string_view a : info.aliases) EXPECT_EQ(FindControllerType(a), &info);
    EXPECT_FALSE(info.summary.empty());
  }
  EXPECT_EQ(FindControllerType("no_such_controller"), nullptr);
  // A built controller reports its registered tag (the cascade of ntsmc_backstepping excepted).
  for (const Case& c : Factories()) {
    if (c.name == "cascade_test_loops" || c.controller->type() == "cascade") continue;
    EXPECT_NE(FindControllerType(c.controller->type()), nullptr) << c.name << ": " << c.controller->type();
  }
}

// ---- random inputs ----

struct Input {
  double t = 0.0;
  MeasuredState x;
  reference::ReferenceSample ref;
  /// The reference at t + l * spacing, l = 1..samples, for a controller that asks for a preview
  /// (Controller::preview()): the sample's pose moved on at its velocity (prepared up front, so
  /// that the allocation test does not count it).
  std::vector<reference::ReferenceSample> preview;
  ControlInput AsControlInput() const { return {t, &x, &ref, preview}; }
};

std::vector<Input> RandomInputs(std::uint64_t seed, int n, double period, PreviewRequest preview = {}) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(-20.0, 20.0), vel(-2.0, 2.0), rate(-1.0, 1.0), acc(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Input> v(n);
  for (int k = 0; k < n; ++k) {
    Input& in = v[k];
    in.t = k * period;
    Quaternion q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));  // uniform random attitude
    q.normalize();
    in.x.p_N = Vector3(pos(rng), pos(rng), pos(rng));
    in.x.q_NB = q;
    in.x.R_NB = q.toRotationMatrix();
    in.x.rpy = math::EulerFromRotation(in.x.R_NB);
    in.x.nu << vel(rng), vel(rng), vel(rng), rate(rng), rate(rng), rate(rng);
    reference::ReferenceSample& r = in.ref;
    r.eta << pos(rng), pos(rng), pos(rng), 0.5 * rate(rng), 1.2 * rate(rng), 3.0 * rate(rng);
    r.eta_dot << vel(rng), vel(rng), vel(rng), rate(rng), rate(rng), rate(rng);
    r.eta_ddot << acc(rng), acc(rng), acc(rng), acc(rng), acc(rng), acc(rng);
    reference::CompleteSample(&r);
  }
  // Some hard cases: zero reference speed, vehicle exactly at the reference, pitch near the singularity.
  if (n > 3) {
    v[1].ref.eta_dot.setZero();
    v[1].ref.eta_ddot.setZero();
    reference::CompleteSample(&v[1].ref);
    v[2].x.p_N = v[2].ref.eta.head<3>();
    v[2].x.q_NB = v[2].ref.q_ND;
    v[2].x.R_NB = v[2].ref.q_ND.toRotationMatrix();
    v[2].x.rpy = math::EulerFromRotation(v[2].x.R_NB);
    v[3].x.rpy = Vector3(0.1, 0.5 * math::kPi - 1e-9, 0.3);
    v[3].x.R_NB = math::RotationFromEuler(v[3].x.rpy);
    v[3].x.q_NB = math::QuaternionFromEuler(v[3].x.rpy);
  }
  for (Input& in : v) {
    for (int l = 1; l <= preview.samples; ++l) {
      reference::ReferenceSample r = in.ref;
      r.eta += l * preview.spacing * in.ref.eta_dot;
      reference::CompleteSample(&r);
      in.preview.push_back(r);
    }
  }
  return v;
}

struct Output {
  Vector6 tau;
  std::vector<double> tel;
};

/// Runs `inputs` through `c` with state `s`, recording outputs.
std::vector<Output> RunSequence(const Controller& c, ControllerState* s, const std::vector<Input>& inputs) {
  std::vector<Output> outs(inputs.size());
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    outs[k].tel.assign(c.telemetry_names().size(), std::numeric_limits<double>::quiet_NaN());
    ControlOutput out;
    out.tau = Vector6::Constant(std::numeric_limits<double>::quiet_NaN());
    out.telemetry = std::span<double>(outs[k].tel);
    c.Compute(inputs[k].AsControlInput(), s, &out);
    outs[k].tau = out.tau;
  }
  return outs;
}

void ExpectBitwiseEqual(const std::vector<Output>& a, const std::vector<Output>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (int i = 0; i < 6; ++i) ASSERT_EQ(a[k].tau[i], b[k].tau[i]) << "sample " << k << " dof " << i;
    ASSERT_EQ(a[k].tel.size(), b[k].tel.size());
    for (std::size_t i = 0; i < a[k].tel.size(); ++i) ASSERT_EQ(a[k].tel[i], b[k].tel[i]) << "sample " << k;
  }
}

class ControllerConformance : public ::testing::TestWithParam<Case> {};

TEST_P(ControllerConformance, NamesAreUniqueAndNonEmpty) {
  const Controller& c = *GetParam().controller;
  EXPECT_FALSE(c.type().empty());
  std::set<std::string> seen;
  for (const auto& n : c.telemetry_names()) {
    EXPECT_FALSE(n.empty());
    EXPECT_TRUE(seen.insert(n).second) << "duplicate telemetry name " << n;
  }
}

TEST_P(ControllerConformance, FiniteOutputAndTelemetryFullyWritten) {
  const Case& cs = GetParam();
  const auto inputs = RandomInputs(11, 400, cs.ctx.period, cs.controller->preview());
  auto s = cs.controller->CreateState();
  const auto outs = RunSequence(*cs.controller, s.get(), inputs);
  for (std::size_t k = 0; k < outs.size(); ++k) {
    ASSERT_TRUE(outs[k].tau.allFinite()) << "sample " << k << ": " << outs[k].tau.transpose();
    for (std::size_t i = 0; i < outs[k].tel.size(); ++i) {
      ASSERT_TRUE(std::isfinite(outs[k].tel[i]))
          << "sample " << k << ": telemetry " << cs.controller->telemetry_names()[i] << " not written or not finite";
    }
  }
}

TEST_P(ControllerConformance, ZeroOnUnactuatedDofs) {
  const Case& cs = GetParam();
  const auto inputs = RandomInputs(12, 200, cs.ctx.period, cs.controller->preview());
  auto s = cs.controller->CreateState();
  const auto outs = RunSequence(*cs.controller, s.get(), inputs);
  bool some_nonzero = false;
  for (const auto& o : outs) {
    for (int i = 0; i < 6; ++i) {
      if (!cs.ctx.actuated.has(i)) {
        ASSERT_EQ(o.tau[i], 0.0) << "DOF " << kDofNames[i] << " is not actuated";
      } else if (o.tau[i] != 0.0) {
        some_nonzero = true;
      }
    }
  }
  EXPECT_TRUE(some_nonzero) << "the controller never commands an actuated DOF";
}

TEST_P(ControllerConformance, Deterministic) {
  const Case& cs = GetParam();
  const auto inputs = RandomInputs(13, 300, cs.ctx.period, cs.controller->preview());
  auto s1 = cs.controller->CreateState();
  auto s2 = cs.controller->CreateState();
  ExpectBitwiseEqual(RunSequence(*cs.controller, s1.get(), inputs), RunSequence(*cs.controller, s2.get(), inputs));
}

TEST_P(ControllerConformance, FreshStateReproducesSequence) {
  const Case& cs = GetParam();
  // A slowly varying input sequence (so integrators accumulate), then unrelated inputs.
  auto seq = RandomInputs(14, 1, cs.ctx.period, cs.controller->preview());
  for (int k = 1; k < 300; ++k) {
    Input in = seq.back();
    in.t += cs.ctx.period;
    in.x.p_N += Vector3(0.01, -0.02, 0.005);
    in.ref.eta[2] += 0.01;
    reference::CompleteSample(&in.ref);
    seq.push_back(in);
  }
  const auto other = RandomInputs(15, 100, cs.ctx.period, cs.controller->preview());
  auto s = cs.controller->CreateState();
  const auto first = RunSequence(*cs.controller, s.get(), seq);
  RunSequence(*cs.controller, s.get(), other);  // dirty the old state
  auto fresh = cs.controller->CreateState();
  ExpectBitwiseEqual(first, RunSequence(*cs.controller, fresh.get(), seq));
}

TEST_P(ControllerConformance, ComputeDoesNotAllocate) {
  const Case& cs = GetParam();
  const auto inputs = RandomInputs(16, 200, cs.ctx.period, cs.controller->preview());
  auto s = cs.controller->CreateState();
  std::vector<double> tel(cs.controller->telemetry_names().size());
  ControlOutput out;
  out.telemetry = std::span<double>(tel);
  std::uint64_t allocations = 0;
  {
    testing::AllocationGuard guard;
    for (const auto& in : inputs) {
      cs.controller->Compute(in.AsControlInput(), s.get(), &out);
    }
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0u) << "Compute() allocated on the heap (" << allocations << " allocations in "
                             << inputs.size() << " calls)";
}

INSTANTIATE_TEST_SUITE_P(AllControllers, ControllerConformance, ::testing::ValuesIn(Factories()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// ---- the allocation counter works here (otherwise the test above could not fail) ----

TEST(ControllerConformanceHarness, AllocationGuardSeesAllocations) {
  const auto cases = Factories();
  std::uint64_t allocations = 0;
  {
    testing::AllocationGuard guard;
    auto s = cases.front().controller->CreateState();  // a virtual call into the library: not elided
    allocations = guard.count();
  }
  EXPECT_GE(allocations, 1u);
}


// ---- constructor validation: bad configuration throws uvtrack::Error saying what to change ----

template <class F>
void ExpectErrorContaining(F&& make, const std::string& fragment) {
  try {
    make();
    ADD_FAILURE() << "expected uvtrack::Error containing '" << fragment << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << "message: " << e.what();
  }
}

TEST(ControllerValidation, Pid) {
  const ControlContext rov = ContextOf(BlueRov2HeavyActuation());
  PidParams p = RovPid();
  p.kp[0] = -1.0;
  ExpectErrorContaining([&] { PidController c(p, rov); }, "kp.surge");
  p = RovPid();
  p.kd[2] = std::numeric_limits<double>::quiet_NaN();
  ExpectErrorContaining([&] { PidController c(p, rov); }, "kd.heave");
  p = RovPid();
  p.kp[3] = p.ki[3] = p.kd[3] = 0.0;
  ExpectErrorContaining([&] { PidController c(p, rov); }, "set at least one gain");
  ControlContext rov4 = rov;
  rov4.actuated = DofMask{0b100111u};
  EXPECT_NO_THROW(PidController(p, rov4));  // roll is not actuated there: no gain needed
  p = RovPid();
  p.integral_limit[5] = 0.0;
  ExpectErrorContaining([&] { PidController c(p, rov); }, "integral_limit.yaw");
  p = RovPid();
  p.restoring_compensation = true;
  ExpectErrorContaining([&] { PidController c(p, rov); }, "nominal vehicle");
  model::VehicleParams bad = BlueRov2Heavy();
  bad.mass = 0.0;
  ExpectErrorContaining([&] { PidController c(p, rov, bad); }, "not physical");
  ControlContext ctx = rov;
  ctx.period = 0.0;
  ExpectErrorContaining([&] { PidController c(RovPid(), ctx); }, "period");
  ctx = rov;
  ctx.tau_min[1] = 1.0;
  ctx.tau_max[1] = -1.0;
  ExpectErrorContaining([&] { PidController c(RovPid(), ctx); }, "sway");
}

TEST(ControllerValidation, ComputedTorque) {
  const ControlContext rov = ContextOf(BlueRov2HeavyActuation());
  ComputedTorqueParams p = CtGains();
  p.kp[2] = 0.0;
  ExpectErrorContaining([&] { ComputedTorqueController c(p, rov, BlueRov2Heavy()); }, "kp.heave");
  p = CtGains();
  p.kd[4] = -2.0;
  ExpectErrorContaining([&] { ComputedTorqueController c(p, rov, BlueRov2Heavy()); }, "kd.pitch");
  model::VehicleParams bad = BlueRov2Heavy();
  bad.M_A(0, 0) = -50.0;
  ExpectErrorContaining([&] { ComputedTorqueController c(CtGains(), rov, bad); }, "added_mass");
}

TEST(ControllerValidation, TorpedoAutopilot) {
  const ControlContext auv = ContextOf(Remus100Actuation());
  ControlContext no_pitch = auv;
  no_pitch.actuated = DofMask{(1u << 0) | (1u << 5)};
  ExpectErrorContaining([&] { TorpedoAutopilot c({}, no_pitch); }, "surge, pitch and yaw");
  TorpedoAutopilotParams p;
  p.theta_max = 1.6;
  ExpectErrorContaining([&] { TorpedoAutopilot c(p, auv); }, "theta_max");
  p = {};
  p.lookahead = 0.0;
  ExpectErrorContaining([&] { TorpedoAutopilot c(p, auv); }, "lookahead");
  p.heading_reference = HeadingReference::kReferenceYaw;  // lookahead unused then
  EXPECT_NO_THROW(TorpedoAutopilot(p, auv));
  p = {};
  p.min_speed = 3.0;
  ExpectErrorContaining([&] { TorpedoAutopilot c(p, auv); }, "min_speed");
  p = {};
  p.kp_z = 0.0;
  ExpectErrorContaining([&] { TorpedoAutopilot c(p, auv); }, "kp_z");
  p = {};
  p.ki_u = -1.0;
  ExpectErrorContaining([&] { TorpedoAutopilot c(p, auv); }, "ki_u");
}

// ---- analytic checks of the control laws ----

MeasuredState StateAt(const Vector3& p, const Vector3& rpy, const Vector6& nu = Vector6::Zero()) {
  MeasuredState x;
  x.p_N = p;
  x.rpy = rpy;
  x.R_NB = math::RotationFromEuler(rpy);
  x.q_NB = math::QuaternionFromEuler(rpy);
  x.nu = nu;
  return x;
}

reference::ReferenceSample RefAt(const Vector6& eta, const Vector6& eta_dot = Vector6::Zero(),
                                 const Vector6& eta_ddot = Vector6::Zero()) {
  reference::ReferenceSample r;
  r.eta = eta;
  r.eta_dot = eta_dot;
  r.eta_ddot = eta_ddot;
  reference::CompleteSample(&r);
  return r;
}

Vector6 ComputeOnce(const Controller& c, ControllerState* s, const MeasuredState& x,
                    const reference::ReferenceSample& r, std::vector<double>* tel = nullptr) {
  std::vector<double> local;
  std::vector<double>& buf = tel ? *tel : local;
  buf.assign(c.telemetry_names().size(), std::numeric_limits<double>::quiet_NaN());
  ControlOutput out;
  out.telemetry = std::span<double>(buf);
  const ControlInput in{0.0, &x, &r, {}};
  c.Compute(in, s, &out);
  return out.tau;
}

TEST(ControllerLaw, PidProportionalDerivativeInBodyFrame) {
  PidParams p;
  p.kp << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0;
  p.kd << 0.5, 0.5, 0.5, 0.25, 0.25, 0.25;
  const ControlContext ctx = ContextOf(BlueRov2HeavyActuation());
  const PidController c(p, ctx);
  auto s = c.CreateState();
  // Vehicle yawed by +90 deg at the origin; reference 1 m north, same attitude, at rest.
  // Body x points east, body y points south: e_p = R^T (1, 0, 0) = (0, -1, 0).
  Vector6 nu = Vector6::Zero();
  nu[0] = 0.2;  // surging at 0.2 m/s: e_v = -0.2 on surge
  const MeasuredState x = StateAt(Vector3::Zero(), Vector3(0, 0, math::kPi / 2), nu);
  Vector6 eta_d;
  eta_d << 1.0, 0.0, 0.0, 0.0, 0.0, math::kPi / 2 + 0.1;  // and 0.1 rad more yaw
  const Vector6 tau = ComputeOnce(c, s.get(), x, RefAt(eta_d));
  Vector6 expected;
  expected << 1.0 * 0.0 + 0.5 * (-0.2), 2.0 * (-1.0), 0.0, 0.0, 0.0, 6.0 * 0.1;
  EXPECT_LT((tau - expected).norm(), 1e-12) << tau.transpose();

  // The desired velocity is rotated into the current body frame: the reference (yaw 0) moves north
  // at 1 m/s, nu_d = (1, 0, 0) in D; the vehicle, yawed +90 deg and at the reference position, sees
  // it as R_BD nu_d = (0, -1, 0) (north is its port side).
  Vector6 eta_dot = Vector6::Zero();
  eta_dot[0] = 1.0;
  const MeasuredState x2 = StateAt(Vector3::Zero(), Vector3(0, 0, math::kPi / 2));
  const Vector6 tau2 = ComputeOnce(c, s.get(), x2, RefAt(Vector6::Zero(), eta_dot));
  Vector6 expected2;
  expected2 << 0.0, 0.5 * (-1.0), 0.0, 0.0, 0.0, 6.0 * (-math::kPi / 2);
  EXPECT_LT((tau2 - expected2).norm(), 1e-12) << tau2.transpose();
}

TEST(ControllerLaw, PidIntegralClampAndConditionalIntegration) {
  const ControlContext ctx = ContextOf(BlueRov2HeavyActuation(), 0.1);
  const MeasuredState x = StateAt(Vector3::Zero(), Vector3::Zero());
  Vector6 eta_d = Vector6::Zero();
  eta_d[2] = 0.5;  // constant 0.5 m heave error
  const auto ref = RefAt(eta_d);
  PidParams p;
  p.kp = Vector6::Constant(1.0);
  p.ki = Vector6::Constant(2.0);
  {
    // No saturation, no clamp: backward-rectangle integral, tau_z = kp e + ki n h e after n samples.
    const PidController c(p, ctx);
    auto s = c.CreateState();
    Vector6 tau;
    for (int k = 0; k < 10; ++k) tau = ComputeOnce(c, s.get(), x, ref);
    EXPECT_NEAR(tau[2], 1.0 * 0.5 + 2.0 * 10 * 0.1 * 0.5, 1e-12);
  }
  {
    // Clamp: the integral action never exceeds integral_limit = 0.3 N.
    p.integral_limit = Vector6::Constant(0.3);
    const PidController c(p, ctx);
    auto s = c.CreateState();
    std::vector<double> tel;
    Vector6 tau;
    for (int k = 0; k < 10; ++k) tau = ComputeOnce(c, s.get(), x, ref, &tel);
    EXPECT_NEAR(tau[2], 0.5 + 0.3, 1e-12);
    EXPECT_NEAR(tel[6 + 2], 0.3, 1e-12);  // int.heave
  }
  {
    // Conditional integration: with tau_max_z = 0.9 N the integral stops growing at the first
    // sample whose command would exceed 0.9 N: 0.5 + 2 (k h 0.5) > 0.9  <=>  k > 4.
    p.integral_limit = Vector6::Constant(std::numeric_limits<double>::infinity());
    ControlContext sat = ctx;
    sat.tau_max[2] = 0.9;
    const PidController c(p, sat);
    auto s = c.CreateState();
    std::vector<double> tel;
    for (int k = 0; k < 50; ++k) ComputeOnce(c, s.get(), x, ref, &tel);
    EXPECT_NEAR(tel[6 + 2], 2.0 * 4 * 0.1 * 0.5, 1e-12);
    EXPECT_EQ(tel[12], 1.0);  // one DOF frozen
    // The error reverses: the integral unwinds immediately (integration is only frozen outward).
    Vector6 eta_up = Vector6::Zero();
    eta_up[2] = -0.5;
    ComputeOnce(c, s.get(), x, RefAt(eta_up), &tel);
    EXPECT_NEAR(tel[6 + 2], 2.0 * 3 * 0.1 * 0.5, 1e-12);
  }
}

TEST(ControllerLaw, PidRestoringCompensationAndFeedforwardUseNominalModel) {
  const ControlContext ctx = ContextOf(BlueRov2HeavyActuation());
  PidParams p;
  p.kp = Vector6::Constant(1.0);
  p.restoring_compensation = true;
  p.acceleration_feedforward = true;
  model::VehicleParams nominal = BlueRov2Heavy();
  nominal.weight += 10.0;  // a nominal model that differs from any plant: the controller must use it
  const PidController c(p, ctx, nominal);
  auto s = c.CreateState();
  const Vector3 rpy(0.2, -0.1, 0.4);
  const MeasuredState x = StateAt(Vector3(1, 2, 3), rpy);
  Vector6 eta_d;
  eta_d << 1, 2, 3, rpy;  // no pose error
  Vector6 eta_ddot = Vector6::Zero();
  eta_ddot[0] = 0.3;  // desired acceleration north
  const auto ref = RefAt(eta_d, Vector6::Zero(), eta_ddot);
  const Vector6 tau = ComputeOnce(c, s.get(), x, ref);
  const model::VehicleModel m(nominal);
  Vector6 a_B = Vector6::Zero();
  a_B.head<3>() = x.R_NB.transpose() * Vector3(0.3, 0.0, 0.0);
  const Vector6 expected = model::RestoringForce(nominal, x.R_NB) + m.M() * a_B;
  EXPECT_LT((tau - expected).norm(), 1e-9) << tau.transpose() << "\n" << expected.transpose();
}

/// nu_d_B(t) for a body rotating at constant body rate w and a smooth reference; the exact
/// derivative a_d_B of ComputeTrackingErrorB must match a central difference.
TEST(ControllerLaw, DesiredBodyAccelerationIsExactDerivative) {
  const Vector3 w(0.3, -0.2, 0.5);
  const Matrix3 R0 = math::RotationFromEuler(0.1, 0.2, 0.3);
  auto state = [&](double t) {
    MeasuredState x;
    x.R_NB = R0 * Eigen::AngleAxisd(w.norm() * t, w.normalized()).toRotationMatrix();
    x.q_NB = Quaternion(x.R_NB);
    x.rpy = math::EulerFromRotation(x.R_NB);
    x.p_N = Vector3(t, 0.5 * t * t, 0.0);
    x.nu << 0.1, 0.0, 0.0, w;
    return x;
  };
  auto ref = [](double t) {
    Vector6 eta, eta_dot, eta_ddot;
    eta << std::sin(t), std::cos(0.5 * t), 0.2 * t * t, 0.1 * std::sin(t), 0.2 * std::cos(t), 0.7 * t;
    eta_dot << std::cos(t), -0.5 * std::sin(0.5 * t), 0.4 * t, 0.1 * std::cos(t), -0.2 * std::sin(t), 0.7;
    eta_ddot << -std::sin(t), -0.25 * std::cos(0.5 * t), 0.4, -0.1 * std::sin(t), -0.2 * std::cos(t), 0.0;
    return RefAt(eta, eta_dot, eta_ddot);
  };
  const double t = 0.7, d = 1e-5;
  TrackingErrorB e0, ep, em;
  ComputeTrackingErrorB(state(t), ref(t), &e0);
  ComputeTrackingErrorB(state(t + d), ref(t + d), &ep);
  ComputeTrackingErrorB(state(t - d), ref(t - d), &em);
  const Vector6 fd = (ep.nu_d_B - em.nu_d_B) / (2.0 * d);
  EXPECT_LT((fd - e0.a_d_B).norm(), 1e-7) << fd.transpose() << "\n" << e0.a_d_B.transpose();
}

TEST(ControllerLaw, ComputedTorqueLinearizesTheNominalModel) {
  // Plugging tau into the same model's forward dynamics gives back the commanded acceleration
  // a = a_d^B + Kd e_v + Kp e exactly (the definition of feedback linearization).
  const ControlContext ctx = ContextOf(BlueRov2HeavyActuation());
  ComputedTorqueParams p;
  p.kp << 1, 2, 3, 4, 5, 6;
  p.kd << 2, 3, 4, 5, 6, 7;
  const model::VehicleParams vp = BlueRov2Heavy();
  const ComputedTorqueController c(p, ctx, vp);
  auto s = c.CreateState();
  const auto inputs = RandomInputs(21, 20, ctx.period);
  const model::VehicleModel m(vp);
  for (const auto& in : inputs) {
    const Vector6 tau = ComputeOnce(c, s.get(), in.x, in.ref);
    TrackingErrorB err;
    ComputeTrackingErrorB(in.x, in.ref, &err);
    const Vector6 a = err.a_d_B + p.kd.cwiseProduct(err.e_v) + p.kp.cwiseProduct(err.e);
    const Vector6 nu_dot = m.Acceleration(in.x.R_NB, in.x.nu, Vector6::Zero(), Vector6::Zero(), tau);
    EXPECT_LT((nu_dot - a).norm(), 1e-9 * (1.0 + a.norm()));
  }
}

TEST(ControllerLaw, TorpedoSignsAndLineOfSight) {
  const ControlContext ctx = ContextOf(Remus100Actuation());
  TorpedoAutopilotParams p;
  p.lookahead = 10.0;
  const TorpedoAutopilot c(p, ctx);
  auto s = c.CreateState();
  std::vector<double> tel;
  // Vehicle at the surface heading north at 1 m/s; the reference runs north at 1.5 m/s, 5 m
  // deeper and 10 m to the east of the vehicle (the vehicle is left of the path: e_y = -10 m).
  Vector6 nu = Vector6::Zero();
  nu[0] = 1.0;
  const MeasuredState x = StateAt(Vector3::Zero(), Vector3::Zero(), nu);
  Vector6 eta_d = Vector6::Zero(), eta_d_dot = Vector6::Zero();
  eta_d << 0.0, 10.0, 5.0, 0, 0, 0;
  eta_d_dot[0] = 1.5;
  const Vector6 tau = ComputeOnce(c, s.get(), x, RefAt(eta_d, eta_d_dot), &tel);
  EXPECT_GT(tau[0], 0.0);              // speed up
  EXPECT_LT(tel[1], 0.0);              // theta_d < 0: nose down to dive
  EXPECT_LT(tau[4], 0.0);              // pitch-down moment
  EXPECT_NEAR(tel[8], -10.0, 1e-12);   // e_cross
  EXPECT_NEAR(tel[2], std::atan(1.0), 1e-12);  // psi_d = 0 - atan(-10 / 10) = +45 deg
  EXPECT_GT(tau[5], 0.0);              // turn to starboard (towards east)
  EXPECT_NEAR(tel[0], 1.5, 1e-12);     // u_d = |p_d'| (along-track gain 0)
}

TEST(ControllerLaw, TorpedoPitchSaturationFreezesDepthIntegral) {
  const ControlContext ctx = ContextOf(Remus100Actuation());
  TorpedoAutopilotParams p;
  p.ki_z = 0.01;
  const TorpedoAutopilot c(p, ctx);
  auto s = c.CreateState();
  std::vector<double> tel;
  const MeasuredState x = StateAt(Vector3::Zero(), Vector3::Zero());
  Vector6 eta_d = Vector6::Zero();
  eta_d[2] = 50.0;  // kp_z e_z = 5 rad >> theta_max: saturated from the first sample
  for (int k = 0; k < 100; ++k) ComputeOnce(c, s.get(), x, RefAt(eta_d), &tel);
  EXPECT_DOUBLE_EQ(tel[1], -p.theta_max);
  EXPECT_EQ(tel[10], 0.0);  // int_z never wound up
}

}  // namespace
}  // namespace uvtrack::control
