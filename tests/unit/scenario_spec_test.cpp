// The typed scenario: ScenarioSpec, Scenario::FromSpec, per-run Realize, VectorArchive, and the
// open-loop controller in a scenario.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "uvtrack/common/error.hpp"
#include "uvtrack/control/open_loop.hpp"
#include "uvtrack/actuation/thrusters.hpp"
#include "uvtrack/control/pid.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/scenario/vector_archive.hpp"

namespace uvtrack::scenario {
namespace {

const char* kPerturbed = R"(
name: perturbed
vehicle: bluerov2_heavy
perturbation: {fraction: 0.2, parameters: [added_mass, damping.linear, mass]}
reference:
  trajectory: {type: constant, position: [1, 0, 2]}
controllers:
  - {name: pid, type: pid, kp: [60, 60, 60, 20, 20, 20], kd: [80, 80, 80, 8, 8, 8]}
  - {name: ct, type: computed_torque, kp: [1, 1, 1, 4, 4, 4], kd: [2, 2, 2, 4, 4, 4]}
simulation: {dt: 0.01, duration: 2}
seed: 7
)";

Scenario Perturbed() { return Scenario::FromText(kPerturbed, "perturbed.yaml", "."); }

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioSpec, RealizeDrawsOnePlantPerSeedWithoutReparsing) {
  const Scenario s = Perturbed();
  std::set<double> added_mass_surge, mass;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const RunSetup r = s.Realize(0, seed);
    EXPECT_EQ(r.seed, seed);
    const model::VehicleParams& p = r.simulator->plant().vehicle().params();
    added_mass_surge.insert(p.M_A(0, 0));
    mass.insert(p.mass);
    ASSERT_EQ(r.perturbation_factors.size(), 13u);  // 6 added mass + 6 damping + mass
  }
  EXPECT_EQ(added_mass_surge.size(), 100u);
  EXPECT_EQ(mass.size(), 100u);
  // The same seed gives the same plant, for every controller of the scenario.
  const RunSetup a = s.Realize(0, 42), b = s.Realize(1, 42);
  EXPECT_EQ(a.simulator->plant().vehicle().M(), b.simulator->plant().vehicle().M());
  EXPECT_EQ(a.perturbation_factors, b.perturbation_factors);
  // Build() is the realisation of the scenario's own seed.
  EXPECT_EQ(s.Build(0).simulator->plant().vehicle().M(), s.Realize(0, 7).simulator->plant().vehicle().M());
  EXPECT_EQ(s.Build(0).simulator->plant().vehicle().M(), s.plant_params().M_A + s.Build(0).simulator->plant().vehicle().M_RB());
  // The free function realises every controller.
  EXPECT_EQ(Realize(s.spec(), 42).size(), 2u);
  EXPECT_EQ(Realize(s.spec(), 42)[1].simulator->plant().vehicle().M(), a.simulator->plant().vehicle().M());
}

TEST(ScenarioSpec, FixedPerturbationSeedGivesOnePlantForEveryRunSeed) {
  ScenarioSpec spec = Perturbed().spec();
  spec.perturbation->seed = 5;
  const Scenario s = Scenario::FromSpec(spec);
  const Matrix6 M = s.Realize(0, 1).simulator->plant().vehicle().M();
  for (std::uint64_t seed = 2; seed < 10; ++seed) EXPECT_EQ(s.Realize(0, seed).simulator->plant().vehicle().M(), M);
}

TEST(ScenarioSpec, UnchangedSpecRebuildsTheSameScenario) {
  const Scenario s = Perturbed();
  const Scenario t = Scenario::FromSpec(s.spec());
  EXPECT_EQ(t.ResolvedYaml(), s.ResolvedYaml());
  EXPECT_EQ(t.plant_params().M_A, s.plant_params().M_A);
  const sim::RunResult a = s.Build(1).simulator->Run(s.Build(1).initial_state, 7);
  const sim::RunResult b = t.Build(1).simulator->Run(t.Build(1).initial_state, 7);
  ASSERT_EQ(a.log.rows(), b.log.rows());
  ASSERT_EQ(a.log.names(), b.log.names());
  for (int c = 0; c < a.log.num_columns(); ++c) {
    if (a.log.deterministic(c)) {
      ASSERT_EQ(a.log.column(c), b.log.column(c)) << a.log.names()[c];
    }
  }
}

