#pragma once
// CDR encoding of the ROS 2 messages in ros2_messages.hpp, as rmw and ros2 bag lay them out.
// encode() writes into a caller's buffer (size it with encoded_size()); neither allocates.
#include <cstddef>
#include <cstdint>
#include <span>

#include "strata/core/cdr/cdr_reader.hpp"
#include "strata/core/cdr/cdr_writer.hpp"
#include "strata/core/cdr/ros2_messages.hpp"
#include "strata/core/status.hpp"

namespace strata::core::ros2 {

// Caller-owned storage for the float/double arrays of decoded messages. Reset it before reusing.
class DecodeScratch {
 public:
  explicit DecodeScratch(std::span<std::byte> storage) : storage_(storage) {}
  template <typename T>
  std::span<T> take(std::size_t n) {
    const auto base = reinterpret_cast<std::uintptr_t>(storage_.data());
    const std::size_t at = (base + used_ + alignof(T) - 1) / alignof(T) * alignof(T) - base;
    if (at > storage_.size() || (storage_.size() - at) / sizeof(T) < n) {
      exhausted_ = true;
      return {};
    }
    used_ = at + n * sizeof(T);
    return {static_cast<T*>(static_cast<void*>(storage_.data() + at)), n};
  }
  void reset() {
    used_ = 0;
    exhausted_ = false;
  }
  bool exhausted() const { return exhausted_; }

 private:
  std::span<std::byte> storage_;
  std::size_t used_ = 0;
  bool exhausted_ = false;
};

#define STRATA_ROS2_CODEC(Type)                   \
  void write(cdr::CdrWriter& w, const Type& v);   \
  void read(cdr::CdrReader& r, Type& v, DecodeScratch& scratch);
STRATA_ROS2_CODEC(Time)
STRATA_ROS2_CODEC(Header)
STRATA_ROS2_CODEC(Vector3)
STRATA_ROS2_CODEC(Point)
STRATA_ROS2_CODEC(Quaternion)
STRATA_ROS2_CODEC(Pose)
STRATA_ROS2_CODEC(PoseStamped)
STRATA_ROS2_CODEC(PoseWithCovariance)
STRATA_ROS2_CODEC(PoseWithCovarianceStamped)
STRATA_ROS2_CODEC(Twist)
STRATA_ROS2_CODEC(TwistWithCovariance)
STRATA_ROS2_CODEC(Imu)
STRATA_ROS2_CODEC(LaserScan)
STRATA_ROS2_CODEC(Image)
STRATA_ROS2_CODEC(RegionOfInterest)
STRATA_ROS2_CODEC(CameraInfo)
STRATA_ROS2_CODEC(NavSatStatus)
STRATA_ROS2_CODEC(NavSatFix)
STRATA_ROS2_CODEC(Odometry)
STRATA_ROS2_CODEC(DeviceIo)
#undef STRATA_ROS2_CODEC

// Bytes of the whole payload, encapsulation header included.
template <typename T>
std::size_t encoded_size(const T& msg) {
  cdr::CdrWriter w;
  write(w, msg);
  return w.size();
}

// Returns the bytes written, or capacity_exceeded when `out` is too small.
template <typename T>
Result<std::size_t> encode(const T& msg, std::span<std::uint8_t> out) {
  cdr::CdrWriter w(out);
  write(w, msg);
  if (w.overflowed()) return Status(ErrorCode::capacity_exceeded, "CDR buffer too small for the message");
  return w.size();
}

// corrupt_data for a payload that is not this message; capacity_exceeded when scratch ran out.
template <typename T>
Status decode(std::span<const std::uint8_t> payload, T& out, DecodeScratch& scratch) {
  cdr::CdrReader r(payload);
  read(r, out, scratch);
  if (scratch.exhausted()) return Status(ErrorCode::capacity_exceeded, "decode scratch too small for the message's arrays");
  if (!r.ok()) return Status(ErrorCode::corrupt_data, "CDR payload does not decode as the message type");
  return Status::success();
}

}  // namespace strata::core::ros2
