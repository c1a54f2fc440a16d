#pragma once
// The DroneCAN messages the gimbal driver speaks, serialised for CAN 2.0 (tail-array optimisation):
// uavcan.equipment.camera_gimbal.Status (1044, in), .AngularCommand (1040, out) and
// uavcan.protocol.NodeStatus (341, both ways).
#include <cstddef>
#include <cstdint>
#include <span>

#include "strata/core/static_vector.hpp"
#include "strata/core/status.hpp"
#include "strata/drivers/gimbal/dronecan_transport.hpp"

namespace strata::drivers::gimbal {

inline constexpr std::uint16_t kStatusDataTypeId = 1044;
inline constexpr std::uint64_t kStatusSignature = 0xB9F127865BE0D61EULL;
inline constexpr std::uint16_t kAngularCommandDataTypeId = 1040;
inline constexpr std::uint64_t kAngularCommandSignature = 0x4AF6E57B2B2BE29CULL;
inline constexpr std::uint16_t kNodeStatusDataTypeId = 341;
inline constexpr std::uint64_t kNodeStatusSignature = 0x0F0868D0C1A7C6F1ULL;

enum class GimbalMode : std::uint8_t {
  angular_velocity = 0,
  orientation_fixed_frame = 1,
  orientation_body_frame = 2,
  geo_poi = 3,
};

// Component order as on the wire.
struct QuaternionXyzw {
  float x = 0.0f, y = 0.0f, z = 0.0f, w = 1.0f;
};

struct GimbalStatus {
  std::uint8_t gimbal_id = 0;
  GimbalMode mode = GimbalMode::orientation_body_frame;
  QuaternionXyzw camera_orientation_in_body;  // body frame FRD
  core::StaticVector<float, 9> covariance;    // 0..9 entries (tail array); +inf marks an absent axis
};
inline constexpr std::size_t kStatusMinBytes = 10;
inline constexpr std::size_t kStatusMaxBytes = 28;

// Fails (corrupt_data) on a size outside 10..28 bytes, an odd covariance tail or an unknown mode.
core::Result<GimbalStatus> decode_status(std::span<const std::uint8_t> payload);

struct AngularCommand {
  std::uint8_t gimbal_id = 0;
  GimbalMode mode = GimbalMode::orientation_fixed_frame;
  QuaternionXyzw quaternion;  // a rate quaternion in angular_velocity mode, an orientation otherwise
};
inline constexpr std::size_t kAngularCommandBytes = 10;
void encode_angular_command(const AngularCommand& command, std::span<std::uint8_t, kAngularCommandBytes> out);

enum class NodeHealth : std::uint8_t { ok = 0, warning = 1, error = 2, critical = 3 };
enum class NodeMode : std::uint8_t { operational = 0, initialization = 1, maintenance = 2, software_update = 3, offline = 7 };

struct NodeStatus {
  std::uint32_t uptime_sec = 0;
  NodeHealth health = NodeHealth::ok;
  std::uint8_t mode = 0;      // NodeMode values, 3 bits
  std::uint8_t sub_mode = 0;  // 3 bits
  std::uint16_t vendor_specific_status_code = 0;
};
inline constexpr std::size_t kNodeStatusBytes = 7;
void encode_node_status(const NodeStatus& status, std::span<std::uint8_t, kNodeStatusBytes> out);
// Fails (corrupt_data) unless the payload is exactly 7 bytes.
core::Result<NodeStatus> decode_node_status(std::span<const std::uint8_t> payload);

}  // namespace strata::drivers::gimbal
