// Heap-allocation counter for "the control/actuation step does not allocate" tests.
//
// API (namespace uvtrack::testing):
//   std::uint64_t AllocationCount();  allocations made by the calling thread since it started
//   AllocationGuard guard;            remembers AllocationCount() at construction;
//   guard.count()                     allocations made by this thread since the guard was built
//   bool MallocIsCounted();           true when malloc & co. are counted as well (see below)
//
// Typical use (gtest macros may allocate, so assert after the guarded code, not inside it):
//   auto state = actuation.CreateState();          // allowed to allocate
//   uvtrack::testing::AllocationGuard guard;
//   actuation.SetCommand(t, tau, nu, state.get()); // must not allocate
//   EXPECT_EQ(guard.count(), 0u);
//
// How: tests/test_utilities/alloc_counter.cpp is linked into uvtrack_tests and replaces the global
// operator new / new[] and operator delete / delete[] in every standard form (plain, nothrow,
// std::align_val_t aligned, sized). Because Eigen's dynamic matrices allocate with std::malloc
// (not operator new), on glibc without a sanitizer the file also interposes malloc, calloc,
// realloc, aligned_alloc, posix_memalign, memalign, valloc and pvalloc, forwarding to glibc's own
// allocator (__libc_malloc & co.). Every allocation is counted exactly once (operator new does not
// go through the counted malloc). realloc counts as one allocation whenever its size is non-zero.
// The counter is thread-local: allocations of other threads are not seen.
//
// Under AddressSanitizer or ThreadSanitizer (`make test-sanitize`) the sanitizer owns malloc & co.,
// so only operator new is counted (MallocIsCounted() is false). A test that is only meaningful
// when malloc is counted too (Eigen's dynamic matrices) starts with
// UVTRACK_SKIP_UNLESS_MALLOC_COUNTED(), which skips it there with the reason; the tests that only
// need operator new counted keep running.
#pragma once

#include <cstdint>

namespace uvtrack::testing {

/// Number of heap allocations made so far by the calling thread.
std::uint64_t AllocationCount();

/// True when C allocation functions (malloc & co.) are counted too, not only operator new.
bool MallocIsCounted();

/// Counts the calling thread's heap allocations from its construction on.
class AllocationGuard {
 public:
  AllocationGuard() : start_(AllocationCount()) {}
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;
  /// Allocations since construction.
  std::uint64_t count() const { return AllocationCount() - start_; }

 private:
  std::uint64_t start_;
};

}  // namespace uvtrack::testing

/// First statement of a gtest test that needs malloc & co. counted: skips the test (GTEST_SKIP,
/// with the reason) in a build where they are not. The including test file includes gtest.
#define UVTRACK_SKIP_UNLESS_MALLOC_COUNTED()                                                            \
  do {                                                                                                  \
    if (!::uvtrack::testing::MallocIsCounted()) {                                                       \
      GTEST_SKIP() << "malloc & co. are not counted in this build (a sanitizer such as ASan owns the C " \
                      "allocator, see tests/test_utilities/alloc_counter.hpp): Eigen's heap allocations " \
                      "would go unseen";                                                                \
    }                                                                                                   \
  } while (0)