TEST(ScenarioSpec, EditedSpecIsValidatedWithLocatedMessages) {
  ScenarioSpec spec = Perturbed().spec();
  spec.simulation.dt = -1.0;
  EXPECT_NE(Message([&] { (void)Scenario::FromSpec(spec); }).find("perturbed.yaml"), std::string::npos);
  EXPECT_NE(Message([&] { (void)Scenario::FromSpec(spec); }).find("simulation.dt: the plant step dt must be > 0"),
            std::string::npos);
  spec = Perturbed().spec();
  std::get<control::PidParams>(spec.controllers[0].spec).kp[2] = -1.0;
  const std::string m = Message([&] { (void)Scenario::FromSpec(spec); });
  EXPECT_NE(m.find("perturbed.yaml:"), std::string::npos) << m;
  EXPECT_NE(m.find("controllers[0]"), std::string::npos) << m;
  spec = Perturbed().spec();
  spec.perturbation->fraction = 1.5;
  EXPECT_NE(Message([&] { (void)Scenario::FromSpec(spec); }).find("perturbation.fraction: must be in [0, 1)"),
            std::string::npos);
  spec = Perturbed().spec();
  spec.controllers[1].name = "pid";
  EXPECT_NE(Message([&] { (void)Scenario::FromSpec(spec); }).find("controller name 'pid' is used twice"),
            std::string::npos);
}

TEST(ScenarioSpec, EditedGainsReachTheControllerAndTheResolvedYaml) {
  ScenarioSpec spec = Perturbed().spec();
  std::get<control::PidParams>(spec.controllers[0].spec).kp[0] = 123.5;
  const Scenario s = Scenario::FromSpec(spec);
  const auto& pid = dynamic_cast<const control::PidController&>(s.Build(0).simulator->controller());
  EXPECT_EQ(pid.params().kp[0], 123.5);
  EXPECT_NE(s.ResolvedYaml().find("kp: [123.5, 60, 60, 20, 20, 20]"), std::string::npos) << s.ResolvedYaml();
  // The resolved YAML of the edited spec loads back to the same spec values.
  const Scenario back = Scenario::FromText(s.ResolvedYaml(), "resolved.yaml", ".");
  EXPECT_EQ(std::get<control::PidParams>(back.spec().controllers[0].spec).kp[0], 123.5);
}

