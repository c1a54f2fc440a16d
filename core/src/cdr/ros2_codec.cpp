#include "strata/core/cdr/ros2_codec.hpp"

namespace strata::core::ros2 {
namespace {

template <typename T, std::size_t N>
void write_array(cdr::CdrWriter& w, const std::array<T, N>& a) {
  w.array(std::span<const T>(a));
}

template <typename T, std::size_t N>
void read_array(cdr::CdrReader& r, std::array<T, N>& a) {
  r.array(std::span<T>(a));
}

// A float/double sequence copied into scratch storage.
template <typename T>
void read_sequence(cdr::CdrReader& r, std::span<const T>& out, DecodeScratch& scratch) {
  std::uint32_t n = 0;
  r.sequence_length(n, sizeof(T));
  const std::span<T> storage = scratch.take<T>(n);
  if (storage.size() != n) {
    r.fail();
    out = {};
    return;
  }
  r.array(storage);
  out = storage;
}

}  // namespace

Time to_ros_time(Timestamp t) {
  constexpr std::int64_t kNsPerS = 1000000000;
  std::int64_t sec = t.ns / kNsPerS;
  std::int64_t nanosec = t.ns % kNsPerS;
  if (nanosec < 0) {
    nanosec += kNsPerS;
    --sec;
  }
  return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(nanosec)};
}

Timestamp from_ros_time(Time t) {
  return Timestamp::from_ns(static_cast<std::int64_t>(t.sec) * 1000000000 + static_cast<std::int64_t>(t.nanosec));
}

void write(cdr::CdrWriter& w, const Time& v) {
  w.i32(v.sec);
  w.u32(v.nanosec);
}
void read(cdr::CdrReader& r, Time& v, DecodeScratch&) {
  r.i32(v.sec);
  r.u32(v.nanosec);
}

void write(cdr::CdrWriter& w, const Header& v) {
  write(w, v.stamp);
  w.string(v.frame_id);
}
void read(cdr::CdrReader& r, Header& v, DecodeScratch& s) {
  read(r, v.stamp, s);
  r.string(v.frame_id);
}

void write(cdr::CdrWriter& w, const Vector3& v) {
  w.f64(v.x);
  w.f64(v.y);
  w.f64(v.z);
}
void read(cdr::CdrReader& r, Vector3& v, DecodeScratch&) {
  r.f64(v.x);
  r.f64(v.y);
  r.f64(v.z);
}

void write(cdr::CdrWriter& w, const Point& v) {
  w.f64(v.x);
  w.f64(v.y);
  w.f64(v.z);
}
void read(cdr::CdrReader& r, Point& v, DecodeScratch&) {
  r.f64(v.x);
  r.f64(v.y);
  r.f64(v.z);
}

void write(cdr::CdrWriter& w, const Quaternion& v) {
  w.f64(v.x);
  w.f64(v.y);
  w.f64(v.z);
  w.f64(v.w);
}
void read(cdr::CdrReader& r, Quaternion& v, DecodeScratch&) {
  r.f64(v.x);
  r.f64(v.y);
  r.f64(v.z);
  r.f64(v.w);
}

void write(cdr::CdrWriter& w, const Pose& v) {
  write(w, v.position);
  write(w, v.orientation);
}
void read(cdr::CdrReader& r, Pose& v, DecodeScratch& s) {
  read(r, v.position, s);
  read(r, v.orientation, s);
}

void write(cdr::CdrWriter& w, const PoseStamped& v) {
  write(w, v.header);
  write(w, v.pose);
}
void read(cdr::CdrReader& r, PoseStamped& v, DecodeScratch& s) {
  read(r, v.header, s);
  read(r, v.pose, s);
}

void write(cdr::CdrWriter& w, const PoseWithCovariance& v) {
  write(w, v.pose);
  write_array(w, v.covariance);
}
void read(cdr::CdrReader& r, PoseWithCovariance& v, DecodeScratch& s) {
  read(r, v.pose, s);
  read_array(r, v.covariance);
}

void write(cdr::CdrWriter& w, const PoseWithCovarianceStamped& v) {
  write(w, v.header);
  write(w, v.pose);
}
void read(cdr::CdrReader& r, PoseWithCovarianceStamped& v, DecodeScratch& s) {
  read(r, v.header, s);
  read(r, v.pose, s);
}

void write(cdr::CdrWriter& w, const Twist& v) {
  write(w, v.linear);
  write(w, v.angular);
}
void read(cdr::CdrReader& r, Twist& v, DecodeScratch& s) {
  read(r, v.linear, s);
  read(r, v.angular, s);
}

void write(cdr::CdrWriter& w, const TwistWithCovariance& v) {
  write(w, v.twist);
  write_array(w, v.covariance);
}
void read(cdr::CdrReader& r, TwistWithCovariance& v, DecodeScratch& s) {
  read(r, v.twist, s);
  read_array(r, v.covariance);
}

