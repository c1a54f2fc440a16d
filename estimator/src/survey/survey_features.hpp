#pragma once
// Features of one survey image and the verified matches between two (OpenCV inside the survey part):
// detection (SIFT, ORB or AKAZE, the strongest max_features kept), nearest-neighbour matching with
// Lowe's ratio test, one to one, and geometric verification by RANSAC on the essential matrix of
// the undistorted points (000_… §II.B uses a homography; farmland is close to a plane, where the
// five-point essential matrix still holds, and a homography would also accept the wrong motion of a
// parallax-free pair). Both counts are kept: a pair that fits a homography far better than its
// epipolar geometry gives little depth.
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "strata/estimator/stereo/stereo_frontend.hpp"
#include "strata/estimator/survey/posed_view.hpp"

namespace strata::estimator::survey {

struct FrameFeatures {
  std::vector<Eigen::Vector2d> px;          // raw (distorted) pixels of the image they came from
  std::vector<Eigen::Vector2d> normalised;  // undistorted (x/z, y/z)
  cv::Mat descriptors;
  bool binary = false;
  // The search structure over the descriptors, built the first time the frame is matched against:
  // a placed frame is matched by many later ones.
  mutable cv::Ptr<cv::DescriptorMatcher> index;
};

class FeatureDetector {
 public:
  FeatureDetector(stereo::FeatureKind kind, std::size_t max_features);
  void detect(const Image8& grey, const SurveyCamera& camera, FrameFeatures& out);

 private:
  stereo::FeatureKind kind_;
  std::size_t max_features_;
  cv::Ptr<cv::Feature2D> detector_;
  std::vector<cv::KeyPoint> keypoints_;
};

struct FeatureMatch {
  int a = -1, b = -1;  // feature indices in the two frames
};

struct PairVerification {
  std::vector<FeatureMatch> inliers;  // epipolar inliers
  std::size_t putative = 0;           // after the ratio test and the mutual check
  std::size_t homography_inliers = 0;
  Eigen::Matrix3d R_b_a = Eigen::Matrix3d::Identity();  // the motion recoverPose gives: x_b = R x_a + t
  Eigen::Vector3d t_b_a = Eigen::Vector3d::Zero();      // unit length
};

// Putative matches a -> b by ratio test against b's index; each feature of b keeps only its best.
std::vector<FeatureMatch> match_features(const FrameFeatures& a, const FrameFeatures& b, double ratio);

// RANSAC on the essential matrix of the undistorted points; threshold in pixels of focal f_px.
PairVerification verify_pair(const FrameFeatures& a, const FrameFeatures& b, const std::vector<FeatureMatch>& putative,
                             double f_px, double threshold_px);

}  // namespace strata::estimator::survey
