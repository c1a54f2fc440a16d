#include "strata/core/buffer_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <thread>

#include "strata/core/spsc_queue.hpp"

namespace strata::core {
namespace {

TEST(BufferPool, AcquireUntilExhaustedThenRelease) {
  BufferPool pool;
  ASSERT_TRUE(pool.init(3, 848 * 480 * 2, "depth").ok());
  BufferHandle a = pool.acquire(), b = pool.acquire(), c = pool.acquire();
  ASSERT_TRUE(a.valid() && b.valid() && c.valid());
  EXPECT_EQ(pool.data(a).size(), 848u * 480u * 2u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(pool.data(a).data()) % 64, 0u);
  EXPECT_FALSE(pool.acquire().valid());
  EXPECT_EQ(pool.exhausted_count(), 1u);
  EXPECT_TRUE(pool.release(b));
  EXPECT_TRUE(pool.acquire().valid());
  EXPECT_EQ(pool.in_use(), 3u);
}

TEST(BufferPool, DoubleAndStaleReleaseRefused) {
  BufferPool pool;
  ASSERT_TRUE(pool.init(2, 16, "test").ok());
  const BufferHandle h = pool.acquire();
  EXPECT_TRUE(pool.release(h));
  EXPECT_FALSE(pool.release(h));            // double release
  EXPECT_TRUE(pool.data(h).empty());        // stale handle sees nothing
  const BufferHandle again = pool.acquire();
  EXPECT_FALSE(pool.release(h));            // old generation of a reused buffer
  EXPECT_TRUE(pool.release(again));
  EXPECT_FALSE(pool.release(BufferHandle{}));
  EXPECT_EQ(pool.bad_release_count(), 3u);
  EXPECT_EQ(pool.in_use(), 0u);
}

TEST(BufferPool, InitErrorsNameThePool) {
  BufferPool pool;
  const InitStatus s = pool.init(0, 16, "gimbal frames");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("gimbal frames"), std::string::npos);
}

// Handles travel through an SPSC queue from a producer that fills buffers to a consumer that checks
// and releases them: the pattern of a camera driver and its consumer.
TEST(BufferPool, HandlesThroughQueueAcrossThreads) {
  constexpr int kFrames = 20000;
  BufferPool pool;
  ASSERT_TRUE(pool.init(8, 4096, "frames").ok());
  static SpscQueue<BufferHandle, 16> q;
  std::thread producer([&] {
    for (int i = 0; i < kFrames; ++i) {
      BufferHandle h;
      while (!(h = pool.acquire()).valid()) std::this_thread::yield();
      std::memset(pool.data(h).data(), i & 0xFF, 4096);
      while (!q.try_push(h)) std::this_thread::yield();
    }
  });
  int received = 0, corrupt = 0;
  while (received < kFrames) {
    BufferHandle h;
    if (!q.try_pop(h)) {
      std::this_thread::yield();
      continue;
    }
    const auto bytes = pool.data(h);
    if (bytes.size() != 4096 || bytes[4095] != std::byte(received & 0xFF)) ++corrupt;
    EXPECT_TRUE(pool.release(h));
    ++received;
  }
  producer.join();
  EXPECT_EQ(corrupt, 0);
  EXPECT_EQ(pool.in_use(), 0u);
  EXPECT_EQ(pool.bad_release_count(), 0u);
}

}  // namespace
}  // namespace strata::core
