// Seed 001 MPC guidance: building the condensed QP at every sample (docs/controllers/state_transform_mpc.md).
//
//   BM_MpcBuild/<model>/<Np>              MpcProblemBuilder::Build: linearize at the measured
//                                         attitude, condense (Ā, B̄ of eq. 21), fill H, g, A_in,
//                                         b_in of eqs. (23)-(30) into a preallocated QpProblem
//   BM_MpcLinearizeCondense/<model>/<Np>  KinematicPrediction::Linearize + Condense alone
//
// <model> five_dof (n_v = 5) or three_dof (n_v = 3), with the paper's Tables 1-3 parameters
// (all limits finite: m_in = 2 N_p n_v + 4 N_p n_v rows) except N_p = 5, 10, 20, 40. Inputs:
// kSamples measured states a few centimetres / degrees off a 1.2 m/s descending line (attitude
// from the velocity direction), each with its N_p-sample reference preview at T = 0.1 s; the
// loop cycles through them. No QP is solved here.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "uvtrack/common/serialize.hpp"
#include "uvtrack/control/mpc/kinematic_prediction.hpp"
#include "uvtrack/control/mpc/mpc_problem.hpp"
#include "uvtrack/optim/qp_problem.hpp"
#include "uvtrack/reference/reference.hpp"
#include "uvtrack/reference/trajectories.hpp"

namespace uvtrack::bench {
namespace {

using control::mpc::MpcGuidanceParams;
using control::mpc::MpcModel;

constexpr int kSamples = 64;

struct MpcInput {
  Vector6 eta = Vector6::Zero();
  Vector6 nu_prev = Vector6::Zero();
  std::vector<reference::ReferenceSample> preview;
};

std::vector<MpcInput> Inputs(MpcModel model, int horizon, double T) {
  reference::StraightLineParams line;
  line.start = Vector3(0.0, 0.0, 2.0);
  line.velocity = model == MpcModel::kFiveDof ? Vector3(1.0, 0.6, 0.3) : Vector3(1.15, 0.0, 0.3);
  const reference::ReferenceGenerator gen(std::make_shared<reference::StraightLine>(line),
                                          reference::AttitudeMode::kFromVelocity);
  const reference::ReferenceState rs = gen.CreateState();
  std::vector<MpcInput> in(kSamples);
  for (int k = 0; k < kSamples; ++k) {
    MpcInput& s = in[static_cast<std::size_t>(k)];
    const double t = 0.5 * k, a = 0.37 * k;
    reference::ReferenceSample now;
    gen.Sample(t, rs, &now);
    s.eta = now.eta;
    s.eta.head<3>() += Vector3(0.05 * std::sin(a), 0.04 * std::cos(1.3 * a), 0.03 * std::sin(0.7 * a));
    s.eta[4] += 0.015 * std::sin(1.1 * a);
    s.eta[5] += 0.04 * std::sin(0.9 * a);
    s.nu_prev = now.nu;
    s.nu_prev[0] += 0.05 * std::cos(a);
    s.preview.resize(static_cast<std::size_t>(horizon));
    for (int l = 1; l <= horizon; ++l) gen.Sample(t + l * T, rs, &s.preview[static_cast<std::size_t>(l - 1)]);
  }
  return in;
}

MpcGuidanceParams Params(MpcModel model, int horizon) {
  MpcGuidanceParams p = model == MpcModel::kFiveDof ? MpcGuidanceParams::FiveDofPaper() : MpcGuidanceParams::ThreeDofPaper();
  p.horizon = horizon;
  return p;
}

void BM_MpcBuild(benchmark::State& state, MpcModel model, int horizon) {
  control::mpc::MpcProblemBuilder builder(Params(model, horizon));
  optim::QpProblem qp = builder.MakeProblem();
  const std::vector<MpcInput> inputs = Inputs(model, horizon, builder.params().sample_time);
  std::size_t k = 0;
  for (auto _ : state) {
    const MpcInput& s = inputs[k];
    builder.Build(s.eta, s.nu_prev, s.preview, &qp);
    benchmark::DoNotOptimize(qp.H.data());
    benchmark::DoNotOptimize(qp.A_in.data());
    benchmark::ClobberMemory();
    k = (k + 1) % inputs.size();
  }
  state.counters["n"] = builder.num_variables();
  state.counters["m_in"] = builder.num_inequalities();
}

void BM_MpcLinearizeCondense(benchmark::State& state, MpcModel model, int horizon) {
  control::mpc::KinematicPrediction pred(model, horizon, 0.1);
  const std::vector<MpcInput> inputs = Inputs(model, horizon, 0.1);
  std::size_t k = 0;
  for (auto _ : state) {
    const MpcInput& s = inputs[k];
    pred.Linearize(s.eta[4], s.eta[5]);
    pred.Condense();
    benchmark::DoNotOptimize(pred.B_bar().data());
    benchmark::ClobberMemory();
    k = (k + 1) % inputs.size();
  }
  state.counters["n"] = pred.num_inputs();
}

const bool kMpcRegistered = [] {
  for (MpcModel model : {MpcModel::kFiveDof, MpcModel::kThreeDof}) {
    for (int horizon : {5, 10, 20, 40}) {
      std::string suffix(EnumName(model));
      suffix.append("/").append(std::to_string(horizon));
      std::string build_name("BM_MpcBuild/"), condense_name("BM_MpcLinearizeCondense/");
      build_name.append(suffix);
      condense_name.append(suffix);
      benchmark::RegisterBenchmark(build_name.c_str(),
                                   [model, horizon](benchmark::State& s) { BM_MpcBuild(s, model, horizon); });
      benchmark::RegisterBenchmark(condense_name.c_str(),
                                   [model, horizon](benchmark::State& s) { BM_MpcLinearizeCondense(s, model, horizon); });
    }
  }
  return true;
}();

}  // namespace
}  // namespace uvtrack::bench
