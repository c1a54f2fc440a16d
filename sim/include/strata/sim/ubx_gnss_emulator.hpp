#pragma once
// A u-blox GNSS receiver on a serial line: sends UBX NAV-PVT at its navigation rate with position
// errors of the chosen quality (standard: metre-level and slowly varying; RTK fixed: centimetres),
// no-fix solutions during configured outages, and time of week from the simulated clock. Its encoder
// is written independently of the driver's decoder (field by field at the documented offsets).
// Scene mode: the antenna follows a Trajectory at its mount, the local ENU world frame anchored at the
// configured latitude, longitude and height (GeographicLib::LocalCartesian on WGS84).
#include <cstdint>
#include <memory>
#include <optional>

#include <Eigen/Core>

#include "strata/core/random.hpp"
#include "strata/core/static_vector.hpp"
#include "strata/hal/soft/fault_injector.hpp"
#include "strata/hal/soft/soft_serial_port.hpp"
#include "strata/sim/gnss_error_model.hpp"
#include "strata/sim/sensor_mount.hpp"

namespace GeographicLib {
class LocalCartesian;
}

namespace strata::sim {

// The antenna phase centre at antenna_mount.p_body_sensor_m on the trajectory's body (its rotation is
// unused); an epoch stamped t reports the position and velocity at trajectory time t + time_offset_s.
struct GnssScene {
  const Trajectory* trajectory = nullptr;  // must outlive the emulator
  SensorMount antenna_mount;
};

struct GnssEmulatorConfig {
  std::uint32_t baud = 115200;
  double rate_hz = 5.0;
  GnssQuality quality = GnssQuality::standard;
  // The antenna's true position at t = 0; in scene mode the origin of the local ENU world frame.
  double latitude_deg = 47.3977;
  double longitude_deg = 8.5456;
  double height_ellipsoid_m = 488.0;
  double velocity_east_mps = 0.0;  // constant true velocity (ENU); unused in scene mode
  double velocity_north_mps = 0.0;
  double velocity_up_mps = 0.0;
  core::StaticVector<hal::soft::TimeWindow, 8> outages;  // no fix inside (still sending)
  std::uint64_t seed = 1;
  std::optional<GnssScene> scene;
};

class UbxGnssEmulator final : public hal::soft::SerialEmulator {
 public:
  explicit UbxGnssEmulator(const GnssEmulatorConfig& config);
  ~UbxGnssEmulator() override;
  UbxGnssEmulator(const UbxGnssEmulator&) = delete;
  UbxGnssEmulator& operator=(const UbxGnssEmulator&) = delete;

  std::uint32_t device_baud() const override { return config_.baud; }
  void on_host_bytes(std::span<const std::uint8_t> bytes, core::Timestamp now) override;
  void on_modem_lines(bool, bool, core::Timestamp) override {}
  void produce(core::Timestamp now, hal::soft::SerialTxSink& line) override;

  // The true antenna position at t (for tests): latitude, longitude (deg), ellipsoidal height (m).
  void truth_at(core::Timestamp t, double& latitude_deg, double& longitude_deg, double& height_m) const;
  // Scene mode: the antenna's true position and velocity in the local ENU world frame at t.
  bool scene_mode() const { return config_.scene.has_value(); }
  Eigen::Vector3d truth_enu_m(core::Timestamp t) const;
  Eigen::Vector3d truth_velocity_enu_m_s(core::Timestamp t) const;
  // Scene mode: local ENU to WGS84 (degrees, ellipsoidal height) about the configured origin.
  void enu_to_geodetic(const Eigen::Vector3d& p_enu_m, double& latitude_deg, double& longitude_deg,
                       double& height_m) const;
  std::uint64_t epochs_sent() const { return epoch_; }
  std::uint64_t host_bytes_ignored() const { return host_bytes_; }

 private:
  void encode_epoch(core::Timestamp t, std::uint8_t* frame);

  GnssEmulatorConfig config_;
  std::unique_ptr<GeographicLib::LocalCartesian> local_;  // scene mode
  core::Rng rng_;
  std::uint64_t epoch_ = 0;
  GnssPositionError error_;
  std::uint64_t host_bytes_ = 0;
};

}  // namespace strata::sim
