#include "strata/apps/record_messages.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace strata::apps {

namespace ros2 = core::ros2;

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
// The RPLIDAR A2's specified range.
constexpr float kLidarRangeMinM = 0.15f;
constexpr float kLidarRangeMaxM = 12.0f;
constexpr std::array<double, 5> kNoDistortion{};
}  // namespace

ros2::Imu imu_message(std::string_view frame_id, core::Timestamp time, ImuField field, double x, double y, double z) {
  ros2::Imu m;
  m.header = ros2::Header{ros2::to_ros_time(time), frame_id};
  m.orientation_covariance[0] = -1.0;
  if (field == ImuField::linear_acceleration) {
    m.linear_acceleration = ros2::Vector3{x, y, z};
    m.angular_velocity_covariance[0] = -1.0;
  } else {
    m.angular_velocity = ros2::Vector3{x, y, z};
    m.linear_acceleration_covariance[0] = -1.0;
  }
  return m;
}

ros2::NavSatFix fix_message(std::string_view frame_id, const drivers::gnss::GnssFix& fix) {
  namespace gnss = drivers::gnss;
  const gnss::NavPvt& p = fix.pvt;
  ros2::NavSatFix m;
  m.header = ros2::Header{ros2::to_ros_time(fix.time), frame_id};
  const bool position = p.gnss_fix_ok && !p.invalid_llh &&
                        (p.fix_type == gnss::FixType::fix_2d || p.fix_type == gnss::FixType::fix_3d ||
                         p.fix_type == gnss::FixType::gnss_dead_reckoning);
  if (!position) {
    m.status.status = ros2::NavSatStatus::STATUS_NO_FIX;
  } else if (p.carrier != gnss::CarrierSolution::none) {
    m.status.status = ros2::NavSatStatus::STATUS_GBAS_FIX;
  } else if (p.differential) {
    m.status.status = ros2::NavSatStatus::STATUS_SBAS_FIX;
  } else {
    m.status.status = ros2::NavSatStatus::STATUS_FIX;
  }
  m.status.service = ros2::NavSatStatus::SERVICE_GPS;
  m.latitude = p.latitude_deg;
  m.longitude = p.longitude_deg;
  m.altitude = p.height_ellipsoid_m;
  const double h2 = p.horizontal_accuracy_m * p.horizontal_accuracy_m;
  m.position_covariance[0] = h2;
  m.position_covariance[4] = h2;
  m.position_covariance[8] = p.vertical_accuracy_m * p.vertical_accuracy_m;
  m.position_covariance_type = ros2::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
  return m;
}

ros2::LaserScan scan_message(std::string_view frame_id, const drivers::rplidar::Revolution& rev,
                             std::span<float> ranges, std::span<float> intensities) {
  const std::span<const drivers::rplidar::ScanPoint> points = rev.view();
  ros2::LaserScan m;
  const std::size_t n = std::min({points.size(), ranges.size(), intensities.size()});
  if (n == 0) return m;
  m.header = ros2::Header{ros2::to_ros_time(points[0].time), frame_id};
  // Bins of one uniform spacing from the smallest angle, one per sample, each sample in the bin
  // of its own angle (rplidar_ros's angle compensation): a sample's angle is its encoder angle less an
  // optical offset that depends on its range (7.2° at 1.75 m, 7.9° at 12 m), so measurement order at
  // the mean spacing would put near returns up to half a degree off their true bearing. The angles
  // are unwrapped from sample to sample: a revolution starts wherever the start flag fell and passes
  // 360° back to 0°, so angle_max may run on past 2 pi.
  std::fill_n(ranges.begin(), n, std::numeric_limits<float>::infinity());
  std::fill_n(intensities.begin(), n, 0.0f);
  // The grid spans the smallest to the largest unwrapped angle: a far return just after a near first
  // sample leaves at a smaller angle than it.
  double angle_deg = static_cast<double>(points[0].angle_deg);
  double first_deg = angle_deg, last_deg = angle_deg;
  for (std::size_t i = 1; i < n; ++i) {
    angle_deg += std::remainder(static_cast<double>(points[i].angle_deg) - static_cast<double>(points[i - 1].angle_deg), 360.0);
    first_deg = std::min(first_deg, angle_deg);
    last_deg = std::max(last_deg, angle_deg);
  }
  const double increment_deg = n > 1 ? std::max(last_deg - first_deg, 1e-6) / static_cast<double>(n - 1) : 0.0;
  angle_deg = static_cast<double>(points[0].angle_deg);
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) angle_deg += std::remainder(static_cast<double>(points[i].angle_deg) - static_cast<double>(points[i - 1].angle_deg), 360.0);
    const float r = points[i].distance_mm > 0 ? points[i].distance_mm * 0.001f : std::numeric_limits<float>::infinity();
    const double bin = increment_deg > 0.0 ? (angle_deg - first_deg) / increment_deg : 0.0;
    const auto k = static_cast<std::size_t>(std::clamp(std::lround(bin), 0L, static_cast<long>(n - 1)));
    // Two samples in one bin: the nearer return stays (a wall before what lies behind it).
    if (r < ranges[k]) {
      ranges[k] = r;
      intensities[k] = static_cast<float>(points[i].quality);
    }
  }
  m.angle_min = static_cast<float>(first_deg * kDegToRad);
  m.angle_max = static_cast<float>((first_deg + increment_deg * static_cast<double>(n - 1)) * kDegToRad);
  const double span_s = (points[n - 1].time - points[0].time).to_seconds();
  if (n > 1) {
    m.angle_increment = static_cast<float>(increment_deg * kDegToRad);
    m.time_increment = static_cast<float>(span_s / static_cast<double>(n - 1));
  }
  m.scan_time = static_cast<float>(span_s);
  m.range_min = kLidarRangeMinM;
  m.range_max = kLidarRangeMaxM;
  m.ranges = ranges.first(n);
  m.intensities = intensities.first(n);
  return m;
}

ros2::PoseStamped pose_message(std::string_view frame_id, core::Timestamp time, const Eigen::Vector3d& p_m,
                               const Eigen::Quaterniond& q) {
  ros2::PoseStamped m;
  m.header = ros2::Header{ros2::to_ros_time(time), frame_id};
  m.pose.position = {p_m.x(), p_m.y(), p_m.z()};
  m.pose.orientation = {q.x(), q.y(), q.z(), q.w()};
  return m;
}

ros2::CameraInfo camera_info_message(std::string_view frame_id, core::Timestamp time, std::uint32_t width,
                                     std::uint32_t height, double fx, double fy, double cx, double cy,
                                     std::span<const double> distortion) {
  ros2::CameraInfo m;
  m.header = ros2::Header{ros2::to_ros_time(time), frame_id};
  m.width = width;
  m.height = height;
  m.distortion_model = "plumb_bob";
  m.d = distortion.empty() ? std::span<const double>(kNoDistortion) : distortion;
  if (fx > 0) {
    m.k = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
    m.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    m.p = {fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0};
  }
  return m;
}

}  // namespace strata::apps
