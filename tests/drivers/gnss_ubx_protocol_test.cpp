#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "strata/drivers/gnss/ubx_protocol.hpp"

namespace strata::drivers::gnss {
namespace {

void put32(std::vector<std::uint8_t>& p, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

TEST(UbxProtocol, ChecksumOfTheMonVerPoll) {
  // The MON-VER poll as every u-blox tool sends it: B5 62 0A 04 00 00 0E 34.
  const std::array<std::uint8_t, 4> body{0x0A, 0x04, 0x00, 0x00};
  const UbxChecksum ck = ubx_checksum(body);
  EXPECT_EQ(ck.a, 0x0E);
  EXPECT_EQ(ck.b, 0x34);
}

// A NAV-PVT payload written field by field from the M8 specification's table.
std::vector<std::uint8_t> sample_payload() {
  std::vector<std::uint8_t> p(92, 0);
  put32(p, 0, 388'800'123);              // iTOW ms
  p[4] = 0xEA; p[5] = 0x07;              // 2026
  p[6] = 12; p[7] = 13; p[8] = 10; p[9] = 20; p[10] = 30;
  p[11] = 0x07;                          // date, time valid, fully resolved
  put32(p, 12, 25);                      // tAcc ns
  put32(p, 16, static_cast<std::uint32_t>(-2000));  // nano
  p[20] = 3;                             // 3D fix
  p[21] = 0x01 | 0x02 | (2u << 6);       // fix ok, differential, RTK fixed
  p[23] = 21;                            // satellites
  put32(p, 24, static_cast<std::uint32_t>(-1'225'000'000));  // lon -122.5°
  put32(p, 28, static_cast<std::uint32_t>(375'000'000));     // lat 37.5°
  put32(p, 32, 12'345);                  // height 12.345 m
  put32(p, 36, static_cast<std::uint32_t>(-20'000));          // hMSL -20 m
  put32(p, 40, 14);                      // hAcc 14 mm
  put32(p, 44, 21);                      // vAcc
  put32(p, 48, 1500);                    // velN 1.5 m/s
  put32(p, 52, static_cast<std::uint32_t>(-500));            // velE
  put32(p, 56, 100);                     // velD
  put32(p, 60, 1581);                    // gSpeed
  put32(p, 64, 34'156'000);              // headMot 341.56°
  put32(p, 68, 80);                      // sAcc
  put32(p, 72, 100'000);                 // headAcc 1°
  p[76] = 0x7B; p[77] = 0x00;            // pDOP 1.23
  return p;
}

TEST(UbxProtocol, NavPvtFieldsInSiUnits) {
  const auto r = parse_nav_pvt(sample_payload());
  ASSERT_TRUE(r.ok());
  const NavPvt& v = r.value();
  EXPECT_EQ(v.itow_ms, 388'800'123u);
  EXPECT_EQ(v.year, 2026);
  EXPECT_EQ(v.second, 30);
  EXPECT_TRUE(v.valid_date && v.valid_time && v.fully_resolved);
  EXPECT_EQ(v.nano_ns, -2000);
  EXPECT_EQ(v.fix_type, FixType::fix_3d);
  EXPECT_TRUE(v.gnss_fix_ok);
  EXPECT_TRUE(v.differential);
  EXPECT_EQ(v.carrier, CarrierSolution::rtk_fixed);
  EXPECT_EQ(v.satellites, 21);
  EXPECT_DOUBLE_EQ(v.longitude_deg, -122.5);
  EXPECT_DOUBLE_EQ(v.latitude_deg, 37.5);
  EXPECT_DOUBLE_EQ(v.height_ellipsoid_m, 12.345);
  EXPECT_DOUBLE_EQ(v.height_msl_m, -20.0);
  EXPECT_DOUBLE_EQ(v.horizontal_accuracy_m, 0.014);
  EXPECT_DOUBLE_EQ(v.velocity_east_mps, -0.5);
  EXPECT_DOUBLE_EQ(v.velocity_down_mps, 0.1);
  EXPECT_NEAR(v.heading_of_motion_deg, 341.56, 1e-9);
  EXPECT_NEAR(v.heading_accuracy_deg, 1.0, 1e-12);
  EXPECT_NEAR(v.pdop, 1.23, 1e-12);
  EXPECT_FALSE(v.invalid_llh);
}

TEST(UbxProtocol, RejectsWrongLengthAndOutOfRangeFields) {
  auto p = sample_payload();
  EXPECT_FALSE(parse_nav_pvt(std::span<const std::uint8_t>(p.data(), 91)).ok());
  p[20] = 6;  // fix type beyond 5
  EXPECT_FALSE(parse_nav_pvt(p).ok());
  p = sample_payload();
  put32(p, 28, 950'000'000);  // latitude 95°
  EXPECT_FALSE(parse_nav_pvt(p).ok());
  p = sample_payload();
  p[21] = 0xC1;  // carrier solution 3 is reserved
  EXPECT_FALSE(parse_nav_pvt(p).ok());
}

}  // namespace
}  // namespace strata::drivers::gnss
