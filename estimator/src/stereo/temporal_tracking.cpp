#include "strata/estimator/stereo/temporal_tracking.hpp"

#include <cmath>
#include <limits>

#include "strata/estimator/eval/umeyama.hpp"

namespace strata::estimator::stereo {

namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

// d(u, v, d)/d(point) of the stereo observation model at a point of the rectified left frame.
Mat3 uvd_jacobian(const StereoCamera& c, const Vec3& p) {
  const double inv_z = 1.0 / p.z();
  Mat3 H = Mat3::Zero();
  H(0, 0) = c.fx_px * inv_z;
  H(0, 2) = -c.fx_px * p.x() * inv_z * inv_z;
  H(1, 1) = c.fy_px * inv_z;
  H(1, 2) = -c.fy_px * p.y() * inv_z * inv_z;
  H(2, 2) = -c.fx_px * c.baseline_m * inv_z * inv_z;
  return H;
}

// The previous landmark seen from the current frame: p_curr = T_prev_curr^-1 p_prev.
Vec3 into_current(const RigidTransform& T_prev_curr, const Vec3& p_prev) {
  return T_prev_curr.q.conjugate() * (p_prev - T_prev_curr.t_m);
}

}  // namespace

bool TemporalTracker::refine(const std::vector<std::uint8_t>& flags, RigidTransform& T) const {
  // One Gauss-Newton step on the weighted (u, v, d) residuals of the flagged pairs, with the local
  // perturbation R <- R Exp(dtheta), t <- t + R dt, for which d(p_curr) = -dt + [p_curr]x dtheta.
  const double s2 = config_.pixel_sigma_px * config_.pixel_sigma_px;
  const Eigen::Vector3d inv_var(1.0 / (2.0 * s2), 1.0 / (2.0 * s2), 1.0 / (4.0 * s2));
  Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
  std::size_t used = 0;
  for (std::size_t k = 0; k < associations_.size(); ++k) {
    if (!flags[k]) continue;
    const Association& a = associations_[k];
    const Vec3 q = into_current(T, (*previous_)[a.previous].p_rect0_m);
    if (!(q.z() > 1e-3)) continue;
    const Eigen::Vector3d e = (*current_)[a.current].uvd_px - rectified_uvd(camera_, q);
    const Mat3 H = uvd_jacobian(camera_, q);
    Eigen::Matrix<double, 3, 6> J;  // d(residual)/d(dt, dtheta)
    J.leftCols<3>() = H;
    J.rightCols<3>() = -H * skew(q);
    const Eigen::Matrix<double, 6, 3> JtW = J.transpose() * inv_var.asDiagonal();
    normal += JtW * J;
    rhs -= JtW * e;
    ++used;
  }
  if (used < 3) return false;
  const Eigen::Matrix<double, 6, 1> step = normal.ldlt().solve(rhs);
  if (!step.allFinite()) return false;
  T.t_m += T.q * step.head<3>();
  T.q = (T.q * quat_exp(step.tail<3>())).normalized();
  return true;
}

TemporalTracker::TemporalTracker(const StereoCamera& camera, const TrackingConfig& config, std::size_t max_landmarks)
    : camera_(camera), config_(config), rng_(config.seed) {
  associations_.reserve(max_landmarks);
  inlier_.reserve(max_landmarks);
  candidate_flags_.reserve(max_landmarks);
  taken_by_.reserve(max_landmarks);
  selection_.reserve(max_landmarks);
  selection_distance_.reserve(max_landmarks);
  sample_.reserve(max_landmarks);
  src_.resize(3, static_cast<Eigen::Index>(max_landmarks));
  dst_.resize(3, static_cast<Eigen::Index>(max_landmarks));
}

bool TemporalTracker::fit(const std::vector<std::size_t>& pairs, std::size_t count, RigidTransform& T) {
  for (std::size_t k = 0; k < count; ++k) {
    const Association& a = associations_[pairs[k]];
    src_.col(static_cast<Eigen::Index>(k)) = (*current_)[a.current].p_rect0_m;
    dst_.col(static_cast<Eigen::Index>(k)) = (*previous_)[a.previous].p_rect0_m;
  }
  const Eigen::Index n = static_cast<Eigen::Index>(count);
  const auto fitted = eval::umeyama_alignment(src_.leftCols(n), dst_.leftCols(n), false);
  if (!fitted.ok()) return false;
  T.q = Quat(fitted.value().R_dst_src).normalized();
  T.t_m = fitted.value().t_dst_src;
  return true;
}

TemporalTracker::Model TemporalTracker::score(const RigidTransform& T_prev_curr, std::vector<std::uint8_t>& flags) const {
  Model m;
  m.T_prev_curr = T_prev_curr;
  flags.assign(associations_.size(), 0);
  // Both frames' pixel noise: twice one observation's variance, the disparity's twice again.
  const double s2 = config_.pixel_sigma_px * config_.pixel_sigma_px;
  const Eigen::Vector3d inv_var(1.0 / (2.0 * s2), 1.0 / (2.0 * s2), 1.0 / (4.0 * s2));
  double sum = 0.0;
  for (std::size_t k = 0; k < associations_.size(); ++k) {
    const Association& a = associations_[k];
    const Vec3 q = into_current(T_prev_curr, (*previous_)[a.previous].p_rect0_m);
    if (!(q.z() > 1e-3)) continue;
    const Eigen::Vector3d e = (*current_)[a.current].uvd_px - rectified_uvd(camera_, q);
    if (e.cwiseProduct(e).dot(inv_var) > config_.inlier_chi2) continue;
    flags[k] = 1;
    ++m.inliers;
    sum += e.norm();
  }
  if (m.inliers > 0) m.mean_error_px = sum / static_cast<double>(m.inliers);
  return m;
}

