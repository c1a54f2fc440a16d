#include "strata/apps/navigation/lidar_inertial_navigator.hpp"

#include <algorithm>
#include <cmath>

#include "strata/apps/mapping/pose_history.hpp"
#include "strata/apps/navigation/imu_combiner.hpp"
#include "strata/core/ring_buffer.hpp"
#include "strata/estimator/filters/dense_ekf.hpp"
#include "strata/estimator/fusion/delayed_fusion.hpp"
#include "strata/estimator/fusion/planar_pose_observation.hpp"
#include "strata/estimator/math/so3.hpp"
#include "strata/estimator/slam2d/lidar_slam2d.hpp"

namespace strata::apps {

namespace {

namespace est = estimator;
namespace s2 = estimator::slam2d;
using Ekf = est::DenseEkf<est::kLandmarkCapacity>;
constexpr double kImuRate_hz = 500.0;  // the BMI055's 2 kHz, joined and averaged by 4
constexpr std::size_t kImuCapacity = 512;
using Fusion = est::DelayedFusion<Ekf, kImuCapacity, 8>;
// A revolution is processed once the IMU has passed its end, 0.1 s after its first beam: its match
// reaches the filter up to about 0.15 s late.
constexpr core::Duration kMaxDelay = core::Duration::milliseconds(250);
constexpr core::Duration kEstimatePeriod = core::Duration::milliseconds(100);
constexpr core::Duration kDepthPoseTolerance = core::Duration::milliseconds(20);
constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kStillAtStart_m = 0.05;

double yaw_of(const est::Quat& q) { return est::euler_zyx_from_quat(q).z(); }

struct PendingScan {
  RevolutionView view;
  std::array<float, kMaxScanBeams> ranges{};
};

s2::Slam2dConfig slam_config(const LidarInertialConfig& c) {
  s2::Slam2dConfig s;
  s.max_range_m = static_cast<float>(c.lidar_max_range_m);
  s.min_range_m = 0.15F;  // the A2's blind zone
  s.max_points_per_scan = static_cast<int>(kLevelScanBins);
  // The growing submaps keep their defaults (2048 cells of 5 cm, 90 insertions): the older one
  // spans two submaps' travel plus the lidar's reach either side of its origin.
  s.submaps.max_submaps = 64;
  // The roadway is flown once, A to B: the estimate is the local matches, fused as they come; the
  // pose graph's loop search would only meet the steel sets' repetition.
  s.loop_every_n_nodes = 1 << 30;
  s.optimize_every_n_nodes = 0;
  s.max_scans = 8000;
  s.max_nodes = 8000;
  s.max_constraints = 40000;
  return s;
}

}  // namespace

const char* to_string(MineSensorSet set) {
  switch (set) {
    case MineSensorSet::lidar: return "lidar";
    case MineSensorSet::lidar_imu: return "lidar+imu";
    case MineSensorSet::lidar_imu_depth: return "lidar+imu+depth";
  }
  return "?";
}

struct LidarInertialNavigator::Impl {
  LidarInertialConfig config;
  bool inertial = false;
  est::NominalState start;
  ImuCombiner combiner{4};
  std::unique_ptr<Fusion> fusion;
  PoseHistory poses;  // the output predictor at every IMU sample: the last second
  core::RingBuffer<PendingScan, 4> pending;
  LevelScan level;
  DepthFloorHeight floor;
  s2::LidarSlam2d slam;
  bool have_world_local = false;
  s2::Pose2d T_world_local;  // the scan matcher's local frame: the body at the first scan
  // Lidar only: the last two matched poses (local frame), for the constant-velocity prediction.
  bool have_last_match = false;
  s2::Pose2d previous_match, last_match, odometry_chain;
  core::Timestamp next_estimate;
  est::eval::Trajectory estimates;
  NavigatorCounters counters;

  explicit Impl(const LidarInertialConfig& c)
      : config(c), level(c.T_body_lidar, c.lidar_max_range_m, c.level_band_m), floor(c.T_body_depth, c.depth) {}

  bool pose_at(core::Timestamp t, Eigen::Isometry3d& T_world_body) const { return poses.at(t, T_world_body) == PoseLookup::ok; }

  void on_imu(const est::ImuSample& s) {
    if (s.t <= start.t) return;
    if (!fusion->add_imu(s)) return;
    ++counters.imu_samples;
    const est::NominalState& x = fusion->output_state();
    poses.add({x.t, x.p_world_body_m, x.q_world_body});
    // The filtered trajectory: the horizon state every estimate period.
    const est::NominalState& h = fusion->horizon_state();
    if (h.t >= next_estimate) {
      estimates.push_back({h.t, h.p_world_body_m, h.q_world_body});
      next_estimate = h.t + kEstimatePeriod;
    }
    while (!pending.empty() && pending.oldest().view.end() <= x.t) {
      PendingScan& p = pending.oldest();
      match_inertial(p.view);
      PendingScan done;
      pending.pop_oldest(done);
    }
  }

