#include "survey_features.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/flann.hpp>

namespace strata::estimator::survey {
namespace {

cv::Ptr<cv::Feature2D> make_detector(stereo::FeatureKind kind, std::size_t max_features) {
  const int n = static_cast<int>(max_features);
  switch (kind) {
    case stereo::FeatureKind::sift: return cv::SIFT::create(n, 3, 0.02);
    case stereo::FeatureKind::orb: return cv::ORB::create(n);
    case stereo::FeatureKind::akaze: return cv::AKAZE::create();
  }
  return cv::SIFT::create(n);
}

// k = 2 nearest neighbours of every query descriptor in train's index: FLANN kd-trees for float
// descriptors (32 checks: with USAC verifying the pairs, as many Seneca frames are placed as with 64,
// at 1.8 rather than 1.4 SIFT frames/s; with plain RANSAC, 32 left half the first strip unverified),
// brute force with Hamming distance for binary ones.
void knn2(const cv::Mat& query, const FrameFeatures& train, std::vector<std::vector<cv::DMatch>>& out) {
  out.clear();
  if (query.rows < 2 || train.descriptors.rows < 2) return;
  if (!train.index) {
    if (train.binary) {
      train.index = cv::makePtr<cv::BFMatcher>(cv::NORM_HAMMING);
    } else {
      train.index = cv::makePtr<cv::FlannBasedMatcher>(cv::makePtr<cv::flann::KDTreeIndexParams>(4),
                                                       cv::makePtr<cv::flann::SearchParams>(32));
    }
    train.index->add(std::vector<cv::Mat>{train.descriptors});
    train.index->train();
  }
  train.index->knnMatch(query, out, 2);
}

struct MotionCandidate {
  Eigen::Matrix3d R;  // x_b = R x_a + t
  Eigen::Vector3d t;  // unit length
};

Eigen::Matrix3d to_eigen(const cv::Mat& R) {
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out(r, c) = R.at<double>(r, c);
  }
  return out;
}

Eigen::Vector3d to_eigen_vector(const cv::Mat& t) { return {t.at<double>(0), t.at<double>(1), t.at<double>(2)}; }

// Matches whose midpoint triangulation under the motion lies in front of both cameras.
std::size_t count_in_front(const FrameFeatures& a, const FrameFeatures& b, const std::vector<FeatureMatch>& matches,
                           const MotionCandidate& motion) {
  std::size_t n = 0;
  const Eigen::Vector3d centre_b = -motion.R.transpose() * motion.t;  // camera b's centre in a's frame
  for (const FeatureMatch& m : matches) {
    const Eigen::Vector3d ra = a.normalised[static_cast<std::size_t>(m.a)].homogeneous();
    const Eigen::Vector3d rb = motion.R.transpose() * b.normalised[static_cast<std::size_t>(m.b)].homogeneous();
    // Depths s, u along both rays that minimise |s ra - (centre_b + u rb)|.
    Eigen::Matrix2d A;
    A << ra.dot(ra), -ra.dot(rb), ra.dot(rb), -rb.dot(rb);
    const Eigen::Vector2d rhs(ra.dot(centre_b), rb.dot(centre_b));
    if (std::abs(A.determinant()) < 1e-12) continue;
    const Eigen::Vector2d depths = A.inverse() * rhs;
    if (depths(0) > 0.0 && depths(1) > 0.0) ++n;
  }
  return n;
}

}  // namespace

FeatureDetector::FeatureDetector(stereo::FeatureKind kind, std::size_t max_features)
    : kind_(kind), max_features_(max_features), detector_(make_detector(kind, max_features)) {}

void FeatureDetector::detect(const Image8& grey, const SurveyCamera& camera, FrameFeatures& out) {
  // OpenCV takes a mutable pointer but only reads the pixels.
  const cv::Mat mat(grey.height, grey.width, CV_8UC1, const_cast<std::uint8_t*>(grey.pixels.data()),
                    static_cast<std::size_t>(grey.width));
  keypoints_.clear();
  out.descriptors.release();
  if (kind_ == stereo::FeatureKind::akaze) {
    detector_->detect(mat, keypoints_);
    cv::KeyPointsFilter::retainBest(keypoints_, static_cast<int>(max_features_));
    detector_->compute(mat, keypoints_, out.descriptors);
  } else {
    detector_->detectAndCompute(mat, cv::noArray(), keypoints_, out.descriptors);
  }
  out.binary = out.descriptors.type() != CV_32F;
  out.px.resize(keypoints_.size());
  out.normalised.resize(keypoints_.size());
  for (std::size_t i = 0; i < keypoints_.size(); ++i) {
    out.px[i] = Eigen::Vector2d(static_cast<double>(keypoints_[i].pt.x), static_cast<double>(keypoints_[i].pt.y));
    out.normalised[i] = camera.undistort(out.px[i]);
  }
}

