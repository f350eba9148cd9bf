// The MPI transport of a distributed campaign (mpi_campaign.hpp, docs/campaigns.md
// "Distributed campaigns"). Only the main thread of each process calls MPI
// (MPI_THREAD_FUNNELED): on rank 0 that is campaign::Execute's writer loop, which polls
// MpiRemoteWorkers between the records of its own threads.
//
// Protocol (MPI_COMM_WORLD, rank 0 <-> rank k > 0):
//   k -> 0  kTagHello      (empty)          k is free: give it a run
//   k -> 0  kTagResult     EncodeRunRecord  a finished run; k is free again
//   k -> 0  kTagCancelled  signal number    k's run was cut short by a signal; nothing to store
//   k -> 0  kTagError      message          k failed outside a run (e.g. writing a log)
//   0 -> k  kTagJob        int64            the next run index, or -1: no more work, k stops
// Every message from k is answered by exactly one kTagJob, and k stops at its first -1, so rank 0
// knows every worker has stopped once it has sent size - 1 of them.
// A signal to one rank interrupts the whole campaign: rank 0 takes a worker's kTagCancelled as
// its own cancellation by that signal (the same stop, database state and exit status as Ctrl-C or
// SIGTERM on rank 0), and the signalled worker exits with 128 + its signal.
#include "mpi_campaign.hpp"

#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <utility>

#include "uvtrack/common/cancel.hpp"
#include "uvtrack/common/error.hpp"

#ifdef UVTRACK_WITH_MPI
#include <mpi.h>
#endif

