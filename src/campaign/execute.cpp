// Executing a campaign (campaign.hpp, docs/campaigns.md "Execution" and "Resume"): worker threads
// simulate the runs not yet in the database; the calling thread is the one writer, storing each
// run in its own transaction.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <cstring>
#include <exception>
#include <mutex>
#include <set>
#include <thread>

#include "campaign/database.hpp"
#include "uvtrack/campaign/campaign.hpp"
#include "uvtrack/common/cancel.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/output/csv.hpp"
#include "uvtrack/output/staging.hpp"
#include "uvtrack/scenario/runner.hpp"

#ifndef UVTRACK_VERSION
#define UVTRACK_VERSION "unknown"
#endif

namespace uvtrack::campaign {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::int64_t kCampaignId = 1;  // one campaign per database

/// The runs already stored.
std::set<std::size_t> StoredRuns(db::Database* d, std::size_t* failures) {
  std::set<std::size_t> done;
  db::Statement st(d->handle(), "SELECT run_index, status FROM runs WHERE campaign_id = ?");
  st.Bind(1, kCampaignId);
  *failures = 0;
  while (st.Step()) {
    done.insert(static_cast<std::size_t>(st.Int(0)));
    if (st.Text(1) != "reached_end") ++*failures;
  }
  return done;
}

/// Creates the campaign's rows, or checks that the database is this campaign's.
void OpenCampaign(db::Database* d, const Campaign& c, const Plan& plan) {
  db::CreateSchema(d);
  d->Exec("BEGIN IMMEDIATE");
  try {
    db::Statement q(d->handle(), "SELECT identity, name FROM campaign WHERE id = ?");
    q.Bind(1, kCampaignId);
    if (q.Step()) {
      if (q.Text(0) != c.identity) {
        throw Error(d->file().string() + " holds the results of a different campaign ('" + q.Text(1) +
                    "', or this campaign file or one of its base scenarios was edited since); use another --out "
                    "folder, or delete that one to start afresh");
      }
    } else {
      db::Statement ins(d->handle(),
                        "INSERT INTO campaign (id, name, campaign_file, campaign_text, identity, uvtrack_version, "
                        "total_runs, report_metrics, started_at) VALUES (?,?,?,?,?,?,?,?,?)");
      std::string metrics;
      for (const auto& m : c.report_metrics) metrics += (metrics.empty() ? "" : ",") + m;
      ins.Bind(1, kCampaignId).Bind(2, c.name).Bind(3, c.file).Bind(4, c.text).Bind(5, c.identity);
      ins.Bind(6, std::string(UVTRACK_VERSION)).Bind(7, static_cast<std::int64_t>(plan.runs.size()));
      ins.Bind(8, metrics).Bind(9, db::UtcNow());
      ins.Run();
      db::Statement sc(d->handle(), "INSERT INTO scenarios VALUES (?,?,?,?,?)");
      for (std::size_t s = 0; s < c.scenarios.size(); ++s) {
        sc.Bind(1, kCampaignId).Bind(2, static_cast<std::int64_t>(s)).Bind(3, c.scenarios[s].file);
        sc.Bind(4, c.scenarios[s].scenario->name()).Bind(5, c.scenarios[s].vehicle);
        sc.Run();
      }
      db::Statement pa(d->handle(), "INSERT INTO parameters VALUES (?,?,?,?)");
      for (std::size_t j = 0; j < c.parameters.size(); ++j) {
        pa.Bind(1, kCampaignId).Bind(2, static_cast<std::int64_t>(j)).Bind(3, c.parameters[j].path);
        pa.Bind(4, std::string(ToString(c.parameters[j].kind)));
        pa.Run();
      }
    }
    d->Exec("COMMIT");
  } catch (...) {
    d->Exec("ROLLBACK");
    throw;
  }
}

/// Stores one run, its varied values and its metrics in one transaction.
class RunWriter {
 public:
  RunWriter(db::Database* d, std::int64_t session)
      : d_(d),
        session_(session),
        run_(d->handle(), "INSERT INTO runs VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)"),
        value_(d->handle(), "INSERT INTO run_values VALUES (?,?,?,?)"),
        info_(d->handle(), "INSERT OR IGNORE INTO metric_info VALUES (?,?,?,?)"),
        metric_(d->handle(), "INSERT INTO metrics VALUES (?,?,?,?)"),
        count_(d->handle(), "UPDATE sessions SET runs_stored = runs_stored + 1 WHERE id = ?") {}

