#pragma once
// One RPLIDAR revolution as the planar scan matcher wants it: every return placed where the vehicle
// was when that beam fired (de-skew: the vehicle moves during the 0.1 s revolution), then carried into
// the level frame of the body at the revolution's end (origin at the body, x along its heading, z up),
// so a scan taken while the vehicle rolls or pitches lands flat (the LiDAR model of 002_… §2.2). A
// tilted beam that met the floor or the roof ends far from the scan plane's level: returns more than
// level_band_m above or below the lidar's own height are dropped. What is left is binned by bearing
// (counter-clockwise from the heading) into a uniform scan, the nearest return per bin.
// Fixed capacity: no allocation after construction.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

#include <Eigen/Geometry>

#include "strata/core/time.hpp"

namespace strata::apps {

inline constexpr std::size_t kLevelScanBins = 1440;  // 0.25°
inline constexpr std::size_t kMaxScanBeams = 2048;

// A revolution as recorded (sensor_msgs/LaserScan from the RPLIDAR): beam i at the clockwise device
// angle angle_min + i * increment, fired at t0 + i * time_increment; no return is +inf.
struct RevolutionView {
  core::Timestamp t0;
  double angle_min_rad = 0.0, angle_increment_rad = 0.0, time_increment_s = 0.0;
  std::span<const float> ranges_m;
  core::Timestamp end() const;
};

struct LevelScanCounts {
  std::uint64_t returns = 0;
  std::uint64_t no_return = 0;    // +inf, NaN or beyond max range
  std::uint64_t off_level = 0;    // met the floor or the roof (or anything off the scan plane's level)
  std::uint64_t no_pose = 0;      // the beam's time had no pose
  std::uint64_t kept = 0;
};

class LevelScan {
 public:
  // The body's pose at a time; false when it is not known.
  using PoseAt = std::function<bool(core::Timestamp, Eigen::Isometry3d& T_world_body)>;

  LevelScan(const Eigen::Isometry3d& T_body_lidar, double max_range_m, double level_band_m)
      : T_body_lidar_(T_body_lidar), max_range_m_(max_range_m), level_band_m_(level_band_m) {}

  // De-skewed and levelled with the poses; false when the revolution's end has no pose.
  bool build(const RevolutionView& rev, const PoseAt& pose_at);
  // Without poses (lidar only): the vehicle taken as level and still during the revolution.
  void build_unlevelled(const RevolutionView& rev);

  // Bins: bearing -pi + (k + 0.5) * 2 pi / kLevelScanBins, +inf where empty.
  std::span<const float> ranges_m() const { return ranges_m_; }
  static constexpr double angle_min_rad() { return -3.14159265358979323846 + 3.14159265358979323846 / kLevelScanBins; }
  static constexpr double angle_increment_rad() { return 2.0 * 3.14159265358979323846 / kLevelScanBins; }
  // The reference: the body's pose at the revolution's end (build), in the world frame.
  const Eigen::Isometry3d& T_world_body_end() const { return T_world_end_; }
  const LevelScanCounts& counts() const { return counts_; }

 private:
  // Beam i's return in the lidar frame; false (counted) when it has none within range.
  bool return_of(const RevolutionView& rev, std::size_t i, Eigen::Vector3d& p_lidar_m);
  void clear_bins();
  void bin(double x_m, double y_m);

  Eigen::Isometry3d T_body_lidar_;
  double max_range_m_, level_band_m_;
  Eigen::Isometry3d T_world_end_ = Eigen::Isometry3d::Identity();
  std::array<float, kLevelScanBins> ranges_m_{};
  LevelScanCounts counts_;
};

}  // namespace strata::apps
