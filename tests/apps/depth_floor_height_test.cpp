// DepthFloorHeight: a forward-looking depth camera 2 m above the floor of a roadway 3.5 m wide (walls
// down to the floor, in its lower image too) reads its height from the floor alone, with the body
// pitched and rolled, and says nothing when it sees no floor.
#include "strata/apps/navigation/depth_floor_height.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace strata::apps {
namespace {

constexpr int kW = 212, kH = 120;
constexpr double kF = 110.0, kHeight_m = 2.0, kHalfWidth_m = 1.75, kRoof_m = 4.0;

// The D435i's optical frame on the body: x right, y down, z forward (body FLU), 15 cm ahead.
Eigen::Isometry3d T_body_depth() {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);
  R.col(1) = Eigen::Vector3d(0, 0, -1);
  R.col(2) = Eigen::Vector3d(1, 0, 0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(0.15, 0, 0);
  return T;
}

// Depth (z along the optical axis) of each pixel in the roadway: floor z = 0, roof 4 m, walls ±1.75 m.
std::vector<std::uint16_t> render(const Eigen::Matrix3d& R_world_body) {
  std::vector<std::uint16_t> depth(static_cast<std::size_t>(kW * kH), 0);
  const Eigen::Isometry3d T_body_camera = T_body_depth();
  const Eigen::Vector3d o = R_world_body * T_body_camera.translation() + Eigen::Vector3d(0, 0, kHeight_m);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      const Eigen::Vector3d ray_camera((u - (kW - 1) / 2.0) / kF, (v - (kH - 1) / 2.0) / kF, 1.0);
      const Eigen::Vector3d d = R_world_body * (T_body_camera.linear() * ray_camera);
      double s = std::numeric_limits<double>::infinity();
      if (d.z() < 0) s = std::min(s, -o.z() / d.z());
      if (d.z() > 0) s = std::min(s, (kRoof_m - o.z()) / d.z());
      if (d.y() > 0) s = std::min(s, (kHalfWidth_m - o.y()) / d.y());
      if (d.y() < 0) s = std::min(s, (-kHalfWidth_m - o.y()) / d.y());
      if (std::isfinite(s) && s < 10.0) depth[static_cast<std::size_t>(v * kW + u)] = static_cast<std::uint16_t>(std::lround(s * 1000.0));
    }
  }
  return depth;
}

DepthFrameView view_of(const std::vector<std::uint16_t>& depth) {
  DepthFrameView f;
  f.width = kW;
  f.height = kH;
  f.fx = f.fy = kF;
  f.cx = (kW - 1) / 2.0;
  f.cy = (kH - 1) / 2.0;
  f.depth_mm = depth;
  return f;
}

TEST(DepthFloorHeight, ReadsTheHeightFromTheFloorWhateverTheTilt) {
  DepthFloorConfig config;
  config.stride_px = 2;
  DepthFloorHeight floor(T_body_depth(), config);
  for (const double pitch_deg : {0.0, 8.0, -5.0}) {
    for (const double roll_deg : {0.0, 4.0}) {
      const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pitch_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(roll_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
      const std::vector<std::uint16_t> depth = render(R);
      const std::optional<double> h = floor.height_m(view_of(depth), R);
      ASSERT_TRUE(h.has_value()) << "pitch " << pitch_deg << " roll " << roll_deg;
      // Millimetre depths: the floor's median within a few millimetres of the truth.
      EXPECT_NEAR(*h, kHeight_m, 0.01) << "pitch " << pitch_deg << " roll " << roll_deg;
    }
  }
  EXPECT_EQ(floor.counts().no_floor, 0u);
}

TEST(DepthFloorHeight, AFrameWithoutFloorGivesNothing) {
  DepthFloorHeight floor(T_body_depth(), DepthFloorConfig{});
  // Nose up 40°: the whole view is above the horizon (walls and roof).
  const Eigen::Matrix3d nose_up = Eigen::AngleAxisd(-40.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const std::vector<std::uint16_t> depth = render(nose_up);
  EXPECT_FALSE(floor.height_m(view_of(depth), nose_up).has_value());
  const Eigen::Matrix3d level = Eigen::Matrix3d::Identity();
  const std::vector<std::uint16_t> empty(static_cast<std::size_t>(kW * kH), 0);
  EXPECT_FALSE(floor.height_m(view_of(empty), level).has_value());
  EXPECT_EQ(floor.counts().no_floor, 2u);
}

}  // namespace
}  // namespace strata::apps
