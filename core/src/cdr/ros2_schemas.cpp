#include "strata/core/cdr/ros2_schemas.hpp"

#include <algorithm>
#include <array>
#include <vector>

namespace strata::core::ros2 {
namespace {

struct Definition {
  std::string_view name;
  std::string_view msg;  // the .msg text; nested types as <package>/<Type>
};

// Field lists as in the ROS 2 (Humble) interface packages, without comments.
constexpr std::array<Definition, 20> kDefinitions{{
    {"builtin_interfaces/msg/Time", "int32 sec\nuint32 nanosec\n"},
    {"std_msgs/msg/Header", "builtin_interfaces/Time stamp\nstring frame_id\n"},
    {"geometry_msgs/msg/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
    {"geometry_msgs/msg/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
    {"geometry_msgs/msg/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
    {"geometry_msgs/msg/Pose", "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n"},
    {"geometry_msgs/msg/PoseStamped", "std_msgs/Header header\ngeometry_msgs/Pose pose\n"},
    {"geometry_msgs/msg/PoseWithCovariance", "geometry_msgs/Pose pose\nfloat64[36] covariance\n"},
    {"geometry_msgs/msg/PoseWithCovarianceStamped", "std_msgs/Header header\ngeometry_msgs/PoseWithCovariance pose\n"},
    {"geometry_msgs/msg/Twist", "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n"},
    {"geometry_msgs/msg/TwistWithCovariance", "geometry_msgs/Twist twist\nfloat64[36] covariance\n"},
    {"sensor_msgs/msg/Imu",
     "std_msgs/Header header\n"
     "geometry_msgs/Quaternion orientation\n"
     "float64[9] orientation_covariance\n"
     "geometry_msgs/Vector3 angular_velocity\n"
     "float64[9] angular_velocity_covariance\n"
     "geometry_msgs/Vector3 linear_acceleration\n"
     "float64[9] linear_acceleration_covariance\n"},
    {"sensor_msgs/msg/LaserScan",
     "std_msgs/Header header\n"
     "float32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
     "float32 time_increment\nfloat32 scan_time\n"
     "float32 range_min\nfloat32 range_max\n"
     "float32[] ranges\nfloat32[] intensities\n"},
    {"sensor_msgs/msg/Image",
     "std_msgs/Header header\n"
     "uint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\nuint32 step\nuint8[] data\n"},
    {"sensor_msgs/msg/RegionOfInterest",
     "uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n"},
    {"sensor_msgs/msg/CameraInfo",
     "std_msgs/Header header\n"
     "uint32 height\nuint32 width\nstring distortion_model\n"
     "float64[] d\nfloat64[9] k\nfloat64[9] r\nfloat64[12] p\n"
     "uint32 binning_x\nuint32 binning_y\nsensor_msgs/RegionOfInterest roi\n"},
    {"sensor_msgs/msg/NavSatStatus",
     "int8 STATUS_NO_FIX = -1\nint8 STATUS_FIX = 0\nint8 STATUS_SBAS_FIX = 1\nint8 STATUS_GBAS_FIX = 2\n"
     "int8 status\n"
     "uint16 SERVICE_GPS = 1\nuint16 SERVICE_GLONASS = 2\nuint16 SERVICE_COMPASS = 4\nuint16 SERVICE_GALILEO = 8\n"
     "uint16 service\n"},
    {"sensor_msgs/msg/NavSatFix",
     "std_msgs/Header header\n"
     "sensor_msgs/NavSatStatus status\n"
     "float64 latitude\nfloat64 longitude\nfloat64 altitude\n"
     "float64[9] position_covariance\n"
     "uint8 COVARIANCE_TYPE_UNKNOWN = 0\nuint8 COVARIANCE_TYPE_APPROXIMATED = 1\n"
     "uint8 COVARIANCE_TYPE_DIAGONAL_KNOWN = 2\nuint8 COVARIANCE_TYPE_KNOWN = 3\n"
     "uint8 position_covariance_type\n"},
    {"nav_msgs/msg/Odometry",
     "std_msgs/Header header\n"
     "string child_frame_id\n"
     "geometry_msgs/PoseWithCovariance pose\n"
     "geometry_msgs/TwistWithCovariance twist\n"},
    // Strata's own (hal::io_log::IoCall values as constants, so a generic reader can name the call).
    {"strata_msgs/msg/DeviceIo",
     "uint8 SERIAL_READ = 1\nuint8 SERIAL_WRITE = 2\nuint8 SERIAL_SET_BAUD = 3\nuint8 SERIAL_SET_DTR = 4\n"
     "uint8 SERIAL_SET_RTS = 5\nuint8 SERIAL_FLUSH_INPUT = 6\nuint8 BUS_TRANSFER = 7\nuint8 SPI_FULLDUPLEX = 8\n"
     "uint8 GPIO_EDGE = 9\nuint8 GPIO_LEVEL = 10\nuint8 HID_INPUT_REPORT = 11\nuint8 HID_SET_FEATURE = 12\n"
     "uint8 HID_GET_FEATURE = 13\nuint8 USB_CONTROL = 14\nuint8 USB_BULK = 15\nuint8 USB_INTERRUPT = 16\n"
     "uint8 USB_CLEAR_HALT = 17\nuint8 CAN_RECEIVE = 18\nuint8 CAN_SEND = 19\nuint8 VIDEO_FRAME = 20\n"
     "builtin_interfaces/Time stamp\n"
     "uint8 call\nuint32 tag\nint32 result\nuint8[] request\nuint8[] response\n"},
}};

const Definition* find(std::string_view name) {
  for (const Definition& d : kDefinitions)
    if (d.name == name) return &d;
  return nullptr;
}

// "<package>/<Type>" as a field names it, to the table's "<package>/msg/<Type>".
const Definition* find_field_type(std::string_view type) {
  const std::size_t slash = type.find('/');
  return find(std::string(type.substr(0, slash)) + "/msg/" + std::string(type.substr(slash + 1)));
}

// The "<package>/<Type>" field types of a .msg text, in order of appearance.
std::vector<std::string> nested_types(std::string_view msg) {
  std::vector<std::string> out;
  while (!msg.empty()) {
    const std::size_t eol = msg.find('\n');
    const std::string_view line = msg.substr(0, eol);
    msg = eol == std::string_view::npos ? std::string_view{} : msg.substr(eol + 1);
    std::string_view type = line.substr(0, line.find(' '));
    type = type.substr(0, type.find('['));
    const std::size_t slash = type.find('/');
    if (slash == std::string_view::npos) continue;
    out.emplace_back(type);
  }
  return out;
}

void append_dependencies(std::string_view msg, std::vector<std::string>& seen, std::string& out) {
  for (const std::string& dep : nested_types(msg)) {
    if (std::find(seen.begin(), seen.end(), dep) != seen.end()) continue;
    seen.push_back(dep);
    const Definition* d = find_field_type(dep);
    if (d == nullptr) continue;
    out += std::string(80, '=');
    out += "\nMSG: ";
    out += dep;
    out += '\n';
    out += d->msg;
    append_dependencies(d->msg, seen, out);
  }
}

}  // namespace

std::string ros2msg_definition(std::string_view type_name) {
  const Definition* d = find(type_name);
  if (d == nullptr) return {};
  std::string out(d->msg);
  std::vector<std::string> seen;
  append_dependencies(d->msg, seen, out);
  return out;
}

}  // namespace strata::core::ros2
