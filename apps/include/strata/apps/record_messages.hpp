#pragma once
// Driver samples as the ROS 2 messages the recorder writes (docs/recording.md). Pure functions on the
// sensor path: the messages view the sample's memory and the caller's arrays, nothing is allocated.
// Every message's frame_id is the device name.
#include <span>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "strata/core/cdr/ros2_messages.hpp"
#include "strata/drivers/gnss/gnss_driver.hpp"
#include "strata/drivers/rplidar/scan.hpp"

namespace strata::apps {

enum class ImuField : std::uint8_t { linear_acceleration, angular_velocity };

// One sensor's reading (m/s² or rad/s): the other fields carry covariance[0] = -1, ROS's "not given".
core::ros2::Imu imu_message(std::string_view frame_id, core::Timestamp time, ImuField field, double x, double y,
                            double z);

// A NAV-PVT solution: fix status from fix type and carrier solution, diagonal covariance from the
// receiver's accuracy estimates, altitude above the ellipsoid.
core::ros2::NavSatFix fix_message(std::string_view frame_id, const drivers::gnss::GnssFix& fix);

// A revolution on uniform bins, stamped with its first sample: one bin per sample from the smallest
// angle at the mean spacing, each sample in the bin of its own angle, the nearer one where
// two meet (empty bins +inf). Angles stay the lidar's (clockwise, 0 at its front), in radians,
// unwrapped past 2 pi. ranges/intensities must hold rev.count values: ranges in metres (+inf where
// there was no return), intensities the quality byte.
core::ros2::LaserScan scan_message(std::string_view frame_id, const drivers::rplidar::Revolution& rev,
                                   std::span<float> ranges, std::span<float> intensities);

// A pose (T_frame_body: position and orientation of the body in frame_id) at time.
core::ros2::PoseStamped pose_message(std::string_view frame_id, core::Timestamp time, const Eigen::Vector3d& p_m,
                                     const Eigen::Quaterniond& q);

// A pinhole camera (plumb_bob: k1, k2, p1, p2, k3; none given: no distortion, as the rectified depth
// image) or, with fx = 0, an uncalibrated one (K all zero, as ROS marks it).
core::ros2::CameraInfo camera_info_message(std::string_view frame_id, core::Timestamp time, std::uint32_t width,
                                           std::uint32_t height, double fx, double fy, double cx, double cy,
                                           std::span<const double> distortion = {});

}  // namespace strata::apps