std::vector<FeatureMatch> match_features(const FrameFeatures& a, const FrameFeatures& b, double ratio) {
  std::vector<std::vector<cv::DMatch>> ab;
  knn2(a.descriptors, b, ab);
  // One to one: a feature of b claimed by several of a keeps the closest.
  std::vector<int> best_a_of_b(static_cast<std::size_t>(b.descriptors.rows), -1);
  std::vector<float> best_distance(static_cast<std::size_t>(b.descriptors.rows), std::numeric_limits<float>::infinity());
  for (const auto& m : ab) {
    if (m.size() != 2 || !(m[0].distance < static_cast<float>(ratio) * m[1].distance)) continue;
    const std::size_t j = static_cast<std::size_t>(m[0].trainIdx);
    if (m[0].distance < best_distance[j]) {
      best_distance[j] = m[0].distance;
      best_a_of_b[j] = m[0].queryIdx;
    }
  }
  std::vector<FeatureMatch> out;
  for (std::size_t j = 0; j < best_a_of_b.size(); ++j) {
    if (best_a_of_b[j] >= 0) out.push_back({best_a_of_b[j], static_cast<int>(j)});
  }
  return out;
}

PairVerification verify_pair(const FrameFeatures& a, const FrameFeatures& b, const std::vector<FeatureMatch>& putative,
                             double f_px, double threshold_px) {
  PairVerification v;
  v.putative = putative.size();
  if (putative.size() < 8) return v;
  std::vector<cv::Point2d> pa, pb;
  pa.reserve(putative.size());
  pb.reserve(putative.size());
  for (const FeatureMatch& m : putative) {
    const Eigen::Vector2d& na = a.normalised[static_cast<std::size_t>(m.a)];
    const Eigen::Vector2d& nb = b.normalised[static_cast<std::size_t>(m.b)];
    pa.emplace_back(na.x(), na.y());
    pb.emplace_back(nb.x(), nb.y());
  }
  const double threshold = threshold_px / f_px;
  cv::Mat mask;
  const cv::Mat E = cv::findEssentialMat(pa, pb, cv::Mat::eye(3, 3, CV_64F), cv::USAC_DEFAULT, 0.999, threshold, mask);
  if (E.rows != 3 || E.cols != 3) return v;  // several solutions stacked only when RANSAC found none better
  cv::Mat R, t;
  const int in_front = cv::recoverPose(E, pa, pb, cv::Mat::eye(3, 3, CV_64F), R, t, mask);
  if (in_front < 8) return v;
  std::vector<MotionCandidate> candidates{{to_eigen(R), to_eigen_vector(t).normalized()}};
  for (std::size_t i = 0; i < putative.size(); ++i) {
    if (mask.at<std::uint8_t>(static_cast<int>(i)) != 0) v.inliers.push_back(putative[i]);
  }
  // Ground seen from above is nearly a plane, and for a plane the essential matrix has a second
  // solution that fits every point as well: the homography's decompositions are candidates too.
  cv::Mat h_mask;
  const cv::Mat H = cv::findHomography(pa, pb, cv::USAC_DEFAULT, threshold, h_mask);
  if (!H.empty()) {
    v.homography_inliers = static_cast<std::size_t>(cv::countNonZero(h_mask));
    std::vector<cv::Mat> rotations, translations, normals;
    cv::decomposeHomographyMat(H, cv::Mat::eye(3, 3, CV_64F), rotations, translations, normals);
    for (std::size_t k = 0; k < rotations.size(); ++k) {
      const Eigen::Vector3d tk = to_eigen_vector(translations[k]);
      if (tk.norm() < 1e-9) continue;
      candidates.push_back({to_eigen(rotations[k]), tk.normalized()});
    }
  }
  // Of the candidates that put nearly all inliers in front of both cameras, the one that tilts the
  // optical axis least: survey frames all look roughly down, the mirror solutions do not.
  double best_tilt = std::numeric_limits<double>::infinity();
  for (const MotionCandidate& c : candidates) {
    if (count_in_front(a, b, v.inliers, c) * 10 < v.inliers.size() * 9) continue;
    const double tilt = std::acos(std::clamp((c.R * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
    if (tilt < best_tilt) {
      best_tilt = tilt;
      v.R_b_a = c.R;
      v.t_b_a = c.t;
    }
  }
  if (!std::isfinite(best_tilt)) v.inliers.clear();
  return v;
}

}  // namespace strata::estimator::survey
