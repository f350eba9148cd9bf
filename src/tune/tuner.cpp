// The scenario objective and Tune (docs/tuning.md).
#include "uvtrack/tune/tuner.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <thread>

#include "uvtrack/common/cancel.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/scenario/runner.hpp"

namespace uvtrack::tune {

namespace {

std::string Trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> SplitList(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    out.push_back(Trim(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

/// A finite number, the whole of `s`, or an Error naming `what`.
double ParseNumber(const std::string& s, const std::string& what) {
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) {
    throw Error(what + ": '" + s + "' is not a finite number");
  }
  return v;
}

/// Runs task(k, w) for k = 0 .. n-1 on up to `threads` threads; w < threads is the worker (0: the
/// calling thread), so a task may use per-worker scratch.
template <class F>
void ParallelFor(std::size_t n, unsigned threads, const F& task) {
  const unsigned workers = static_cast<unsigned>(std::min<std::size_t>(std::max(1u, threads), n));
  if (workers <= 1) {
    for (std::size_t k = 0; k < n; ++k) task(k, 0u);
    return;
  }
  std::atomic<std::size_t> next{0};
  auto work = [&](unsigned w) {
    for (std::size_t k = next++; k < n; k = next++) task(k, w);
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (unsigned w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0u);
  for (auto& t : pool) t.join();
}

/// Per worker, the result a realisation is simulated into: its log keeps its memory from one
/// run to the next (Simulator::RunInto), so a tuning run does not page-fault a fresh log for
/// every evaluation (that was about 45 % of the time of BM_TuneDefaultPid, benchmarks/README.md).
using Scratch = std::vector<sim::RunResult>;

/// One realisation: J_k, or why it is not feasible (*fraction: the part of the run completed).
struct Realisation {
  double value = 0.0;
  bool feasible = true;
  double fraction = 1.0;
  std::string problem;
};

Realisation RunRealisation(const scenario::Scenario& s, std::size_t controller, std::uint64_t seed,
                           const std::vector<ObjectiveTerm>& terms, sim::RunResult* scratch) {
  Realisation out;
  const scenario::RunSetup setup = s.Realize(controller, seed);
  setup.simulator->RunInto(setup.initial_state, setup.seed, scratch);
  const sim::RunResult& r = *scratch;
  const double duration = setup.simulator->config().duration;
  if (r.status != sim::RunStatus::kReachedEnd) {
    out.feasible = false;
    out.fraction = std::clamp(r.t_end / duration, 0.0, 1.0);
    out.problem = "seed " + std::to_string(seed) + ": " + std::string(sim::ToString(r.status)) + ": " + r.reason;
    return out;
  }
  try {
    const metrics::MetricSet m = scenario::ScenarioMetrics(s, r.log);
    for (const auto& t : terms) out.value += t.weight * m.Value(t.metric);
  } catch (const Error& e) {
    out.feasible = false;
    out.problem = "seed " + std::to_string(seed) + ": metrics: " + e.what();
    return out;
  }
  if (!std::isfinite(out.value)) {
    out.feasible = false;
    out.problem = "seed " + std::to_string(seed) + ": the objective is not finite (a NaN metric)";
  }
  return out;
}

/// Realisation k of point p of a batch, laid out p * seeds + k.
std::vector<Evaluation> EvaluateBatch(const scenario::ScenarioSpec& spec, const scenario::VectorArchive& archive,
                                      const std::vector<Eigen::VectorXd>& points, const TuneOptions& o,
                                      double penalty, Scratch* scratch) {
  const auto threads = static_cast<unsigned>(scratch->size());
  const std::size_t seeds = static_cast<std::size_t>(o.seeds);
  std::vector<std::shared_ptr<const scenario::Scenario>> built(points.size());
  std::vector<std::string> build_error(points.size());
  // Building validates the edited spec (a gain the controller refuses makes the point infeasible).
  ParallelFor(points.size(), threads, [&](std::size_t p, unsigned) {
    try {
      scenario::ScenarioSpec s = spec;
      archive.Set(points[p], &s);
      built[p] = std::make_shared<const scenario::Scenario>(scenario::Scenario::FromSpec(std::move(s)));
    } catch (const Error& e) {
      build_error[p] = e.what();
    }
  });
  std::vector<Realisation> runs(points.size() * seeds);
  ParallelFor(runs.size(), threads, [&](std::size_t j, unsigned w) {
    const std::size_t p = j / seeds, k = j % seeds;
    if (!built[p]) return;
    try {
      runs[j] = RunRealisation(*built[p], o.controller, spec.seed + k, o.objective, &(*scratch)[w]);
    } catch (const Error& e) {
      runs[j].feasible = false;
      runs[j].fraction = 0.0;
      runs[j].problem = e.what();
    }
  });
  std::vector<Evaluation> out(points.size());
  for (std::size_t p = 0; p < points.size(); ++p) {
    Evaluation& e = out[p];
    if (!built[p]) {
      e.feasible = false;
      e.problem = "invalid scenario: " + build_error[p];
      e.objective = 2.0 * penalty;
      continue;
    }
    double sum = 0.0, worst_fraction = 1.0;
    for (std::size_t k = 0; k < seeds; ++k) {
      const Realisation& r = runs[p * seeds + k];
      if (!r.feasible) {
        if (e.feasible) e.problem = r.problem;
        e.feasible = false;
        worst_fraction = std::min(worst_fraction, r.fraction);
      }
      sum += r.value;
    }
    // Infeasible: the penalty, larger the earlier a run stopped (a slope towards feasible gains).
    e.objective = e.feasible ? sum / static_cast<double>(seeds) : penalty * (2.0 - worst_fraction);
  }
  return out;
}

void CheckOptions(const scenario::ScenarioSpec& spec, const TuneOptions& o) {
  if (o.controller >= spec.controllers.size()) {
    throw Error("tune: the scenario has " + std::to_string(spec.controllers.size()) + " controller(s); index " +
                std::to_string(o.controller) + " does not exist");
  }
  if (o.params.empty()) throw Error("tune: no parameters selected (--params)");
  if (o.objective.empty()) throw Error("tune: the objective has no terms (--objective)");
  for (const auto& t : o.objective) {
    if (!std::isfinite(t.weight) || t.weight == 0.0) {
      throw Error("tune: objective term " + t.metric + " needs a finite, non-zero weight");
    }
  }
  if (o.seeds < 1) throw Error("tune: seeds must be >= 1");
  for (const auto& f : o.params) {
    if (!std::isfinite(f.lower) || !std::isfinite(f.upper) || !(f.lower < f.upper)) {
      throw Error::ForKey(f.name, "tune: bounds must be finite with lower < upper, got [" + FormatNumber(f.lower, 9) +
                                      ", " + FormatNumber(f.upper, 9) + "]");
    }
  }
}

}  // namespace

std::vector<ObjectiveTerm> ParseObjective(std::string_view text) {
  std::vector<ObjectiveTerm> terms;
  for (const std::string& item : SplitList(text)) {
    if (item.empty()) throw Error("--objective '" + std::string(text) + "': empty term (terms look like pos_rmse=1,effort=1e-6)");
    const auto eq = item.find('=');
    ObjectiveTerm t;
    t.metric = Trim(item.substr(0, eq));
    if (t.metric.empty()) throw Error("--objective: term '" + item + "' has no metric name");
    if (eq != std::string::npos) t.weight = ParseNumber(Trim(item.substr(eq + 1)), "--objective " + t.metric + " weight");
    for (const auto& other : terms) {
      if (other.metric == t.metric) throw Error("--objective: metric " + t.metric + " appears twice");
    }
    terms.push_back(t);
  }
  return terms;
}

std::vector<scenario::VectorArchive::Field> ParseParameters(std::string_view text) {
  std::vector<scenario::VectorArchive::Field> fields;
  for (const std::string& item : SplitList(text)) {
    if (item.empty()) {
      throw Error("--params '" + std::string(text) + "': empty entry (entries look like controllers[0].kp=0:200)");
    }
    const auto eq = item.find('=');
    if (eq == std::string::npos) {
      throw Error("--params " + item + ": give the bounds as " + item + "=lower:upper (e.g. " + item + "=0:100)");
    }
    scenario::VectorArchive::Field f;
    f.name = Trim(item.substr(0, eq));
    const std::string b = Trim(item.substr(eq + 1));
    const auto colon = b.find(':');
    if (f.name.empty()) throw Error("--params " + item + ": no key path before '='");
    if (colon == std::string::npos) {
      throw Error("--params " + item + ": bounds must be lower:upper (e.g. " + f.name + "=0:100)");
    }
    f.lower = ParseNumber(Trim(b.substr(0, colon)), "--params " + f.name + " lower bound");
    f.upper = ParseNumber(Trim(b.substr(colon + 1)), "--params " + f.name + " upper bound");
    if (!(f.lower < f.upper)) {
      throw Error("--params " + f.name + ": the lower bound " + FormatNumber(f.lower, 9) +
                  " must be less than the upper bound " + FormatNumber(f.upper, 9));
    }
    fields.push_back(f);
  }
  return fields;
}

Evaluation EvaluateScenario(const scenario::ScenarioSpec& spec, const scenario::VectorArchive& archive,
                            const Eigen::VectorXd& x, const TuneOptions& options, double penalty) {
  Scratch scratch(1);
  return EvaluateBatch(spec, archive, {x}, options, penalty, &scratch).front();
}

TuneResult Tune(const scenario::ScenarioSpec& spec, const TuneOptions& options) {
  CheckOptions(spec, options);
  const scenario::VectorArchive archive(spec, options.params);  // unknown / non-numeric paths throw here
  TuneResult out;
  out.names = archive.names();
  out.lower = archive.lower();
  out.upper = archive.upper();
  out.x0 = archive.Get(spec);
  for (int i = 0; i < archive.size(); ++i) {
    if (!(out.x0[i] >= out.lower[i] && out.x0[i] <= out.upper[i])) {
      throw Error::ForKey(out.names[static_cast<std::size_t>(i)],
                          "tune: the scenario's value " + FormatNumber(out.x0[i], 9) + " is outside the bounds [" +
                              FormatNumber(out.lower[i], 9) + ", " + FormatNumber(out.upper[i], 9) +
                              "]; widen them or start from a value inside");
    }
  }
  out.threads = options.threads > 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  Scratch scratch(out.threads);

  // The metric names are checked on the initial run, which must be feasible.
  const scenario::Scenario initial = scenario::Scenario::FromSpec(spec);
  {
    const scenario::RunSetup setup = initial.Realize(options.controller, spec.seed);
    const sim::RunResult r = setup.simulator->Run(setup.initial_state, setup.seed);
    if (r.status != sim::RunStatus::kReachedEnd) {
      throw Error("tune: the initial values do not give a complete run (" + std::string(sim::ToString(r.status)) +
                  ": " + r.reason + "); the tuner needs a starting point that reaches the end of the run");
    }
    out.initial_metrics = scenario::ScenarioMetrics(initial, r.log);
    for (const auto& t : options.objective) {
      if (!out.initial_metrics.Find(t.metric)) {
        std::string names;
        for (const auto& m : out.initial_metrics) names += (names.empty() ? "" : ", ") + m.name;
        throw Error("--objective: unknown metric '" + t.metric + "' (this scenario's metrics: " + names + ")");
      }
    }
  }
  out.initial = EvaluateBatch(spec, archive, {out.x0}, options, 0.0, &scratch).front();
  if (!out.initial.feasible) {
    throw Error("tune: the objective at the initial values is not defined (" + out.initial.problem +
                "); the tuner needs a starting point where every realisation reaches its end");
  }
  out.penalty = 10.0 * std::abs(out.initial.objective) + 1.0;

  MinimizeOptions mo = options.minimize;
  const auto user = options.minimize.on_iteration;
  int infeasible = 0;              // penalised evaluations so far
  std::vector<int> infeasible_at;  // ... at each iteration, for the history
  mo.on_iteration = [&](const IterationRecord& rec) {
    IterationRecord r = rec;
    r.infeasible = infeasible;
    infeasible_at.push_back(infeasible);
    if (CancelRequested()) return false;
    return user ? user(r) : true;
  };
  const BatchObjective f = [&](const std::vector<Eigen::VectorXd>& points) {
    std::vector<double> v;
    for (const Evaluation& e : EvaluateBatch(spec, archive, points, options, out.penalty, &scratch)) {
      v.push_back(e.objective);
      if (!e.feasible) ++infeasible;
    }
    return v;
  };
  out.run = Minimize(f, out.x0, out.lower, out.upper, mo);
  for (std::size_t k = 0; k < out.run.history.size() && k < infeasible_at.size(); ++k) {
    out.run.history[k].infeasible = infeasible_at[k];
  }
  if (CancelRequested()) throw Interrupted(CancelSignal());
  // The initial point is the first iteration, so the best point is never worse than it.
  out.x = out.run.x;
  out.tuned_spec = spec;
  archive.Set(out.x, &out.tuned_spec);
  out.tuned = EvaluateBatch(spec, archive, {out.x}, options, out.penalty, &scratch).front();
  const scenario::Scenario tuned = scenario::Scenario::FromSpec(out.tuned_spec);
  const scenario::RunSetup setup = tuned.Realize(options.controller, spec.seed);
  const sim::RunResult r = setup.simulator->Run(setup.initial_state, setup.seed);
  if (r.status == sim::RunStatus::kReachedEnd) out.tuned_metrics = scenario::ScenarioMetrics(tuned, r.log);
  return out;
}

}  // namespace uvtrack::tune