  s2::Slam2dScanResult match(const RevolutionView& rev, const s2::Pose2d* odometry) {
    s2::LaserScanView view;
    view.time_s = rev.end().to_seconds();
    view.angle_min_rad = static_cast<float>(LevelScan::angle_min_rad());
    view.angle_increment_rad = static_cast<float>(LevelScan::angle_increment_rad());
    view.range_min_m = 0.15F;
    view.range_max_m = static_cast<float>(config.lidar_max_range_m);
    view.ranges_m = level.ranges_m();
    return slam.add_scan(view, odometry);
  }

  void match_inertial(const RevolutionView& rev) {
    if (!level.build(rev, [this](core::Timestamp t, Eigen::Isometry3d& T) { return pose_at(t, T); })) {
      ++counters.scans_without_pose;
      return;
    }
    const Eigen::Isometry3d& T_end = level.T_world_body_end();
    const s2::Pose2d odometry{T_end.translation().x(), T_end.translation().y(), yaw_of(est::Quat(T_end.linear()))};
    if (!have_world_local) {
      // The scan map's frame: the start pose when the vehicle has not left it yet (a hover at the
      // start point: the filter's heading has by then drifted by the gyroscope's unknown offset),
      // else the filter's pose at the first scan.
      const s2::Pose2d start_2d{start.p_world_body_m.x(), start.p_world_body_m.y(), yaw_of(start.q_world_body)};
      const bool at_start = (T_end.translation() - start.p_world_body_m).norm() < kStillAtStart_m;
      T_world_local = at_start ? start_2d : odometry;
      have_world_local = true;
    }
    const s2::Slam2dScanResult r = match(rev, &odometry);
    // No submap to match against yet (the first scan): the pose is the prediction itself.
    if (!r.accepted || !(r.match_probability > 0.0)) return;
    const s2::Pose2d world = T_world_local * r.T_local_base;
    // The match's covariance is in the matcher's local frame: turned into the world's.
    est::Mat3 R_world_local = est::Mat3::Identity();
    R_world_local.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(T_world_local.yaw_rad).toRotationMatrix();
    est::Mat3 covariance = R_world_local * r.match_covariance * R_world_local.transpose();
    covariance(0, 0) = std::max(covariance(0, 0), config.match_sigma_xy_m * config.match_sigma_xy_m);
    covariance(1, 1) = std::max(covariance(1, 1), config.match_sigma_xy_m * config.match_sigma_xy_m);
    covariance(2, 2) = std::max(covariance(2, 2), config.match_sigma_yaw_rad * config.match_sigma_yaw_rad);
    const est::DelayedMeasurement m =
        est::planar_pose_measurement(rev.end(), {world.x_m, world.y_m, world.yaw_rad}, covariance, config.match_gate_chi2);
    if (fusion->add_measurement(m)) {
      ++counters.scans_matched;
    } else {
      ++counters.scans_rejected;
    }
  }

