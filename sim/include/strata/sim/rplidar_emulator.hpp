#pragma once
// A Slamtec RPLIDAR A2 (A2M8 at 115200 baud or A2M12 at 256000) on a serial line, for the soft HAL.
// It answers GET_INFO, GET_HEALTH, GET_SAMPLERATE, GET_LIDAR_CONF, GET_ACC_BOARD_FLAG, STOP, RESET,
// SET_MOTOR_PWM, SCAN/FORCE_SCAN (standard nodes, 2 kSa/s) and EXPRESS_SCAN (legacy express capsules,
// 4 kSa/s), spins its motor up after DTR is deasserted, turns at 10 Hz and ray-casts its ranges
// against a Room from a fixed pose, with seeded Gaussian range noise. Its byte encoding is written
// here from the protocol notes, independently of the driver's decoder.
//
// Angles: the device's angle grows clockwise seen from above (as the real unit's); a sample at angle
// θ looks along the world bearing yaw − θ.
#include <array>
#include <cstdint>
#include <span>

#include "strata/core/random.hpp"
#include "strata/core/static_vector.hpp"
#include "strata/core/time.hpp"
#include "strata/hal/soft/soft_serial_port.hpp"
#include "strata/sim/room.hpp"

namespace strata::sim {

enum class RplidarModel : std::uint8_t { a2m8, a2m12 };

struct RplidarEmulatorConfig {
  RplidarModel model = RplidarModel::a2m8;
  Room room{};
  Pose2d pose{2.0, 2.0, 0.0};
  double range_noise_mm = 5.0;  // standard deviation
  double max_range_m = 12.0;
  double rotation_hz = 10.0;
  core::Duration spin_up = core::Duration::milliseconds(700);
  core::Duration answer_delay = core::Duration::microseconds(300);
  core::Duration reboot_time = core::Duration::milliseconds(500);
  bool reset_clears_error = true;
  std::uint64_t seed = 1;
};

struct RplidarEmulatorCounters {
  std::uint64_t requests = 0;
  std::uint64_t bad_requests = 0;  // checksum wrong or unknown command
  std::uint64_t samples = 0;
  std::uint64_t capsules = 0;
  std::uint64_t resets = 0;
};

class RplidarEmulator final : public hal::soft::SerialEmulator {
 public:
  explicit RplidarEmulator(const RplidarEmulatorConfig& config = {});

  std::uint32_t device_baud() const override;
  void on_host_bytes(std::span<const std::uint8_t> bytes, core::Timestamp now) override;
  void on_modem_lines(bool dtr_asserted, bool rts_asserted, core::Timestamp now) override;
  void produce(core::Timestamp now, hal::soft::SerialTxSink& line) override;

  // 0 ok, 1 warning, 2 error, with the device's error code.
  void set_health(std::uint8_t status, std::uint16_t error_code) {
    health_status_ = status;
    health_code_ = error_code;
  }
  void set_pose(const Pose2d& pose) { config_.pose = pose; }
  bool motor_on() const { return motor_on_; }
  bool scanning() const { return scan_ != Scan::none; }
  const RplidarEmulatorCounters& counters() const { return counters_; }
  std::uint8_t model_byte() const { return config_.model == RplidarModel::a2m8 ? 0x28 : 0x2C; }

  static constexpr std::uint16_t kStandardUsPerSample = 500;
  static constexpr std::uint16_t kExpressUsPerSample = 250;

 private:
  enum class Scan : std::uint8_t { none, standard, express };
  void handle_request(std::uint8_t cmd, std::span<const std::uint8_t> payload, core::Timestamp now);
  void queue(std::span<const std::uint8_t> bytes, core::Timestamp at);
  void queue_descriptor(std::uint32_t size, bool loop, std::uint8_t type, core::Timestamp at);
  void queue_answer(std::uint8_t type, std::span<const std::uint8_t> payload, core::Timestamp at);
  void answer_lidar_conf(std::span<const std::uint8_t> payload, core::Timestamp at);
  void start_scan(Scan scan, core::Timestamp now);
  void generate(core::Timestamp now, hal::soft::SerialTxSink& line);
  double angle_deg_at(core::Timestamp t) const;
  std::uint16_t measure_mm(double angle_deg);
  core::Duration sample_period() const;

  RplidarEmulatorConfig config_;
  core::Rng rng_;
  // Request parser.
  std::array<std::uint8_t, 260> rx_{};
  std::size_t rx_len_ = 0;
  // Answers waiting for their send time.
  struct Segment {
    core::Timestamp at;
    std::size_t begin;
    std::size_t size;
  };
  std::array<std::uint8_t, 1024> tx_{};
  std::size_t tx_len_ = 0;
  core::StaticVector<Segment, 16> segments_;
  // Device state.
  std::uint8_t health_status_ = 0;
  std::uint16_t health_code_ = 0;
  bool motor_on_ = false;
  core::Timestamp motor_ready_at_{};
  core::Timestamp rebooting_until_{};
  Scan scan_ = Scan::none;
  core::Timestamp next_sample_at_{};
  double prev_angle_deg_ = 0;
  bool first_capsule_ = true;
  std::array<std::uint8_t, 84> capsule_{};
  std::size_t capsule_samples_ = 0;
  RplidarEmulatorCounters counters_;
};

}  // namespace strata::sim
