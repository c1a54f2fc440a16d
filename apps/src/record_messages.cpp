#include "strata/apps/record_messages.hpp"

#include <algorithm>
#include <array>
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
  for (std::size_t i = 0; i < n; ++i) {
    ranges[i] = points[i].distance_mm > 0 ? points[i].distance_mm * 0.001f : std::numeric_limits<float>::infinity();
    intensities[i] = static_cast<float>(points[i].quality);
  }
  // A revolution starts wherever the unit's start flag fell, so its angles usually pass 360° back to
  // 0°: angle_max runs on past 2 pi then, or angle_increment would be near zero or negative.
  const double first_deg = static_cast<double>(points[0].angle_deg);
  double last_deg = static_cast<double>(points[n - 1].angle_deg);
  if (n > 1 && last_deg <= first_deg) last_deg += 360.0;
  m.angle_min = static_cast<float>(first_deg * kDegToRad);
  m.angle_max = static_cast<float>(last_deg * kDegToRad);
  const double span_s = (points[n - 1].time - points[0].time).to_seconds();
  if (n > 1) {
    m.angle_increment = (m.angle_max - m.angle_min) / static_cast<float>(n - 1);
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