namespace uvtrack::cli {

namespace {

int EnvInt(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return -1;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  if (*end != '\0' || x < 0 || x > 1 << 24) return -1;
  return static_cast<int>(x);
}

}  // namespace

LaunchInfo MpiLaunch() {
  const std::pair<const char*, const char*> launchers[] = {{"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"},
                                                          {"PMI_RANK", "PMI_SIZE"}};
  for (const auto& [rank, size] : launchers) {
    const int r = EnvInt(rank), n = EnvInt(size);
    if (r >= 0 && n > 0) return {r, n};
  }
  return {};
}

#ifndef UVTRACK_WITH_MPI

bool BuiltWithMpi() { return false; }

int RunCampaignCommandMpi(const CampaignCommand& c, bool quiet) {
  const LaunchInfo l = MpiLaunch();
  if (l.size > 1) {
    throw Error("started by an MPI launcher as one of " + std::to_string(l.size) +
                " processes, but this uvtrack was built without MPI (every process would run the whole campaign): "
                "install libopenmpi-dev (scripts/install_deps.sh) and configure again with -DUVTRACK_WITH_MPI=ON, or "
                "run `uvtrack campaign` without mpirun (it uses all cores of this machine)");
  }
  return RunCampaignCommand(c, quiet);
}

#else

bool BuiltWithMpi() { return true; }

namespace {

constexpr int kTagHello = 1, kTagResult = 2, kTagCancelled = 3, kTagError = 4, kTagJob = 10;

/// MPI_Init_thread / MPI_Finalize.
class MpiSession {
 public:
  MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    const LaunchInfo launch = MpiLaunch();
    if (launch.size > 0 && (launch.rank != rank_ || launch.size != size_)) {
      // The calls bound to another library's MPI stubs (apps/uvtrack/CMakeLists.txt explains).
      std::cerr << "internal error: the launcher started this process as rank " << launch.rank << " of " << launch.size
                << " but MPI reports rank " << rank_ << " of " << size_
                << ": this executable's MPI calls resolve to a library other than the MPI it was built with\n";
      std::exit(1);
    }
    if (provided < MPI_THREAD_FUNNELED) {
      // Our threads never call MPI, but MPI must tolerate their existence.
      std::cerr << "error: the MPI library offers no MPI_THREAD_FUNNELED support, which uvtrack needs\n";
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

void SendJob(int dest, std::optional<std::size_t> job) {
  const std::int64_t v = job ? static_cast<std::int64_t>(*job) : -1;
  MPI_Send(&v, 1, MPI_INT64_T, dest, kTagJob, MPI_COMM_WORLD);
}

/// Receives the message `st` describes (any size) as bytes.
std::string ReceiveBytes(const MPI_Status& probed) {
  int count = 0;
  MPI_Get_count(&probed, MPI_BYTE, &count);
  std::string buf(static_cast<std::size_t>(count), '\0');
  MPI_Recv(buf.data(), count, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return buf;
}

/// The signal number a kTagCancelled carries (decimal), or 0 when it is not one.
int ParseSignal(const std::string& bytes) {
  if (bytes.empty() || bytes.size() > 3) return 0;
  int v = 0;
  for (const char ch : bytes) {
    if (ch < '0' || ch > '9') return 0;
    v = v * 10 + (ch - '0');
  }
  return v < 128 ? v : 0;
}

const char* SignalName(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "?"; }

/// Rank 0's view of the other ranks.
class MpiRemoteWorkers final : public campaign::RemoteWorkers {
 public:
  explicit MpiRemoteWorkers(int size) : workers_(size - 1) {}

  bool Poll(const std::function<std::optional<std::size_t>()>& next,
            const std::function<void(campaign::RunRecord&&)>& store) override {
    bool any = false;
    for (;;) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (!flag) return any;
      any = true;
      const int src = st.MPI_SOURCE;
      const std::string bytes = ReceiveBytes(st);
      switch (st.MPI_TAG) {
        case kTagHello:
          Reply(src, next());
          break;
        case kTagResult: {
          campaign::RunRecord rec;
          try {
            rec = campaign::DecodeRunRecord(bytes);
          } catch (const Error& e) {
            Reply(src, std::nullopt);
            throw Error("rank " + std::to_string(src) + " sent a malformed result: " + e.what());
          }
          store(std::move(rec));
          Reply(src, next());
          break;
        }
        case kTagCancelled: {
          Reply(src, std::nullopt);
          if (CancelRequested()) break;  // the same interruption reached this rank too
          const int sig = ParseSignal(bytes);
          if (sig <= 0) {
            throw Error("rank " + std::to_string(src) + " reported a cancelled run without a valid signal number");
          }
          std::cerr << "rank " << src << " was stopped by signal " << sig << " (" << SignalName(sig)
                    << "): stopping the campaign\n";
          RequestCancel(sig);
          break;
        }
        case kTagError:
          Reply(src, std::nullopt);
          throw Error("rank " + std::to_string(src) + ": " + bytes);
        default:
          Reply(src, std::nullopt);
          throw Error("rank " + std::to_string(src) + " sent an unknown message (tag " + std::to_string(st.MPI_TAG) +
                      ")");
      }
    }
  }

  bool Finished() const override { return stopped_ == workers_; }

  /// Tells every worker still asking that there is no more work, dropping what they send: after
  /// a failure of rank 0 outside Execute's loop, so no rank waits forever.
  void Drain() {
    while (!Finished()) {
      MPI_Status st;
      MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
      (void)ReceiveBytes(st);
      Reply(st.MPI_SOURCE, std::nullopt);
    }
  }

 private:
  void Reply(int dest, std::optional<std::size_t> job) {
    SendJob(dest, job);
    if (!job) ++stopped_;
  }

  int workers_;
  int stopped_ = 0;
};

/// A rank > 0: one run at a time, each taken from rank 0.
void Serve(const campaign::Plan& plan, const CampaignCommand& cmd) {
  namespace fs = std::filesystem;
  const fs::path log_dir = cmd.keep_logs ? fs::path(cmd.out_dir) / "logs" : fs::path();
  sim::RunResult scratch;
  MPI_Send(nullptr, 0, MPI_BYTE, 0, kTagHello, MPI_COMM_WORLD);
  for (;;) {
    std::int64_t job = -1;
    MPI_Recv(&job, 1, MPI_INT64_T, 0, kTagJob, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (job < 0) return;
    try {
      if (static_cast<std::uint64_t>(job) >= plan.runs.size()) {
        throw Error("rank 0 sent run " + std::to_string(job) + " of " + std::to_string(plan.runs.size()));
      }
      const std::optional<campaign::RunRecord> rec =
          campaign::SimulateRun(plan, static_cast<std::size_t>(job), &scratch, log_dir);
      if (!rec) {
        const std::string sig = std::to_string(CancelSignal());
        MPI_Send(sig.data(), static_cast<int>(sig.size()), MPI_BYTE, 0, kTagCancelled, MPI_COMM_WORLD);
        continue;
      }
      const std::string bytes = campaign::EncodeRunRecord(*rec);
      MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kTagResult, MPI_COMM_WORLD);
    } catch (const std::exception& e) {
      const std::string msg = e.what();
      MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_BYTE, 0, kTagError, MPI_COMM_WORLD);
    }
  }
}

void BroadcastString(std::string* s) {
  std::uint64_t n = s->size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  s->resize(static_cast<std::size_t>(n));
  MPI_Bcast(s->data(), static_cast<int>(n), MPI_BYTE, 0, MPI_COMM_WORLD);
}

}  // namespace

int RunCampaignCommandMpi(const CampaignCommand& cmd, bool quiet) {
  MpiSession mpi;
  if (mpi.size() == 1) return RunCampaignCommand(cmd, quiet);
  const int rank = mpi.rank();

  // Every rank prepares the campaign; all agree before any run starts.
  std::optional<campaign::Campaign> c;
  std::optional<campaign::Plan> plan;
  int code = 0;
  std::string message;
  try {
    c.emplace(campaign::LoadCampaign(cmd.campaign_file));
    if (rank == 0) PrintCampaignWarnings(*c);
    plan.emplace(campaign::MakePlan(*c));
    if (rank == 0) campaign::CheckOutputFolder(*c, cmd.out_dir);
  } catch (const Error& e) {
    code = 2;
    message = std::string("error: ") + e.what();
  } catch (const std::exception& e) {
    code = 1;
    message = std::string("internal error: ") + e.what();
  }
  std::string identity = rank == 0 && code == 0 ? c->identity : std::string();
  BroadcastString(&identity);
  const bool root_ready = !identity.empty();
  if (rank != 0 && code == 0 && root_ready && c->identity != identity) {
    code = 2;
    message = "error: " + cmd.campaign_file +
              ": the campaign file or one of its base scenarios reads differently on this host than on rank 0: every "
              "process must see the same files (run from a folder shared by every host, docs/campaigns.md)";
  }
  int worst = 0;
  MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (worst != 0) {
    // A bad campaign fails the same way on every rank: rank 0 says it once. A rank that failed
    // alone says why itself.
    if (code != 0 && (rank == 0 || root_ready)) {
      std::cerr << (rank == 0 ? "" : "rank " + std::to_string(rank) + ": ") << message << "\n";
    }
    if (rank == 0 && code == 0) std::cerr << "error: another process of the MPI job could not prepare the campaign\n";
    return worst;
  }

  if (rank != 0) {
    Serve(*plan, cmd);
    return CancelRequested() ? 128 + CancelSignal() : 0;
  }
  if (!quiet) {
    std::cerr << "MPI: " << mpi.size() << " processes; rank 0 writes " << campaign::DatabasePath(cmd.out_dir).string()
              << "\n";
  }
  MpiRemoteWorkers remote(mpi.size());
  int exit_code = 0;
  try {
    // One rank per core is the MPI convention: rank 0 simulates with one thread unless --threads says more.
    exit_code = ExecuteCampaign(*c, *plan, cmd, quiet, &remote, 1);
  } catch (...) {
    remote.Drain();
    throw;
  }
  // Also when ExecuteCampaign returned before Execute ran (a signal right after the start): no
  // rank may be left waiting for work while this one finalizes.
  remote.Drain();
  return exit_code;
}

#endif

}  // namespace uvtrack::cli
