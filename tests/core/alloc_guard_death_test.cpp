#include "strata/core/alloc_guard.hpp"

#include <gtest/gtest.h>

namespace strata::core {
namespace {

template <typename T>
void escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
}

// Not PORTABLE: a forked death-test child spins forever under qemu-aarch64 7.2.
TEST(AllocationGuardDeathTest, AbortModeStopsWithAStackTrace) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        AllocationGuard::abort_on_allocation(true);
        AllocationGuard::freeze();
        auto* p = new int(7);
        escape(p);
      },
      "heap allocation after AllocationGuard::freeze");
}

}  // namespace
}  // namespace strata::core
