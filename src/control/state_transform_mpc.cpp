// State-transform MPC guidance and the seed-001 cascade (state_transform_mpc.hpp,
// docs/controllers/state_transform_mpc.md).
#include "uvtrack/control/state_transform_mpc.hpp"

#include <algorithm>
#include <cmath>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/optim/qp_baselines.hpp"

namespace uvtrack::control {

namespace {

/// What one stage's MPC keeps between samples (all sized at CreateState).
struct StageWork {
  mpc::MpcProblemBuilder builder;
  optim::QpProblem qp;
  optim::QpWorkspace workspace;
  Eigen::VectorXd x;     ///< the last solve's output
  Eigen::VectorXd plan;  ///< the last accepted plan ΔV (what a fallback shifts)
  Eigen::VectorXd x0;    ///< start of a baseline solver: the shifted plan
  bool has_plan = false;

  StageWork(const mpc::MpcProblemBuilder& b, const optim::ActiveSetQpSolver& solver)
      : builder(b),
        qp(b.MakeProblem()),
        workspace(solver.CreateWorkspace()),
        x(Eigen::VectorXd::Zero(b.num_variables())),
        plan(Eigen::VectorXd::Zero(b.num_variables())),
        x0(Eigen::VectorXd::Zero(b.num_variables())) {}
};

struct GuidanceState final : ControllerState {
  StageWork searching, diving;
  bool started = false;
  int stage = 2;
  long sample = 0;
  Vector6 v_prev = Vector6::Zero();  ///< v(k-1) of eq. (16): the previous command
  Vector6 v_d = Vector6::Zero();
  Vector6 v_from = Vector6::Zero();  ///< the command at the start of the current sample (ramp)
  ControlStatus status = ControlStatus::kOk;
  // The last solve, for telemetry.
  optim::QpInfo info;
  double cost = 0.0;
  bool fallback = false;
  bool pitch_guard = false;