RelativeMotion TemporalTracker::track(const std::vector<StereoLandmark>& previous, const FeatureSet& previous_left,
                                      const std::vector<StereoLandmark>& current, const FeatureSet& current_left,
                                      const RigidTransform& prior) {
  RelativeMotion out;
  previous_ = &previous;
  current_ = &current;
  associations_.clear();
  inlier_.clear();
  taken_by_.assign(current.size(), kNone);
  selection_.assign(previous.size(), kNone);
  selection_distance_.assign(previous.size(), 0.0);

  // Association, gated by the Mahalanobis distance of the predicted (u, v, d).
  const double s2 = config_.pixel_sigma_px * config_.pixel_sigma_px;
  const Mat3 observation_px2 = Eigen::Vector3d(s2, 0.5 * s2, 2.0 * s2).asDiagonal();
  const Mat3 R_curr_prev = prior.q.conjugate().toRotationMatrix();
  const double sr2 = config_.prior_rotation_sigma_rad * config_.prior_rotation_sigma_rad;
  const double st2 = config_.prior_translation_sigma_m * config_.prior_translation_sigma_m;
  for (std::size_t i = 0; i < previous.size(); ++i) {
    const StereoLandmark& p = previous[i];
    const Vec3 q = into_current(prior, p.p_rect0_m);
    if (!(q.z() > 1e-3)) continue;
    const Eigen::Vector3d predicted = rectified_uvd(camera_, q);
    const Mat3 H = uvd_jacobian(camera_, q);
    const Mat3 q_cross = skew(q);
    const Mat3 point_m2 = R_curr_prev * p.covariance_m2 * R_curr_prev.transpose() + st2 * Mat3::Identity() +
                          sr2 * q_cross * q_cross.transpose();
    const Mat3 S_inv = (H * point_m2 * H.transpose() + observation_px2).inverse();
    double best = std::numeric_limits<double>::infinity(), second = best;
    std::size_t best_j = kNone;
    bool gated = false;
    for (std::size_t j = 0; j < current.size(); ++j) {
      const Eigen::Vector3d e = current[j].uvd_px - predicted;
      if (e.dot(S_inv * e) > config_.gate_chi2) continue;
      gated = true;
      const double d = previous_left.distance(p.left, current_left, current[j].left);
      if (d < best) {
        second = best;
        best = d;
        best_j = j;
      } else if (d < second) {
        second = d;
      }
    }
    if (!gated) continue;
    ++out.gated;
    if (std::isfinite(second) && !(best < config_.ratio * second)) continue;
    selection_[i] = best_j;
    selection_distance_[i] = best;
    if (taken_by_[best_j] == kNone || best < selection_distance_[taken_by_[best_j]]) taken_by_[best_j] = i;
  }
  for (std::size_t i = 0; i < previous.size(); ++i) {
    const std::size_t j = selection_[i];
    if (j != kNone && taken_by_[j] == i) associations_.push_back(Association{i, j});
  }
  out.tracked = associations_.size();
  if (associations_.size() < 3) return out;

  // RANSAC on minimal samples of three pairs.
  std::vector<std::size_t>& sample = sample_;
  Model best;
  const std::size_t n = associations_.size();
  int needed = config_.max_rounds;
  for (int round = 0; round < needed && round < config_.max_rounds; ++round) {
    ++out.rounds;
    sample.resize(3);
    sample[0] = static_cast<std::size_t>(rng_.below(n));
    do sample[1] = static_cast<std::size_t>(rng_.below(n)); while (sample[1] == sample[0]);
    do sample[2] = static_cast<std::size_t>(rng_.below(n)); while (sample[2] == sample[0] || sample[2] == sample[1]);
    RigidTransform T;
    if (!fit(sample, 3, T)) continue;
    const Model m = score(T, candidate_flags_);
    if (m.inliers > best.inliers || (m.inliers == best.inliers && m.inliers > 0 && m.mean_error_px < best.mean_error_px)) {
      best = m;
      inlier_.swap(candidate_flags_);
      const double w = static_cast<double>(best.inliers) / static_cast<double>(n);
      const double all_inliers = w * w * w;
      if (all_inliers >= 1.0) needed = round + 1;
      else if (all_inliers > 0.0) needed = static_cast<int>(std::ceil(std::log(1.0 - config_.confidence) / std::log(1.0 - all_inliers)));
    }
  }
  if (best.inliers < 3) return out;

  // Re-estimation from every inlier while the inliers' mean error falls. The minimal model is fitted
  // in 3-D, where far points' depth noise is large; the re-estimation weighs the (u, v, d) residuals
  // by their noise instead (one Gauss-Newton step each time).
  for (int k = 0; k < config_.max_refinements; ++k) {
    RigidTransform T = best.T_prev_curr;
    if (!refine(inlier_, T)) break;
    const Model m = score(T, candidate_flags_);
    if (m.inliers < 3 || !(m.mean_error_px < best.mean_error_px)) break;
    best = m;
    inlier_.swap(candidate_flags_);
    ++out.refinements;
  }
  out.inliers = best.inliers;
  out.inlier_mean_error_px = best.mean_error_px;
  out.T_prev_curr = best.T_prev_curr;
  out.valid = best.inliers >= config_.min_inliers;
  return out;
}

}  // namespace strata::estimator::stereo
