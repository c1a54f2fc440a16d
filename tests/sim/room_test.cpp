#include "strata/sim/room.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace strata::sim {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Room, WallsAlongTheAxes) {
  const Room room;
  EXPECT_NEAR(*room.range_m(2.0, 2.0, 0.0), 6.0, 1e-9);
  EXPECT_NEAR(*room.range_m(2.0, 2.0, kPi / 2), 3.0, 1e-9);
  EXPECT_NEAR(*room.range_m(2.0, 2.0, kPi), 2.0, 1e-9);
  EXPECT_NEAR(*room.range_m(2.0, 2.0, -kPi / 2), 2.0, 1e-9);
  EXPECT_NEAR(*room.range_m(2.0, 2.0, kPi / 4), 3.0 * std::numbers::sqrt2, 1e-9);  // hits y = 5 at x = 5
}

TEST(Room, PillarShadowsTheWall) {
  const Room room;
  // From (2, 3) looking along +x: the pillar's face at x = 5.3.
  EXPECT_NEAR(*room.range_m(2.0, 3.0, 0.0), 3.3, 1e-9);
  // Just past its edge the wall is seen again.
  EXPECT_NEAR(*room.range_m(2.0, 3.25, 0.0), 6.0, 1e-9);
  // Looking back from beyond it: the far face at x = 5.7.
  EXPECT_NEAR(*room.range_m(7.0, 3.0, kPi), 1.3, 1e-9);
}

TEST(Room, OutsideOrInsideThePillarHasNoRange) {
  const Room room;
  EXPECT_FALSE(room.range_m(-1.0, 2.0, 0.0));
  EXPECT_FALSE(room.range_m(5.5, 3.0, 0.0));
}

}  // namespace
}  // namespace strata::sim
