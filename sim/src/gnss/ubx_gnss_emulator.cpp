#include "strata/sim/ubx_gnss_emulator.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <cstring>

namespace strata::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWgs84A = 6378137.0;
constexpr double kWgs84E2 = 6.69437999014e-3;
constexpr std::size_t kFrameBytes = 8 + 92;
// GPS time of week at simulated time zero (a Tuesday noon), so iTOW does not start at 0.
constexpr std::int64_t kTowAtZeroMs = 2LL * 86400000 + 12LL * 3600000;

void put_u16(std::uint8_t* p, std::size_t at, std::uint16_t v) {
  p[at] = static_cast<std::uint8_t>(v);
  p[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(std::uint8_t* p, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_i32(std::uint8_t* p, std::size_t at, std::int32_t v) { put_u32(p, at, static_cast<std::uint32_t>(v)); }
std::int32_t scaled(double v, double scale) { return static_cast<std::int32_t>(std::llround(v * scale)); }

}  // namespace

UbxGnssEmulator::UbxGnssEmulator(const GnssEmulatorConfig& config)
    : config_(config), rng_(config.seed), error_(gnss_error_model(config.quality)) {
  if (config_.scene && config_.scene->trajectory == nullptr) config_.scene.reset();  // scene_mode() tells
  if (config_.scene) {
    local_ = std::make_unique<GeographicLib::LocalCartesian>(config_.latitude_deg, config_.longitude_deg,
                                                             config_.height_ellipsoid_m);
  }
}

UbxGnssEmulator::~UbxGnssEmulator() = default;

Eigen::Vector3d UbxGnssEmulator::truth_enu_m(core::Timestamp t) const {
  const GnssScene& sc = *config_.scene;
  return T_world_sensor(*sc.trajectory, sc.antenna_mount, t.to_seconds()).translation();
}

Eigen::Vector3d UbxGnssEmulator::truth_velocity_enu_m_s(core::Timestamp t) const {
  const GnssScene& sc = *config_.scene;
  return v_world_sensor_m_s(*sc.trajectory, sc.antenna_mount, t.to_seconds());
}

void UbxGnssEmulator::enu_to_geodetic(const Eigen::Vector3d& p, double& latitude_deg, double& longitude_deg,
                                      double& height_m) const {
  local_->Reverse(p.x(), p.y(), p.z(), latitude_deg, longitude_deg, height_m);
}

void UbxGnssEmulator::on_host_bytes(std::span<const std::uint8_t> bytes, core::Timestamp) {
  host_bytes_ += bytes.size();  // configuration messages are accepted and not acted on
}

void UbxGnssEmulator::truth_at(core::Timestamp t, double& latitude_deg, double& longitude_deg, double& height_m) const {
  if (config_.scene) {
    enu_to_geodetic(truth_enu_m(t), latitude_deg, longitude_deg, height_m);
    return;
  }
  const double s = t.to_seconds();
  const double lat0 = config_.latitude_deg * kPi / 180.0;
  const double sin_lat = std::sin(lat0);
  const double w = std::sqrt(1.0 - kWgs84E2 * sin_lat * sin_lat);
  const double radius_north = kWgs84A * (1.0 - kWgs84E2) / (w * w * w);  // meridian radius
  const double radius_east = kWgs84A / w;                                // prime vertical radius
  latitude_deg = config_.latitude_deg + (config_.velocity_north_mps * s) / radius_north * 180.0 / kPi;
  longitude_deg = config_.longitude_deg + (config_.velocity_east_mps * s) / (radius_east * std::cos(lat0)) * 180.0 / kPi;
  height_m = config_.height_ellipsoid_m + config_.velocity_up_mps * s;
}

void UbxGnssEmulator::encode_epoch(core::Timestamp t, std::uint8_t* f) {
  const GnssErrorModel& model = gnss_error_model(config_.quality);
  const Eigen::Vector3d& error_enu_m = error_.step(1.0 / config_.rate_hz, rng_);

  bool in_outage = false;
  for (const hal::soft::TimeWindow& w : config_.outages) in_outage |= w.contains(t);

  double lat = 0, lon = 0, height = 0;
  double v_east = config_.velocity_east_mps, v_north = config_.velocity_north_mps, v_up = config_.velocity_up_mps;
  if (config_.scene) {
    enu_to_geodetic(truth_enu_m(t) + error_enu_m, lat, lon, height);
    const Eigen::Vector3d v = truth_velocity_enu_m_s(t);
    v_east = v.x();
    v_north = v.y();
    v_up = v.z();
  } else {
    truth_at(t, lat, lon, height);
    const double lat_rad = lat * kPi / 180.0;
    lat += error_enu_m.y() / 111132.95;  // metres per degree of latitude, near enough for an error
    lon += error_enu_m.x() / (111319.49 * std::cos(lat_rad));
    height += error_enu_m.z();
  }

  std::memset(f, 0, kFrameBytes);
  f[0] = 0xB5;
  f[1] = 0x62;
  f[2] = 0x01;  // NAV
  f[3] = 0x07;  // PVT
  put_u16(f, 4, 92);
  std::uint8_t* p = f + 6;
  const std::int64_t tow_ms = kTowAtZeroMs + t.ns / 1'000'000;
  put_u32(p, 0, static_cast<std::uint32_t>(tow_ms % (7LL * 86400000)));
  put_u16(p, 4, 2026);
  p[6] = 12;
  p[7] = 15;
  p[8] = static_cast<std::uint8_t>((tow_ms / 3600000) % 24);
  p[9] = static_cast<std::uint8_t>((tow_ms / 60000) % 60);
  p[10] = static_cast<std::uint8_t>((tow_ms / 1000) % 60);
  p[11] = 0x07;  // valid date, valid time, fully resolved
  put_u32(p, 12, 30);
  put_i32(p, 16, static_cast<std::int32_t>((tow_ms % 1000) * 1'000'000));
  if (in_outage) {
    p[20] = 0;  // no fix
    p[21] = 0;
    p[23] = 2;
    put_u32(p, 40, 999999000);
    put_u32(p, 44, 999999000);
    put_u16(p, 78, 0x0001);  // invalid llh
  } else {
    p[20] = 3;  // 3D
    p[21] = static_cast<std::uint8_t>(0x01 | (config_.quality == GnssQuality::rtk_fixed ? (0x02 | (2u << 6)) : 0));
    p[23] = config_.quality == GnssQuality::rtk_fixed ? 22 : 14;
    put_i32(p, 24, scaled(lon, 1e7));
    put_i32(p, 28, scaled(lat, 1e7));
    put_i32(p, 32, scaled(height, 1e3));
    put_i32(p, 36, scaled(height - 47.0, 1e3));  // a fixed geoid separation for the MSL height
    put_u32(p, 40, static_cast<std::uint32_t>(model.reported_h_acc_m * 1e3));
    put_u32(p, 44, static_cast<std::uint32_t>(model.reported_v_acc_m * 1e3));
    put_i32(p, 48, scaled(v_north, 1e3));
    put_i32(p, 52, scaled(v_east, 1e3));
    put_i32(p, 56, scaled(-v_up, 1e3));
    put_i32(p, 60, scaled(std::hypot(v_north, v_east), 1e3));
    const double heading = std::atan2(v_east, v_north) * 180.0 / kPi;
    put_i32(p, 64, scaled(heading < 0 ? heading + 360.0 : heading, 1e5));
    put_u32(p, 68, 150);
    put_u32(p, 72, 500000);
    put_u16(p, 76, 120);  // pDOP 1.2
  }
  std::uint8_t ck_a = 0, ck_b = 0;
  for (std::size_t i = 2; i < kFrameBytes - 2; ++i) {
    ck_a = static_cast<std::uint8_t>(ck_a + f[i]);
    ck_b = static_cast<std::uint8_t>(ck_b + ck_a);
  }
  f[kFrameBytes - 2] = ck_a;
  f[kFrameBytes - 1] = ck_b;
}

void UbxGnssEmulator::produce(core::Timestamp now, hal::soft::SerialTxSink& line) {
  for (;;) {
    const core::Timestamp t{static_cast<std::int64_t>(std::llround(static_cast<double>(epoch_) * 1e9 / config_.rate_hz))};
    if (t > now) return;
    std::uint8_t frame[kFrameBytes];
    encode_epoch(t, frame);
    line.send(std::span<const std::uint8_t>(frame, kFrameBytes), t);
    ++epoch_;
  }
}

}  // namespace strata::sim
