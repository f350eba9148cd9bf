// Process-wide cancellation (Ctrl-C / SIGTERM), docs/outputs.md "Interrupted runs".
//
// The CLI's signal handler calls RequestCancel() (async-signal-safe: one lock-free atomic store).
// The simulator checks CancelRequested() every step and stops with RunStatus::kStopped; a
// StagedDirectory refuses to Commit() once cancellation was requested and throws Interrupted, so
// the staging folder is removed by its destructor and no partial result is left behind.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace uvtrack {

namespace internal {
inline std::atomic<int> g_cancel_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "RequestCancel must be async-signal-safe");
}  // namespace internal

/// Marks the process as cancelled by `signal_number` (> 0). Async-signal-safe.
inline void RequestCancel(int signal_number) noexcept {
  internal::g_cancel_signal.store(signal_number, std::memory_order_relaxed);
}
/// The signal that requested cancellation, 0 when none.
inline int CancelSignal() noexcept { return internal::g_cancel_signal.load(std::memory_order_relaxed); }
inline bool CancelRequested() noexcept { return CancelSignal() != 0; }
/// For tests: forget a request.
inline void ResetCancel() noexcept { internal::g_cancel_signal.store(0, std::memory_order_relaxed); }

/// Thrown where work would be committed after a cancellation request.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal_number)
      : std::runtime_error("interrupted by signal " + std::to_string(signal_number)), signal_(signal_number) {}
  int signal_number() const { return signal_; }

 private:
  int signal_;
};

}  // namespace uvtrack
