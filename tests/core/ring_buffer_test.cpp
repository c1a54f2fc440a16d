#include "strata/core/ring_buffer.hpp"

#include <gtest/gtest.h>

namespace strata::core {
namespace {

TEST(RingBuffer, OverwritesOldestAndCountsIt) {
  RingBuffer<int, 3> r;
  for (int i = 1; i <= 5; ++i) r.push(i);
  EXPECT_EQ(r.size(), 3u);
  EXPECT_EQ(r.overwritten(), 2u);
  EXPECT_EQ(r.oldest(), 3);
  EXPECT_EQ(r.newest(), 5);
  EXPECT_EQ(r[1], 4);
}

TEST(RingBuffer, PopOldestInOrder) {
  RingBuffer<int, 4> r;
  r.push(7);
  r.push(8);
  int v = 0;
  ASSERT_TRUE(r.pop_oldest(v));
  EXPECT_EQ(v, 7);
  ASSERT_TRUE(r.pop_oldest(v));
  EXPECT_EQ(v, 8);
  EXPECT_FALSE(r.pop_oldest(v));
  EXPECT_TRUE(r.empty());
}

TEST(RingBuffer, WrapsManyTimes) {
  RingBuffer<int, 5> r;
  for (int i = 0; i < 1003; ++i) r.push(i);
  for (std::size_t k = 0; k < r.size(); ++k) EXPECT_EQ(r[k], 998 + static_cast<int>(k));
}

}  // namespace
}  // namespace strata::core
