#include "strata/estimator/stereo/stereo_matching.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "strata/estimator/ins/nominal_state.hpp"

namespace strata::estimator::stereo {

namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

RigidTransform inverse(const RigidTransform& T) {
  RigidTransform out;
  out.q = T.q.conjugate();
  out.t_m = -(out.q * T.t_m);
  return out;
}

RigidTransform compose(const RigidTransform& a, const RigidTransform& b) {
  RigidTransform out;
  out.q = (a.q * b.q).normalized();
  out.t_m = a.q * b.t_m + a.t_m;
  return out;
}

}  // namespace

void rectify_features(FeatureSet& features, const PinholeRadtan& camera, const Mat3& R_rect_cam,
                      const StereoCamera& rectified) {
  for (std::size_t i = 0; i < features.size(); ++i) {
    const Eigen::Vector2d n = undistort_normalised(camera, features.raw_px(i));
    const Vec3 ray = R_rect_cam * Vec3(n.x(), n.y(), 1.0);
    // A ray that rectification turns backwards cannot match; NaN keeps it out of every row band.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    features.set_rect_px(i, ray.z() > 0.0 ? Eigen::Vector2d(rectified.fx_px * ray.x() / ray.z() + rectified.cx_px,
                                                            rectified.fy_px * ray.y() / ray.z() + rectified.cy_px)
                                          : Eigen::Vector2d(nan, nan));
  }
}

StereoMatcher::StereoMatcher(const StereoRig& rig, const RectifiedStereo& rectified, const StereoMatchConfig& config,
                             std::size_t max_features)
    : rig_(rig), rectified_(rectified), config_(config) {
  T_cam1_cam0_ = compose(inverse(rig.T_body_cam1), rig.T_body_cam0);
  right_by_row_.reserve(max_features);
  best_right_.reserve(max_features);
  best_distance_.reserve(max_features);
  claimed_by_.reserve(max_features);
}

StereoMatchStats StereoMatcher::match(const FeatureSet& left, const FeatureSet& right, std::vector<StereoLandmark>& landmarks) {
  StereoMatchStats stats;
  landmarks.clear();
  right_by_row_.clear();
  for (std::size_t j = 0; j < right.size(); ++j) {
    if (std::isfinite(right.rect_px(j).y())) right_by_row_.push_back(j);
  }
  std::sort(right_by_row_.begin(), right_by_row_.end(),
            [&](std::size_t a, std::size_t b) { return right.rect_px(a).y() < right.rect_px(b).y(); });
  best_right_.assign(left.size(), kNone);
  best_distance_.assign(left.size(), 0.0);
  claimed_by_.assign(right.size(), kNone);

  for (std::size_t i = 0; i < left.size(); ++i) {
    const Eigen::Vector2d& l = left.rect_px(i);
    if (!std::isfinite(l.y())) continue;
    auto it = std::lower_bound(right_by_row_.begin(), right_by_row_.end(), l.y() - config_.max_row_error_px,
                               [&](std::size_t j, double v) { return right.rect_px(j).y() < v; });
    double best = std::numeric_limits<double>::infinity(), second = best;
    std::size_t best_j = kNone;
    for (; it != right_by_row_.end() && right.rect_px(*it).y() <= l.y() + config_.max_row_error_px; ++it) {
      const double disparity = l.x() - right.rect_px(*it).x();
      if (disparity < config_.min_disparity_px || disparity > config_.max_disparity_px) continue;
      const double d = left.distance(i, right, *it);
      if (d < best) {
        second = best;
        best = d;
        best_j = *it;
      } else if (d < second) {
        second = d;
      }
    }
    if (best_j == kNone) continue;
    ++stats.candidates;
    // A single candidate in the band passes: the epipolar constraint has already ruled out the rest.
    if (std::isfinite(second) && !(best < config_.ratio * second)) {
      ++stats.ratio_rejected;
      continue;
    }
    best_right_[i] = best_j;
    best_distance_[i] = best;
    const std::size_t holder = claimed_by_[best_j];
    if (holder == kNone || best < best_distance_[holder]) claimed_by_[best_j] = i;
  }

  const double s2 = config_.pixel_sigma_px * config_.pixel_sigma_px;
  // (u, v) of the left feature; v averaged over both rows; disparity the difference of two positions.
  const Mat3 covariance_px2 = Eigen::Vector3d(s2, 0.5 * s2, 2.0 * s2).asDiagonal();
  const NominalState at_origin;
  const RigidTransform identity;
  double sum = 0.0, sum_sq = 0.0;
  for (std::size_t i = 0; i < left.size(); ++i) {
    const std::size_t j = best_right_[i];
    if (j == kNone) continue;
    if (claimed_by_[j] != i) {
      ++stats.duplicate_rejected;
      continue;
    }
    const Eigen::Vector2d& l = left.rect_px(i);
    const Eigen::Vector2d& r = right.rect_px(j);
    StereoLandmark lm;
    lm.uvd_px = Eigen::Vector3d(l.x(), 0.5 * (l.y() + r.y()), l.x() - r.x());
    LandmarkInitialisation init;
    if (!initialise_landmark_from_stereo(at_origin, lm.uvd_px, covariance_px2, rectified_.camera, identity, init)) continue;
    lm.p_rect0_m = init.landmark_world_m;
    lm.covariance_m2 = init.noise_world;
    lm.left = i;
    lm.right = j;
    const Vec3 p_cam0 = rectified_.R_rect0_cam0.transpose() * lm.p_rect0_m;
    const Vec3 p_cam1 = T_cam1_cam0_.apply(p_cam0);
    if (!(p_cam0.z() > 0.0) || !(p_cam1.z() > 0.0)) continue;
    const double e0 = (project_distorted(rig_.cam0, p_cam0) - left.raw_px(i)).norm();
    const double e1 = (project_distorted(rig_.cam1, p_cam1) - right.raw_px(j)).norm();
    lm.reprojection_error_px = std::sqrt(0.5 * (e0 * e0 + e1 * e1));
    sum += e0 + e1;
    sum_sq += e0 * e0 + e1 * e1;
    stats.reprojection_max_px = std::max({stats.reprojection_max_px, e0, e1});
    landmarks.push_back(lm);
  }
  stats.matches = landmarks.size();
  if (stats.matches > 0) {
    const double n = 2.0 * static_cast<double>(stats.matches);
    stats.reprojection_mean_px = sum / n;
    stats.reprojection_rmse_px = std::sqrt(sum_sq / n);
  }
  return stats;
}

}  // namespace strata::estimator::stereo