  void Store(const Plan& plan, const RunRecord& r) {
    const RunKey& key = plan.runs[r.index];
    const Point& pt = plan.points[key.point];
    d_->Exec("BEGIN IMMEDIATE");
    try {
      run_.Bind(1, kCampaignId).Bind(2, static_cast<std::int64_t>(r.index)).Bind(3, static_cast<std::int64_t>(pt.scenario));
      run_.Bind(4, key.controller_name).Bind(5, r.controller_type).Bind(6, static_cast<std::int64_t>(key.point));
      run_.Bind(7, static_cast<std::int64_t>(pt.grid_index)).Bind(8, static_cast<std::int64_t>(pt.sample_index));
      run_.Bind(9, static_cast<std::int64_t>(key.seed)).Bind(10, r.status).Bind(11, r.reason).Bind(12, r.t_end);
      run_.Bind(13, static_cast<std::int64_t>(r.steps)).Bind(14, r.wall_s).Bind(15, session_);
      run_.Run();
      for (std::size_t j = 0; j < pt.values.size(); ++j) {
        value_.Bind(1, kCampaignId).Bind(2, static_cast<std::int64_t>(r.index)).Bind(3, static_cast<std::int64_t>(j));
        value_.Bind(4, pt.values[j]);
        value_.Run();
      }
      for (const auto& m : r.metrics) {
        if (known_.insert(m.name).second) {
          info_.Bind(1, m.name).Bind(2, m.unit).Bind(3, m.description).Bind(4, std::int64_t{m.deterministic ? 1 : 0});
          info_.Run();
        }
        metric_.Bind(1, kCampaignId).Bind(2, static_cast<std::int64_t>(r.index)).Bind(3, m.name).Bind(4, m.value);
        metric_.Run();
      }
      count_.Bind(1, session_);
      count_.Run();
      d_->Exec("COMMIT");
    } catch (...) {
      run_.Reset();
      value_.Reset();
      info_.Reset();
      metric_.Reset();
      count_.Reset();
      d_->Exec("ROLLBACK");
      throw;
    }
  }

 private:
  db::Database* d_;
  std::int64_t session_;
  db::Statement run_, value_, info_, metric_, count_;
  std::set<std::string> known_;
};

}  // namespace

std::optional<RunRecord> SimulateRun(const Plan& plan, std::size_t run_index, sim::RunResult* result, const fs::path& log_dir) {
  const RunKey& key = plan.runs.at(run_index);
  RunRecord rec;
  rec.index = key.index;
  const Point& pt = plan.points[key.point];
  const auto t0 = Clock::now();
  try {
    const scenario::RunSetup setup = pt.built->Realize(key.controller, key.seed);
    rec.controller_type = setup.controller_type;
    setup.simulator->RunInto(setup.initial_state, setup.seed, result);
    if (result->status == sim::RunStatus::kStopped && CancelRequested()) return std::nullopt;
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    scenario::RunSummary sum = scenario::Summarize(*pt.built, setup, *result, wall);
    rec.status = std::string(sim::ToString(sum.status));
    rec.reason = sum.reason;
    rec.t_end = sum.t_end;
    rec.steps = sum.steps;
    rec.metrics = std::move(sum.metrics);
    if (!log_dir.empty()) {
      // Written whole under a temporary name, then renamed: a log present is complete.
      const fs::path final_path = log_dir / ("run_" + std::to_string(key.index) + ".csv");
      const fs::path tmp = log_dir / ("run_" + std::to_string(key.index) + ".csv.tmp");
      output::WriteLogCsv(result->log, tmp);
      output::MoveIntoPlace(tmp, final_path);
    }
  } catch (const WriteError&) {
    throw;
  } catch (const std::exception& e) {
    if (CancelRequested()) return std::nullopt;
    rec.status = "error";
    rec.reason = e.what();
    rec.metrics = {};
  }
  rec.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return rec;
}

namespace {

// The wire format of a record: fixed-width fields in the machine's own byte order (the same build
// on every process), strings as a 64-bit length and the bytes.
class Encoder {
 public:
  void U64(std::uint64_t v) { Raw(&v, sizeof v); }
  void F64(double v) { Raw(&v, sizeof v); }
  void Str(const std::string& v) {
    U64(v.size());
    out_.append(v);
  }
  std::string Take() { return std::move(out_); }

