#pragma once
// Proves that the steady-state loop allocates nothing. Linking strata_core replaces the global
// operator new/delete (and, outside sanitizer builds, malloc/calloc/realloc) with counting versions.
// After freeze() every allocation in the process is counted; with abort_on_allocation(true) the first
// one prints a stack trace to stderr and aborts, which points straight at the offending call.
#include <cstdint>

namespace strata::core {

class AllocationGuard {
 public:
  // Starts counting from zero. Call once start-up is finished.
  static void freeze();
  // Stops counting (e.g. for shutdown, which may allocate).
  static void thaw();
  static bool frozen();
  // Allocations seen since the last freeze() (stays readable after thaw()).
  static std::uint64_t allocations_since_freeze();
  static std::uint64_t bytes_since_freeze();
  // Debug mode: abort with a stack trace on the first allocation while frozen.
  static void abort_on_allocation(bool enabled);
  // True when malloc itself is counted too (not under ASan/TSan, which own malloc).
  static bool counts_malloc();
};

// Freezes for the scope's lifetime; the count is read before the scope ends.
class ScopedAllocationFreeze {
 public:
  ScopedAllocationFreeze() { AllocationGuard::freeze(); }
  ~ScopedAllocationFreeze() { AllocationGuard::thaw(); }
  ScopedAllocationFreeze(const ScopedAllocationFreeze&) = delete;
  ScopedAllocationFreeze& operator=(const ScopedAllocationFreeze&) = delete;
  std::uint64_t allocations() const { return AllocationGuard::allocations_since_freeze(); }
};

}  // namespace strata::core
