#include "strata/drivers/gnss/ubx_protocol.hpp"

namespace strata::drivers::gnss {

namespace {

std::uint16_t u16(std::span<const std::uint8_t> p, std::size_t at) {
  return static_cast<std::uint16_t>(p[at] | (p[at + 1] << 8));
}
std::uint32_t u32(std::span<const std::uint8_t> p, std::size_t at) {
  return static_cast<std::uint32_t>(p[at]) | (static_cast<std::uint32_t>(p[at + 1]) << 8) |
         (static_cast<std::uint32_t>(p[at + 2]) << 16) | (static_cast<std::uint32_t>(p[at + 3]) << 24);
}
std::int32_t i32(std::span<const std::uint8_t> p, std::size_t at) { return static_cast<std::int32_t>(u32(p, at)); }

}  // namespace

UbxChecksum ubx_checksum(std::span<const std::uint8_t> bytes) {
  UbxChecksum ck;
  for (const std::uint8_t b : bytes) {
    ck.a = static_cast<std::uint8_t>(ck.a + b);
    ck.b = static_cast<std::uint8_t>(ck.b + ck.a);
  }
  return ck;
}

core::Result<NavPvt> parse_nav_pvt(std::span<const std::uint8_t> p) {
  if (p.size() != kNavPvtPayloadBytes) return core::Status{core::ErrorCode::corrupt_data, "NAV-PVT payload is not 92 bytes"};
  NavPvt v;
  v.itow_ms = u32(p, 0);
  v.year = u16(p, 4);
  v.month = p[6];
  v.day = p[7];
  v.hour = p[8];
  v.minute = p[9];
  v.second = p[10];
  const std::uint8_t valid = p[11];
  v.valid_date = (valid & 0x01) != 0;
  v.valid_time = (valid & 0x02) != 0;
  v.fully_resolved = (valid & 0x04) != 0;
  v.time_accuracy_ns = u32(p, 12);
  v.nano_ns = i32(p, 16);
  if (p[20] > 5) return core::Status{core::ErrorCode::corrupt_data, "NAV-PVT fix type out of range"};
  v.fix_type = static_cast<FixType>(p[20]);
  const std::uint8_t flags = p[21];
  v.gnss_fix_ok = (flags & 0x01) != 0;
  v.differential = (flags & 0x02) != 0;
  const std::uint8_t carrier = static_cast<std::uint8_t>((flags >> 6) & 0x03);
  if (carrier > 2) return core::Status{core::ErrorCode::corrupt_data, "NAV-PVT carrier solution out of range"};
  v.carrier = static_cast<CarrierSolution>(carrier);
  v.satellites = p[23];
  const std::int32_t lon = i32(p, 24), lat = i32(p, 28);
  if (lon < -1'800'000'000 || lon > 1'800'000'000 || lat < -900'000'000 || lat > 900'000'000) {
    return core::Status{core::ErrorCode::corrupt_data, "NAV-PVT latitude/longitude out of range"};
  }
  v.longitude_deg = lon * 1e-7;
  v.latitude_deg = lat * 1e-7;
  v.height_ellipsoid_m = i32(p, 32) * 1e-3;
  v.height_msl_m = i32(p, 36) * 1e-3;
  v.horizontal_accuracy_m = u32(p, 40) * 1e-3;
  v.vertical_accuracy_m = u32(p, 44) * 1e-3;
  v.velocity_north_mps = i32(p, 48) * 1e-3;
  v.velocity_east_mps = i32(p, 52) * 1e-3;
  v.velocity_down_mps = i32(p, 56) * 1e-3;
  v.ground_speed_mps = i32(p, 60) * 1e-3;
  v.heading_of_motion_deg = i32(p, 64) * 1e-5;
  v.speed_accuracy_mps = u32(p, 68) * 1e-3;
  v.heading_accuracy_deg = u32(p, 72) * 1e-5;
  v.pdop = u16(p, 76) * 0.01;
  v.invalid_llh = (u16(p, 78) & 0x0001) != 0;
  return v;
}

}  // namespace strata::drivers::gnss
