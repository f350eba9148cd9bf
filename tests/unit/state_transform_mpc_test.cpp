// The seed-001 controller state_transform_mpc (control/state_transform_mpc.hpp,
// docs/controllers/state_transform_mpc.md §8): the stage switch of eq. (22), a command without
// jumps beyond the increment box, the fallback of a failed solve, the packaged solvers on the same
// problems, and parameter errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "uvtrack/common/error.hpp"
#include "uvtrack/control/registry.hpp"
#include "uvtrack/control/state_transform_mpc.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::control {
namespace {

std::string Scenario(const std::string& controllers, double duration = 40.0) {
  return R"(
name: stmpc_test
vehicle: remus100_prestero
locked_dofs: [roll]
actuation: {type: generalized_force, dofs: [surge, sway, heave, pitch, yaw]}
reference:
  attitude: from_velocity
  trajectory: {type: straight_line, start: [0, 0, 0], velocity: [1.5, 0.2, 0.2]}
initial_state: {position: [0.5, 0, 0]}
controllers:
)" + controllers + "simulation: {dt: 0.01, control_period: 0.02, duration: " + std::to_string(duration) + "}\n";
}

sim::RunResult RunFirst(const std::string& text) {
  const scenario::Scenario s = scenario::Scenario::FromText(text, "stmpc_test.yaml", ".");
  const scenario::RunSetup r = s.Build(0);
  return r.simulator->Run(r.initial_state, r.seed);
}

const std::vector<double>& Col(const sim::RunResult& r, const std::string& name) { return r.log.column(name); }

TEST(StateTransformMpc, DivesIn3DofAndSwitchesOnceAtKTimesTheTargetDepth) {
  const sim::RunResult r = RunFirst(Scenario("  - {name: p, type: state_transform_mpc, target_depth: 5}\n"));
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd);
  const auto& stage = Col(r, "tel.outer.stage");
  const auto& solved = Col(r, "tel.outer.solved");
  const auto& z = Col(r, "z");
  const auto& v_d = Col(r, "tel.nu_d.v");
  const auto& r_d = Col(r, "tel.nu_d.r");
  std::size_t first2 = stage.size();
  for (std::size_t k = 0; k < stage.size(); ++k) {
    if (stage[k] == 2.0) {
      first2 = k;
      break;
    }
    // Diving: the 3-DOF MPC commands no sway or yaw rate.
    EXPECT_EQ(v_d[k], 0.0) << k;
    EXPECT_EQ(r_d[k], 0.0) << k;
  }
  ASSERT_LT(first2, stage.size()) << "never reached the searching stage";
  EXPECT_EQ(solved[first2], 1.0);  // the stage is decided at an MPC sample
  EXPECT_GE(z[first2], 0.9 * 5.0);
  // The previous MPC sample (5 control samples earlier) was still above K * target depth.
  ASSERT_GE(first2, 5u);
  EXPECT_LT(z[first2 - 5], 0.9 * 5.0);
  // One-way: the searching stage stays.
  for (std::size_t k = first2; k < stage.size(); ++k) ASSERT_EQ(stage[k], 2.0) << k;
  // And it then commands sway and yaw to follow the line's sideways motion.
  EXPECT_GT(*std::max_element(v_d.begin() + static_cast<long>(first2), v_d.end()), 0.05);
}

TEST(StateTransformMpc, TheCommandNeverJumpsByMoreThanTheIncrementBox) {
  // Eqs. (26)-(27) with U = +-0.8 per MPC sample, also across the stage switch.
  const sim::RunResult r = RunFirst(Scenario("  - {name: p, type: state_transform_mpc, target_depth: 5}\n"));
  for (const char* dof : {"u", "v", "w", "q", "r"}) {
    const auto& c = Col(r, std::string("tel.nu_d.") + dof);
    for (std::size_t k = 1; k < c.size(); ++k) ASSERT_LE(std::abs(c[k] - c[k - 1]), 0.8 + 1e-12) << dof << " " << k;
  }
  // The plan is re-solved every T = 0.1 s = 5 control samples and held in between.
  const auto& solved = Col(r, "tel.outer.solved");
  for (std::size_t k = 0; k < solved.size(); ++k) ASSERT_EQ(solved[k], k % 5 == 0 ? 1.0 : 0.0) << k;
}