  void match_lidar_only(const RevolutionView& rev) {
    level.build_unlevelled(rev);
    if (!have_world_local) {
      T_world_local = {start.p_world_body_m.x(), start.p_world_body_m.y(), yaw_of(start.q_world_body)};
      have_world_local = true;
    }
    // Without odometry the matcher would start each scan from the last pose, and along a roadway
    // the walls hold the vehicle back: the scans' own motion is carried on (constant velocity).
    // The matcher predicts from the odometry's step between scans: a chain of the last steps.
    if (have_last_match) odometry_chain = odometry_chain * between(previous_match, last_match);
    const s2::Slam2dScanResult r = match(rev, &odometry_chain);
    if (!r.accepted) return;
    ++counters.scans_matched;
    previous_match = have_last_match ? last_match : r.T_local_base;
    last_match = r.T_local_base;
    have_last_match = true;
    const s2::Pose2d world = T_world_local * r.T_local_base;
    estimates.push_back({rev.end(), est::Vec3(world.x_m, world.y_m, start.p_world_body_m.z()), est::quat_from_euler_zyx(0.0, 0.0, world.yaw_rad)});
  }
};

core::InitResult<std::unique_ptr<LidarInertialNavigator>> LidarInertialNavigator::create(const LidarInertialConfig& config,
                                                                                         const est::NominalState& start) {
  auto impl = std::make_unique<Impl>(config);
  impl->start = start;
  impl->inertial = config.sensors != MineSensorSet::lidar;
  STRATA_CHECK(impl->slam.init(slam_config(config)));
  if (impl->inertial) {
    est::DelayedFusionConfig fusion_config;
    fusion_config.max_delay = kMaxDelay;
    fusion_config.imu_rate_hz = kImuRate_hz;
    fusion_config.min_measurement_interval = core::Duration::milliseconds(90);  // 10 Hz scans (depth has its own kind)
    fusion_config.ins.q_body_imu = config.q_body_imu;
    STRATA_CHECK(est::check_delayed_fusion_config(fusion_config, kImuCapacity, 8));
    impl->fusion = std::make_unique<Fusion>(fusion_config);
    // Known start pose (a surveyed point); the gyroscope's turn-on offset unknown within the
    // BMI055's ±1 °/s, the accelerometer calibrated before flight (EKF2's 0.2 m/s²).
    est::VehicleVector sigma;
    sigma << 0.01, 0.01, 0.01, 0.02, 0.02, 0.02, 0.5 * kDeg, 0.5 * kDeg, 0.5 * kDeg, 0.02, 0.02, 0.02, 0.2, 0.2, 0.2;
    STRATA_CHECK(impl->fusion->initialize(start, sigma.cwiseProduct(sigma).asDiagonal()));
  }
  impl->next_estimate = start.t;
  impl->estimates.reserve(8192);
  return std::unique_ptr<LidarInertialNavigator>(new LidarInertialNavigator(std::move(impl)));
}

LidarInertialNavigator::LidarInertialNavigator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LidarInertialNavigator::~LidarInertialNavigator() = default;

void LidarInertialNavigator::add_gyro(core::Timestamp t, const est::Vec3& rate_rad_s) {
  if (!impl_->inertial) return;
  impl_->combiner.add_gyro(t, rate_rad_s);
  est::ImuSample s;
  while (impl_->combiner.pop(s)) impl_->on_imu(s);
}

void LidarInertialNavigator::add_accel(core::Timestamp t, const est::Vec3& specific_force_m_s2) {
  if (!impl_->inertial) return;
  impl_->combiner.add_accel(t, specific_force_m_s2);
  est::ImuSample s;
  while (impl_->combiner.pop(s)) impl_->on_imu(s);
}

void LidarInertialNavigator::add_scan(const RevolutionView& revolution) {
  Impl& m = *impl_;
  ++m.counters.scans;
  if (!m.inertial) {
    m.match_lidar_only(revolution);
    return;
  }
  if (m.pending.full()) {
    ++m.counters.scans_without_pose;  // the IMU stopped: the oldest waiting scan is given up
    PendingScan dropped;
    m.pending.pop_oldest(dropped);
  }
  PendingScan p;
  const std::size_t n = std::min(revolution.ranges_m.size(), kMaxScanBeams);
  std::copy_n(revolution.ranges_m.begin(), n, p.ranges.begin());
  p.view = revolution;
  m.pending.push(p);
  PendingScan& stored = m.pending.newest();
  stored.view.ranges_m = std::span<const float>(stored.ranges.data(), n);
}

void LidarInertialNavigator::add_depth(core::Timestamp t, const DepthFrameView& frame) {
  Impl& m = *impl_;
  if (m.config.sensors != MineSensorSet::lidar_imu_depth) return;
  ++m.counters.depth_frames;
  Eigen::Isometry3d T_world_body;
  if (!m.pose_at(t, T_world_body)) {
    // Captured a moment after the newest IMU sample: its attitude then is close enough. (Older than
    // the pose buffer: no attitude.)
    if (m.poses.empty() || t < m.poses.newest().t || t - m.poses.newest().t > kDepthPoseTolerance) return;
    T_world_body.linear() = m.poses.newest().q_world_body.toRotationMatrix();
  }
  const std::optional<double> height_m = m.floor.height_m(frame, T_world_body.linear());
  if (!height_m) return;
  est::DelayedMeasurement d;
  d.t = t;
  d.gate_chi2 = m.config.altitude_gate_chi2;
  d.observation = est::AltitudeObservation{m.config.floor_height_m + *height_m, m.config.altitude_sigma_m * m.config.altitude_sigma_m};
  if (m.fusion->add_measurement(d)) {
    ++m.counters.heights_measured;
  } else {
    ++m.counters.heights_rejected;
  }
}

void LidarInertialNavigator::finish() {
  // Scans whose end the IMU never reached have no pose to be levelled with.
  impl_->counters.scans_without_pose += impl_->pending.size();
  impl_->pending.clear();
}

const est::eval::Trajectory& LidarInertialNavigator::estimates() const { return impl_->estimates; }

NavigatorCounters LidarInertialNavigator::counters() const {
  NavigatorCounters c = impl_->counters;
  c.scan_points = impl_->level.counts();
  c.depth = impl_->floor.counts();
  if (impl_->fusion) {
    const est::FilterCounters& f = impl_->fusion->ins().counters();
    c.scans_fused = f.of(est::MeasurementKind::absolute_pose).fused;
    c.scans_gated = f.of(est::MeasurementKind::absolute_pose).gated;
    c.heights_fused = f.of(est::MeasurementKind::altitude).fused;
    c.heights_gated = f.of(est::MeasurementKind::altitude).gated;
    c.imu_gaps = f.imu_gaps;
  }
  return c;
}

}  // namespace strata::apps
