// Dynamics benchmarks: the vehicle model's acceleration, the plant's state derivative, one RK4 step
// of the plant, and the actuation's per-sample command (thrust allocation).
//
//   BM_VehicleAcceleration/<vehicle>   VehicleModel::Acceleration (M^-1 (tau - C nu - D nu - g))
//   BM_AccelerationJacobians/<vehicle> VehicleModel::AccelerationJacobians, all three outputs
//                                      (d nu_dot / d nu, d tau, d attitude), as an MPC step calls it
//   BM_PlantDerivative/<actuation>     Plant::Derivative: current, actuation, dynamics, kinematics
//   BM_Rk4Step/<actuation>             sim::Rk4Step with Plant::Derivative (4 derivative evaluations)
//   BM_ActuationSetCommand/<actuation> Actuation::SetCommand (allocation + saturation for thrusters)
//   BM_RemusStep/<vehicle>             one controller sample of a REMUS 100 model: SetCommand, then
//                                      one sim::Rk4Step of the plant with its default actuation
//                                      (remus100, remus100_full: generalized force; remus100_fins:
//                                      propeller and fins, 3 actuator states), at 2.5 m/s
//
// <actuation> is `generalized_force` (6-DOF direct force, no actuator states) or `thrusters`
// (the BlueROV2 Heavy's 8 thrusters with first-order thrust dynamics: 8 extra states).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "bench_common.hpp"

