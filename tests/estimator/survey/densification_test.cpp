// Densification (paper 000 §III.A–B, OpenREALM §3.3) on ground rendered into three posed views 50 m up:
// the reference, one 8 m east and one 6 m north flying the other way (turned 180 deg, slightly rolled).
// The dense points must lie on the true surface, points seen by only one neighbour must go, and so must
// everything when a neighbour's pose is wrong.
#include "strata/estimator/survey/densification.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "strata/core/alloc_guard.hpp"
#include "strata/core/random.hpp"
#include "survey/synthetic_ground.hpp"

namespace strata::estimator::survey {
namespace {

using testing::HeightField;

struct Scene {
  SurveyCamera camera = testing::test_camera();
  std::array<Eigen::Isometry3d, 3> poses;
  std::array<Image8, 3> images;
  Image8 colour;
  std::vector<TiePoint> ties;
  const HeightField* height = nullptr;

  explicit Scene(const HeightField& h) : height(&h) {
    poses = {testing::nadir_pose({0.0, 0.0, 50.0}, 0.0), testing::nadir_pose({8.0, 0.3, 50.4}, 2.0),
             testing::nadir_pose({-0.5, 6.0, 49.7}, 180.0, 1.5)};
    for (std::size_t k = 0; k < 3; ++k) images[k] = testing::render(camera, poses[k], h);
    // The reference's colour: a recognisable function of its grey.
    colour.width = camera.width_px;
    colour.height = camera.height_px;
    colour.channels = 3;
    for (std::uint8_t g : images[0].pixels) colour.pixels.insert(colour.pixels.end(), {g, static_cast<std::uint8_t>(255 - g), 7});
    // Tie points on a jittered 24 px lattice, at their true world points plus 2 cm of noise.
    core::Rng rng(7);
    for (int y = 12; y < camera.height_px; y += 24)
      for (int x = 12; x < camera.width_px; x += 24) {
        const Eigen::Vector2d px(x + rng.uniform(-6.0, 6.0), y + rng.uniform(-6.0, 6.0));
        const Eigen::Vector3d p = testing::cut_surface(poses[0].translation(), testing::pixel_ray(camera, poses[0], px), h);
        ties.push_back({px, p + Eigen::Vector3d(rng.normal(0.0, 0.02), rng.normal(0.0, 0.02), rng.normal(0.0, 0.02))});
      }
  }
  PosedView view(std::size_t k) const { return {&images[k], k == 0 ? &colour : nullptr, camera, poses[k]}; }
  std::vector<PosedView> neighbours() const { return {view(1), view(2)}; }
};

struct SurfaceError {
  double max_m = 0.0;
  double rms_m = 0.0;
  double rms_normalised = 0.0;  // error / reported sigma
};

SurfaceError surface_error(const std::vector<DensePoint>& points, const HeightField& h) {
  SurfaceError e;
  double ss = 0.0, ssn = 0.0;
  for (const DensePoint& p : points) {
    const double dz = p.p_world.z() - h(p.p_world.x(), p.p_world.y());
    e.max_m = std::max(e.max_m, std::fabs(dz));
    ss += dz * dz;
    ssn += dz * dz / p.variance_m2;
  }
  e.rms_m = std::sqrt(ss / static_cast<double>(points.size()));
  e.rms_normalised = std::sqrt(ssn / static_cast<double>(points.size()));
  return e;
}

std::size_t grid_points(const std::vector<DensePoint>& points) {
  return static_cast<std::size_t>(std::count_if(points.begin(), points.end(), [](const DensePoint& p) { return !p.from_tie_point; }));
}

void expect_counts_add_up(const DensificationCounts& c) {
  EXPECT_EQ(c.grid_points_tried, c.grid_points_kept + c.rejected_no_plane + c.rejected_low_texture +
                                     c.rejected_no_match + c.rejected_unsupported);
  EXPECT_EQ(c.grid_points_matched, c.grid_points_kept + c.rejected_unsupported);
  EXPECT_EQ(c.tie_points_tried, c.tie_points_kept + c.tie_points_rejected);
  EXPECT_EQ(c.searches, c.search_outside_image + c.search_low_ncc + c.search_at_range_end + c.search_weak_geometry +
                            c.search_matched);
}

void print(const char* what, const DensificationCounts& c, const SurfaceError& e) {
  std::printf("%s: grid tried %llu matched %llu kept %llu (no plane %llu, texture %llu, no match %llu, unsupported %llu); "
              "ties %llu/%llu; searches %llu matched %llu outside %llu ncc %llu end %llu weak %llu; "
              "error max %.3f rms %.3f m, rms/sigma %.2f\n",
              what, static_cast<unsigned long long>(c.grid_points_tried), static_cast<unsigned long long>(c.grid_points_matched),
              static_cast<unsigned long long>(c.grid_points_kept), static_cast<unsigned long long>(c.rejected_no_plane),
              static_cast<unsigned long long>(c.rejected_low_texture), static_cast<unsigned long long>(c.rejected_no_match),
              static_cast<unsigned long long>(c.rejected_unsupported), static_cast<unsigned long long>(c.tie_points_kept),
              static_cast<unsigned long long>(c.tie_points_tried), static_cast<unsigned long long>(c.searches),
              static_cast<unsigned long long>(c.search_matched), static_cast<unsigned long long>(c.search_outside_image),
              static_cast<unsigned long long>(c.search_low_ncc), static_cast<unsigned long long>(c.search_at_range_end),
              static_cast<unsigned long long>(c.search_weak_geometry), e.max_m, e.rms_m, e.rms_normalised);
}

const Scene& rolling_scene() {
  static const Scene scene(testing::rolling_ground());
  return scene;
}

const Scene& flat_scene() {
  static const Scene scene(testing::flat_ground());
  return scene;
}

class DensificationOnGround : public ::testing::TestWithParam<const HeightField*> {};

TEST_P(DensificationOnGround, PointsLieOnTheTrueSurface) {
  const Scene& scene = GetParam() == &testing::flat_ground() ? flat_scene() : rolling_scene();
  Densifier densifier{DensificationConfig{}};
  const std::vector<PosedView> neighbours = scene.neighbours();
  ASSERT_TRUE(densifier.densify(scene.view(0), neighbours, scene.ties).ok());
  const DensificationResult& r = densifier.result();
  const SurfaceError e = surface_error(r.points, *scene.height);
  print("true poses", r.counts, e);
  expect_counts_add_up(r.counts);
  // The grid is 20 x 15 at 16 px; the parts of the reference that both neighbours see are most of it.
  EXPECT_EQ(r.counts.grid_points_tried, 20u * 15u);
  EXPECT_GT(r.counts.grid_points_kept, r.counts.grid_points_tried / 2);
  EXPECT_EQ(grid_points(r.points), r.counts.grid_points_kept);
  EXPECT_GT(r.counts.tie_points_kept, r.counts.tie_points_tried / 2);
  EXPECT_LT(e.max_m, 0.35);
  EXPECT_LT(e.rms_m, 0.08);
  // The variance is a fair scale of the error: on the conservative side (rendered images match better
  // than the 0.3 px the default assumes of real ones), never too small.
  EXPECT_GT(e.rms_normalised, 0.1);
  EXPECT_LT(e.rms_normalised, 3.0);
  for (const DensePoint& p : r.points) EXPECT_GE(p.supporting_views, 2);
}

INSTANTIATE_TEST_SUITE_P(FlatAndRolling, DensificationOnGround,
                         ::testing::Values(&testing::flat_ground(), &testing::rolling_ground()),
                         [](const ::testing::TestParamInfo<const HeightField*>& param_info) {
                           return std::string(param_info.param == &testing::flat_ground() ? "Flat" : "Rolling");
                         });

// Kept points must be seen by both neighbours; where only one sees the ground, points are matched and
// then rejected. With one neighbour, nothing is kept.
TEST(Densification, TwoOtherFramesMustAgree) {
  const Scene& scene = flat_scene();
  Densifier densifier{DensificationConfig{}};
  const std::vector<PosedView> both = scene.neighbours();
  ASSERT_TRUE(densifier.densify(scene.view(0), both, scene.ties).ok());
  const DensificationResult& r = densifier.result();
  EXPECT_GT(r.counts.rejected_unsupported, 50u);
  for (const DensePoint& p : r.points)
    for (const PosedView& n : both) {
      Eigen::Vector2d px;
      ASSERT_TRUE(n.camera.project(n.T_world_camera.inverse() * p.p_world, px));
      EXPECT_TRUE(px.x() >= 0.0 && px.y() >= 0.0 && px.x() < n.camera.width_px && px.y() < n.camera.height_px)
          << p.p_world.transpose();
    }

  const std::vector<PosedView> one = {scene.view(1)};
  ASSERT_TRUE(densifier.densify(scene.view(0), one, scene.ties).ok());
  const DensificationCounts& c = densifier.result().counts;
  print("one neighbour", c, {});
  expect_counts_add_up(c);
  EXPECT_GT(c.search_matched, 150u);  // it does match ...
  EXPECT_EQ(c.grid_points_kept, 0u);  // ... but one frame is not enough
  EXPECT_EQ(c.tie_points_kept, 0u);
  EXPECT_TRUE(densifier.result().points.empty());

  // Asking for one supporting frame keeps those matches: the rule is what rejected them.
  DensificationConfig lenient;
  lenient.min_supporting_views = 1;
  Densifier single(lenient);
  ASSERT_TRUE(single.densify(scene.view(0), one, scene.ties).ok());
  EXPECT_GT(single.result().counts.grid_points_kept, 150u);
}

// A neighbour's pose wrong by a metre along its baseline puts its depths off the other neighbour's; one
// tilted by a degree across its baseline puts the match off the epipolar line: nothing survives.
TEST(Densification, WrongPosesAreRejected) {
  const Scene& scene = flat_scene();
  Densifier densifier{DensificationConfig{}};
  const std::vector<PosedView> good = scene.neighbours();
  ASSERT_TRUE(densifier.densify(scene.view(0), good, scene.ties).ok());
  const std::uint64_t kept_good = densifier.result().counts.grid_points_kept;

  std::vector<PosedView> shifted = good;
  shifted[0].T_world_camera.translation().x() += 1.0;
  ASSERT_TRUE(densifier.densify(scene.view(0), shifted, scene.ties).ok());
  print("neighbour 1 m off", densifier.result().counts, {});
  EXPECT_LE(densifier.result().counts.grid_points_kept * 50, kept_good);
  EXPECT_LE(densifier.result().counts.tie_points_kept * 20, densifier.result().counts.tie_points_tried);

  // Pitched by one degree about its own y axis: its image moves 7 px across its (north-south) baseline.
  std::vector<PosedView> tilted = good;
  tilted[1].T_world_camera.linear() =
      tilted[1].T_world_camera.linear() * Eigen::AngleAxisd(std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  ASSERT_TRUE(densifier.densify(scene.view(0), tilted, scene.ties).ok());
  print("neighbour tilted 1 deg", densifier.result().counts, {});
  EXPECT_LE(densifier.result().counts.grid_points_kept * 50, kept_good);

  // The reference itself 1.5 m off: its rays meet the neighbours' nowhere consistent.
  PosedView reference = scene.view(0);
  reference.T_world_camera.translation().y() += 1.5;
  ASSERT_TRUE(densifier.densify(reference, good, scene.ties).ok());
  print("reference 1.5 m off", densifier.result().counts, {});
  EXPECT_LE(densifier.result().counts.grid_points_kept * 50, kept_good);
}

// Tie points the bundle adjustment got wrong (3 m high) fail the check; the others pass.
TEST(Densification, WrongTiePointsAreRejected) {
  const Scene& scene = flat_scene();
  std::vector<TiePoint> ties = scene.ties;
  for (std::size_t k = 0; k < ties.size(); k += 5) ties[k].p_world.z() += 3.0;
  Densifier densifier{DensificationConfig{}};
  const std::vector<PosedView> neighbours = scene.neighbours();
  ASSERT_TRUE(densifier.densify(scene.view(0), neighbours, ties).ok());
  std::size_t kept = 0;
  for (const DensePoint& p : densifier.result().points) {
    if (!p.from_tie_point) continue;
    ++kept;
    EXPECT_LT(std::fabs(p.p_world.z()), 0.1) << "a wrong tie point was kept";
  }
  EXPECT_EQ(kept, densifier.result().counts.tie_points_kept);
  EXPECT_GT(kept, 50u);
  // The grid around the wrong ones still finds the ground: the search absorbs the tilted local plane.
  const SurfaceError e = surface_error(densifier.result().points, testing::flat_ground());
  EXPECT_LT(e.max_m, 0.35);
}

TEST(Densification, ColourComesFromTheReference) {
  const Scene& scene = flat_scene();
  Densifier densifier{DensificationConfig{}};
  const std::vector<PosedView> neighbours = scene.neighbours();
  ASSERT_TRUE(densifier.densify(scene.view(0), neighbours, scene.ties).ok());
  ASSERT_TRUE(densifier.result().coloured);
  const PosedView ref = scene.view(0);
  for (const DensePoint& p : densifier.result().points) {
    if (p.from_tie_point) continue;
    Eigen::Vector2d px;
    ASSERT_TRUE(ref.camera.project(ref.T_world_camera.inverse() * p.p_world, px));
    const std::uint8_t g = ref.grey->row(static_cast<int>(std::lround(px.y())))[std::lround(px.x())];
    EXPECT_EQ(p.rgb[0], g);
    EXPECT_EQ(p.rgb[1], 255 - g);
    EXPECT_EQ(p.rgb[2], 7);
  }
  PosedView grey_only = ref;
  grey_only.colour = nullptr;
  ASSERT_TRUE(densifier.densify(grey_only, neighbours, scene.ties).ok());
  EXPECT_FALSE(densifier.result().coloured);
  ASSERT_FALSE(densifier.result().points.empty());
  for (const DensePoint& p : densifier.result().points) EXPECT_TRUE(p.rgb[0] == p.rgb[1] && p.rgb[1] == p.rgb[2]);
}

TEST(Densification, BadViewsAreRefusedOrSkipped) {
  const Scene& scene = flat_scene();
  Densifier densifier{DensificationConfig{}};
  const std::vector<PosedView> neighbours = scene.neighbours();
  PosedView no_image = scene.view(0);
  no_image.grey = nullptr;
  const core::Status refused = densifier.densify(no_image, neighbours, scene.ties);
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(std::string(refused.what()).find("reference"), std::string::npos);
  PosedView wrong_colour = scene.view(0);
  wrong_colour.colour = &scene.images[1];  // one channel
  EXPECT_FALSE(densifier.densify(wrong_colour, neighbours, scene.ties).ok());

  Image8 small = scene.images[1];
  small.width = 100;
  std::vector<PosedView> with_bad = neighbours;
  with_bad.push_back(scene.view(1));
  with_bad.back().grey = &small;
  with_bad.push_back(scene.view(2));
  with_bad.back().T_world_camera.translation().x() = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(densifier.densify(scene.view(0), with_bad, scene.ties).ok());
  EXPECT_EQ(densifier.result().counts.neighbours_skipped, 2u);
  EXPECT_GT(densifier.result().counts.grid_points_kept, 100u);

  // Tie points outside the image or not finite are rejected and counted, never used.
  std::vector<TiePoint> ties = scene.ties;
  ties.push_back({Eigen::Vector2d(-5.0, 10.0), Eigen::Vector3d::Zero()});
  ties.push_back({Eigen::Vector2d(50.0, 50.0), Eigen::Vector3d(std::numeric_limits<double>::infinity(), 0.0, 0.0)});
  ASSERT_TRUE(densifier.densify(scene.view(0), neighbours, ties).ok());
  EXPECT_EQ(densifier.result().counts.tie_points_tried, ties.size());
  expect_counts_add_up(densifier.result().counts);
}

TEST(Densification, CapsBoundTheWorkAndFramesDoNotAllocate) {
  const Scene& scene = flat_scene();
  DensificationConfig config;
  config.max_grid_points = 50;
  config.max_tie_points = 20;
  config.max_neighbours = 1;
  Densifier densifier(config);
  const std::vector<PosedView> neighbours = scene.neighbours();
  ASSERT_TRUE(densifier.densify(scene.view(0), neighbours, scene.ties).ok());
  const DensificationCounts& c = densifier.result().counts;
  EXPECT_EQ(c.grid_points_tried, 50u);
  EXPECT_EQ(c.grid_points_over_cap, 250u);
  EXPECT_EQ(c.tie_points_tried, 20u);
  EXPECT_EQ(c.tie_points_over_cap, scene.ties.size() - 20u);
  EXPECT_EQ(c.neighbours_skipped, 1u);
  EXPECT_GT(c.searches, 0u);
  EXPECT_LE(c.searches, 50u + 20u);  // one neighbour: at most one search a point

  // The second frame of the same camera allocates nothing.
  Densifier steady{DensificationConfig{}};
  ASSERT_TRUE(steady.densify(scene.view(0), neighbours, scene.ties).ok());
  const std::vector<DensePoint> first = steady.result().points;
  core::ScopedAllocationFreeze freeze;
  ASSERT_TRUE(steady.densify(scene.view(0), neighbours, scene.ties).ok());
  EXPECT_EQ(freeze.allocations(), 0u);
  ASSERT_EQ(steady.result().points.size(), first.size());
  for (std::size_t k = 0; k < first.size(); ++k) EXPECT_EQ(steady.result().points[k].p_world, first[k].p_world);
}

}  // namespace
}  // namespace strata::estimator::survey
