// Campaign execution (campaign/campaign.hpp): the same numbers whatever the thread count, resume
// after a cancellation with every run exactly once, a foreign database refused, and the
// aggregates read back from the database.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>

#include "test_utilities/cli_runner.hpp"
#include "uvtrack/campaign/campaign.hpp"
#include "uvtrack/common/cancel.hpp"
#include "uvtrack/common/error.hpp"

namespace uvtrack {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;
using testing::WriteFile;

// A stochastic current and a perturbed plant: every seed gives a different run.
const std::string kScenario =
    "name: campaign_exec\n"
    "vehicle: bluerov2_heavy\n"
    "perturbation: {fraction: 0.2, parameters: [added_mass, damping.linear]}\n"
    "environment:\n"
    "  current: {type: gauss_markov, speed: {mean: 0.1, mu: 0.5, sigma: 0.05}}\n"
    "reference:\n"
    "  trajectory: {type: helix, centre: [0, 0, 1], radius: 2.0, omega: 0.1}\n"
    "controllers:\n"
    "  - {name: pid, type: pid, kp: [60, 60, 60, 20, 20, 20], ki: [6, 6, 6, 2, 2, 2], kd: [80, 80, 80, 8, 8, 8]}\n"
    "  - {name: ct, type: computed_torque, kp: [1, 1, 1, 4, 4, 4], kd: [2, 2, 2, 4, 4, 4]}\n"
    "simulation: {dt: 0.01, control_period: 0.02, duration: 1.0}\n"
    "seed: 3\n";

const std::string kCampaign =
    "name: exec\n"
    "scenario: base.yaml\n"
    "vary:\n"
    "  - path: controllers[0].kp[0]\n"
    "    values: [30, 60]\n"
    "  - path: perturbation.fraction\n"
    "    uniform: {low: 0.0, high: 0.3}\n"
    "samples: 2\n"
    "seeds: 3\n";  // 2 controllers x 2 x 2 x 3 = 24 runs

struct CampaignDir {
  TempDir dir{"uvtrack_campaign_exec"};
  campaign::Campaign c;
  campaign::Plan plan;
  explicit CampaignDir(const std::string& text = kCampaign) {
    WriteFile(dir / "base.yaml", kScenario);
    WriteFile(dir / "campaign.yaml", text);
    c = campaign::LoadCampaign(dir / "campaign.yaml");
    plan = campaign::MakePlan(c);
  }
};

/// run index -> (status, seed, deterministic metrics by name) read straight from the database.
using RunTable = std::map<long long, std::tuple<std::string, long long, std::map<std::string, double>>>;

RunTable ReadRuns(const fs::path& out_dir, long long* rows) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(campaign::DatabasePath(out_dir).c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  RunTable t;
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "SELECT run_index, status, seed FROM runs", -1, &st, nullptr);
  *rows = 0;
  while (sqlite3_step(st) == SQLITE_ROW) {
    ++*rows;
    std::get<0>(t[sqlite3_column_int64(st, 0)]) = reinterpret_cast<const char*>(sqlite3_column_text(st, 1));
    std::get<1>(t[sqlite3_column_int64(st, 0)]) = sqlite3_column_int64(st, 2);
  }
  sqlite3_finalize(st);
  sqlite3_prepare_v2(db,
                     "SELECT m.run_index, m.name, m.value FROM metrics m JOIN metric_info i ON i.name = m.name "
                     "WHERE i.deterministic = 1",
                     -1, &st, nullptr);
  while (sqlite3_step(st) == SQLITE_ROW) {
    const double v = sqlite3_column_type(st, 2) == SQLITE_NULL ? std::nan("") : sqlite3_column_double(st, 2);
    std::get<2>(t[sqlite3_column_int64(st, 0)])[reinterpret_cast<const char*>(sqlite3_column_text(st, 1))] = v;
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return t;
}

void ExpectSameRuns(const RunTable& a, const RunTable& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [idx, ra] : a) {
    const auto it = b.find(idx);
    ASSERT_NE(it, b.end()) << "run " << idx;
    EXPECT_EQ(std::get<0>(ra), std::get<0>(it->second)) << "run " << idx;
    EXPECT_EQ(std::get<1>(ra), std::get<1>(it->second)) << "run " << idx;
    const auto& ma = std::get<2>(ra);
    const auto& mb = std::get<2>(it->second);
    ASSERT_EQ(ma.size(), mb.size()) << "run " << idx;
    ASSERT_FALSE(ma.empty()) << "run " << idx;
    for (const auto& [name, v] : ma) {
      const double w = mb.at(name);
      // Bit-identical (NaN equal to NaN).
      EXPECT_TRUE((std::isnan(v) && std::isnan(w)) || v == w) << "run " << idx << " " << name << ": " << v << " vs " << w;
    }
  }
}