 private:
  void Raw(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  std::string out_;
};

class Decoder {
 public:
  explicit Decoder(std::string_view in) : in_(in) {}
  std::uint64_t U64() {
    std::uint64_t v = 0;
    Raw(&v, sizeof v);
    return v;
  }
  double F64() {
    double v = 0.0;
    Raw(&v, sizeof v);
    return v;
  }
  std::string Str() {
    const std::uint64_t n = U64();
    if (n > in_.size() - pos_) throw Error("run record: a string runs past the end of the record (truncated message?)");
    std::string v(in_.substr(pos_, n));
    pos_ += n;
    return v;
  }
  bool AtEnd() const { return pos_ == in_.size(); }

 private:
  void Raw(void* p, std::size_t n) {
    if (n > in_.size() - pos_) throw Error("run record: truncated after " + std::to_string(pos_) + " bytes");
    std::memcpy(p, in_.data() + pos_, n);
    pos_ += n;
  }
  std::string_view in_;
  std::size_t pos_ = 0;
};

constexpr std::uint64_t kRecordMagic = 0x75767472'65633031ULL;  // "uvtrec01"

}  // namespace

std::string EncodeRunRecord(const RunRecord& r) {
  Encoder e;
  e.U64(kRecordMagic);
  e.U64(r.index);
  e.Str(r.status);
  e.Str(r.reason);
  e.Str(r.controller_type);
  e.F64(r.t_end);
  e.U64(r.steps);
  e.F64(r.wall_s);
  e.U64(r.metrics.size());
  for (const auto& m : r.metrics) {
    e.Str(m.name);
    e.F64(m.value);
    e.Str(m.unit);
    e.Str(m.description);
    e.U64(m.deterministic ? 1 : 0);
  }
  return e.Take();
}

RunRecord DecodeRunRecord(std::string_view bytes) {
  Decoder d(bytes);
  if (d.U64() != kRecordMagic) throw Error("run record: not a record of this uvtrack build (bad header)");
  RunRecord r;
  r.index = static_cast<std::size_t>(d.U64());
  r.status = d.Str();
  r.reason = d.Str();
  r.controller_type = d.Str();
  r.t_end = d.F64();
  r.steps = static_cast<std::size_t>(d.U64());
  r.wall_s = d.F64();
  const std::uint64_t n = d.U64();
  if (n > bytes.size()) throw Error("run record: metric count " + std::to_string(n) + " exceeds the record's size");
  r.metrics.metrics.reserve(static_cast<std::size_t>(n));
  for (std::uint64_t k = 0; k < n; ++k) {
    metrics::Metric m;
    m.name = d.Str();
    m.value = d.F64();
    m.unit = d.Str();
    m.description = d.Str();
    const std::uint64_t det = d.U64();
    if (det > 1) throw Error("run record: malformed metric flag");
    m.deterministic = det == 1;
    r.metrics.metrics.push_back(std::move(m));
  }
  if (!d.AtEnd()) throw Error("run record: " + std::string("trailing bytes after the last metric"));
  return r;
}

fs::path DatabasePath(const fs::path& out_dir) { return out_dir / "campaign.sqlite"; }

void CheckOutputFolder(const Campaign& c, const fs::path& out_dir) {
  std::error_code ec;
  if (!fs::exists(out_dir, ec)) return;
  if (!fs::is_directory(out_dir, ec)) throw Error("--out " + out_dir.string() + " exists and is not a folder");
  const fs::path file = DatabasePath(out_dir);
  if (!fs::exists(file, ec)) {
    if (fs::is_empty(out_dir, ec)) return;
    throw Error("--out " + out_dir.string() + " exists, is not empty and holds no campaign.sqlite; a campaign writes only "
                "into a new or empty folder or its own earlier folder (to resume): use another --out");
  }
  db::Database d(file, db::Database::Mode::kReadOnly);
  if (!db::HasCampaignTable(&d)) throw Error(file.string() + " is not a campaign database; use another --out folder");
  db::Statement q(d.handle(), "SELECT identity, name FROM campaign WHERE id = 1");
  if (q.Step() && q.Text(0) != c.identity) {
    throw Error("--out " + out_dir.string() + " holds the results of a different campaign ('" + q.Text(1) +
                "'; or this campaign file or one of its base scenarios was edited since it was started): use another "
                "--out folder, or delete that one to start afresh");
  }
}

Outcome Execute(const Campaign& c, const Plan& plan, const fs::path& out_dir, const ExecuteOptions& options) {
  CheckOutputFolder(c, out_dir);
  Outcome out;
  out.total = plan.runs.size();
  out.threads = options.threads > 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  fs::create_directories(out_dir);
  db::Database d(DatabasePath(out_dir), db::Database::Mode::kReadWrite);
  OpenCampaign(&d, c, plan);

  std::int64_t session = 0;
  {
    db::Statement st(d.handle(), "INSERT INTO sessions (campaign_id, started_at, threads) VALUES (?,?,?)");
    st.Bind(1, kCampaignId).Bind(2, db::UtcNow()).Bind(3, static_cast<std::int64_t>(out.threads));
    st.Run();
    session = sqlite3_last_insert_rowid(d.handle());
  }

  std::size_t failures = 0;
  const std::set<std::size_t> done = StoredRuns(&d, &failures);
  out.done_before = done.size();
  std::vector<std::size_t> pending;
  for (const auto& r : plan.runs) {
    if (!done.count(r.index)) pending.push_back(r.index);
  }

  fs::path log_dir;
  if (options.keep_logs) {
    log_dir = out_dir / "logs";
    fs::create_directories(log_dir);
    // A log left half-written by a killed session.
    for (const auto& e : fs::directory_iterator(log_dir)) {
      if (e.path().extension() == ".tmp") fs::remove(e.path());
    }
  }

  // Workers -> writer queue. Local threads and remote workers draw from the same counter, so
  // the pending runs form one dynamic queue whoever simulates them.
  std::mutex mu;
  std::condition_variable cv;
  std::deque<RunRecord> queue;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  unsigned running = 0;
  std::exception_ptr worker_error;
  RemoteWorkers* const remote = options.remote;
  const unsigned workers = static_cast<unsigned>(std::min<std::size_t>(out.threads, std::max<std::size_t>(1, pending.size())));
  auto work = [&] {
    sim::RunResult result;  // its log's memory is reused run after run (Simulator::RunInto)
    try {
      for (std::size_t k = next++; k < pending.size(); k = next++) {
        if (stop || CancelRequested()) break;
        std::optional<RunRecord> rec = SimulateRun(plan, pending[k], &result, log_dir);
        if (!rec) break;
        std::lock_guard<std::mutex> lock(mu);
        queue.push_back(std::move(*rec));
        cv.notify_one();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      if (!worker_error) worker_error = std::current_exception();
      stop = true;
    }
    std::lock_guard<std::mutex> lock(mu);
    --running;
    cv.notify_one();
  };
  std::vector<std::thread> pool;
  const unsigned started = pending.empty() ? 0 : workers;
  running = started;  // before any worker runs (they decrement it under the lock)
  for (unsigned w = 0; w < started; ++w) pool.emplace_back(work);

  // What the remote workers were given and have not returned: a record is stored only for a run
  // handed out and not yet stored, so a duplicate or stray message cannot make a second row.
  std::set<std::size_t> remote_out;
  const auto next_for_remote = [&]() -> std::optional<std::size_t> {
    if (stop || CancelRequested()) return std::nullopt;
    const std::size_t k = next++;
    if (k >= pending.size()) return std::nullopt;
    remote_out.insert(pending[k]);
    return pending[k];
  };

  const auto t0 = Clock::now();
  Progress prog;
  prog.total = out.total;
  prog.done = done.size();
  prog.done_before = done.size();
  prog.failures = failures;
  std::exception_ptr writer_error;
  std::optional<RunWriter> writer;
  try {
    writer.emplace(&d, session);
    if (options.progress) options.progress(prog);
  } catch (...) {
    writer_error = std::current_exception();
    stop = true;
  }
  // After an error the loop goes on, storing nothing, until every worker has stopped: the local
  // threads are joined and the remote ones are told there is no more work.
  const auto store = [&](RunRecord&& rec, bool from_remote) {
    if (writer_error) return;
    try {
      if (from_remote && remote_out.erase(rec.index) == 0) {
        throw Error("a remote worker returned run " + std::to_string(rec.index) + ", which it was not given");
      }
      writer->Store(plan, rec);
      ++out.done_now;
      if (from_remote) ++out.done_remote;
      ++prog.done;
      if (rec.status != "reached_end") ++prog.failures;
      prog.elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
      if (options.progress) options.progress(prog);
    } catch (...) {
      writer_error = std::current_exception();
      stop = true;
    }
  };
  const auto store_remote = [&](RunRecord&& rec) { store(std::move(rec), true); };
  for (;;) {
    bool polled = false;
    if (remote != nullptr) {
      try {
        polled = remote->Poll(next_for_remote, store_remote);
      } catch (...) {
        // A remote worker's failure: no more work is handed out; the others are still drained.
        polled = true;
        std::lock_guard<std::mutex> lock(mu);
        if (!worker_error) worker_error = std::current_exception();
        stop = true;
      }
    }
    std::optional<RunRecord> rec;
    {
      std::unique_lock<std::mutex> lock(mu);
      const auto ready = [&] { return !queue.empty() || running == 0; };
      if (remote == nullptr) {
        cv.wait(lock, ready);
      } else if (!polled) {
        // Woken by a local record; otherwise back to the remote workers within 0.5 ms (also once
        // the local threads are done, so this loop never spins).
        cv.wait_for(lock, std::chrono::microseconds(500), [&] { return !queue.empty(); });
      }
      if (!queue.empty()) {
        rec = std::move(queue.front());
        queue.pop_front();
      } else if (running == 0 && (remote == nullptr || remote->Finished())) {
        break;
      }
    }
    if (rec) store(std::move(*rec), false);
  }
  for (auto& t : pool) t.join();
  out.failures = prog.failures;
  out.interrupted = CancelRequested() && prog.done < out.total;
  const bool complete = prog.done == out.total;
  try {
    db::Statement st(d.handle(), "UPDATE sessions SET ended_at = ?, outcome = ? WHERE id = ?");
    st.Bind(1, db::UtcNow())
        .Bind(2, std::string(writer_error || worker_error ? "error" : complete ? "complete" : "interrupted"))
        .Bind(3, session);
    st.Run();
    if (complete) {
      db::Statement en(d.handle(), "UPDATE campaign SET ended_at = ? WHERE id = ? AND ended_at IS NULL");
      en.Bind(1, db::UtcNow()).Bind(2, kCampaignId);
      en.Run();
    }
    // Fold the WAL into the main file so the folder is one self-contained file when idle.
    sqlite3_wal_checkpoint_v2(d.handle(), nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr);
  } catch (const Error&) {
    if (!writer_error && !worker_error) throw;
  }
  if (writer_error) std::rethrow_exception(writer_error);
  if (worker_error) std::rethrow_exception(worker_error);
  return out;
}

std::vector<std::size_t> KeepWorst(const Campaign& c, const Plan& plan, const fs::path& out_dir, std::size_t n,
                                   const std::string& metric) {
  (void)c;
  std::vector<std::size_t> chosen;
  if (n == 0) return chosen;
  db::Database d(DatabasePath(out_dir), db::Database::Mode::kReadOnly);
  {
    db::Statement known(d.handle(), "SELECT count(*) FROM metric_info WHERE name = ?");
    known.Bind(1, metric);
    if (!known.Step() || known.Int(0) == 0) {
      throw Error("--worst-metric " + metric + ": no stored run has this metric (docs/metrics.md lists the standard set)");
    }
  }
  // Failed runs first (by index), then the complete ones by decreasing metric (NULL last).
  db::Statement st(d.handle(),
                   "SELECT r.run_index FROM runs r LEFT JOIN metrics m ON m.campaign_id = r.campaign_id AND "
                   "m.run_index = r.run_index AND m.name = ? WHERE r.campaign_id = 1 ORDER BY "
                   "(r.status = 'reached_end'), (m.value IS NULL), m.value DESC, r.run_index LIMIT ?");
  st.Bind(1, metric).Bind(2, static_cast<std::int64_t>(n));
  while (st.Step()) chosen.push_back(static_cast<std::size_t>(st.Int(0)));
  const fs::path dir = out_dir / "worst";
  fs::create_directories(dir);
  sim::RunResult result;
  for (std::size_t idx : chosen) {
    if (CancelRequested()) throw Interrupted(CancelSignal());
    const RunKey& key = plan.runs.at(idx);
    const Point& pt = plan.points[key.point];
    const scenario::RunSetup setup = pt.built->Realize(key.controller, key.seed);
    setup.simulator->RunInto(setup.initial_state, setup.seed, &result);
    const fs::path tmp = dir / ("run_" + std::to_string(idx) + ".csv.tmp");
    output::WriteLogCsv(result.log, tmp);
    output::MoveIntoPlace(tmp, dir / ("run_" + std::to_string(idx) + ".csv"));
  }
  return chosen;
}

}  // namespace uvtrack::campaign
