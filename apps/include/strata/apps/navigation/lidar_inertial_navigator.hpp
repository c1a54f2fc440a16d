#pragma once
// GPS-denied navigation from the mine vehicle's sensors, in the three sensor sets of the PMC-SLAM
// experiment (002_… §5; docs/estimator.md, "Mine roadway"):
//  - lidar: each revolution, taken as level, matched by the planar scan matcher (slam2d's local
//    matching against its growing submaps, from the last pose); height stays at the start's, roll
//    and pitch at zero: nothing measures them.
//  - lidar_imu: the delayed-horizon EKF on the IMU; each revolution de-skewed and levelled with the
//    filter's poses (LevelScan), matched from the filter's motion as odometry, and the matched x, y
//    and heading fused as a planar pose at the revolution's end. Roll and pitch follow from the IMU
//    and the matches; the height only from the IMU.
//  - lidar_imu_depth: as lidar_imu, plus the depth camera's height above the floor (DepthFloorHeight)
//    fused as an altitude at each frame's capture.
// The world frame is the map's: the start pose is given (the vehicle starts at rest at a known
// place, as a mine survey starts at a surveyed point). Estimates: lidar only, one per revolution at
// its end; with the IMU, the filter's state at the fusion horizon every 100 ms.
// Capacities are fixed at create(); scans and frames allocate nothing (the scan matcher's submaps are
// preallocated), except the estimates, which an offline run keeps.
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "strata/apps/navigation/depth_floor_height.hpp"
#include "strata/apps/navigation/level_scan.hpp"
#include "strata/core/status.hpp"
#include "strata/core/time.hpp"
#include "strata/estimator/eval/tum_trajectory.hpp"
#include "strata/estimator/ins/imu_sample.hpp"
#include "strata/estimator/ins/nominal_state.hpp"

namespace strata::apps {

enum class MineSensorSet : std::uint8_t { lidar, lidar_imu, lidar_imu_depth };
const char* to_string(MineSensorSet set);

struct LidarInertialConfig {
  MineSensorSet sensors = MineSensorSet::lidar_imu_depth;
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_body_depth = Eigen::Isometry3d::Identity();  // optical frame
  estimator::Quat q_body_imu = estimator::Quat::Identity();
  double lidar_max_range_m = 12.0;
  double level_band_m = 0.5;
  // Floors on the planar match's covariance: the matcher's own comes from the grid's gradients, which
  // a rough wall's relief and the grid's interpolation make tighter than the match is.
  double match_sigma_xy_m = 0.03, match_sigma_yaw_rad = 0.005;
  double match_gate_chi2 = 16.3;  // chi-square, 3 degrees of freedom, 99.9 %
  double floor_height_m = 0.0;
  double altitude_sigma_m = 0.03;
  double altitude_gate_chi2 = 10.8;  // 1 degree of freedom, 99.9 %
  DepthFloorConfig depth;
};

struct NavigatorCounters {
  std::uint64_t imu_samples = 0;
  std::uint64_t scans = 0;
  std::uint64_t scans_matched = 0;   // handed to the filter (or, lidar only, taken)
  std::uint64_t scans_without_pose = 0;
  std::uint64_t scans_rejected = 0;  // refused by the fusion horizon (late, or its queue full)
  std::uint64_t scans_fused = 0, scans_gated = 0;  // when the horizon reached them
  std::uint64_t depth_frames = 0;
  std::uint64_t heights_measured = 0;  // handed to the filter
  std::uint64_t heights_rejected = 0;
  std::uint64_t heights_fused = 0, heights_gated = 0;
  std::uint64_t imu_gaps = 0;
  LevelScanCounts scan_points;
  DepthFloorCounts depth;
};

class LidarInertialNavigator {
 public:
  // start: the pose (and velocity, biases) at start.t.
  static core::InitResult<std::unique_ptr<LidarInertialNavigator>> create(const LidarInertialConfig& config,
                                                                           const estimator::NominalState& start);
  ~LidarInertialNavigator();

  // The IMU's halves in its own frame, in time order (ignored by the lidar-only set).
  void add_gyro(core::Timestamp t, const estimator::Vec3& rate_rad_s);
  void add_accel(core::Timestamp t, const estimator::Vec3& specific_force_m_s2);
  // A revolution (its ranges are copied); processed once the IMU has passed its end.
  void add_scan(const RevolutionView& revolution);
  // A depth frame at its capture time (processed at once: its pixels are not kept).
  void add_depth(core::Timestamp t, const DepthFrameView& frame);
  // Processes what still waits.
  void finish();

  const estimator::eval::Trajectory& estimates() const;
  NavigatorCounters counters() const;

 private:
  struct Impl;
  explicit LidarInertialNavigator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace strata::apps
