// The image front end (OpenCV): rectification of the EuRoC calibration checked with synthetic points,
// and the pipeline on real EuRoC images with bad files among them (when the data folder exists).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <ostream>

#include "strata/estimator/stereo/rectification.hpp"
#include "strata/estimator/stereo/stereo_frontend.hpp"
#include "synthetic_scene.hpp"

#ifdef STRATA_EUROC_V101_MICRO
#include "strata/estimator/stereo/euroc_dataset.hpp"
#endif

namespace strata::estimator::stereo {

// Test names and failure messages show the detector's name, not its byte.
void PrintTo(FeatureKind kind, std::ostream* os) { *os << to_string(kind); }

namespace {

using test::compose;

TEST(StereoRectification, EurocPairBecomesRowAligned) {
  const StereoRig rig = test::euroc_rig();
  const auto rectified = rectify_stereo(rig);
  ASSERT_TRUE(rectified.ok()) << rectified.error().message;
  const RectifiedStereo& r = rectified.value();
  EXPECT_NEAR(r.camera.baseline_m, 0.1101, 1e-4);  // README: 0.1101 m
  EXPECT_GT(r.camera.fx_px, 300.0);

  // Known points seen through both raw (distorted) cameras: after rectification their rows agree and
  // the disparity gives back the depth; the matcher turns them into the same points.
  core::Rng rng(11);
  const auto scene = test::make_scene(rng, 300, 1.0, 15.0);
  FeatureSet left, right;
  left.reserve(1000, DescriptorMetric::euclidean_float, test::kDescriptorSize);
  right.reserve(1000, DescriptorMetric::euclidean_float, test::kDescriptorSize);
  const RigidTransform T_cam0_cam1 = compose(test::inverse(rig.T_body_cam0), rig.T_body_cam1);
  test::observe(scene, rig.cam0, RigidTransform{}, rng, 0.0, 0.01, left);
  test::observe(scene, rig.cam1, T_cam0_cam1, rng, 0.0, 0.01, right);
  rectify_features(left, rig.cam0, r.R_rect0_cam0, r.camera);
  rectify_features(right, rig.cam1, r.R_rect1_cam1, r.camera);
  StereoMatcher matcher(rig, r, StereoMatchConfig{}, 1000);
  std::vector<StereoLandmark> landmarks;
  const StereoMatchStats stats = matcher.match(left, right, landmarks);
  EXPECT_GE(stats.matches, 250u);
  EXPECT_LT(stats.reprojection_max_px, 1e-3);
  double worst_relative = 0.0;
  for (const StereoLandmark& lm : landmarks) {
    const Vec3 p_cam0 = r.R_rect0_cam0.transpose() * lm.p_rect0_m;
    double best = 1e9;
    Vec3 truth = Vec3::Zero();
    for (const auto& p : scene) {
      const double d = (p.p_cam0_m - p_cam0).norm();
      if (d < best) best = d, truth = p.p_cam0_m;
    }
    worst_relative = std::max(worst_relative, best / truth.z());
  }
  EXPECT_LT(worst_relative, 1e-5);
}

TEST(StereoRectification, ARightCameraOnTheLeftIsRefused) {
  StereoRig rig = test::euroc_rig();
  std::swap(rig.cam0, rig.cam1);
  std::swap(rig.T_body_cam0, rig.T_body_cam1);
  const auto rectified = rectify_stereo(rig);
  ASSERT_FALSE(rectified.ok());
  EXPECT_NE(rectified.error().message.find("not to the right"), std::string::npos);
}

TEST(StereoFrontend, FeatureKindsParse) {
  FeatureKind k = FeatureKind::sift;
  EXPECT_TRUE(parse_feature_kind("akaze", k));
  EXPECT_EQ(k, FeatureKind::akaze);
  EXPECT_FALSE(parse_feature_kind("surf", k));
  EXPECT_TRUE(stereo_frontend_available());
}

#ifdef STRATA_EUROC_V101_MICRO
namespace fs = std::filesystem;

class EurocFrames : public ::testing::TestWithParam<FeatureKind> {};

TEST_P(EurocFrames, RealPairsMatchTrackAndStayStill) {
  const auto read = read_euroc(STRATA_EUROC_V101_MICRO);
  ASSERT_TRUE(read.ok()) << read.error().message;
  const EurocDataset& d = read.value();
  StereoFrontendConfig config;
  config.features = GetParam();
  auto created = create_stereo_frontend(d.rig, config);
  ASSERT_TRUE(created.ok()) << created.error().message;
  StereoFrontend& f = *created.value();

  const fs::path scratch = fs::path(::testing::TempDir()) / "stereo_bad_png";
  fs::create_directories(scratch);
  const std::string corrupt = (scratch / "corrupt.png").string();
  std::ofstream(corrupt) << "\x89PNG\r\n\x1a\nnot really";

  for (std::size_t i = 0; i < 3; ++i) {
    if (i == 1) {
      // A corrupt and a missing left image: errors naming the file; the next pair tracks the first.
      auto bad = f.process_files(d.frames[i].t, corrupt, d.frames[i].right_png, RigidTransform{});
      ASSERT_FALSE(bad.ok());
      EXPECT_NE(bad.error().message.find("corrupt.png: missing or not a readable image"), std::string::npos);
      bad = f.process_files(d.frames[i].t, (scratch / "absent.png").string(), d.frames[i].right_png, RigidTransform{});
      ASSERT_FALSE(bad.ok());
      EXPECT_NE(bad.error().message.find("absent.png"), std::string::npos);
      continue;
    }
    const auto r = f.process_files(d.frames[i].t, d.frames[i].left_png, d.frames[i].right_png, RigidTransform{});
    ASSERT_TRUE(r.ok()) << r.error().message;
    const StereoFrameReport& report = r.value();
    EXPECT_GT(report.features_left, 300u);
    EXPECT_GT(report.stereo.matches, 100u);
    EXPECT_LT(report.stereo.reprojection_rmse_px, 1.0);
    EXPECT_EQ(report.has_previous, i > 0);
    if (i == 0) continue;
    ASSERT_TRUE(report.motion.valid);
    EXPECT_GT(report.motion.inliers, 50u);
    // The vehicle stands still: the motion between frames is the noise of the estimate.
    EXPECT_LT(report.motion.T_prev_curr.t_m.norm(), 0.01);
    EXPECT_LT(quat_log(report.motion.T_prev_curr.q).norm(), 0.2 * M_PI / 180.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Detectors, EurocFrames, ::testing::Values(FeatureKind::sift, FeatureKind::orb, FeatureKind::akaze),
                         [](const auto& case_info) { return std::string(to_string(case_info.param)); });
#endif

}  // namespace
}  // namespace strata::estimator::stereo
