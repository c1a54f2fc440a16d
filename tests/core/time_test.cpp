#include "strata/core/time.hpp"

#include <gtest/gtest.h>

#include "strata/core/clock.hpp"

namespace strata::core {
namespace {

using namespace literals;

TEST(Time, ArithmeticAndConversions) {
  const Timestamp t = Timestamp::from_seconds(1.5);
  EXPECT_EQ(t.ns, 1'500'000'000);
  EXPECT_EQ((t + 250_ms).ns, 1'750'000'000);
  EXPECT_EQ((t + 250_ms) - t, 250_ms);
  EXPECT_DOUBLE_EQ((2_s).to_seconds(), 2.0);
  EXPECT_EQ(Duration::from_seconds(-0.0000000016).ns, -2);
  EXPECT_LT(1_us, 1_ms);
}

TEST(Time, SimulatedClockOnlyMovesForward) {
  SimulatedClock clock(Timestamp::from_seconds(10.0));
  EXPECT_TRUE(clock.advance_to(Timestamp::from_seconds(11.0)));
  EXPECT_FALSE(clock.advance_to(Timestamp::from_seconds(10.5)));
  EXPECT_EQ(clock.now(), Timestamp::from_seconds(11.0));
}

TEST(Time, MonotonicClockDoesNotGoBack) {
  MonotonicClock clock;
  Timestamp previous = clock.now();
  for (int i = 0; i < 1000; ++i) {
    const Timestamp now = clock.now();
    ASSERT_GE(now, previous);
    previous = now;
  }
  EXPECT_GT(previous.ns, 0);
}

}  // namespace
}  // namespace strata::core
