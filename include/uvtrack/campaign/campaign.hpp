// Campaigns (`uvtrack campaign`, docs/campaigns.md): many runs of one or more base scenarios —
// controllers × grid points × sampled points × Monte Carlo seeds — executed on a thread pool,
// recorded run by run in an SQLite database (resumable after any interruption), then aggregated.
//
// Three layers:
//   LoadCampaign  the strict read of a campaign file (located errors like the scenario format);
//   MakePlan      every point's scenario built and validated, every run enumerated with its index;
//   Execute       the runs not yet in DIR/campaign.sqlite, in parallel, one writer thread;
//   Summarize*    the aggregates, from the database alone (campaign-report).
// The YAML and SQLite layers are private; this header is free of both.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "uvtrack/metrics/metrics.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/sim/simulator.hpp"

namespace uvtrack::campaign {

/// How a varied parameter takes its values.
enum class ParameterKind { kGrid, kUniform, kNormal, kLogUniform };
std::string_view ToString(ParameterKind k);

/// A `vary:` entry: a numeric scenario field (a VectorArchive key path) and its values.
struct Parameter {
  std::string path;
  ParameterKind kind = ParameterKind::kGrid;
  std::vector<double> values;  ///< kGrid: the grid values, in file order
  double a = 0.0;              ///< uniform / log_uniform: low; normal: mean
  double b = 0.0;              ///< uniform / log_uniform: high; normal: std
};

/// A base scenario of the campaign.
struct BaseScenario {
  std::string file;     ///< as written in the campaign file (relative to it)
  std::string vehicle;  ///< the scenario's `vehicle:` (a name, a file's stem, or "inline")
  std::shared_ptr<const scenario::Scenario> scenario;
};

/// A campaign file, read and checked (every base scenario loaded, every path resolved).
struct Campaign {
  std::string file;  ///< the campaign file's path as given
  std::string text;  ///< its bytes
  std::string name;
  std::string description;
  std::vector<BaseScenario> scenarios;
  std::vector<std::string> controllers;  ///< requested names; empty: every controller of each scenario
  std::vector<Parameter> parameters;     ///< in file order
  int seeds = 1;                         ///< Monte Carlo realisations per point
  std::optional<std::uint64_t> seed_base;  ///< first run seed; default: each scenario's own `seed`
  int samples = 0;                       ///< draws of the distribution parameters (0: none)
  std::uint64_t sample_seed = 1;         ///< seed of the draws
  std::vector<std::string> report_metrics;  ///< metrics in summary.md (summary.json has all)
  /// The identity of the campaign for resuming: the campaign text and every base scenario's
  /// resolved YAML. A database made from a different identity is refused.
  std::string identity;
};

/// Reads and checks a campaign file. Throws uvtrack::Error "file:line:col: key: message" (exit 2)
/// for unknown keys, missing or empty lists, bad distributions, unknown or non-numeric parameter
/// paths and base scenarios that do not load.
Campaign LoadCampaign(const std::filesystem::path& file);
/// Same, from text (label: used in messages; base scenario paths resolve against base_dir).
Campaign LoadCampaignFromText(const std::string& text, const std::string& label,
                              const std::filesystem::path& base_dir);

/// The distribution draws of sample `k` (one value per non-grid parameter, in file order): a pure
/// function of (sample_seed, k), so a sample keeps its values whatever `samples` is.
std::vector<double> DrawSample(const std::vector<Parameter>& parameters, std::uint64_t sample_seed, std::size_t k);

/// One point: a base scenario with the varied values written in, built once for all its runs.
struct Point {
  std::size_t scenario = 0;      ///< index into Campaign::scenarios
  std::size_t grid_index = 0;    ///< index of the grid combination (row-major, first parameter slowest)
  std::size_t sample_index = 0;  ///< index of the draw (0 when there are no distributions)
  std::vector<double> values;    ///< one per Campaign::parameters
  std::shared_ptr<const scenario::Scenario> built;
};

/// One run of the campaign.
struct RunKey {
  std::size_t index = 0;       ///< 0 .. total-1, stable for the campaign file
  std::size_t point = 0;       ///< index into Plan::points
  std::size_t controller = 0;  ///< index into the point's scenario
  std::string controller_name;
  std::uint64_t seed = 0;      ///< the run seed given to Scenario::Realize
};

struct Plan {
  std::vector<Point> points;
  std::vector<RunKey> runs;  ///< ordered by index: scenario, controller, grid point, sample, seed
};

/// Builds every point (Scenario::FromSpec validates the written values) and enumerates the runs.
/// Throws uvtrack::Error located in the campaign file when a value is refused.
Plan MakePlan(const Campaign& c);

/// The result of one run as the database stores it: what a worker (a thread, or another process
/// of a distributed campaign) hands to the writer.
struct RunRecord {
  std::size_t index = 0;        ///< RunKey::index
  std::string status;           ///< sim::ToString(RunStatus), or "error"
  std::string reason;
  std::string controller_type;
  double t_end = 0.0;
  std::size_t steps = 0;
  double wall_s = 0.0;
  metrics::MetricSet metrics;
};

/// Simulates run `run_index` of `plan` (reusing `scratch`'s log memory) and, when `log_dir` is not
/// empty, writes its log to log_dir/run_<index>.csv (whole, then renamed). A run that throws is a
/// result with status "error". nullopt when the run was cut short by a cancellation request.
/// Throws uvtrack::WriteError when the log cannot be written.
std::optional<RunRecord> SimulateRun(const Plan& plan, std::size_t run_index, sim::RunResult* scratch,
                                     const std::filesystem::path& log_dir);

/// A record as bytes and back, for sending it between processes of the same build (doubles are
/// copied bit for bit, so a decoded record stores exactly what the sender computed). Decode throws
/// uvtrack::Error for truncated or malformed bytes.
std::string EncodeRunRecord(const RunRecord& r);
RunRecord DecodeRunRecord(std::string_view bytes);

/// Workers outside this process (docs/campaigns.md "Distributed campaigns"): Execute's writer
/// loop polls it between the records of its own threads. The implementation owns the transport
/// (the CLI's is MPI, apps/uvtrack/mpi_campaign.cpp); Execute owns the queue and the database.
class RemoteWorkers {
 public:
  virtual ~RemoteWorkers() = default;
  /// Handles the messages that have arrived, without waiting for more: every finished record is
  /// given to `store`; every worker that asks for work gets `next()` (nullopt: no more work, and
  /// that worker stops). Returns true when it handled at least one message. May throw
  /// uvtrack::Error for a worker's failure: Execute then hands out no more work, goes on polling
  /// until Finished, and rethrows the first error.
  virtual bool Poll(const std::function<std::optional<std::size_t>()>& next,
                    const std::function<void(RunRecord&&)>& store) = 0;
  /// True once every remote worker has been told that there is no more work.
  virtual bool Finished() const = 0;
};

/// Progress of Execute, reported from the writer thread after every stored run.
struct Progress {
  std::size_t total = 0;         ///< runs of the campaign
  std::size_t done = 0;          ///< runs in the database (earlier sessions included)
  std::size_t done_before = 0;   ///< runs found in the database at the start
  std::size_t failures = 0;      ///< runs in the database that did not reach their end
  double elapsed_s = 0.0;        ///< since this session started
};

struct ExecuteOptions {
  unsigned threads = 0;          ///< worker threads; 0: std::thread::hardware_concurrency()
  bool keep_logs = false;        ///< write DIR/logs/run_<index>.csv for every run
  std::function<void(const Progress&)> progress;  ///< called from the writer thread
  /// Workers in other processes sharing the runs with this process's threads (a dynamic queue:
  /// each worker takes the next pending run when it is free). nullptr: this process alone.
  RemoteWorkers* remote = nullptr;
};

struct Outcome {
  std::size_t total = 0;
  std::size_t done_before = 0;   ///< runs skipped because they were already in the database
  std::size_t done_now = 0;      ///< runs stored by this session
  std::size_t failures = 0;      ///< runs in the database that did not reach their end
  bool interrupted = false;      ///< stopped by a cancellation request (common/cancel.hpp)
  unsigned threads = 1;
  std::size_t done_remote = 0;   ///< of done_now, the runs simulated by ExecuteOptions::remote
};

/// The database of a campaign folder.
std::filesystem::path DatabasePath(const std::filesystem::path& out_dir);

/// Throws uvtrack::Error (exit 2) when out_dir exists and holds something other than this
/// campaign's database (a different campaign, or an unrelated folder). Creates nothing.
void CheckOutputFolder(const Campaign& c, const std::filesystem::path& out_dir);

/// Runs every run of `plan` not yet in out_dir/campaign.sqlite (created on first use) and stores
/// each in its own transaction. On cancellation the runs in flight are dropped and the database
/// is left consistent (Outcome::interrupted). Throws uvtrack::Error for a foreign database.
Outcome Execute(const Campaign& c, const Plan& plan, const std::filesystem::path& out_dir, const ExecuteOptions& options);

/// Writes the N worst complete-or-failed runs' logs to out_dir/worst/run_<index>.csv by simulating
/// them again (runs are deterministic): failed runs first, then by decreasing `metric`. Throws
/// uvtrack::Error when no stored run has `metric`.
std::vector<std::size_t> KeepWorst(const Campaign& c, const Plan& plan, const std::filesystem::path& out_dir,
                                   std::size_t n, const std::string& metric);

// ---- aggregates (from the database alone) ----

struct MetricStats {
  std::string name;
  std::string unit;
  std::size_t n = 0;  ///< runs with a value (complete runs whose metric is defined)
  double mean = 0.0, std = 0.0, median = 0.0, p5 = 0.0, p95 = 0.0;  ///< NaN when n == 0 (std: n < 2)
  std::vector<double> values;  ///< the n defined values, in run-index order (distribution plots)
};

/// One group: controller × base scenario (vehicle) × grid point; samples and seeds are pooled.
struct Group {
  std::string scenario;  ///< the base scenario file as written
  std::string vehicle;
  std::string controller;
  std::size_t grid_index = 0;
  std::vector<std::pair<std::string, double>> grid_values;  ///< the grid parameters' values
  std::size_t runs = 0;
  std::size_t failures = 0;  ///< runs that did not reach their end (diverged, bound reached, error)
  double failure_rate = 0.0;
  std::vector<MetricStats> metrics;  ///< every metric the group's complete runs have, in their order
};

struct Summary {
  std::string name;
  std::string campaign_file;
  std::string version;
  std::string started_at, ended_at;  ///< UTC, ISO 8601; ended_at empty while incomplete
  std::size_t total = 0, done = 0, failures = 0;
  std::vector<std::string> parameters;  ///< key paths of the varied parameters
  std::vector<std::string> report_metrics;
  std::vector<Group> groups;
};

/// Reads out_dir/campaign.sqlite and aggregates it. Throws uvtrack::Error when there is none.
Summary ReadSummary(const std::filesystem::path& out_dir);
/// summary.md (the report metrics) and summary.json (every metric) as text.
std::string SummaryMarkdown(const Summary& s);
std::string SummaryJson(const Summary& s);
/// Writes out_dir/summary.md and out_dir/summary.json (each written whole, then renamed into place).
void WriteSummaryFiles(const std::filesystem::path& out_dir, const Summary& s);
/// out_dir/report.html (docs/reports.md): summary.md rendered, the failure-rate cells coloured
/// (0: pass, else fail), the SVG figures of out_dir/plots inlined (`plots` false: the page says
/// they are off), relative links to the database, the summaries and the kept logs. Written whole,
/// then renamed into place.
void WriteHtmlReport(const std::filesystem::path& out_dir, const Summary& s, bool plots);
/// The robustness matrix: out_dir/plots/robustness_<metric>.png and .svg (with its .gp script and
/// .dat data), the mean of `metric` per controller × base scenario (rows) and grid point (columns), by
/// gnuplot. Returns the images (PNG first). Throws uvtrack::Error when no group has the metric or gnuplot fails.
std::vector<std::filesystem::path> WriteRobustnessPlot(const std::filesystem::path& out_dir, const Summary& s,
                                                       const std::string& metric);
/// The distribution of `metric` per group: out_dir/plots/distribution_<metric>.png and .svg (with
/// .gp and .dat), one gnuplot box plot per controller × base scenario × grid point over its runs
/// (samples and seeds pooled): box = quartiles, line = median, whiskers to the furthest value within
/// 1.5 IQR, points beyond them drawn; the group's run count under its label. Returns the images (PNG
/// first). Throws uvtrack::Error when no group has a value of the metric or gnuplot fails.
std::vector<std::filesystem::path> WriteDistributionPlot(const std::filesystem::path& out_dir, const Summary& s,
                                                         const std::string& metric);

}  // namespace uvtrack::campaign
