#pragma once
// The ROS 2 messages Strata records, field for field as their .msg files define them (so the field
// names are ROS's; units are ROS's too: SI, radians, seconds). Variable-length arrays and strings
// are views: an encoder writes them from the caller's spans without copying or allocating, and a
// decoder points strings and byte arrays into the payload and copies float arrays into a
// DecodeScratch (CDR gives their elements no alignment in memory).
#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "strata/core/time.hpp"

namespace strata::core::ros2 {

struct Time {  // builtin_interfaces/msg/Time
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};
// Nanoseconds since the epoch to ROS time (nanosec is always in [0, 1e9)).
Time to_ros_time(Timestamp t);
Timestamp from_ros_time(Time t);

struct Header {  // std_msgs/msg/Header
  Time stamp;
  std::string_view frame_id;
};

struct Vector3 {  // geometry_msgs/msg/Vector3
  double x = 0, y = 0, z = 0;
};
struct Point {  // geometry_msgs/msg/Point
  double x = 0, y = 0, z = 0;
};
struct Quaternion {  // geometry_msgs/msg/Quaternion
  double x = 0, y = 0, z = 0, w = 1;
};
struct Pose {  // geometry_msgs/msg/Pose
  Point position;
  Quaternion orientation;
};
struct PoseStamped {  // geometry_msgs/msg/PoseStamped
  Header header;
  Pose pose;
};
struct PoseWithCovariance {  // geometry_msgs/msg/PoseWithCovariance: row-major 6x6 (x y z rotX rotY rotZ)
  Pose pose;
  std::array<double, 36> covariance{};
};
struct PoseWithCovarianceStamped {  // geometry_msgs/msg/PoseWithCovarianceStamped
  Header header;
  PoseWithCovariance pose;
};
struct Twist {  // geometry_msgs/msg/Twist
  Vector3 linear;
  Vector3 angular;
};
struct TwistWithCovariance {  // geometry_msgs/msg/TwistWithCovariance
  Twist twist;
  std::array<double, 36> covariance{};
};

struct Imu {  // sensor_msgs/msg/Imu
  Header header;
  Quaternion orientation;
  std::array<double, 9> orientation_covariance{};
  Vector3 angular_velocity;
  std::array<double, 9> angular_velocity_covariance{};
  Vector3 linear_acceleration;
  std::array<double, 9> linear_acceleration_covariance{};
};

struct LaserScan {  // sensor_msgs/msg/LaserScan
  Header header;
  float angle_min = 0;
  float angle_max = 0;
  float angle_increment = 0;
  float time_increment = 0;
  float scan_time = 0;
  float range_min = 0;
  float range_max = 0;
  std::span<const float> ranges;
  std::span<const float> intensities;
};

struct Image {  // sensor_msgs/msg/Image
  Header header;
  std::uint32_t height = 0;
  std::uint32_t width = 0;
  std::string_view encoding;  // e.g. "16UC1", "rgb8"
  std::uint8_t is_bigendian = 0;
  std::uint32_t step = 0;  // bytes per row
  std::span<const std::uint8_t> data;
};

struct RegionOfInterest {  // sensor_msgs/msg/RegionOfInterest
  std::uint32_t x_offset = 0;
  std::uint32_t y_offset = 0;
  std::uint32_t height = 0;
  std::uint32_t width = 0;
  bool do_rectify = false;
};

struct CameraInfo {  // sensor_msgs/msg/CameraInfo
  Header header;
  std::uint32_t height = 0;
  std::uint32_t width = 0;
  std::string_view distortion_model;  // "plumb_bob", "rational_polynomial", "equidistant"
  std::span<const double> d;
  std::array<double, 9> k{};
  std::array<double, 9> r{};
  std::array<double, 12> p{};
  std::uint32_t binning_x = 0;
  std::uint32_t binning_y = 0;
  RegionOfInterest roi;
};

struct NavSatStatus {  // sensor_msgs/msg/NavSatStatus
  static constexpr std::int8_t STATUS_NO_FIX = -1;
  static constexpr std::int8_t STATUS_FIX = 0;
  static constexpr std::int8_t STATUS_SBAS_FIX = 1;
  static constexpr std::int8_t STATUS_GBAS_FIX = 2;
  static constexpr std::uint16_t SERVICE_GPS = 1;
  static constexpr std::uint16_t SERVICE_GLONASS = 2;
  static constexpr std::uint16_t SERVICE_COMPASS = 4;
  static constexpr std::uint16_t SERVICE_GALILEO = 8;
  std::int8_t status = STATUS_NO_FIX;
  std::uint16_t service = 0;
};

struct NavSatFix {  // sensor_msgs/msg/NavSatFix
  static constexpr std::uint8_t COVARIANCE_TYPE_UNKNOWN = 0;
  static constexpr std::uint8_t COVARIANCE_TYPE_APPROXIMATED = 1;
  static constexpr std::uint8_t COVARIANCE_TYPE_DIAGONAL_KNOWN = 2;
  static constexpr std::uint8_t COVARIANCE_TYPE_KNOWN = 3;
  Header header;
  NavSatStatus status;
  double latitude = 0;   // degrees
  double longitude = 0;  // degrees
  double altitude = 0;   // metres above the WGS 84 ellipsoid
  std::array<double, 9> position_covariance{};  // m^2, ENU
  std::uint8_t position_covariance_type = COVARIANCE_TYPE_UNKNOWN;
};

struct Odometry {  // nav_msgs/msg/Odometry
  Header header;
  std::string_view child_frame_id;
  PoseWithCovariance pose;
  TwistWithCovariance twist;
};

// Strata's own: one call at a device's HAL boundary as the driver made it (hal/io_log/), so that a
// replay can give the drivers the same answers. `call` names the interface call (hal::io_log::IoCall),
// `tag` its address (endpoint, CAN id, report id), `result` its status (>= 0: ok or a count/value;
// < 0: minus the core::ErrorCode). `time` is the host clock when the call returned, or the device's
// timestamp of the event when it has one (a GPIO edge, a CAN frame, a camera frame's capture).
struct DeviceIo {  // strata_msgs/msg/DeviceIo
  Time stamp;
  std::uint8_t call = 0;
  std::uint32_t tag = 0;
  std::int32_t result = 0;
  std::span<const std::uint8_t> request;   // what the host sent
  std::span<const std::uint8_t> response;  // what the device returned
};

}  // namespace strata::core::ros2
