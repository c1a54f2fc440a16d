#include "strata/core/random.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace strata::core {
namespace {

TEST(Rng, SameSeedSameSequenceOnEveryPlatform) {
  Rng a(42), b(42), c(43);
  // Fixed reference values: a change here changes every simulation and replay.
  const std::uint64_t first = a.next_u64();
  EXPECT_EQ(first, b.next_u64());
  EXPECT_NE(first, c.next_u64());
  Rng reference(1);
  EXPECT_EQ(reference.next_u64(), 0xB3F2AF6D0FC710C5ull);
}

TEST(Rng, NormalHasUnitVariance) {
  Rng rng(3);
  double sum = 0, sum_sq = 0;
  constexpr int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(sum_sq / n - mean * mean, 1.0, 0.02);
}

TEST(Rng, BelowIsInRange) {
  Rng rng(5);
  for (int i = 0; i < 10000; ++i) EXPECT_LT(rng.below(7), 7u);
}

}  // namespace
}  // namespace strata::core