void write(cdr::CdrWriter& w, const Imu& v) {
  write(w, v.header);
  write(w, v.orientation);
  write_array(w, v.orientation_covariance);
  write(w, v.angular_velocity);
  write_array(w, v.angular_velocity_covariance);
  write(w, v.linear_acceleration);
  write_array(w, v.linear_acceleration_covariance);
}
void read(cdr::CdrReader& r, Imu& v, DecodeScratch& s) {
  read(r, v.header, s);
  read(r, v.orientation, s);
  read_array(r, v.orientation_covariance);
  read(r, v.angular_velocity, s);
  read_array(r, v.angular_velocity_covariance);
  read(r, v.linear_acceleration, s);
  read_array(r, v.linear_acceleration_covariance);
}

void write(cdr::CdrWriter& w, const LaserScan& v) {
  write(w, v.header);
  w.f32(v.angle_min);
  w.f32(v.angle_max);
  w.f32(v.angle_increment);
  w.f32(v.time_increment);
  w.f32(v.scan_time);
  w.f32(v.range_min);
  w.f32(v.range_max);
  w.sequence(v.ranges);
  w.sequence(v.intensities);
}
void read(cdr::CdrReader& r, LaserScan& v, DecodeScratch& s) {
  read(r, v.header, s);
  r.f32(v.angle_min);
  r.f32(v.angle_max);
  r.f32(v.angle_increment);
  r.f32(v.time_increment);
  r.f32(v.scan_time);
  r.f32(v.range_min);
  r.f32(v.range_max);
  read_sequence(r, v.ranges, s);
  read_sequence(r, v.intensities, s);
}

void write(cdr::CdrWriter& w, const Image& v) {
  write(w, v.header);
  w.u32(v.height);
  w.u32(v.width);
  w.string(v.encoding);
  w.u8(v.is_bigendian);
  w.u32(v.step);
  w.sequence(v.data);
}
void read(cdr::CdrReader& r, Image& v, DecodeScratch& s) {
  read(r, v.header, s);
  r.u32(v.height);
  r.u32(v.width);
  r.string(v.encoding);
  r.u8(v.is_bigendian);
  r.u32(v.step);
  r.byte_sequence(v.data);
}

void write(cdr::CdrWriter& w, const RegionOfInterest& v) {
  w.u32(v.x_offset);
  w.u32(v.y_offset);
  w.u32(v.height);
  w.u32(v.width);
  w.boolean(v.do_rectify);
}
void read(cdr::CdrReader& r, RegionOfInterest& v, DecodeScratch&) {
  r.u32(v.x_offset);
  r.u32(v.y_offset);
  r.u32(v.height);
  r.u32(v.width);
  r.boolean(v.do_rectify);
}

void write(cdr::CdrWriter& w, const CameraInfo& v) {
  write(w, v.header);
  w.u32(v.height);
  w.u32(v.width);
  w.string(v.distortion_model);
  w.sequence(v.d);
  write_array(w, v.k);
  write_array(w, v.r);
  write_array(w, v.p);
  w.u32(v.binning_x);
  w.u32(v.binning_y);
  write(w, v.roi);
}
void read(cdr::CdrReader& r, CameraInfo& v, DecodeScratch& s) {
  read(r, v.header, s);
  r.u32(v.height);
  r.u32(v.width);
  r.string(v.distortion_model);
  read_sequence(r, v.d, s);
  read_array(r, v.k);
  read_array(r, v.r);
  read_array(r, v.p);
  r.u32(v.binning_x);
  r.u32(v.binning_y);
  read(r, v.roi, s);
}

void write(cdr::CdrWriter& w, const NavSatStatus& v) {
  w.i8(v.status);
  w.u16(v.service);
}
void read(cdr::CdrReader& r, NavSatStatus& v, DecodeScratch&) {
  r.i8(v.status);
  r.u16(v.service);
}

void write(cdr::CdrWriter& w, const NavSatFix& v) {
  write(w, v.header);
  write(w, v.status);
  w.f64(v.latitude);
  w.f64(v.longitude);
  w.f64(v.altitude);
  write_array(w, v.position_covariance);
  w.u8(v.position_covariance_type);
}
void read(cdr::CdrReader& r, NavSatFix& v, DecodeScratch& s) {
  read(r, v.header, s);
  read(r, v.status, s);
  r.f64(v.latitude);
  r.f64(v.longitude);
  r.f64(v.altitude);
  read_array(r, v.position_covariance);
  r.u8(v.position_covariance_type);
}

void write(cdr::CdrWriter& w, const Odometry& v) {
  write(w, v.header);
  w.string(v.child_frame_id);
  write(w, v.pose);
  write(w, v.twist);
}
void read(cdr::CdrReader& r, Odometry& v, DecodeScratch& s) {
  read(r, v.header, s);
  r.string(v.child_frame_id);
  read(r, v.pose, s);
  read(r, v.twist, s);
}

void write(cdr::CdrWriter& w, const DeviceIo& v) {
  write(w, v.stamp);
  w.u8(v.call);
  w.u32(v.tag);
  w.i32(v.result);
  w.sequence(v.request);
  w.sequence(v.response);
}
void read(cdr::CdrReader& r, DeviceIo& v, DecodeScratch& s) {
  read(r, v.stamp, s);
  r.u8(v.call);
  r.u32(v.tag);
  r.i32(v.result);
  r.byte_sequence(v.request);
  r.byte_sequence(v.response);
}

}  // namespace strata::core::ros2
