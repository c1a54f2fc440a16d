#include "strata/estimator/slam2d/pose2d.hpp"

#include <gtest/gtest.h>

namespace strata::estimator::slam2d {
namespace {

TEST(Pose2d, ComposeThenBetweenGivesTheRelativePoseBack) {
  const Pose2d T_w_a{1.0, -2.0, 3.0};
  const Pose2d T_a_b{0.5, 0.25, -2.5};
  const Pose2d T_w_b = T_w_a * T_a_b;
  const Pose2d back = between(T_w_a, T_w_b);
  EXPECT_NEAR(back.x_m, T_a_b.x_m, 1e-12);
  EXPECT_NEAR(back.y_m, T_a_b.y_m, 1e-12);
  EXPECT_NEAR(back.yaw_rad, T_a_b.yaw_rad, 1e-12);
  // 3.0 - 2.5 = 0.5 rad, and the point (1, 0) of b lands where a's frame puts it.
  EXPECT_NEAR(T_w_b.yaw_rad, 0.5, 1e-12);
  const Eigen::Vector2d p = T_w_b * Eigen::Vector2d(1.0, 0.0);
  const Eigen::Vector2d q = T_w_a * (T_a_b * Eigen::Vector2d(1.0, 0.0));
  EXPECT_NEAR((p - q).norm(), 0.0, 1e-12);
}

TEST(Pose2d, InverseUndoesThePose) {
  const Pose2d T{3.0, 4.0, -1.0};
  const Pose2d I = T * T.inverse();
  EXPECT_NEAR(I.x_m, 0.0, 1e-12);
  EXPECT_NEAR(I.y_m, 0.0, 1e-12);
  EXPECT_NEAR(I.yaw_rad, 0.0, 1e-12);
}

TEST(Pose2d, AnglesWrapIntoTheHalfOpenInterval) {
  constexpr double kPi = 3.14159265358979323846;
  EXPECT_DOUBLE_EQ(wrap_angle_rad(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle_rad(-kPi), kPi);
  EXPECT_NEAR(wrap_angle_rad(3.0 * kPi / 2.0), -kPi / 2.0, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(-7.0), -7.0 + 2.0 * kPi, 1e-12);
}

}  // namespace
}  // namespace strata::estimator::slam2d