TEST(CampaignExecuteTest, SameNumbersWhateverTheThreadCount) {
  CampaignDir s;
  ASSERT_EQ(s.plan.runs.size(), 24u);
  campaign::ExecuteOptions one;
  one.threads = 1;
  campaign::ExecuteOptions three;
  three.threads = 3;  // more threads than cores: the order of completion surely differs
  const auto o1 = campaign::Execute(s.c, s.plan, s.dir / "t1", one);
  const auto o3 = campaign::Execute(s.c, s.plan, s.dir / "t3", three);
  EXPECT_EQ(o1.done_now, 24u);
  EXPECT_EQ(o3.done_now, 24u);
  EXPECT_FALSE(o1.interrupted);
  long long rows1 = 0, rows3 = 0;
  const RunTable r1 = ReadRuns(s.dir / "t1", &rows1);
  const RunTable r3 = ReadRuns(s.dir / "t3", &rows3);
  EXPECT_EQ(rows1, 24);
  EXPECT_EQ(rows3, 24);
  ExpectSameRuns(r1, r3);
  // The seeds differ between realisations: their metrics do too.
  EXPECT_NE(std::get<2>(r1.at(0)).at("pos_rmse"), std::get<2>(r1.at(1)).at("pos_rmse"));
  // The summaries agree too.
  const campaign::Summary a = campaign::ReadSummary(s.dir / "t1");
  const campaign::Summary b = campaign::ReadSummary(s.dir / "t3");
  ASSERT_EQ(a.groups.size(), 4u);  // 2 controllers x 2 grid points
  ASSERT_EQ(b.groups.size(), 4u);
  for (std::size_t g = 0; g < a.groups.size(); ++g) {
    EXPECT_EQ(a.groups[g].runs, 6u);  // 2 samples x 3 seeds pooled
    for (std::size_t m = 0; m < a.groups[g].metrics.size(); ++m) {
      const auto& x = a.groups[g].metrics[m];
      if (x.name.rfind("compute_ns", 0) == 0) continue;  // wall-clock metrics
      EXPECT_TRUE(x.mean == b.groups[g].metrics[m].mean || (std::isnan(x.mean) && std::isnan(b.groups[g].metrics[m].mean)))
          << x.name;
    }
  }
}

/// Remote workers in this process, answering as the MPI transport does: each of `n` workers says
/// hello, then simulates the run it is given (through SimulateRun and the wire format) and asks
/// again, until it is told there is no more work. Polls handle one message per worker.
class InProcessWorkers final : public campaign::RemoteWorkers {
 public:
  InProcessWorkers(const campaign::Plan& plan, int n) : plan_(plan), jobs_(static_cast<std::size_t>(n)) {}

