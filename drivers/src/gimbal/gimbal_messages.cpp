#include "strata/drivers/gimbal/gimbal_messages.hpp"

#include "strata/drivers/gimbal/float16.hpp"

namespace strata::drivers::gimbal {

namespace {
float read_f16(std::span<const std::uint8_t> p, std::size_t at) {
  return half_to_float(static_cast<std::uint16_t>(p[at] | (p[at + 1] << 8)));
}
void write_f16(std::span<std::uint8_t> p, std::size_t at, float v) {
  const std::uint16_t h = float_to_half(v);
  p[at] = static_cast<std::uint8_t>(h & 0xFF);
  p[at + 1] = static_cast<std::uint8_t>(h >> 8);
}
}  // namespace

core::Result<GimbalStatus> decode_status(std::span<const std::uint8_t> payload) {
  if (payload.size() < kStatusMinBytes || payload.size() > kStatusMaxBytes) {
    return core::Status{core::ErrorCode::corrupt_data, "camera_gimbal.Status: payload not 10..28 bytes"};
  }
  if ((payload.size() - kStatusMinBytes) % 2 != 0) {
    return core::Status{core::ErrorCode::corrupt_data, "camera_gimbal.Status: covariance tail not whole float16s"};
  }
  if (payload[1] > static_cast<std::uint8_t>(GimbalMode::geo_poi)) {
    return core::Status{core::ErrorCode::corrupt_data, "camera_gimbal.Status: unknown mode"};
  }
  GimbalStatus s;
  s.gimbal_id = payload[0];
  s.mode = static_cast<GimbalMode>(payload[1]);
  s.camera_orientation_in_body = {read_f16(payload, 2), read_f16(payload, 4), read_f16(payload, 6), read_f16(payload, 8)};
  // Tail-array optimisation: no length prefix, the rest of the payload is the array.
  for (std::size_t at = kStatusMinBytes; at < payload.size(); at += 2) (void)s.covariance.push_back(read_f16(payload, at));
  return s;
}

void encode_angular_command(const AngularCommand& command, std::span<std::uint8_t, kAngularCommandBytes> out) {
  out[0] = command.gimbal_id;
  out[1] = static_cast<std::uint8_t>(command.mode);
  write_f16(out, 2, command.quaternion.x);
  write_f16(out, 4, command.quaternion.y);
  write_f16(out, 6, command.quaternion.z);
  write_f16(out, 8, command.quaternion.w);
}

// Bit fields are packed from the most significant bit of each byte (UAVCAN v0), scalars little-endian.
void encode_node_status(const NodeStatus& status, std::span<std::uint8_t, kNodeStatusBytes> out) {
  for (std::size_t i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(status.uptime_sec >> (8 * i));
  out[4] = static_cast<std::uint8_t>(((static_cast<unsigned>(status.health) & 0x3u) << 6) |
                                     ((status.mode & 0x7u) << 3) | (status.sub_mode & 0x7u));
  out[5] = static_cast<std::uint8_t>(status.vendor_specific_status_code & 0xFF);
  out[6] = static_cast<std::uint8_t>(status.vendor_specific_status_code >> 8);
}

core::Result<NodeStatus> decode_node_status(std::span<const std::uint8_t> payload) {
  if (payload.size() != kNodeStatusBytes) {
    return core::Status{core::ErrorCode::corrupt_data, "uavcan.protocol.NodeStatus: payload not 7 bytes"};
  }
  NodeStatus s;
  s.uptime_sec = static_cast<std::uint32_t>(payload[0]) | (static_cast<std::uint32_t>(payload[1]) << 8) |
                 (static_cast<std::uint32_t>(payload[2]) << 16) | (static_cast<std::uint32_t>(payload[3]) << 24);
  s.health = static_cast<NodeHealth>(payload[4] >> 6);
  s.mode = static_cast<std::uint8_t>((payload[4] >> 3) & 0x7u);
  s.sub_mode = static_cast<std::uint8_t>(payload[4] & 0x7u);
  s.vendor_specific_status_code = static_cast<std::uint16_t>(payload[5] | (payload[6] << 8));
  return s;
}

}  // namespace strata::drivers::gimbal
