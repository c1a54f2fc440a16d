#pragma once
// u-blox UBX binary protocol: frame layout, checksum and the NAV-PVT solution message.
// Frame: B5 62 <class> <id> <length u16 LE> <payload> <CK_A> <CK_B>, where CK_A/CK_B is the 8-bit
// Fletcher checksum over class, id, length and payload (u-blox M8 protocol specification §32.4).
#include <cstddef>
#include <cstdint>
#include <span>

#include "strata/core/status.hpp"

namespace strata::drivers::gnss {

inline constexpr std::uint8_t kUbxSync1 = 0xB5;
inline constexpr std::uint8_t kUbxSync2 = 0x62;
inline constexpr std::size_t kUbxOverheadBytes = 8;  // 2 sync + class + id + 2 length + 2 checksum
inline constexpr std::uint8_t kClassNav = 0x01;
inline constexpr std::uint8_t kIdNavPvt = 0x07;
inline constexpr std::size_t kNavPvtPayloadBytes = 92;

struct UbxChecksum {
  std::uint8_t a = 0;
  std::uint8_t b = 0;
};
// Over class, id, length and payload: everything between the sync bytes and the checksum.
UbxChecksum ubx_checksum(std::span<const std::uint8_t> bytes);

enum class FixType : std::uint8_t { none = 0, dead_reckoning = 1, fix_2d = 2, fix_3d = 3, gnss_dead_reckoning = 4, time_only = 5 };
enum class CarrierSolution : std::uint8_t { none = 0, rtk_float = 1, rtk_fixed = 2 };

// NAV-PVT in SI units (degrees for angles on the ellipsoid).
struct NavPvt {
  std::uint32_t itow_ms = 0;  // GPS time of week of the navigation epoch
  std::uint16_t year = 0;
  std::uint8_t month = 0, day = 0, hour = 0, minute = 0, second = 0;
  bool valid_date = false, valid_time = false, fully_resolved = false;
  std::int32_t nano_ns = 0;
  std::uint32_t time_accuracy_ns = 0;
  FixType fix_type = FixType::none;
  bool gnss_fix_ok = false;
  bool differential = false;
  CarrierSolution carrier = CarrierSolution::none;
  std::uint8_t satellites = 0;
  double longitude_deg = 0.0;
  double latitude_deg = 0.0;
  double height_ellipsoid_m = 0.0;
  double height_msl_m = 0.0;
  double horizontal_accuracy_m = 0.0;
  double vertical_accuracy_m = 0.0;
  double velocity_north_mps = 0.0, velocity_east_mps = 0.0, velocity_down_mps = 0.0;
  double ground_speed_mps = 0.0;
  double heading_of_motion_deg = 0.0;
  double speed_accuracy_mps = 0.0;
  double heading_accuracy_deg = 0.0;
  double pdop = 0.0;
  bool invalid_llh = false;  // flags3 bit 0: the receiver says lon/lat/height are not valid
};

// Decodes a NAV-PVT payload (exactly 92 bytes; values out of their documented ranges are rejected).
core::Result<NavPvt> parse_nav_pvt(std::span<const std::uint8_t> payload);

}  // namespace strata::drivers::gnss