  bool Poll(const std::function<std::optional<std::size_t>()>& next,
            const std::function<void(campaign::RunRecord&&)>& store) override {
    bool any = false;
    for (auto& w : jobs_) {
      if (w.stopped) continue;
      any = true;
      if (w.job) {
        sim::RunResult scratch;
        const auto rec = campaign::SimulateRun(plan_, *w.job, &scratch, {});
        if (!rec) throw Error("cancelled");
        ++simulated;
        store(campaign::DecodeRunRecord(campaign::EncodeRunRecord(*rec)));
        if (duplicate_once && simulated == 2) store(campaign::DecodeRunRecord(campaign::EncodeRunRecord(*rec)));
        if (fail_after > 0 && simulated == fail_after) {
          w.job.reset();
          w.stopped = true;  // told "no more work" by the transport itself, as MpiRemoteWorkers does
          throw Error("worker failed");
        }
      }
      w.job = next();
      if (!w.job) w.stopped = true;
    }
    return any;
  }
  bool Finished() const override {
    return std::all_of(jobs_.begin(), jobs_.end(), [](const Worker& w) { return w.stopped; });
  }

  std::size_t simulated = 0;
  bool duplicate_once = false;   ///< return the second run twice
  std::size_t fail_after = 0;    ///< throw from Poll after this many runs (0: never)

 private:
  struct Worker {
    std::optional<std::size_t> job;
    bool stopped = false;
  };
  const campaign::Plan& plan_;
  std::vector<Worker> jobs_;
};

TEST(CampaignExecuteTest, RemoteWorkersShareTheQueueAndStoreTheSameRows) {
  CampaignDir s;
  campaign::ExecuteOptions local;
  local.threads = 2;
  campaign::Execute(s.c, s.plan, s.dir / "local", local);

  InProcessWorkers remote(s.plan, 2);
  campaign::ExecuteOptions mixed;
  mixed.threads = 1;
  mixed.remote = &remote;
  const auto o = campaign::Execute(s.c, s.plan, s.dir / "mixed", mixed);
  EXPECT_EQ(o.done_now, 24u);
  EXPECT_EQ(o.done_remote, remote.simulated);
  EXPECT_GT(remote.simulated, 0u);
  EXPECT_LT(remote.simulated, 24u);  // the local thread took some of the queue
  EXPECT_TRUE(remote.Finished());
  long long rows_local = 0, rows_mixed = 0;
  const RunTable a = ReadRuns(s.dir / "local", &rows_local);
  const RunTable b = ReadRuns(s.dir / "mixed", &rows_mixed);
  EXPECT_EQ(rows_mixed, 24);
  ExpectSameRuns(a, b);

  // The same folder again: every run is stored, so nothing is simulated and the workers are told
  // at once that there is no work.
  InProcessWorkers again(s.plan, 3);
  mixed.remote = &again;
  const auto o2 = campaign::Execute(s.c, s.plan, s.dir / "mixed", mixed);
  EXPECT_EQ(o2.done_now, 0u);
  EXPECT_EQ(again.simulated, 0u);
  EXPECT_TRUE(again.Finished());
}