TEST(StateTransformMpc, AnInfeasibleQpFallsBackToTheShiftedPlanWithoutThrowing) {
  // x limited to 3 m while the line runs on: once the prediction cannot stay inside, the QP is
  // infeasible; the controller keeps running on the previous plan and says so.
  const sim::RunResult r = RunFirst(
      Scenario("  - {name: p, type: state_transform_mpc, transform: false,\n"
               "     searching: {pose_max: [3, 200, 200, .inf, 6.3, 6.3]}}\n",
               10.0));
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd);
  const auto& status = Col(r, "control_status");
  const auto& qp_status = Col(r, "tel.outer.qp_status");
  const auto& fallback = Col(r, "tel.outer.fallback");
  bool saw_infeasible = false;
  for (std::size_t k = 0; k < status.size(); ++k) {
    if (qp_status[k] == static_cast<double>(static_cast<int>(optim::QpStatus::kPrimalInfeasible))) {
      saw_infeasible = true;
      EXPECT_EQ(status[k], static_cast<double>(static_cast<int>(ControlStatus::kInfeasible))) << k;
      EXPECT_EQ(fallback[k], 1.0) << k;
    }
  }
  EXPECT_TRUE(saw_infeasible);
  EXPECT_EQ(status[0], 0.0);  // feasible at the start
}

TEST(StateTransformMpc, PackagedSolversOnTheSameProblems) {
  // The first sample's QP is the same for every solver (same state, same reference). Ipopt finds
  // the active-set solution (and so the same command over the whole run); SLSQP, on this
  // ill-conditioned QP (Q_x = 1e5, Q_u = 1e-4), stops "roundoff limited" at a worse point: its
  // cost is never below the active-set optimum.
  const std::string base = "  - {name: p, type: state_transform_mpc, transform: false, solver: ";
  const sim::RunResult a = RunFirst(Scenario(base + "active_set}\n", 3.0));
  const sim::RunResult i = RunFirst(Scenario(base + "ipopt}\n", 3.0));
  const sim::RunResult s = RunFirst(Scenario(base + "slsqp}\n", 3.0));
  ASSERT_EQ(i.status, sim::RunStatus::kReachedEnd);
  ASSERT_EQ(s.status, sim::RunStatus::kReachedEnd);
  const double cost_a = Col(a, "tel.outer.cost")[0];
  EXPECT_NEAR(Col(i, "tel.outer.cost")[0], cost_a, 1e-6 * cost_a);
  EXPECT_GE(Col(s, "tel.outer.cost")[0], cost_a * (1.0 - 1e-9));
  double max_diff = 0.0;
  for (const char* dof : {"u", "v", "w", "q", "r"}) {
    const auto& ca = Col(a, std::string("tel.nu_d.") + dof);
    const auto& ci = Col(i, std::string("tel.nu_d.") + dof);
    for (std::size_t k = 0; k < ca.size(); ++k) max_diff = std::max(max_diff, std::abs(ca[k] - ci[k]));
  }
  EXPECT_LT(max_diff, 1e-3);
  // Neither baseline needed the fallback.
  for (const sim::RunResult* r : {&i, &s}) {
    const auto& fb = Col(*r, "tel.outer.fallback");
    EXPECT_EQ(*std::max_element(fb.begin(), fb.end()), 0.0);
  }
}

TEST(StateTransformMpc, RampedCommandInterpolatesAndFeedsItsRateToTheVelocityLoop) {
  // desired_velocity: ramp (decision 4): between MPC samples v_d runs linearly from v_d(k-1) to
  // v_d(k), reached one sample later, and v_d' = dv*(k)/T goes to the velocity loop's M v_d' term.
  const std::string ramp = "  - {name: p, type: state_transform_mpc, transform: false, desired_velocity: ramp}\n";
  const std::string hold = "  - {name: p, type: state_transform_mpc, transform: false}\n";
  const sim::RunResult r = RunFirst(Scenario(ramp, 10.0));
  const sim::RunResult h = RunFirst(Scenario(hold, 10.0));
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd);
  for (const char* dof : {"u", "v", "w", "q", "r"}) {
    const auto& c = Col(r, std::string("tel.nu_d.") + dof);
    for (std::size_t k0 = 0; k0 + 5 < c.size(); k0 += 5) {
      for (std::size_t j = 1; j < 5; ++j) {
        ASSERT_NEAR(c[k0 + j], c[k0] + (static_cast<double>(j) / 5.0) * (c[k0 + 5] - c[k0]), 1e-12) << dof << " " << k0;
      }
    }
  }
  // With the feed-forward the vehicle follows the command closely; held, it lags.
  for (const char* dof : {"surge", "heave"}) {
    const double er = *std::max_element(Col(r, std::string("tel.inner.ev.") + dof).begin(),
                                        Col(r, std::string("tel.inner.ev.") + dof).end(),
                                        [](double a, double b) { return std::abs(a) < std::abs(b); });
    const double eh = *std::max_element(Col(h, std::string("tel.inner.ev.") + dof).begin(),
                                        Col(h, std::string("tel.inner.ev.") + dof).end(),
                                        [](double a, double b) { return std::abs(a) < std::abs(b); });
    EXPECT_LT(std::abs(er), 0.5 * std::abs(eh)) << dof;
  }
}