TEST(VectorArchive, NamesFollowTheScenarioKeyPaths) {
  const ScenarioSpec spec = Perturbed().spec();
  const std::vector<std::string> names = VectorArchive::Names(spec);
  for (const char* n : {"controllers[0].kp[0]", "controllers[0].kp[5]", "controllers[0].integral_limit[2]",
                        "controllers[1].kd[3]", "simulation.dt", "simulation.duration", "initial_state.position[2]",
                        "initial_state.velocity[5]", "perturbation.fraction", "metrics.settling_band"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
  // Not continuous: booleans, strings, integers, enums.
  for (const char* n : {"controllers[0].name", "controllers[0].conditional_integration", "seed"}) {
    EXPECT_EQ(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
}

TEST(VectorArchive, GetSetRoundTripAndBounds) {
  ScenarioSpec spec = Perturbed().spec();
  const VectorArchive va(spec, {{"controllers[0].kp", 0.0, 500.0}, {"perturbation.fraction", 0.0, 0.5}});
  ASSERT_EQ(va.size(), 7);
  EXPECT_EQ(va.names()[0], "controllers[0].kp[0]");
  EXPECT_EQ(va.names()[6], "perturbation.fraction");
  Eigen::VectorXd x = va.Get(spec);
  EXPECT_EQ(x[2], 60.0);
  EXPECT_EQ(x[6], 0.2);
  x[2] = 70.0;
  x[6] = 0.9;
  va.Set(x, &spec);
  EXPECT_EQ(std::get<control::PidParams>(spec.controllers[0].spec).kp[2], 70.0);
  EXPECT_EQ(spec.perturbation->fraction, 0.9);
  EXPECT_EQ(va.Clamp(x)[6], 0.5);
  EXPECT_EQ(va.upper()[0], 500.0);
  x[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(Message([&] { va.Set(x, &spec); }).find("controllers[0].kp[0]: value must be finite"), std::string::npos);
  EXPECT_NE(Message([&] { va.Set(Eigen::VectorXd::Zero(3), &spec); }).find("expected 7 values"), std::string::npos);
}

TEST(VectorArchive, UnknownOrRepeatedFieldsAreErrors) {
  const ScenarioSpec spec = Perturbed().spec();
  const std::string m = Message([&] { VectorArchive va(spec, {{"controllers[0].kq"}}); });
  EXPECT_NE(m.find("controllers[0].kq: VectorArchive: no numeric field of this name"), std::string::npos) << m;
  EXPECT_NE(m.find("controllers[0].kp[0]"), std::string::npos) << m;  // the hint
  EXPECT_NE(Message([&] { VectorArchive va(spec, {{"controllers[0].kp"}, {"controllers[0].kp[1]"}}); })
                .find("selected twice"),
            std::string::npos);
  EXPECT_NE(Message([&] { VectorArchive va(spec, {{"simulation.dt", 1.0, 0.0}}); }).find("lower <= upper"),
            std::string::npos);
  // A prefix selects only whole members: "controllers[0].k" is not "controllers[0].kp".
  EXPECT_NE(Message([&] { VectorArchive va(spec, {{"controllers[0].k"}}); }).find("no numeric field"),
            std::string::npos);
}

TEST(ScenarioSpec, EnvironmentActuationAndReferenceAreEditableValues) {
  ScenarioSpec spec = Perturbed().spec();
  // The environment, the actuation and the reference are the registries' typed specs.
  ASSERT_TRUE(std::holds_alternative<environment::NoCurrentParams>(spec.environment.current));
  ASSERT_TRUE(std::holds_alternative<actuation::ThrusterParams>(spec.actuation));  // the vehicle's own
  ASSERT_TRUE(spec.reference.trajectory.has_value());
  spec.environment.current = environment::ConstantCurrentParams{.velocity = Vector3(0.25, -0.1, 0.0)};
  environment::DisturbanceTerm term;
  term.dof = Dof::kYaw;
  term.constant = 0.5;
  spec.environment.disturbances.push_back(DisturbanceEntry{term});
  std::get<reference::ConstantParams>(*spec.reference.trajectory).position = Vector3(2.0, 0.0, 2.0);
  std::get<actuation::ThrusterParams>(spec.actuation).thrusters[0].f_max *= 0.5;
  const Scenario s = Scenario::FromSpec(spec);
  environment::EnvironmentState env = s.plant().environment().CreateState(1);
  EXPECT_EQ(s.plant().environment().current().VelocityN(0.0, env), Vector3(0.25, -0.1, 0.0));
  ASSERT_EQ(s.plant().environment().disturbances().size(), 1u);
  reference::ReferenceSample sample;
  s.reference().Sample(0.0, s.reference().CreateState(), &sample);
  EXPECT_EQ(Vector3(sample.eta.head<3>()), Vector3(2.0, 0.0, 2.0));
  const auto& thrusters = dynamic_cast<const actuation::ThrusterActuation&>(s.plant().actuation());
  EXPECT_EQ(thrusters.params().thrusters[0].f_max, std::get<actuation::ThrusterParams>(spec.actuation).thrusters[0].f_max);
  // The resolved YAML is written from the edited values and loads back to them.
  const Scenario back = Scenario::FromText(s.ResolvedYaml(), "resolved.yaml", ".");
  EXPECT_EQ(std::get<environment::ConstantCurrentParams>(back.spec().environment.current).velocity,
            Vector3(0.25, -0.1, 0.0));
  ASSERT_EQ(back.spec().environment.disturbances.size(), 1u);
  EXPECT_EQ(std::get<environment::DisturbanceTerm>(back.spec().environment.disturbances[0].spec).constant, 0.5);
  EXPECT_EQ(std::get<reference::ConstantParams>(*back.spec().reference.trajectory).position,
            Vector3(2.0, 0.0, 2.0));
  EXPECT_EQ(std::get<actuation::ThrusterParams>(back.spec().actuation).thrusters[0].f_max,
            std::get<actuation::ThrusterParams>(spec.actuation).thrusters[0].f_max);
  EXPECT_EQ(back.ResolvedYaml(), s.ResolvedYaml());
}

TEST(ScenarioSpec, EditedComponentSpecsAreValidatedAtTheirKeys) {
  ScenarioSpec spec = Perturbed().spec();
  spec.environment.current =
      environment::ConstantCurrentParams{.velocity = Vector3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0)};
  std::string m = Message([&] { (void)Scenario::FromSpec(spec); });
  EXPECT_NE(m.find("perturbed.yaml"), std::string::npos) << m;
  EXPECT_NE(m.find("environment.current.velocity: the current velocity must be finite"), std::string::npos) << m;
  spec = Perturbed().spec();
  std::get<actuation::ThrusterParams>(spec.actuation).time_constant = -1.0;
  std::get<actuation::ThrusterParams>(spec.actuation).dynamics = actuation::ThrusterParams::Dynamics::kFirstOrder;
  m = Message([&] { (void)Scenario::FromSpec(spec); });
  EXPECT_NE(m.find("actuation.time_constant"), std::string::npos) << m;
  spec = Perturbed().spec();
  std::get<reference::ConstantParams>(*spec.reference.trajectory).position[1] =
      std::numeric_limits<double>::infinity();
  m = Message([&] { (void)Scenario::FromSpec(spec); });
  EXPECT_NE(m.find("reference.trajectory.position"), std::string::npos) << m;
}

TEST(ScenarioSpec, ControlPeriodOfALoadedSpecCanChangeWithARateLimitedActuation) {
  // The actuation is built from its spec for the spec's control period, so a rate-limited
  // generalized force (its slew is held per controller sample) follows an edited period.
  const Scenario s = Scenario::FromText(R"(
name: rate_limited
vehicle: bluerov2_heavy
actuation: {type: generalized_force, rate_limits: {surge: 10}}
reference:
  trajectory: {type: constant, position: [1, 0, 0]}
controllers:
  - {name: pid, type: pid, kp: [60, 60, 60, 20, 20, 20], kd: [80, 80, 80, 8, 8, 8]}
simulation: {dt: 0.01, duration: 1}
)",
                                        "rate_limited.yaml", ".");
  ScenarioSpec spec = s.spec();
  spec.simulation.control_period = 0.05;
  spec.simulation.log_period = 0.05;
  const Scenario t = Scenario::FromSpec(spec);
  const RunSetup r = t.Build(0);
  const sim::RunResult out = r.simulator->Run(r.initial_state, 1);
  ASSERT_GT(out.log.rows(), 2);
  // The applied surge force rises by at most rate * period per sample.
  const auto& names = out.log.names();
  const auto it = std::find(names.begin(), names.end(), "tau.X");
  ASSERT_NE(it, names.end());
  const auto col = out.log.column(static_cast<int>(it - names.begin()));
  EXPECT_NEAR(col[1] - col[0], 10.0 * 0.05, 1e-9);
}

TEST(VectorArchive, ComponentSpecsContributeTheirFields) {
  const ScenarioSpec spec = Perturbed().spec();
  const std::vector<std::string> names = VectorArchive::Names(spec);
  for (const char* n : {"reference.trajectory.position[0]", "reference.fixed_attitude[2]",
                        "actuation.thrusters[0].position[1]", "actuation.thrusters[7].max", "actuation.time_constant"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
  // A current's fields, varied without text: the run sees the new value.
  ScenarioSpec with_current = spec;
  with_current.environment.current = environment::ConstantCurrentParams{};
  const VectorArchive va(with_current, {{"environment.current.velocity[1]"}});
  ASSERT_EQ(va.size(), 1);
  va.Set(Eigen::VectorXd::Constant(1, 0.4), &with_current);
  const Scenario s = Scenario::FromSpec(with_current);
  environment::EnvironmentState env = s.plant().environment().CreateState(1);
  EXPECT_EQ(s.plant().environment().current().VelocityN(3.0, env), Vector3(0.0, 0.4, 0.0));
  // Maps by key and ranges as [min, max].
  ScenarioSpec gf = spec;
  actuation::GeneralizedForceSpec g;
  g.limits["surge"] = Range{-20.0, 30.0};
  gf.actuation = g;
  const std::vector<std::string> gnames = VectorArchive::Names(gf);
  EXPECT_NE(std::find(gnames.begin(), gnames.end(), "actuation.limits.surge[1]"), gnames.end());
  EXPECT_EQ(VectorArchive(gf, {{"actuation.limits.surge"}}).Get(gf), Eigen::Vector2d(-20.0, 30.0));
}

TEST(ScenarioSpec, ControlContextCarriesTheActuationConstraints) {
  const Scenario s = Perturbed();
  const control::ControlContext ctx = s.Build(0).simulator->context();
  ASSERT_NE(ctx.constraints, nullptr);
  const actuation::ActuationConstraints& c = s.plant().actuation().constraints();
  EXPECT_EQ(ctx.constraints.get(), &c);  // shares the actuation's own set
  EXPECT_EQ(ctx.constraints->num_inputs(), 8);  // the BlueROV2 Heavy's eight thrusters
}

// ---- the open-loop controller ----

TEST(OpenLoop, ScheduleShapesAndWindows) {
  control::OpenLoopParams p;
  control::ForceTerm step;
  step.dof = Dof::kSurge;
  step.value = 10.0;
  step.t_start = 1.0;
  step.t_end = 3.0;
  control::ForceTerm ramp;
  ramp.dof = Dof::kYaw;
  ramp.shape = control::ForceShape::kRamp;
  ramp.value = -4.0;
  ramp.ramp_time = 2.0;
  control::ForceTerm sine;
  sine.dof = Dof::kSurge;
  sine.shape = control::ForceShape::kSine;
  sine.value = 2.0;
  sine.omega = 0.5;
  sine.phase = 0.25;
  p.terms = {step, ramp, sine};
  const control::OpenLoopController c(p, control::ControlContext{});
  EXPECT_EQ(c.Force(0.5)[0], 2.0 * std::sin(0.5 * 0.5 + 0.25));
  EXPECT_EQ(c.Force(2.0)[0], 10.0 + 2.0 * std::sin(0.5 * 2.0 + 0.25));
  EXPECT_EQ(c.Force(3.0)[0], 2.0 * std::sin(0.5 * 3.0 + 0.25));  // t_end is exclusive
  EXPECT_EQ(c.Force(1.0)[5], -2.0);
  EXPECT_EQ(c.Force(5.0)[5], -4.0);  // ramp and hold
  for (int i : {1, 2, 3, 4}) EXPECT_EQ(c.Force(2.0)[i], 0.0);
}

TEST(OpenLoop, InvalidTermsNameTheirKey) {
  control::ControlContext ctx;
  ctx.actuated = DofMask{0b110001u};
  control::OpenLoopParams p;
  p.terms.resize(2);
  p.terms[1].dof = Dof::kSway;
  try {
    control::OpenLoopController c(p, ctx);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "terms[1].dof");
    EXPECT_NE(e.message().find("not actuated"), std::string::npos);
  }
  p.terms[1].dof = Dof::kYaw;
  p.terms[1].shape = control::ForceShape::kRamp;
  try {
    control::OpenLoopController c(p, ctx);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "terms[1].ramp_time");
  }
  p.terms[1].ramp_time = 1.0;
  p.terms[1].t_end = -1.0;
  EXPECT_NE(Message([&] { control::OpenLoopController c(p, ctx); }).find("terms[1].t_end"), std::string::npos);
}

TEST(OpenLoop, NoControlScenarioRunsWithZeroCommandedForce) {
  const Scenario s = Scenario::FromText(R"(
name: drift
vehicle: bluerov2_heavy
environment: {current: {type: constant, velocity: [0.2, 0, 0]}}
reference:
  trajectory: {type: constant, position: [0, 0, 2]}
controllers:
  - {name: none, type: open_loop}
  - name: push
    type: open_loop
    terms: [{dof: heave, value: 5, t_start: 0.5}]
simulation: {dt: 0.01, duration: 2}
)",
                                        "drift.yaml", ".");
  const RunSetup r = s.Build(0);
  const sim::RunResult res = r.simulator->Run(r.initial_state, r.seed);
  ASSERT_EQ(res.status, sim::RunStatus::kReachedEnd);
  const std::vector<double>& z = res.log.column("tau_cmd.Z");
  ASSERT_FALSE(z.empty());
  for (double v : z) ASSERT_EQ(v, 0.0);
  const RunSetup r2 = s.Build(1);
  const sim::RunResult res2 = r2.simulator->Run(r2.initial_state, r2.seed);
  const std::vector<double>& z2 = res2.log.column("tau_cmd.Z");
  const std::vector<double>& t = res2.log.column("t");
  for (std::size_t k = 0; k < z2.size(); ++k) ASSERT_EQ(z2[k], t[k] >= 0.5 ? 5.0 : 0.0) << "row " << k;
  // A term on an unactuated DOF is located at its key in the file.
  const std::string m = Message([&] {
    (void)Scenario::FromText(R"(
name: bad
vehicle: remus100
reference:
  trajectory: {type: constant, position: [0, 0, 2]}
controllers:
  - name: push
    type: open_loop
    terms: [{dof: sway, value: 5}]
simulation: {dt: 0.01, duration: 2}
)",
                             "bad.yaml", ".");
  });
  EXPECT_NE(m.find("bad.yaml:"), std::string::npos) << m;
  EXPECT_NE(m.find("controllers[0].terms[0].dof: DOF sway is not actuated"), std::string::npos) << m;
}

TEST(ControllerAliases, OldTagsLoadAndResolveToTheNewNames) {
  const Scenario s = Scenario::FromText(R"(
name: alias
vehicle: seed3_auv
reference:
  trajectory: {type: helix, radius: 100, omega: 0.01, vertical_rate: 0.1}
  attitude: from_velocity
controllers:
  - {name: a, type: seed3_ntsmc}
simulation: {dt: 0.01, duration: 1}
)",
                                        "alias.yaml", ".");
  EXPECT_EQ(s.Build(0).controller_type, "ntsmc_backstepping");
  EXPECT_NE(s.ResolvedYaml().find("type: ntsmc_backstepping"), std::string::npos);
}

}  // namespace
}  // namespace uvtrack::scenario
