// MineWorld::render_depth against one raycast per pixel, in each kind of cell, and its checks.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "look_at.hpp"
#include "strata/core/alloc_guard.hpp"
#include "strata/core/random.hpp"
#include "strata/sim/flights/roadway_flight.hpp"
#include "strata/sim/sensor_mount.hpp"
#include "strata/sim/world/mine_world.hpp"

namespace strata::sim::world {
namespace {

struct Images {
  std::vector<float> depth_m, albedo;
  explicit Images(const PinholeIntrinsics& k)
      : depth_m(static_cast<std::size_t>(k.width_px * k.height_px)), albedo(depth_m.size()) {}
  DepthImageView view() { return {depth_m, albedo}; }
};

// Renders a half-size D435i frame (same field of view; quicker under sanitizers and qemu) and compares
// sampled pixels with a ray cast through the pixel.
void expect_render_matches_raycast(const MineWorld& mine, const Eigen::Isometry3d& T_world_camera,
                                   double max_range_m = 60.0, int min_hits = 1500) {
  const PinholeIntrinsics k{424, 240, 212.0, 212.0, 211.5, 119.5};
  Images images(k);
  ASSERT_TRUE(mine.render_depth(T_world_camera, k, max_range_m, images.view()).ok());
  core::Rng rng(3);
  int hits = 0;
  for (int n = 0; n < 2000; ++n) {
    const int col = static_cast<int>(rng.below(static_cast<std::uint64_t>(k.width_px)));
    const int row = static_cast<int>(rng.below(static_cast<std::uint64_t>(k.height_px)));
    const Eigen::Vector3d ray_camera((col - k.cx_px) / k.fx_px, (row - k.cy_px) / k.fy_px, 1.0);
    const auto hit =
        mine.raycast(T_world_camera.translation(), T_world_camera.rotation() * ray_camera.normalized(), max_range_m);
    const std::size_t index = static_cast<std::size_t>(row * k.width_px + col);
    if (!hit) {
      EXPECT_EQ(images.depth_m[index], 0.0f) << col << "," << row;
      continue;
    }
    ++hits;
    const double depth_m = hit->range_m / ray_camera.norm();
    EXPECT_NEAR(static_cast<double>(images.depth_m[index]), depth_m, 1e-5 * depth_m + 1e-6) << col << "," << row;
    // The renderer looks textures up at float coordinates relative to the camera: about 1e-5 lattice
    // cells at 15 m (90 cells out at 6 per metre), times a slope of at most 2 per cell and layer weights
    // of 0.12 in all, bounds the error near 1e-5 (1.3e-6 seen over the tests' samples). The depth keeps
    // its tolerance (float rays from double, 6e-6 m seen; the camera reports millimetres).
    EXPECT_NEAR(static_cast<double>(images.albedo[index]), hit->albedo, 1e-5) << col << "," << row;
  }
  EXPECT_GT(hits, min_hits);
}

TEST(MineRender, DepthEqualsRaycastInTheStraightRoadway) {
  auto mine = std::move(MineWorld::create({}, 11)).value();
  expect_render_matches_raycast(*mine, testing::look_level(Eigen::Vector3d(30.0, 0.3, 2.0), 0.05));
  // Near a wall, looking back towards face A and slightly up.
  expect_render_matches_raycast(
      *mine, testing::look_along(Eigen::Vector3d(12.0, -1.5, 3.7), Eigen::Vector3d(-1.0, 0.3, 0.2),
                                 Eigen::Vector3d(-0.3, -1.0, 0.0)));
}

// The benchmark's range (10 m) cuts the view down the roadway, and close to a support set the image is
// mostly supports; a camera above the supports' opening (between two sets) is traced pixel by pixel.
TEST(MineRender, DepthEqualsRaycastAtShortRangeAmongSupportsAndAboveTheirOpening) {
  auto mine = std::move(MineWorld::create({}, 11)).value();
  expect_render_matches_raycast(*mine, testing::look_level(Eigen::Vector3d(30.0, 0.0, 2.0), 0.0), 10.0, 1000);
  expect_render_matches_raycast(
      *mine, testing::look_along(Eigen::Vector3d(33.5, 0.5, 2.5), Eigen::Vector3d(1.0, 0.6, 0.4),
                                 Eigen::Vector3d(0.6, -1.0, 0.0)));
  expect_render_matches_raycast(*mine, testing::look_level(Eigen::Vector3d(32.0, -1.0, 3.9), 0.4));
}

TEST(MineRender, DepthEqualsRaycastThroughTheArcAndTheChamber) {
  auto mine = std::move(MineWorld::create({}, 11)).value();
  const double arc_station_m = 90.0;
  Eigen::Vector3d p = mine->centreline_point(arc_station_m);
  p.z() = 2.0;
  expect_render_matches_raycast(*mine, testing::look_level(p, mine->centreline_heading_rad(arc_station_m)));
  // From the roadway before the chamber, looking into it at an angle.
  p = mine->centreline_point(150.0);
  p.z() = 1.5;
  expect_render_matches_raycast(*mine, testing::look_level(p, mine->centreline_heading_rad(150.0) + 0.3));
  p = mine->centreline_point(mine->geometry().chamber_station_m) + Eigen::Vector3d(1.0, 2.0, 1.0);
  expect_render_matches_raycast(*mine, testing::look_level(p, -2.0));
}

// The benchmark's flight (tests/sim/scene/bench_scene.cpp): 2 m above the floor at 1 m/s from face A
// to face B, the depth camera looking forward 10 cm ahead of the body, the D435i's render range. Poses
// every 1/24 of the flight cover both straight roadways among their supports, the arc, the chamber and
// the approach to face B, with the vehicle's tilt in the corners; at each, 2000 sampled pixels of the
// row-by-row renderer must agree with a ray traced through the cells (depth to 1e-5 relative, albedo
// to 1e-5, the same misses).
TEST(MineRender, DepthEqualsRaycastAlongTheWholeFlight) {
  auto mine = std::move(MineWorld::create({}, 1)).value();
  auto flight = roadway_flight(mine->centreline_waypoints(), 2.0, 1.0);
  ASSERT_TRUE(flight.ok());
  SensorMount mount;
  Eigen::Matrix3d R_body_optical;
  R_body_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  mount.q_body_sensor = Eigen::Quaterniond(R_body_optical);
  mount.p_body_sensor_m = {0.1, 0.0, 0.0};
  constexpr int kPoses = 24;
  for (int k = 0; k < kPoses; ++k) {
    const double t_s = (k + 0.5) * flight.value().duration_s() / kPoses;
    SCOPED_TRACE(t_s);
    expect_render_matches_raycast(*mine, T_world_sensor(flight.value(), mount, t_s), 15.2, 1000);
  }
}

// Poses along the benchmark's flight (as above), for the tests below.
std::vector<Eigen::Isometry3d> flight_poses(const MineWorld& mine, int count) {
  const auto flight = roadway_flight(mine.centreline_waypoints(), 2.0, 1.0);
  SensorMount mount;
  Eigen::Matrix3d R_body_optical;
  R_body_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  mount.q_body_sensor = Eigen::Quaterniond(R_body_optical);
  mount.p_body_sensor_m = {0.1, 0.0, 0.0};
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < count; ++k) {
    poses.push_back(T_world_sensor(flight.value(), mount, (k + 0.5) * flight.value().duration_s() / count));
  }
  return poses;
}

// The eight-lane kernel (AVX2, where the processor has it) and the four-lane one draw the same bits.
TEST(MineRender, KernelWidthsGiveTheSameImage) {
  auto mine = std::move(MineWorld::create({}, 1)).value();
  const PinholeIntrinsics k;
  Images widest(k), four(k);
  for (const Eigen::Isometry3d& T : flight_poses(*mine, 12)) {
    mine->set_render_lanes(MineWorld::RenderLanes::widest);
    ASSERT_TRUE(mine->render_depth(T, k, 15.2, widest.view()).ok());
    mine->set_render_lanes(MineWorld::RenderLanes::four);
    ASSERT_TRUE(mine->render_depth(T, k, 15.2, four.view()).ok());
    EXPECT_EQ(widest.depth_m, four.depth_m);
    EXPECT_EQ(widest.albedo, four.albedo);
  }
}

// With the D435i's dark limit the renderer may skip albedo it knows is bright enough: the depth is the
// same bits and every pixel up to the limit's depth passes or fails the dark test as with the albedo.
TEST(MineRender, ADarkLimitKeepsTheDepthAndTheDarkPixels) {
  auto mine = std::move(MineWorld::create({}, 1)).value();
  const PinholeIntrinsics k;
  Images full(k), limited(k);
  const float dark_per_m2 = 0.0015f, max_depth_m = 10.0f;
  int skipped = 0, dark = 0;
  for (const Eigen::Isometry3d& T : flight_poses(*mine, 12)) {
    ASSERT_TRUE(mine->render_depth(T, k, 15.2, full.view()).ok());
    const DepthImageView view{limited.depth_m, limited.albedo, static_cast<double>(dark_per_m2),
                              static_cast<double>(max_depth_m)};
    ASSERT_TRUE(mine->render_depth(T, k, 15.2, view).ok());
    ASSERT_EQ(full.depth_m, limited.depth_m);
    for (std::size_t i = 0; i < full.depth_m.size(); ++i) {
      const float z = full.depth_m[i];
      if (!(z > 0.0f && z <= max_depth_m)) continue;
      const bool full_dark = full.albedo[i] < dark_per_m2 * z * z;
      ASSERT_EQ(full_dark, limited.albedo[i] < dark_per_m2 * z * z) << i;
      skipped += limited.albedo[i] != full.albedo[i];
      dark += full_dark;
    }
  }
  EXPECT_GT(skipped, 100000);  // the point of the limit
  EXPECT_GT(dark, 100);        // and the test has dark pixels to keep
}

TEST(MineRender, SameSeedSameImageAndNoAllocation) {
  auto a = std::move(MineWorld::create({}, 21)).value();
  auto b = std::move(MineWorld::create({}, 21)).value();
  const PinholeIntrinsics k;
  Images ia(k), ib(k);
  const Eigen::Isometry3d T = testing::look_level(Eigen::Vector3d(60.0, 0.0, 2.0), 0.1);
  {
    const core::ScopedAllocationFreeze freeze;
    ASSERT_TRUE(a->render_depth(T, k, 60.0, ia.view()).ok());
    EXPECT_EQ(freeze.allocations(), 0u);
  }
  ASSERT_TRUE(b->render_depth(T, k, 60.0, ib.view()).ok());
  EXPECT_EQ(ia.depth_m, ib.depth_m);
  EXPECT_EQ(ia.albedo, ib.albedo);
}

TEST(MineRender, WrongImageSizeIsRefusedAndACameraOutsideSeesNothing) {
  auto mine = std::move(MineWorld::create({}, 1)).value();
  PinholeIntrinsics k;
  k.width_px = 8;
  k.height_px = 4;
  k.cx_px = 3.5;
  k.cy_px = 1.5;
  std::vector<float> depth(31, 1.0f), albedo(32, 1.0f);
  const Eigen::Isometry3d inside = testing::look_level(Eigen::Vector3d(30.0, 0.0, 2.0), 0.0);
  EXPECT_EQ(mine->render_depth(inside, k, 50.0, {depth, {}}).code(), core::ErrorCode::invalid_argument);
  depth.resize(32);
  EXPECT_EQ(mine->render_depth(inside, k, 50.0, {depth, std::span<float>(albedo).first(5)}).code(),
            core::ErrorCode::invalid_argument);
  const Eigen::Isometry3d outside = testing::look_level(Eigen::Vector3d(30.0, 20.0, 2.0), 0.0);
  ASSERT_TRUE(mine->render_depth(outside, k, 50.0, {depth, albedo}).ok());
  for (float v : depth) EXPECT_EQ(v, 0.0f);
  ASSERT_TRUE(mine->render_depth(inside, k, 200.0, {depth, {}}).ok());  // the arc's outer wall is about 60 m away
  for (float v : depth) EXPECT_GT(v, 0.0f);
}

}  // namespace
}  // namespace strata::sim::world