namespace uvtrack::bench {
namespace {

void BM_VehicleAcceleration(benchmark::State& state, const std::string& name, bool torpedo) {
  const model::VehicleModel model(Vehicle(name).params);
  OperatingPoint op = TypicalPoint(torpedo);
  for (auto _ : state) {
    // Let the compiler see the inputs change so nothing is hoisted out of the loop.
    benchmark::DoNotOptimize(op.nu.data());
    Vector6 nu_dot = model.Acceleration(op.R_NB, op.nu, op.nu_c, op.nu_c_dot, op.tau);
    benchmark::DoNotOptimize(nu_dot.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK_CAPTURE(BM_VehicleAcceleration, remus100, std::string("remus100"), true);
BENCHMARK_CAPTURE(BM_VehicleAcceleration, remus100_full, std::string("remus100_full"), true);
BENCHMARK_CAPTURE(BM_VehicleAcceleration, remus100_prestero, std::string("remus100_prestero"), true);
BENCHMARK_CAPTURE(BM_VehicleAcceleration, bluerov2_heavy, std::string("bluerov2_heavy"), false);
BENCHMARK_CAPTURE(BM_VehicleAcceleration, jhu_rov, std::string("jhu_rov"), false);

void BM_AccelerationJacobians(benchmark::State& state, const std::string& name, bool torpedo) {
  const model::VehicleModel model(Vehicle(name).params);
  OperatingPoint op = TypicalPoint(torpedo);
  Matrix6 J_nudot_nu, J_nudot_tau;
  Eigen::Matrix<double, 6, 3> J_nudot_delta;
  for (auto _ : state) {
    benchmark::DoNotOptimize(op.nu.data());
    model.AccelerationJacobians(op.R_NB, op.nu, op.nu_c, op.nu_c_dot, op.tau, &J_nudot_nu, &J_nudot_tau,
                                &J_nudot_delta);
    benchmark::DoNotOptimize(J_nudot_nu.data());
    benchmark::DoNotOptimize(J_nudot_tau.data());
    benchmark::DoNotOptimize(J_nudot_delta.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK_CAPTURE(BM_AccelerationJacobians, remus100, std::string("remus100"), true);
BENCHMARK_CAPTURE(BM_AccelerationJacobians, remus100_full, std::string("remus100_full"), true);
BENCHMARK_CAPTURE(BM_AccelerationJacobians, remus100_prestero, std::string("remus100_prestero"), true);
BENCHMARK_CAPTURE(BM_AccelerationJacobians, bluerov2_heavy, std::string("bluerov2_heavy"), false);
BENCHMARK_CAPTURE(BM_AccelerationJacobians, jhu_rov, std::string("jhu_rov"), false);

/// The BlueROV2 Heavy plant with either actuation, in the default scenario's current, with a
/// command already held (as inside a run).
struct RovPlant {
  std::shared_ptr<sim::Plant> plant;
  std::unique_ptr<actuation::ActuationState> act_state;
  environment::EnvironmentState env_state;
  Eigen::VectorXd x;

  explicit RovPlant(bool thrusters) {
    const scenario::VehicleInfo info = Vehicle("bluerov2_heavy");
    std::shared_ptr<const actuation::Actuation> act = thrusters ? info.default_actuation : GeneralizedForce6Dof();
    plant = std::make_shared<sim::Plant>(std::make_shared<model::VehicleModel>(info.params), act,
                                         ConstantCurrentEnvironment());
    act_state = act->CreateState();
    env_state = plant->environment().CreateState(1);
    const OperatingPoint op = TypicalPoint(false);
    act->SetCommand(0.0, op.tau, op.nu, act_state.get());
    x = PlantState(*plant, Vector3(1.0, -2.0, 3.0), Vector3(0.05, -0.1, 0.8), op.nu);
  }
};

void BM_PlantDerivative(benchmark::State& state, bool thrusters) {
  RovPlant p(thrusters);
  Eigen::VectorXd xdot(p.plant->num_states());
  double t = 0.0;
  for (auto _ : state) {
    p.plant->Derivative(t, p.x, *p.act_state, p.env_state, &xdot);
    benchmark::DoNotOptimize(xdot.data());
    benchmark::ClobberMemory();
    t += 1e-3;
  }
  state.counters["states"] = static_cast<double>(p.plant->num_states());
}
BENCHMARK_CAPTURE(BM_PlantDerivative, generalized_force, false);
BENCHMARK_CAPTURE(BM_PlantDerivative, thrusters, true);

void BM_Rk4Step(benchmark::State& state, bool thrusters) {
  RovPlant p(thrusters);
  const int n = p.plant->num_states();
  Eigen::VectorXd k1(n), k2(n), k3(n), k4(n), tmp(n);
  const Eigen::VectorXd x0 = p.x;
  const sim::Plant& plant = *p.plant;
  auto f = [&](double t, const Eigen::VectorXd& xs, Eigen::VectorXd* xd) {
    plant.Derivative(t, xs, *p.act_state, p.env_state, xd);
  };
  const double h = 0.01;
  double t = 0.0;
  long steps = 0;
  for (auto _ : state) {
    sim::Rk4Step(f, t, h, &p.x, &k1, &k2, &k3, &k4, &tmp);
    benchmark::DoNotOptimize(p.x.data());
    benchmark::ClobberMemory();
    t += h;
    // Restart from the operating point now and then so the state stays in the typical regime
    // (without a controller the ROV would slowly drift and spin down).
    if (++steps == 1000) {
      p.x = x0;
      t = 0.0;
      steps = 0;
    }
  }
  state.counters["states"] = static_cast<double>(n);
}
BENCHMARK_CAPTURE(BM_Rk4Step, generalized_force, false);
BENCHMARK_CAPTURE(BM_Rk4Step, thrusters, true);

void BM_RemusStep(benchmark::State& state, const std::string& name) {
  const scenario::VehicleInfo info = Vehicle(name);
  const auto plant = std::make_shared<sim::Plant>(std::make_shared<model::VehicleModel>(info.params),
                                                  info.default_actuation, ConstantCurrentEnvironment());
  auto act_state = plant->actuation().CreateState();
  auto env_state = plant->environment().CreateState(1);
  Vector6 nu;
  nu << 2.5, 0.05, -0.03, 0.02, 0.04, 0.06;
  Vector6 tau;
  tau << 30.0, 0.0, 0.0, 0.0, 1.5, -0.8;
  const Eigen::VectorXd x0 = PlantState(*plant, Vector3(1.0, -2.0, 10.0), Vector3(0.05, -0.1, 0.8), nu);
  Eigen::VectorXd x = x0;
  const int n = plant->num_states();
  Eigen::VectorXd k1(n), k2(n), k3(n), k4(n), tmp(n);
  auto f = [&](double t, const Eigen::VectorXd& xs, Eigen::VectorXd* xd) {
    plant->Derivative(t, xs, *act_state, env_state, xd);
  };
  const double h = 0.01;
  double t = 0.0;
  long steps = 0;
  for (auto _ : state) {
    plant->actuation().SetCommand(t, tau, x.segment<6>(7), act_state.get());
    sim::Rk4Step(f, t, h, &x, &k1, &k2, &k3, &k4, &tmp);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
    t += h;
    if (++steps == 1000) {  // stay near the operating point
      x = x0;
      t = 0.0;
      steps = 0;
    }
  }
  state.counters["states"] = static_cast<double>(n);
}
BENCHMARK_CAPTURE(BM_RemusStep, remus100, std::string("remus100"));
BENCHMARK_CAPTURE(BM_RemusStep, remus100_full, std::string("remus100_full"));
BENCHMARK_CAPTURE(BM_RemusStep, remus100_fins, std::string("remus100_fins"));

void BM_ActuationSetCommand(benchmark::State& state, bool thrusters) {
  const scenario::VehicleInfo info = Vehicle("bluerov2_heavy");
  std::shared_ptr<const actuation::Actuation> act = thrusters ? info.default_actuation : GeneralizedForce6Dof();
  auto act_state = act->CreateState();
  // Alternate a feasible and a saturating command so both branches of the limiter run.
  Vector6 tau_small, tau_large;
  tau_small << 20.0, -10.0, 15.0, 0.5, -0.4, 1.2;
  tau_large << 150.0, 90.0, -140.0, 8.0, 6.0, -12.0;
  bool flip = false;
  for (auto _ : state) {
    act->SetCommand(0.0, flip ? tau_large : tau_small, Vector6::Zero(), act_state.get());
    benchmark::DoNotOptimize(act_state.get());
    benchmark::ClobberMemory();
    flip = !flip;
  }
}
BENCHMARK_CAPTURE(BM_ActuationSetCommand, generalized_force, false);
BENCHMARK_CAPTURE(BM_ActuationSetCommand, thrusters, true);

}  // namespace
}  // namespace uvtrack::bench
