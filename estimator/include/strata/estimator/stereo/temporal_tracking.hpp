#pragma once
// Frame-to-frame tracking of stereo landmarks and the relative motion between the frames.
//
// Data association: each previous landmark is predicted into the current rectified left camera with
// the motion prior (the IMU's rotation, no translation), with the covariance of its (u, v, d) from the
// landmark's own covariance, the prior's and the current observation's pixel noise. Only current
// landmarks within the Mahalanobis gate (chi-square, 3 dof) are compared by descriptor, with the ratio
// test; each current landmark is taken once.
//
// Motion: RANSAC over the associations as in the VSLAM paper's loop (section II.B) with a rigid 3D-3D
// model instead of its homography: a minimal sample of 3 pairs gives a model (Horn/Umeyama), the pairs
// whose (u, v, d) reprojection passes the inlier gate are its inliers, and the best model is
// re-estimated from all its inliers (Gauss-Newton on the noise-weighted (u, v, d) residuals) until
// their mean error stops falling. Seeded, so deterministic.
// Work buffers are reserved at construction.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "strata/core/random.hpp"
#include "strata/estimator/stereo/feature_set.hpp"
#include "strata/estimator/stereo/stereo_matching.hpp"

namespace strata::estimator::stereo {

struct TrackingConfig {
  double ratio = 0.8;
  double gate_chi2 = 11.34;          // 3 dof, 99 %
  double prior_rotation_sigma_rad = 0.01;
  double prior_translation_sigma_m = 0.05;
  double pixel_sigma_px = 1.0;
  double inlier_chi2 = 7.81;         // 3 dof, 95 %
  int max_rounds = 300;
  double confidence = 0.999;         // ends the sampling early once an all-inlier sample is this likely
  int max_refinements = 10;
  std::size_t min_inliers = 6;
  std::uint64_t seed = 1;
};

struct Association {
  std::size_t previous = 0, current = 0;  // landmark indices
};

struct RelativeMotion {
  bool valid = false;                 // enough inliers for a model
  RigidTransform T_prev_curr;         // p_prev = T_prev_curr p_curr, rectified left camera frames
  std::size_t gated = 0;              // previous landmarks with a current one inside their gate
  std::size_t tracked = 0;            // associations after the ratio test and uniqueness
  std::size_t inliers = 0;
  int rounds = 0;                     // RANSAC samples drawn
  int refinements = 0;                // re-estimations that lowered the mean error
  double inlier_mean_error_px = 0.0;  // |(u, v, d) residual| over the inliers
};

class TemporalTracker {
 public:
  TemporalTracker(const StereoCamera& camera, const TrackingConfig& config, std::size_t max_landmarks);

  RelativeMotion track(const std::vector<StereoLandmark>& previous, const FeatureSet& previous_left,
                       const std::vector<StereoLandmark>& current, const FeatureSet& current_left,
                       const RigidTransform& T_prev_curr_prior);
  const std::vector<Association>& associations() const { return associations_; }
  const std::vector<std::uint8_t>& inlier_flags() const { return inlier_; }  // per association

 private:
  struct Model {
    RigidTransform T_prev_curr;
    std::size_t inliers = 0;
    double mean_error_px = 0.0;
  };
  bool fit(const std::vector<std::size_t>& pairs, std::size_t count, RigidTransform& T);
  Model score(const RigidTransform& T_prev_curr, std::vector<std::uint8_t>& flags) const;
  bool refine(const std::vector<std::uint8_t>& flags, RigidTransform& T) const;

  StereoCamera camera_;
  TrackingConfig config_;
  core::Rng rng_;
  const std::vector<StereoLandmark>* previous_ = nullptr;
  const std::vector<StereoLandmark>* current_ = nullptr;
  std::vector<Association> associations_;
  std::vector<std::uint8_t> inlier_, candidate_flags_;
  std::vector<std::size_t> taken_by_;           // per current landmark: the previous one that claimed it
  std::vector<std::size_t> selection_;          // per previous landmark: its best current one
  std::vector<double> selection_distance_;      // and that descriptor distance
  std::vector<std::size_t> sample_;
  Eigen::Matrix3Xd src_, dst_;
};

}  // namespace strata::estimator::stereo
