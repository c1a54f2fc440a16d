#include "strata/core/alloc_guard.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <vector>

#include "strata/core/ring_buffer.hpp"
#include "strata/core/spsc_queue.hpp"

namespace strata::core {
namespace {

// Keeps the compiler from eliding the allocation under test.
template <typename T>
void escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
}

TEST(AllocationGuard, CountsADeliberateAllocation) {
  AllocationGuard::freeze();
  auto* p = new int(42);
  escape(p);
  const auto count = AllocationGuard::allocations_since_freeze();
  AllocationGuard::thaw();
  delete p;
  EXPECT_EQ(count, 1u);
  EXPECT_GE(AllocationGuard::bytes_since_freeze(), sizeof(int));
}

TEST(AllocationGuard, CountsContainerGrowthAndMalloc) {
  std::vector<int> v;
  AllocationGuard::freeze();
  v.push_back(1);
  void* c_block = std::malloc(64);
  escape(c_block);
  const auto count = AllocationGuard::allocations_since_freeze();
  AllocationGuard::thaw();
  std::free(c_block);
  EXPECT_EQ(count, AllocationGuard::counts_malloc() ? 2u : 1u);
}

TEST(AllocationGuard, FixedContainersDoNotAllocate) {
  static SpscQueue<int, 64> q;
  RingBuffer<double, 32> ring;
  ScopedAllocationFreeze freeze;
  int out = 0;
  for (int i = 0; i < 100000; ++i) {
    (void)q.try_push(i);
    (void)q.try_pop(out);
    ring.push(i);
  }
  EXPECT_EQ(freeze.allocations(), 0u);
}

TEST(AllocationGuard, NothingCountedWhileThawed) {
  AllocationGuard::freeze();
  AllocationGuard::thaw();
  auto p = std::make_unique<int>(1);
  escape(p.get());
  EXPECT_EQ(AllocationGuard::allocations_since_freeze(), 0u);
}

}  // namespace
}  // namespace strata::core
