// The world camera over the field: a check-point target appears where the distorted pinhole model puts
// it; frames repeat bit for bit and render without allocating.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "scene_helpers.hpp"
#include "strata/core/alloc_guard.hpp"
#include "strata/sim/world/field_world.hpp"
#include "strata/sim/world_camera.hpp"

namespace strata::sim {
namespace {

using core::Timestamp;

const world::FieldWorld& field() {
  static const auto w = std::move(world::FieldWorld::create({}, 1)).value();
  return *w;
}

WorldCameraIntrinsics small_distorted_camera() {
  WorldCameraIntrinsics k;
  k.width_px = 320;
  k.height_px = 240;
  k.fx = 400.0;
  k.fy = 402.0;
  k.cx = 166.5;
  k.cy = 114.5;
  k.k1 = -0.12;
  k.k2 = 0.03;
  k.p1 = 0.001;
  k.p2 = -0.0015;
  k.k3 = 0.004;
  return k;
}

TEST(WorldCamera, UnprojectInvertsProject) {
  const WorldCameraIntrinsics k = small_distorted_camera();
  for (double u = 0.0; u < 320.0; u += 31.0) {
    for (double v = 0.0; v < 240.0; v += 23.0) {
      double u2 = 0, v2 = 0;
      ASSERT_TRUE(k.project(k.unproject(u, v), u2, v2));
      EXPECT_NEAR(u2, u, 1e-6);
      EXPECT_NEAR(v2, v, 1e-6);
    }
  }
}

TEST(WorldCamera, ACheckPointTargetIsWhereTheCameraModelPutsIt) {
  const world::CheckPoint& cp = field().check_points()[5];
  // 30 m above the target, off to one side and a little tilted, so that the target lands off-centre
  // where the distortion moves it by several pixels.
  const testing::StaticTrajectory vehicle(cp.p_world_m + Eigen::Vector3d(8.0, -4.0, 30.0),
                                          testing::yaw_pitch_roll(0.3, 0.06, -0.04));
  WorldCameraConfig config;
  config.scene = {&field(), &vehicle};
  config.intrinsics = small_distorted_camera();
  config.intrinsics.k1 = -0.25;
  WorldCamera camera(config, nullptr);
  const Timestamp t = Timestamp::from_seconds(2.0);
  std::vector<std::byte> image(camera.format().frame_bytes());
  camera.render(image, t, 0);
  double u = 0, v = 0;
  ASSERT_TRUE(camera.project(cp.p_world_m, t, u, v));
  ASSERT_GT(u, 10.0);
  ASSERT_LT(u, 310.0);
  ASSERT_GT(v, 10.0);
  ASSERT_LT(v, 230.0);
  WorldCameraIntrinsics pinhole = config.intrinsics;
  pinhole.k1 = pinhole.k2 = pinhole.p1 = pinhole.p2 = pinhole.k3 = 0.0;
  double u0 = 0, v0 = 0;
  ASSERT_TRUE(pinhole.project(camera.T_world_camera(t).inverse() * cp.p_world_m, u0, v0));
  EXPECT_GT(std::hypot(u - u0, v - v0), 2.0);  // the distortion matters here
  // Points 0.1 m (1.3 px) from the centre into each quadrant: white where east and north offsets have
  // the same sign, black otherwise.
  const auto grey_at = [&](const Eigen::Vector3d& p) {
    double pu = 0, pv = 0;
    EXPECT_TRUE(camera.project(p, t, pu, pv));
    const std::size_t i = (static_cast<std::size_t>(std::lround(pv)) * 320 + static_cast<std::size_t>(std::lround(pu))) * 3;
    return std::to_integer<int>(image[i]);
  };
  for (const double dx : {-0.1, 0.1, -0.35, 0.35}) {
    for (const double dy : {-0.1, 0.1, -0.35, 0.35}) {
      const bool white = (dx > 0) == (dy > 0);
      const int grey = grey_at(cp.p_world_m + Eigen::Vector3d(dx, dy, 0.0));
      if (white) {
        EXPECT_GT(grey, 200) << dx << " " << dy;
      } else {
        EXPECT_LT(grey, 100) << dx << " " << dy;
      }
    }
  }
}

TEST(WorldCamera, FieldColoursDependOnTheMaterial) {
  const testing::StaticTrajectory vehicle(Eigen::Vector3d(200.0, 150.0, 200.0), Eigen::Quaterniond::Identity());
  WorldCameraConfig config;
  config.scene = {&field(), &vehicle};
  config.intrinsics.width_px = 64;
  config.intrinsics.height_px = 48;
  config.intrinsics.fx = config.intrinsics.fy = 40.0;
  config.intrinsics.cx = 31.5;
  config.intrinsics.cy = 23.5;
  WorldCamera camera(config, nullptr);
  std::vector<std::byte> image(camera.format().frame_bytes());
  camera.render(image, Timestamp{}, 0);
  // Looking down on crops, grass and roads from 200 m: green dominates somewhere, red somewhere less.
  int greenish = 0;
  for (std::size_t i = 0; i < image.size(); i += 3) {
    const int r = std::to_integer<int>(image[i]), g = std::to_integer<int>(image[i + 1]), b = std::to_integer<int>(image[i + 2]);
    if (g > r + 10 && g > b + 10) ++greenish;
  }
  EXPECT_GT(greenish, 64 * 48 / 10);
}

TEST(WorldCamera, FramesRepeatAndRenderWithoutAllocating) {
  const testing::StaticTrajectory vehicle(Eigen::Vector3d(120.0, 100.0, 80.0), testing::yaw_pitch_roll(1.0, 0.1, 0.0));
  WorldCameraConfig config;
  config.scene = {&field(), &vehicle};
  config.intrinsics = small_distorted_camera();
  config.intrinsics.width_px = 160;
  config.intrinsics.height_px = 120;
  config.intrinsics.cx = 80.5;
  config.intrinsics.cy = 58.5;
  WorldCamera camera(config, nullptr);
  std::vector<std::byte> a(camera.format().frame_bytes()), b(a.size());
  camera.render(a, Timestamp::from_seconds(1.0), 0);
  {
    core::ScopedAllocationFreeze freeze;
    camera.render(b, Timestamp::from_seconds(1.0), 1);
    EXPECT_EQ(freeze.allocations(), 0u);
  }
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace strata::sim
