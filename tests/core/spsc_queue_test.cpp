#include "strata/core/spsc_queue.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <thread>

namespace strata::core {
namespace {

TEST(SpscQueue, FifoAndFullEmpty) {
  SpscQueue<int, 4> q;
  int out = 0;
  EXPECT_FALSE(q.try_pop(out));
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.try_push(i));
  EXPECT_FALSE(q.try_push(99));
  EXPECT_EQ(q.dropped(), 1u);
  EXPECT_EQ(q.size_approx(), 4u);
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.try_pop(out));
    EXPECT_EQ(out, i);
  }
  EXPECT_FALSE(q.try_pop(out));
}

TEST(SpscQueue, IndicesOnSeparateCacheLines) {
  // The layout promise that keeps producer and consumer from false sharing.
  EXPECT_GE(alignof(SpscQueue<int, 8>), kCacheLineBytes);
  EXPECT_GE(sizeof(SpscQueue<int, 8>), 3 * kCacheLineBytes);
}

struct Item {
  std::uint64_t sequence = 0;
  std::uint64_t payload = 0;
};

// Two threads, ten million items: every item arrives once, in order, and the checksum matches.
// Run under ThreadSanitizer by the tsan preset.
TEST(SpscQueue, TwoThreadsTenMillionItemsInOrder) {
  constexpr std::uint64_t kItems = 10'000'000;
  static SpscQueue<Item, 1024> q;  // static: 16 KiB of slots
  std::uint64_t producer_sum = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems; ++i) {
      const Item item{i, i * 2654435761u};
      producer_sum += item.payload;
      while (!q.try_push(item)) std::this_thread::yield();
    }
  });
  std::uint64_t consumer_sum = 0;
  std::uint64_t expected = 0;
  std::uint64_t out_of_order = 0;
  Item item;
  while (expected < kItems) {
    if (!q.try_pop(item)) {
      std::this_thread::yield();
      continue;
    }
    if (item.sequence != expected || item.payload != expected * 2654435761u) ++out_of_order;
    consumer_sum += item.payload;
    ++expected;
  }
  producer.join();
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(consumer_sum, producer_sum);
  EXPECT_TRUE(q.empty_approx());
}

}  // namespace
}  // namespace strata::core
