#pragma once
// The schema name and "ros2msg" definition of each recorded ROS 2 type. A definition is the type's
// own .msg text followed by each type it uses (depth first, each once) after a line of 80 '=' and a
// line "MSG: <package>/<Type>" naming it as the field does, the way ros2 bag stores them in MCAP
// and Foxglove (@foxglove/rosmsg) resolves them.
#include <string>
#include <string_view>

#include "strata/core/cdr/ros2_messages.hpp"

namespace strata::core::ros2 {

template <typename T>
struct MessageType;

#define STRATA_ROS2_TYPE(Type, full_name) \
  template <>                             \
  struct MessageType<Type> {              \
    static constexpr std::string_view name = full_name; \
  };
STRATA_ROS2_TYPE(Time, "builtin_interfaces/msg/Time")
STRATA_ROS2_TYPE(Header, "std_msgs/msg/Header")
STRATA_ROS2_TYPE(Vector3, "geometry_msgs/msg/Vector3")
STRATA_ROS2_TYPE(Point, "geometry_msgs/msg/Point")
STRATA_ROS2_TYPE(Quaternion, "geometry_msgs/msg/Quaternion")
STRATA_ROS2_TYPE(Pose, "geometry_msgs/msg/Pose")
STRATA_ROS2_TYPE(PoseStamped, "geometry_msgs/msg/PoseStamped")
STRATA_ROS2_TYPE(PoseWithCovariance, "geometry_msgs/msg/PoseWithCovariance")
STRATA_ROS2_TYPE(PoseWithCovarianceStamped, "geometry_msgs/msg/PoseWithCovarianceStamped")
STRATA_ROS2_TYPE(Twist, "geometry_msgs/msg/Twist")
STRATA_ROS2_TYPE(TwistWithCovariance, "geometry_msgs/msg/TwistWithCovariance")
STRATA_ROS2_TYPE(Imu, "sensor_msgs/msg/Imu")
STRATA_ROS2_TYPE(LaserScan, "sensor_msgs/msg/LaserScan")
STRATA_ROS2_TYPE(Image, "sensor_msgs/msg/Image")
STRATA_ROS2_TYPE(RegionOfInterest, "sensor_msgs/msg/RegionOfInterest")
STRATA_ROS2_TYPE(CameraInfo, "sensor_msgs/msg/CameraInfo")
STRATA_ROS2_TYPE(NavSatStatus, "sensor_msgs/msg/NavSatStatus")
STRATA_ROS2_TYPE(NavSatFix, "sensor_msgs/msg/NavSatFix")
STRATA_ROS2_TYPE(Odometry, "nav_msgs/msg/Odometry")
STRATA_ROS2_TYPE(DeviceIo, "strata_msgs/msg/DeviceIo")
#undef STRATA_ROS2_TYPE

// The full ros2msg definition of a type named as above; empty for a type not in the table.
std::string ros2msg_definition(std::string_view type_name);

template <typename T>
std::string ros2msg_definition() {
  return ros2msg_definition(MessageType<T>::name);
}

}  // namespace strata::core::ros2