TEST(StateTransformMpc, MeasuredPreviousVelocityKeepsTheCommandWithinOneIncrementOfTheVelocity) {
  // previous_velocity: measured (decision 3): v(k-1) of eq. (16) is the measured velocity, so
  // v_d(k) = nu(k) + dv*(k|k) lies within the increment box of the measured velocity.
  const sim::RunResult r = RunFirst(Scenario(
      "  - {name: p, type: state_transform_mpc, transform: false, previous_velocity: measured}\n", 10.0));
  ASSERT_EQ(r.status, sim::RunStatus::kReachedEnd);
  const auto& solved = Col(r, "tel.outer.solved");
  double largest = 0.0;
  for (const char* dof : {"u", "v", "w", "q", "r"}) {
    const auto& c = Col(r, std::string("tel.nu_d.") + dof);
    const auto& nu = Col(r, dof);
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (solved[k] != 1.0) continue;
      ASSERT_LE(std::abs(c[k] - nu[k]), 0.8 + 1e-12) << dof << " " << k;
      largest = std::max(largest, std::abs(c[k] - nu[k]));
    }
  }
  EXPECT_GT(largest, 0.1);  // the increments are used, not zero
}

TEST(StateTransformMpc, InvalidParametersNameTheirKey) {
  const auto message = [](const std::string& controller) {
    try {
      (void)scenario::Scenario::FromText(Scenario(controller), "stmpc_test.yaml", ".");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string m = message("  - {name: p, type: state_transform_mpc}\n");
  EXPECT_NE(m.find("controllers[0].target_depth"), std::string::npos) << m;
  m = message("  - {name: p, type: state_transform_mpc, transform: false, searching: {sample_time: 0.03}}\n");
  EXPECT_NE(m.find("controllers[0].diving.sample_time"), std::string::npos) << m;
  m = message("  - {name: p, type: state_transform_mpc, transform: false, searching: {sample_time: 0.03},\n"
              "     diving: {sample_time: 0.03}}\n");
  EXPECT_NE(m.find("controllers[0].searching.sample_time"), std::string::npos) << m;
  EXPECT_NE(m.find("integer multiple of the control period"), std::string::npos) << m;
  m = message("  - {name: p, type: state_transform_mpc, target_depth: 5, searching: {horizon: 0}}\n");
  EXPECT_NE(m.find("controllers[0].searching.horizon"), std::string::npos) << m;
  m = message("  - {name: p, type: state_transform_mpc, target_depth: 5, velocity: {r: [0.05, 0.05, 0.05, 0.05, 1.5, 0.05]}}\n");
  EXPECT_NE(m.find("controllers[0].velocity"), std::string::npos) << m;
  EXPECT_NE(m.find("r.pitch"), std::string::npos) << m;
  m = message("  - {name: p, type: state_transform_mpc, target_depth: 5, qp: {max_iterations: 0}}\n");
  EXPECT_NE(m.find("controllers[0].qp.max_iterations"), std::string::npos) << m;
  m = message("  - {name: p, type: state_transform_mpc, target_depth: 5, desired_velocity: linear}\n");
  EXPECT_NE(m.find("controllers[0].desired_velocity"), std::string::npos) << m;
  EXPECT_NE(m.find("ramp"), std::string::npos) << m;  // lists the valid names
  m = message("  - {name: p, type: state_transform_mpc, target_depth: 5, previous_velocity: estimated}\n");
  EXPECT_NE(m.find("controllers[0].previous_velocity"), std::string::npos) << m;
}

}  // namespace
}  // namespace uvtrack::control
