// The survey's pose stage on rendered ground: a two-strip lawnmower over rolling textured terrain,
// GNSS with seeded noise, a lens with distortion the nominal camera does not know. The frames must all
// be placed, near their true poses, the camera self-calibrated, the tie points on the true surface.
#include <cmath>
#include <algorithm>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "strata/estimator/survey/incremental_reconstruction.hpp"
#include "survey/synthetic_ground.hpp"

namespace strata::estimator::survey {
namespace {

using testing::nadir_pose;
using testing::render;
using testing::rolling_ground;

struct Flight {
  SurveyCamera true_camera;
  std::vector<Eigen::Isometry3d> T_world_camera;
  std::vector<Image8> images;
  std::vector<Eigen::Vector3d> gnss_enu_m;
};

// 640 x 480 with f = 500 px: 12.8 cm a pixel at 50 m.
SurveyCamera vga_camera() {
  SurveyCamera c;
  c.width_px = 640;
  c.height_px = 480;
  c.f_px = 500.0;
  c.cx_px = 319.5;
  c.cy_px = 239.5;
  return c;
}

// Two strips along x, 50 m up: 16 m between frames (75 % forward overlap of the 64 m footprint), 26 m
// between strips; the return strip flies west, camera turned 180 degrees; small seeded tilts.
Flight fly(double gnss_sigma_m, std::uint32_t seed) {
  Flight f;
  f.true_camera = vga_camera();
  f.true_camera.k1 = -0.04;
  std::mt19937 rng(seed);
  std::normal_distribution<double> tilt_deg(0.0, 2.0), gnss(0.0, gnss_sigma_m);
  for (int strip = 0; strip < 2; ++strip) {
    for (int k = 0; k < 6; ++k) {
      const double x = strip == 0 ? 16.0 * k : 16.0 * (5 - k);
      const Eigen::Vector3d position(x, 26.0 * strip, 50.0);
      Eigen::Isometry3d T = nadir_pose(position, strip == 0 ? 0.0 : 180.0, tilt_deg(rng));
      T.linear() = T.linear() * Eigen::AngleAxisd(tilt_deg(rng) * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
      f.T_world_camera.push_back(T);
      f.images.push_back(render(f.true_camera, T, rolling_ground()));
      f.gnss_enu_m.push_back(position + Eigen::Vector3d(gnss(rng), gnss(rng), 2.0 * gnss(rng)));
    }
  }
  return f;
}

SurveyCamera nominal(const SurveyCamera& truth) {
  SurveyCamera c = truth;
  c.f_px = truth.f_px * 1.02;  // EXIF focal lengths are rounded, sensor widths nominal
  c.k1 = c.k2 = 0.0;
  return c;
}

double angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / std::numbers::pi;
}

struct Outcome {
  std::vector<PlacementResult> results;
  FinishReport finish;
  std::vector<PlacedFrame> placed;
  std::vector<Eigen::Vector3d> points;
  SurveyCamera camera;
};

Outcome reconstruct(const Flight& f, const ReconstructionConfig& config, const std::vector<const Image8*>& images) {
  auto created = create_reconstruction(config);
  EXPECT_TRUE(created.ok());
  auto& rec = created.value();
  Outcome out;
  for (std::size_t i = 0; i < images.size(); ++i) {
    FrameInput input;
    input.grey = images[i];
    input.camera = nominal(f.true_camera);
    input.has_gnss = true;
    input.gnss_enu_m = f.gnss_enu_m[std::min(i, f.gnss_enu_m.size() - 1)];
    out.results.push_back(rec->add_frame(input));
  }
  out.finish = rec->finish();
  out.placed = rec->placed_frames();
  out.points = rec->points();
  out.camera = rec->camera();
  return out;
}

std::vector<const Image8*> all_images(const Flight& f) {
  std::vector<const Image8*> images;
  for (const Image8& i : f.images) images.push_back(&i);
  return images;
}

TEST(SurveyReconstruction, PlacesALawnmowerNearTheTruthAndSelfCalibrates) {
  if (!survey_reconstruction_available()) GTEST_SKIP() << "no OpenCV or Ceres in this build";
  const Flight f = fly(1.0, 7);
  ReconstructionConfig config;
  config.max_features = 2000;
  const Outcome out = reconstruct(f, config, all_images(f));

  ASSERT_EQ(out.placed.size(), f.images.size());
  EXPECT_LT(out.finish.reprojection_rms_px, 0.5);
  EXPECT_GT(out.finish.points, 1000u);
  // The 2 % focal error and the unknown k1 are found again (against the 3 % prior on the nominal f).
  EXPECT_NEAR(out.camera.f_px, f.true_camera.f_px, 0.01 * f.true_camera.f_px);
  EXPECT_NEAR(out.camera.k1, f.true_camera.k1, 0.005);

  // Absolute: the block sits where its GNSS puts it. With 1 m (2 m vertical) of noise on 12 frames over
  // 80 x 26 m, its tilt is uncertain by about 1 degree, its position by about half a metre.
  std::vector<Eigen::Vector3d> estimated, truth;
  double position_sum2 = 0.0, worst_angle_deg = 0.0;
  for (const PlacedFrame& p : out.placed) {
    const Eigen::Isometry3d& T_true = f.T_world_camera[p.input_index];
    estimated.push_back(p.T_world_camera.translation());
    truth.push_back(T_true.translation());
    position_sum2 += (p.T_world_camera.translation() - T_true.translation()).squaredNorm();
    worst_angle_deg = std::max(worst_angle_deg, angle_deg(p.T_world_camera.linear(), T_true.linear()));
  }
  EXPECT_LT(std::sqrt(position_sum2 / static_cast<double>(out.placed.size())), 2.0);
  EXPECT_LT(worst_angle_deg, 2.5);

  // Relative: once the block's similarity to the truth is taken out (GNSS fixes its scale to about 1 %),
  // the camera centres agree to centimetres, and the tie points lie on the true surface to what the
  // self-calibrated focal length allows (nadir views couple it with height: 0.5 % of f is 25 cm at 50 m).
  const GeoreferenceFit to_truth = fit_georeference(estimated, truth, 1.0);
  ASSERT_FALSE(to_truth.degenerate);
  EXPECT_LT(std::hypot(to_truth.rms_horizontal_m, to_truth.rms_vertical_m), 0.05);
  EXPECT_NEAR(to_truth.similarity.scale, 1.0, 0.03);
  std::vector<double> errors;
  for (const Eigen::Vector3d& p_estimated : out.points) {
    const Eigen::Vector3d p = to_truth.similarity.apply(p_estimated);
    errors.push_back(std::abs(p.z() - rolling_ground()(p.x(), p.y())));
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.3);  // the relief is 4 m peak to peak
  EXPECT_LT(errors[errors.size() * 95 / 100], 0.4);
}

TEST(SurveyReconstruction, AFrameThatMatchesNothingIsReportedAndTheSurveyGoesOn) {
  if (!survey_reconstruction_available()) GTEST_SKIP() << "no OpenCV or Ceres in this build";
  const Flight f = fly(1.0, 11);
  // The fourth frame sees other ground (far away): it matches nothing.
  const Image8 elsewhere = render(f.true_camera, nadir_pose(Eigen::Vector3d(5000.0, 5000.0, 50.0), 0.0), rolling_ground());
  std::vector<const Image8*> images = all_images(f);
  images.insert(images.begin() + 3, &elsewhere);
  Flight with_gnss = f;
  with_gnss.gnss_enu_m.insert(with_gnss.gnss_enu_m.begin() + 3, f.gnss_enu_m[3]);
  ReconstructionConfig config;
  config.max_features = 2000;
  const Outcome out = reconstruct(with_gnss, config, images);
  EXPECT_EQ(out.results[3].placement, FramePlacement::no_match);
  EXPECT_NE(out.results[3].message.find("no placed frame verified a match"), std::string::npos);
  EXPECT_EQ(out.placed.size(), f.images.size());  // every real frame, the stray one left out
  for (const PlacedFrame& p : out.placed) EXPECT_NE(p.input_index, 3u);
}

TEST(SurveyReconstruction, RefusesAnImageOfAnotherSizeAndABadConfig) {
  if (!survey_reconstruction_available()) GTEST_SKIP() << "no OpenCV or Ceres in this build";
  ReconstructionConfig bad;
  bad.min_inliers = 3;
  EXPECT_FALSE(create_reconstruction(bad).ok());

  const SurveyCamera camera = vga_camera();
  const Image8 image = render(camera, nadir_pose(Eigen::Vector3d(0.0, 0.0, 50.0), 0.0), rolling_ground());
  auto rec = std::move(create_reconstruction(ReconstructionConfig{}).value());
  FrameInput input;
  input.grey = &image;
  input.camera = camera;
  EXPECT_EQ(rec->add_frame(input).placement, FramePlacement::first_frame);
  Image8 small;
  small.width = 320;
  small.height = 240;
  small.channels = 1;
  small.pixels.assign(320 * 240, 128);
  input.grey = &small;
  input.camera.width_px = 320;
  input.camera.height_px = 240;
  const PlacementResult r = rec->add_frame(input);
  EXPECT_EQ(r.placement, FramePlacement::no_features);
  EXPECT_NE(r.message.find("320x240"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace strata::estimator::survey