  GuidanceState(const mpc::MpcProblemBuilder& s, const optim::ActiveSetQpSolver& ss, const mpc::MpcProblemBuilder& d,
                const optim::ActiveSetQpSolver& ds)
      : searching(s, ss), diving(d, ds) {}
};

constexpr DofMask kDivingDofs{0b010101u};     // u, w, q
constexpr DofMask kSearchingDofs{0b110111u};  // u, v, w, q, r

mpc::MpcProblemBuilder BuilderOf(const mpc::MpcGuidanceParams& p, const char* key, mpc::MpcModel model) {
  if (p.model != model) {
    throw Error::ForKey(std::string(key).append(".model"),
                        std::string("must be ").append(model == mpc::MpcModel::kFiveDof ? "five_dof" : "three_dof"));
  }
  try {
    return mpc::MpcProblemBuilder(p);
  } catch (const Error& e) {
    throw Error::ForKey(e.key().empty() ? std::string(key) : std::string(key).append(".").append(e.key()), e.message());
  }
}

/// The active-set solver's settings, validated with their key under `qp.`.
const optim::QpSettings& CheckedQpSettings(const optim::QpSettings& s) {
  try {
    s.Validate();
  } catch (const Error& e) {
    throw Error::ForKey(e.key().empty() ? std::string("qp") : "qp." + e.key(), e.message());
  }
  return s;
}

/// Shifts a plan by one step (drops Δv(k|k-1), appends zero): the fallback of a failed solve.
void ShiftPlan(Eigen::VectorXd* plan, int nv) {
  const Eigen::Index n = plan->size();
  for (Eigen::Index i = 0; i + nv < n; ++i) (*plan)[i] = (*plan)[i + nv];  // in place, no temporary
  plan->tail(nv).setZero();
}

/// 1/2 x'Hx + g'x without a temporary vector (QpProblem::Cost allocates one).
double QuadraticCost(const optim::QpProblem& qp, const Eigen::VectorXd& x) {
  double c = 0.0;
  for (Eigen::Index j = 0; j < x.size(); ++j) c += (0.5 * qp.H.col(j).dot(x) + qp.g[j]) * x[j];
  return c;
}

}  // namespace

StateTransformMpcGuidance::StateTransformMpcGuidance(StateTransformMpcGuidanceParams p, double control_period)
    : p_(std::move(p)),
      searching_builder_(BuilderOf(p_.searching, "searching", mpc::MpcModel::kFiveDof)),
      diving_builder_(BuilderOf(p_.diving, "diving", mpc::MpcModel::kThreeDof)),
      searching_solver_(searching_builder_.num_variables(), 0, searching_builder_.num_inequalities(),
                        CheckedQpSettings(p_.qp)),
      diving_solver_(diving_builder_.num_variables(), 0, diving_builder_.num_inequalities(), p_.qp) {
  if (p_.diving.sample_time != p_.searching.sample_time) {
    throw Error::ForKey("diving.sample_time", "must equal searching.sample_time (one MPC sample period, Table 1)");
  }
  if (!(control_period > 0.0) || !std::isfinite(control_period)) {
    throw Error("state_transform_mpc: the control period must be > 0 s");
  }
  const double ratio = p_.searching.sample_time / control_period;
  samples_per_solve_ = static_cast<int>(std::lround(ratio));
  if (samples_per_solve_ < 1 || std::abs(ratio - samples_per_solve_) > 1e-6 * ratio) {
    throw Error::ForKey("searching.sample_time",
                        "the MPC sample time must be a positive integer multiple of the control period (" +
                            FormatNumber(control_period, 6) + " s)");
  }
  if (!(p_.transform_k > 0.0 && p_.transform_k <= 1.0)) {
    throw Error::ForKey("transform_k", "K of eq. (22) must be in (0, 1] (the paper: 0.9)");
  }
  if (p_.transform && !(p_.target_depth > 0.0 && std::isfinite(p_.target_depth))) {
    throw Error::ForKey("target_depth",
                        "the depth the diving stage descends to (NED z, m) must be > 0 with transform: true");
  }
  preview_ = {std::max(p_.searching.horizon, p_.transform ? p_.diving.horizon : 0), p_.searching.sample_time};
  names_ = {"stage", "solved", "qp_status", "qp_iterations", "qp_active", "cost", "fallback", "pitch_guard"};
}

std::unique_ptr<ControllerState> StateTransformMpcGuidance::CreateState() const {
  return std::make_unique<GuidanceState>(searching_builder_, searching_solver_, diving_builder_, diving_solver_);
}

void StateTransformMpcGuidance::Compute(const ControlInput& in, ControllerState* state, VirtualControl* out,
                                        std::span<double> telemetry) const {
  auto& st = static_cast<GuidanceState&>(*state);
  const MeasuredState& x = *in.x;
  const double depth_switch = p_.transform_k * p_.target_depth;
  if (!st.started) {
    st.started = true;
    st.v_prev = x.nu;
    st.v_prev[3] = 0.0;  // the models have no roll rate
    st.v_d = st.v_prev;
    st.stage = p_.transform && x.p_N.z() < depth_switch ? 1 : 2;
  }
  const bool solve_now = st.sample % samples_per_solve_ == 0;
  ++st.sample;
  if (solve_now) {
    // Eq. (22): the diving stage ends once the depth reaches K times the target depth (no return).
    if (st.stage == 1 && x.p_N.z() >= depth_switch) st.stage = 2;
    if (p_.previous_velocity == MpcVelocityState::kMeasured) {
      st.v_prev = x.nu;
      st.v_prev[3] = 0.0;  // the models have no roll rate
    }
    StageWork& w = st.stage == 1 ? st.diving : st.searching;
    const optim::ActiveSetQpSolver& solver = st.stage == 1 ? diving_solver_ : searching_solver_;
    const int nv = w.builder.prediction().num_velocities();
    const mpc::MpcBuildReport report = w.builder.Build(x.eta(), st.v_prev, in.preview, &w.qp);
    st.pitch_guard = report.pitch_guard_acted;
    switch (p_.solver) {
      case MpcSolver::kActiveSet:
        st.info = solver.Solve(w.qp, &w.workspace, &w.x);
        break;
      case MpcSolver::kSlsqp:
      case MpcSolver::kIpopt: {
        w.x0 = w.plan;
        if (w.has_plan) ShiftPlan(&w.x0, nv);
        if (p_.solver == MpcSolver::kSlsqp) {
          optim::SlsqpSettings s;
          s.time_limit = p_.qp.time_limit;
          st.info = optim::SolveQpWithSlsqp(w.qp, s, &w.x0, &w.x);
        } else {
          optim::IpoptSettings s;
          s.time_limit = p_.qp.time_limit;
          st.info = optim::SolveQpWithIpopt(w.qp, s, &w.x0, &w.x);
        }
        break;
      }
    }
    const bool usable =
        st.info.status == optim::QpStatus::kSolved || st.info.status == optim::QpStatus::kSolvedInaccurate;
    if (usable) {
      w.plan = w.x;
      w.has_plan = true;
      st.fallback = false;
      st.status = st.info.status == optim::QpStatus::kSolved ? ControlStatus::kOk : ControlStatus::kInaccurate;
    } else {
      // The previous plan, shifted by one sample (zero increments when there is none).
      if (w.has_plan) {
        ShiftPlan(&w.plan, nv);
      } else {
        w.plan.setZero();
      }
      st.fallback = true;
      st.status = st.info.status == optim::QpStatus::kPrimalInfeasible ? ControlStatus::kInfeasible
                                                                        : ControlStatus::kFallback;
    }
    st.cost = QuadraticCost(w.qp, w.plan) + w.builder.cost_constant();
    st.v_from = st.v_d;  // the command so far (its end value, with the ramp)
    st.v_d = w.builder.DesiredVelocity(st.v_prev, w.plan);  // eqs. (26)-(27)
    st.v_prev = st.v_d;
  }
  if (p_.desired_velocity == MpcVelocityProfile::kRamp) {
    // From v_d(k-1) at the MPC sample to v_d(k) one sample later, with its rate as v_d'.
    const double j = static_cast<double>((st.sample - 1) % samples_per_solve_);
    const double frac = j / static_cast<double>(samples_per_solve_);
    out->nu_d = st.v_from + frac * (st.v_d - st.v_from);
    out->nu_d_dot = (st.v_d - st.v_from) / p_.searching.sample_time;
  } else {
    out->nu_d = st.v_d;
    out->nu_d_dot.setZero();  // v_d is held between MPC samples
  }
  out->dnu_d_dot_dnu.setZero();
  out->nu_d_ddot_rest.setZero();
  out->commanded = st.stage == 1 ? kDivingDofs : kSearchingDofs;
  out->status = st.status;
  telemetry[0] = st.stage;
  telemetry[1] = solve_now ? 1.0 : 0.0;
  telemetry[2] = static_cast<double>(static_cast<int>(st.info.status));
  telemetry[3] = st.info.iterations;
  telemetry[4] = st.info.num_active;
  telemetry[5] = st.cost;
  telemetry[6] = st.fallback ? 1.0 : 0.0;
  telemetry[7] = st.pitch_guard ? 1.0 : 0.0;
}

std::shared_ptr<CascadeController> MakeStateTransformMpc(const StateTransformMpcParams& p, const ControlContext& ctx,
                                                       const model::VehicleParams& nominal) {
  auto outer = std::make_shared<StateTransformMpcGuidance>(p.guidance, ctx.period);
  std::shared_ptr<const SlidingModeVelocityLoop> inner;
  try {
    inner = std::make_shared<SlidingModeVelocityLoop>(p.velocity, ctx, nominal);
  } catch (const Error& e) {
    throw Error::ForKey(e.key().empty() ? std::string("velocity") : "velocity." + e.key(), e.message());
  }
  return std::make_shared<CascadeController>(std::move(outer), std::move(inner));
}

}  // namespace uvtrack::control