TEST(CampaignExecuteTest, RemoteDuplicatesAndFailuresStopTheCampaignAndLeaveItResumable) {
  CampaignDir s;
  {
    InProcessWorkers remote(s.plan, 1);
    remote.duplicate_once = true;
    campaign::ExecuteOptions opt;
    opt.threads = 1;
    opt.remote = &remote;
    try {
      campaign::Execute(s.c, s.plan, s.dir / "dup", opt);
      FAIL() << "a duplicate record must be refused";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("which it was not given"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(remote.Finished());  // drained before the error is rethrown
  }
  {
    InProcessWorkers remote(s.plan, 2);
    remote.fail_after = 3;
    campaign::ExecuteOptions opt;
    opt.threads = 1;
    opt.remote = &remote;
    EXPECT_THROW(campaign::Execute(s.c, s.plan, s.dir / "fail", opt), Error);
    EXPECT_TRUE(remote.Finished());
  }
  // The same folder resumes and ends with every run once.
  campaign::ExecuteOptions opt;
  opt.threads = 2;
  const auto o = campaign::Execute(s.c, s.plan, s.dir / "fail", opt);
  EXPECT_GT(o.done_before, 0u);
  long long rows = 0;
  const RunTable t = ReadRuns(s.dir / "fail", &rows);
  EXPECT_EQ(rows, 24);
  EXPECT_EQ(t.size(), 24u);
}

TEST(CampaignExecuteTest, RunRecordWireFormatRoundTripsAndRefusesDamage) {
  campaign::RunRecord r;
  r.index = 17;
  r.status = "diverged";
  r.reason = "|nu| > 1e3 at t = 0.5 s";
  r.controller_type = "pid";
  r.t_end = 0.5;
  r.steps = 50;
  r.wall_s = 0.012;
  r.metrics.metrics.push_back({"pos_rmse", 0.125, "m", "rms position error", true});
  r.metrics.metrics.push_back({"settling_time_pos", std::nan(""), "s", "never settles", true});
  r.metrics.metrics.push_back({"compute_ns_p99", 1234.5, "ns", "wall clock", false});
  const std::string bytes = campaign::EncodeRunRecord(r);
  const campaign::RunRecord d = campaign::DecodeRunRecord(bytes);
  EXPECT_EQ(d.index, 17u);
  EXPECT_EQ(d.status, r.status);
  EXPECT_EQ(d.reason, r.reason);
  EXPECT_EQ(d.controller_type, "pid");
  EXPECT_EQ(d.t_end, 0.5);
  EXPECT_EQ(d.steps, 50u);
  EXPECT_EQ(d.wall_s, 0.012);
  ASSERT_EQ(d.metrics.size(), 3u);
  EXPECT_EQ(d.metrics.metrics[0].value, 0.125);
  EXPECT_TRUE(std::isnan(d.metrics.metrics[1].value));
  EXPECT_FALSE(d.metrics.metrics[2].deterministic);
  EXPECT_EQ(d.metrics.metrics[2].unit, "ns");
  for (std::size_t cut : {std::size_t{0}, std::size_t{7}, bytes.size() / 2, bytes.size() - 1}) {
    EXPECT_THROW(campaign::DecodeRunRecord(std::string_view(bytes).substr(0, cut)), Error) << cut;
  }
  EXPECT_THROW(campaign::DecodeRunRecord(bytes + "x"), Error);
  std::string bad_magic = bytes;
  bad_magic[0] ^= 1;
  EXPECT_THROW(campaign::DecodeRunRecord(bad_magic), Error);
}

TEST(CampaignExecuteTest, ResumesAfterCancellationWithEveryRunOnce) {
  // 160 runs: far more than the workers finish while the writer stores the first five.
  std::string text = kCampaign;
  text.replace(text.find("seeds: 3"), 8, "seeds: 20");
  CampaignDir s(text);
  const std::size_t total = s.plan.runs.size();
  ASSERT_EQ(total, 160u);
  campaign::ExecuteOptions opt;
  opt.threads = 2;
  std::size_t seen = 0;
  opt.progress = [&seen](const campaign::Progress& p) {
    seen = p.done;
    if (p.done >= 5) RequestCancel(2);
  };
  const auto first = campaign::Execute(s.c, s.plan, s.dir / "out", opt);
  ResetCancel();
  EXPECT_TRUE(first.interrupted);
  EXPECT_GE(first.done_now, 5u);
  EXPECT_LT(first.done_now, total);
  long long rows = 0;
  EXPECT_EQ(ReadRuns(s.dir / "out", &rows).size(), first.done_now);
  EXPECT_EQ(rows, static_cast<long long>(first.done_now));

  opt.progress = {};
  const auto second = campaign::Execute(s.c, s.plan, s.dir / "out", opt);
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(second.done_before, first.done_now);
  EXPECT_EQ(second.done_before + second.done_now, total);
  const RunTable resumed = ReadRuns(s.dir / "out", &rows);
  EXPECT_EQ(rows, static_cast<long long>(total));  // no run twice (the primary key would refuse it anyway)

  // The resumed database holds the same numbers as an uninterrupted campaign.
  campaign::ExecuteOptions plain;
  plain.threads = 1;
  campaign::Execute(s.c, s.plan, s.dir / "plain", plain);
  long long plain_rows = 0;
  ExpectSameRuns(resumed, ReadRuns(s.dir / "plain", &plain_rows));

  // A complete campaign started again runs nothing.
  const auto third = campaign::Execute(s.c, s.plan, s.dir / "out", opt);
  EXPECT_EQ(third.done_now, 0u);
  EXPECT_EQ(third.done_before, total);
  const campaign::Summary sum = campaign::ReadSummary(s.dir / "out");
  EXPECT_EQ(sum.done, total);
  EXPECT_FALSE(sum.ended_at.empty());
}

TEST(CampaignExecuteTest, RefusesADifferentCampaignAndAForeignFolder) {
  CampaignDir s;
  campaign::ExecuteOptions opt;
  opt.threads = 1;
  campaign::Execute(s.c, s.plan, s.dir / "out", opt);
  // The same campaign with one more seed is a different campaign.
  CampaignDir other(kCampaign + "seed_base: 10\n");
  EXPECT_THROW(campaign::CheckOutputFolder(other.c, s.dir / "out"), Error);
  try {
    campaign::Execute(other.c, other.plan, s.dir / "out", opt);
    ADD_FAILURE() << "a different campaign was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("different campaign"), std::string::npos) << e.what();
  }
  // A non-empty folder without a database.
  WriteFile(s.dir / "other" / "notes.txt", "x");
  EXPECT_THROW(campaign::CheckOutputFolder(s.c, s.dir / "other"), Error);
  EXPECT_NO_THROW(campaign::CheckOutputFolder(s.c, s.dir / "out"));
}

TEST(CampaignExecuteTest, SummaryGroupsAndStatistics) {
  CampaignDir s("name: stats\nscenario: base.yaml\ncontrollers: [pid]\nseeds: 5\n");
  campaign::ExecuteOptions opt;
  opt.threads = 2;
  campaign::Execute(s.c, s.plan, s.dir / "out", opt);
  const campaign::Summary sum = campaign::ReadSummary(s.dir / "out");
  ASSERT_EQ(sum.groups.size(), 1u);
  const campaign::Group& g = sum.groups[0];
  EXPECT_EQ(g.controller, "pid");
  EXPECT_EQ(g.vehicle, "bluerov2_heavy");
  EXPECT_EQ(g.runs, 5u);
  EXPECT_EQ(g.failures, 0u);
  EXPECT_EQ(g.failure_rate, 0.0);
  // The statistics of pos_rmse against the five stored values.
  long long rows = 0;
  const RunTable t = ReadRuns(s.dir / "out", &rows);
  std::vector<double> v;
  for (const auto& [idx, r] : t) v.push_back(std::get<2>(r).at("pos_rmse"));
  double mean = 0;
  for (double x : v) mean += x / 5.0;
  std::sort(v.begin(), v.end());
  const campaign::MetricStats* ms = nullptr;
  for (const auto& m : g.metrics) {
    if (m.name == "pos_rmse") ms = &m;
  }
  ASSERT_NE(ms, nullptr);
  EXPECT_EQ(ms->n, 5u);
  EXPECT_NEAR(ms->mean, mean, 1e-12 * mean);
  EXPECT_EQ(ms->median, v[2]);
  EXPECT_NEAR(ms->p5, v[0] + 0.2 * (v[1] - v[0]), 1e-12);   // h = 4 * 0.05 = 0.2
  EXPECT_NEAR(ms->p95, v[3] + 0.8 * (v[4] - v[3]), 1e-12);  // h = 4 * 0.95 = 3.8
  EXPECT_GT(ms->std, 0.0);
  const std::string md = campaign::SummaryMarkdown(sum);
  EXPECT_NE(md.find("## pos_rmse (m)"), std::string::npos) << md;
  EXPECT_NE(md.find("5 of 5 runs stored"), std::string::npos) << md;
}

}  // namespace
}  // namespace uvtrack
