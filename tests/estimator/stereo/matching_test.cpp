// Stereo matching and temporal tracking on synthetic observations of known points (no images): an
// ideal rectified rig for the exact cases, with noise and outliers for the robust ones.
#include <gtest/gtest.h>

#include <cmath>

#include "strata/core/alloc_guard.hpp"
#include "strata/estimator/stereo/stereo_matching.hpp"
#include "strata/estimator/stereo/temporal_tracking.hpp"
#include "synthetic_scene.hpp"

namespace strata::estimator::stereo {
namespace {

using test::compose;
using test::kDescriptorSize;

// Two undistorted cameras with the EuRoC focal length, 0.11 m apart along x, already rectified.
struct IdealRig {
  StereoRig rig;
  RectifiedStereo rectified;
  IdealRig() {
    rig.cam0 = PinholeRadtan{752, 480, 436.0, 436.0, 376.0, 240.0, 0.0, 0.0, 0.0, 0.0};
    rig.cam1 = rig.cam0;
    rig.T_body_cam1.t_m = Vec3(0.11, 0.0, 0.0);
    rectified.camera = StereoCamera{436.0, 436.0, 376.0, 240.0, 0.11};
  }
};

void observe_pair(const std::vector<test::ScenePoint>& scene, const IdealRig& r, const RigidTransform& T_scene_cam0,
                  core::Rng& rng, double pixel_sigma, FeatureSet& left, FeatureSet& right) {
  test::observe(scene, r.rig.cam0, T_scene_cam0, rng, pixel_sigma, 0.01, left);
  test::observe(scene, r.rig.cam1, compose(T_scene_cam0, r.rig.T_body_cam1), rng, pixel_sigma, 0.01, right);
  rectify_features(left, r.rig.cam0, Mat3::Identity(), r.rectified.camera);
  rectify_features(right, r.rig.cam1, Mat3::Identity(), r.rectified.camera);
}

FeatureSet make_set() {
  FeatureSet f;
  f.reserve(2000, DescriptorMetric::euclidean_float, kDescriptorSize);
  return f;
}

TEST(StereoMatching, ExactObservationsRecoverEveryDepth) {
  core::Rng rng(3);
  const IdealRig r;
  const auto scene = test::make_scene(rng, 300, 1.0, 20.0);
  FeatureSet left = make_set(), right = make_set();
  observe_pair(scene, r, RigidTransform{}, rng, 0.0, left, right);
  StereoMatcher matcher(r.rig, r.rectified, StereoMatchConfig{}, 2000);
  std::vector<StereoLandmark> landmarks;
  const StereoMatchStats stats = matcher.match(left, right, landmarks);
  // Points seen by both cameras; a few near the left edge fall outside the right image.
  EXPECT_GE(stats.matches, 280u);
  EXPECT_EQ(stats.matches, landmarks.size());
  EXPECT_LT(stats.reprojection_max_px, 1e-6);
  for (const StereoLandmark& lm : landmarks) {
    // The left feature's index is its point's index among those in view; find the point by position.
    const Eigen::Vector2d px = left.raw_px(lm.left);
    double best = 1e9;
    Vec3 truth = Vec3::Zero();
    for (const auto& p : scene) {
      const double d = (project_distorted(r.rig.cam0, p.p_cam0_m) - px).norm();
      if (d < best) best = d, truth = p.p_cam0_m;
    }
    ASSERT_LT(best, 1e-9);
    EXPECT_NEAR(lm.p_rect0_m.z(), truth.z(), 1e-9 * truth.z());
    EXPECT_LT((lm.p_rect0_m - truth).norm(), 1e-9 * truth.z());
  }
}

TEST(StereoMatching, EpipolarBandAndRatioTestDecide) {
  const IdealRig r;
  StereoMatcher matcher(r.rig, r.rectified, StereoMatchConfig{}, 2000);
  std::vector<StereoLandmark> landmarks;
  std::vector<float> d(kDescriptorSize, 0.25f), other(kDescriptorSize, 0.75f);
  auto set_of = [&](std::initializer_list<std::pair<Eigen::Vector2d, const std::vector<float>*>> features) {
    FeatureSet f = make_set();
    for (const auto& [px, desc] : features) f.add_float(px, desc->data(), desc->size());
    rectify_features(f, r.rig.cam0, Mat3::Identity(), r.rectified.camera);
    return f;
  };
  const FeatureSet left = set_of({{{400.0, 240.0}, &d}});

  // The same descriptor 3 px off the row: outside the 2 px band, so no candidate at all.
  StereoMatchStats stats = matcher.match(left, set_of({{{380.0, 243.0}, &d}}), landmarks);
  EXPECT_EQ(stats.candidates, 0u);
  EXPECT_EQ(stats.matches, 0u);
  // ... or at a negative disparity (right of the left position).
  stats = matcher.match(left, set_of({{{410.0, 240.0}, &d}}), landmarks);
  EXPECT_EQ(stats.matches, 0u);

  // Two equally good candidates on the row: ambiguous, the ratio test refuses.
  stats = matcher.match(left, set_of({{{380.0, 240.0}, &d}, {{370.0, 240.5}, &d}}), landmarks);
  EXPECT_EQ(stats.ratio_rejected, 1u);
  EXPECT_EQ(stats.matches, 0u);

  // A clearly better candidate wins: 20 px of disparity is f b / 20 = 2.398 m.
  stats = matcher.match(left, set_of({{{380.0, 240.0}, &d}, {{370.0, 240.5}, &other}}), landmarks);
  ASSERT_EQ(stats.matches, 1u);
  EXPECT_NEAR(landmarks[0].uvd_px.z(), 20.0, 1e-9);
  EXPECT_NEAR(landmarks[0].p_rect0_m.z(), 436.0 * 0.11 / 20.0, 1e-9);

  // Two left features wanting one right feature: only the closer descriptor keeps it.
  std::vector<float> near_d(kDescriptorSize, 0.26f);
  const FeatureSet two_left = set_of({{{400.0, 240.0}, &d}, {{401.0, 240.2}, &near_d}});
  stats = matcher.match(two_left, set_of({{{380.0, 240.0}, &d}}), landmarks);
  EXPECT_EQ(stats.matches, 1u);
  EXPECT_EQ(stats.duplicate_rejected, 1u);
  ASSERT_EQ(landmarks.size(), 1u);
  EXPECT_EQ(landmarks[0].left, 0u);
}

TEST(StereoMatching, NoisyObservationsGiveDepthWithinTheModelsSigma) {
  core::Rng rng(6);
  const IdealRig r;
  const auto scene = test::make_scene(rng, 400, 1.0, 8.0);
  FeatureSet left = make_set(), right = make_set();
  observe_pair(scene, r, RigidTransform{}, rng, 0.3, left, right);
  StereoMatcher matcher(r.rig, r.rectified, StereoMatchConfig{}, 2000);
  std::vector<StereoLandmark> landmarks;
  const StereoMatchStats stats = matcher.match(left, right, landmarks);
  EXPECT_GE(stats.matches, 360u);
  // 0.3 px per coordinate: the reprojection residual of a rectified pair is half the row difference.
  EXPECT_LT(stats.reprojection_rmse_px, 0.3);
  EXPECT_GT(stats.reprojection_rmse_px, 0.05);
}

struct TrackingCase {
  IdealRig r;
  FeatureSet left[2] = {make_set(), make_set()}, right[2] = {make_set(), make_set()};
  std::vector<StereoLandmark> landmarks[2];
};

TEST(TemporalTracking, RansacRecoversAKnownMotionDespiteOutliers) {
  core::Rng rng(7);
  TrackingCase c;
  auto scene = test::make_scene(rng, 300, 1.5, 10.0);
  RigidTransform motion;  // T_prev_curr: the camera turns 2 degrees and moves 6 cm
  motion.q = quat_exp(Vec3(0.01, -0.03, 0.012));
  motion.t_m = Vec3(0.05, -0.02, 0.03);
  observe_pair(scene, c.r, RigidTransform{}, rng, 0.2, c.left[0], c.right[0]);
  // A quarter of the points move between the frames (outliers to a rigid motion).
  for (std::size_t i = 0; i < scene.size(); i += 4) scene[i].p_cam0_m += Vec3(rng.uniform(-0.3, 0.3), 0.2, rng.uniform(-0.5, 0.5));
  observe_pair(scene, c.r, motion, rng, 0.2, c.left[1], c.right[1]);
  StereoMatcher matcher(c.r.rig, c.r.rectified, StereoMatchConfig{}, 2000);
  matcher.match(c.left[0], c.right[0], c.landmarks[0]);
  matcher.match(c.left[1], c.right[1], c.landmarks[1]);

  TrackingConfig config;
  config.prior_rotation_sigma_rad = 0.05;
  config.prior_translation_sigma_m = 0.1;
  TemporalTracker tracker(c.r.rectified.camera, config, 2000);
  const RelativeMotion m = tracker.track(c.landmarks[0], c.left[0], c.landmarks[1], c.left[1], RigidTransform{});
  ASSERT_TRUE(m.valid);
  EXPECT_GE(m.tracked, 200u);
  // About three quarters are rigid; the moved points mostly fail the gate or the inlier test.
  EXPECT_GT(m.inliers, m.tracked / 2);
  EXPECT_LT(m.inliers, m.tracked);
  EXPECT_LT(quat_log(motion.q.conjugate() * m.T_prev_curr.q).norm(), 2e-3);
  EXPECT_LT((m.T_prev_curr.t_m - motion.t_m).norm(), 0.01);
  EXPECT_LT(m.inlier_mean_error_px, 1.5);
}

TEST(TemporalTracking, SameSeedSameAnswer) {
  auto run = [] {
    core::Rng rng(8);
    TrackingCase c;
    const auto scene = test::make_scene(rng, 200, 1.5, 10.0);
    observe_pair(scene, c.r, RigidTransform{}, rng, 0.3, c.left[0], c.right[0]);
    observe_pair(scene, c.r, RigidTransform{}, rng, 0.3, c.left[1], c.right[1]);
    StereoMatcher matcher(c.r.rig, c.r.rectified, StereoMatchConfig{}, 2000);
    matcher.match(c.left[0], c.right[0], c.landmarks[0]);
    matcher.match(c.left[1], c.right[1], c.landmarks[1]);
    TemporalTracker tracker(c.r.rectified.camera, TrackingConfig{}, 2000);
    return tracker.track(c.landmarks[0], c.left[0], c.landmarks[1], c.left[1], RigidTransform{});
  };
  const RelativeMotion a = run(), b = run();
  ASSERT_TRUE(a.valid);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.rounds, b.rounds);
  EXPECT_EQ(a.T_prev_curr.t_m, b.T_prev_curr.t_m);
  EXPECT_EQ(a.T_prev_curr.q.coeffs(), b.T_prev_curr.q.coeffs());
  // A static pair: the motion is near identity.
  EXPECT_LT(a.T_prev_curr.t_m.norm(), 0.01);
}

TEST(TemporalTracking, MatchingAndTrackingDoNotAllocatePerFrame) {
  core::Rng rng(10);
  TrackingCase c;
  const auto scene = test::make_scene(rng, 500, 1.5, 10.0);
  StereoMatcher matcher(c.r.rig, c.r.rectified, StereoMatchConfig{}, 2000);
  TemporalTracker tracker(c.r.rectified.camera, TrackingConfig{}, 2000);
  for (auto& l : c.landmarks) l.reserve(2000);
  // Observations made before the freeze; the first frame pair warms nothing up that is not reserved.
  FeatureSet lefts[4] = {make_set(), make_set(), make_set(), make_set()};
  FeatureSet rights[4] = {make_set(), make_set(), make_set(), make_set()};
  for (int k = 0; k < 4; ++k) observe_pair(scene, c.r, RigidTransform{}, rng, 0.3, lefts[k], rights[k]);
  std::size_t inliers = 0;
  core::ScopedAllocationFreeze freeze;
  for (int k = 0; k < 4; ++k) {
    matcher.match(lefts[k], rights[k], c.landmarks[k % 2]);
    if (k > 0) inliers += tracker.track(c.landmarks[(k + 1) % 2], lefts[k - 1], c.landmarks[k % 2], lefts[k], RigidTransform{}).inliers;
  }
  EXPECT_EQ(freeze.allocations(), 0u);
  EXPECT_GT(inliers, 3u * 300u);
}

TEST(TemporalTracking, TooFewAssociationsGiveNoMotion) {
  core::Rng rng(9);
  TrackingCase c;
  const auto scene = test::make_scene(rng, 2, 2.0, 4.0);
  observe_pair(scene, c.r, RigidTransform{}, rng, 0.0, c.left[0], c.right[0]);
  observe_pair(scene, c.r, RigidTransform{}, rng, 0.0, c.left[1], c.right[1]);
  StereoMatcher matcher(c.r.rig, c.r.rectified, StereoMatchConfig{}, 2000);
  matcher.match(c.left[0], c.right[0], c.landmarks[0]);
  matcher.match(c.left[1], c.right[1], c.landmarks[1]);
  TemporalTracker tracker(c.r.rectified.camera, TrackingConfig{}, 2000);
  const RelativeMotion m = tracker.track(c.landmarks[0], c.left[0], c.landmarks[1], c.left[1], RigidTransform{});
  EXPECT_FALSE(m.valid);
  EXPECT_EQ(m.inliers, 0u);
}

}  // namespace
}  // namespace strata::estimator::stereo
