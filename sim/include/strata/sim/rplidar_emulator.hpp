#pragma once
// A Slamtec RPLIDAR A2 (A2M8 at 115200 baud or A2M12 at 256000) on a serial line, for the soft HAL.
// It answers GET_INFO, GET_HEALTH, GET_SAMPLERATE, GET_LIDAR_CONF (the model's scan modes),
// GET_ACC_BOARD_FLAG, STOP, RESET, SET_MOTOR_PWM, SCAN/FORCE_SCAN (standard nodes) and EXPRESS_SCAN in
// any reported mode (legacy express, ultra or dense capsules), spins its motor up after DTR is
// deasserted, turns at a speed that follows the commanded PWM duty, and ray-casts its ranges against
// a Room from a fixed pose, with seeded Gaussian range noise; or, in scene mode, ray-casts a 3-D World
// from its mounting on a Trajectory (see RplidarScene). Its byte encoding is written here from
// the protocol notes and Slamtec's SDK, independently of the driver's decoder.
//
// Angles: the device's angle grows clockwise seen from above (as the real unit's); a sample at angle
// θ looks along the world bearing yaw − θ. In the ultra-capsule modes the beam of a sample leaves at
// the encoder angle minus the A2's distance-dependent optical offset, as the SDK models it.
#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "strata/core/random.hpp"
#include "strata/core/static_vector.hpp"
#include "strata/core/time.hpp"
#include "strata/hal/soft/soft_serial_port.hpp"
#include "strata/sim/room.hpp"
#include "strata/sim/sensor_mount.hpp"

namespace strata::sim {

enum class RplidarModel : std::uint8_t { a2m8, a2m12 };

// One scan mode as GET_LIDAR_CONF reports it (its id is its index in the model's list).
struct RplidarModeSpec {
  const char* name;
  std::uint32_t us_per_sample_q8;  // µs per sample, Q8
  std::uint8_t answer_type;        // 0x81 nodes, 0x82 express, 0x84 ultra, 0x85 dense capsules
};
// The modes a model reports, in id order. A2M8 (firmware 1.29): Standard 2 kSa/s, Express 4 kSa/s,
// Boost and Sensitivity 8 kSa/s, Stability 5 kSa/s. A2M12: the same Standard and Express, Boost and
// Sensitivity at its 16 kSa/s, Stability 10 kSa/s and DenseBoost (dense capsules) 10 kSa/s.
std::span<const RplidarModeSpec> rplidar_scan_modes(RplidarModel model);
// The mode id each model reports as typical: Sensitivity on both.
std::uint16_t rplidar_typical_mode(RplidarModel model);

// Scene mode: each sample's beam leaves the scanner's origin at the sample's own time t (the emulator's
// clock, seconds since its zero, plus the mount's time offset, is the trajectory's time), in the scan
// plane at the vehicle's full attitude then. Sensor frame: z up along the rotor axis, device angle θ
// clockwise from +x seen from above, so the beam points along (cos θ, −sin θ, 0).
// Return model (ours; the A2 datasheet gives only 0.15–12 m): the echo's strength is
// s = albedo · cos(incidence) · (max_range_m / r)² / min_signal; no return where s < 1 (a surface of
// albedo min_signal at normal incidence is seen out to max_range_m, a darker one less far), nor
// below min_range_m or beyond max_range_m. quality = clamp(15 + 8 · log2 s, 1, 63).
struct RplidarScene {
  SceneRef scene;  // both set
  SensorMount mount;
  double min_range_m = 0.15;         // A2 datasheet
  double angular_jitter_deg = 0.05;  // 1σ per sample, around the encoder angle
  double min_signal = 0.1;
};

struct RplidarEmulatorConfig {
  RplidarModel model = RplidarModel::a2m8;
  Room room{};
  Pose2d pose{2.0, 2.0, 0.0};
  double range_noise_mm = 5.0;  // standard deviation
  double max_range_m = 12.0;  // A2 datasheet (both modes)
  double rotation_hz = 10.0;  // at the power-on PWM duty, kNominalPwm
  // The A2's accessory board: GET_ACC_BOARD_FLAG reports PWM motor control and SET_MOTOR_PWM sets
  // the speed. Without it the flag is 0, SET_MOTOR_PWM is ignored and only DTR starts the motor.
  bool pwm_board = true;
  std::optional<std::uint16_t> typical_mode;  // reported instead of the model's typical mode
  core::Duration spin_up = core::Duration::milliseconds(700);
  core::Duration answer_delay = core::Duration::microseconds(300);
  core::Duration reboot_time = core::Duration::milliseconds(500);
  bool reset_clears_error = true;
  std::uint64_t seed = 1;
  std::optional<RplidarScene> scene;  // instead of room and pose when set
};

// The noiseless truth of one beam (scene mode): where it left from and what it met.
struct RplidarBeamTruth {
  Eigen::Isometry3d T_world_sensor = Eigen::Isometry3d::Identity();
  Eigen::Vector3d direction_world = Eigen::Vector3d::UnitX();
  std::optional<world::RayHit> hit;  // within max_range_m, before the return model
  double range_m = 0.0;              // reported before noise: 0 when there is no return
  std::uint8_t quality = 0;
};

struct RplidarEmulatorCounters {
  std::uint64_t requests = 0;
  std::uint64_t bad_requests = 0;  // checksum wrong, unknown command, wrong payload or unknown mode
  std::uint64_t samples = 0;
  std::uint64_t capsules = 0;
  std::uint64_t resets = 0;
  std::uint64_t pwm_commands = 0;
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
  bool motor_on() const { return rotor_hz_ > 0.0; }
  double rotation_hz() const { return rotor_hz_; }
  std::uint16_t motor_pwm() const { return pwm_; }
  // The encoder angle at time t (valid from the last speed change on).
  double rotor_angle_deg(core::Timestamp t) const;
  bool scanning() const { return format_ != Format::none; }
  const RplidarEmulatorCounters& counters() const { return counters_; }
  std::uint8_t model_byte() const { return config_.model == RplidarModel::a2m8 ? 0x28 : 0x2C; }
  // Scene mode: the beam at device angle angle_deg at time t, and the last sample's beam (its true
  // angle, jitter included).
  RplidarBeamTruth beam_truth(core::Timestamp t, double angle_deg) const;
  RplidarBeamTruth beam_truth(const Eigen::Isometry3d& T_world_sensor, double angle_deg) const;
  const RplidarBeamTruth& last_beam() const { return last_beam_; }
  bool scene_mode() const { return config_.scene.has_value(); }

  static constexpr std::uint16_t kStandardUsPerSample = 500;
  static constexpr std::uint16_t kExpressUsPerSample = 250;
  static constexpr std::uint16_t kNominalPwm = 660;

 private:
  enum class Format : std::uint8_t { none, nodes, express, ultra, dense };
  void handle_request(std::uint8_t cmd, std::span<const std::uint8_t> payload, core::Timestamp now);
  void queue(std::span<const std::uint8_t> bytes, core::Timestamp at);
  void queue_descriptor(std::uint32_t size, bool loop, std::uint8_t type, core::Timestamp at);
  void queue_answer(std::uint8_t type, std::span<const std::uint8_t> payload, core::Timestamp at);
  void answer_lidar_conf(std::span<const std::uint8_t> payload, core::Timestamp at);
  void express_scan(std::uint8_t working_mode, core::Timestamp now);
  void start_scan(Format format, std::uint32_t us_per_sample_q8, core::Timestamp now);
  void update_rotor(core::Timestamp now);
  void generate(core::Timestamp now, hal::soft::SerialTxSink& line);
  void emit_node(double raw_deg, core::Timestamp t, hal::soft::SerialTxSink& line);
  void add_express_sample(double raw_deg, core::Timestamp t, hal::soft::SerialTxSink& line);
  void add_dense_sample(double raw_deg, core::Timestamp t, hal::soft::SerialTxSink& line);
  void add_ultra_sample(double raw_deg, core::Timestamp t, hal::soft::SerialTxSink& line);
  void send_ultra_capsule(std::uint16_t next_first_mm, core::Timestamp t, hal::soft::SerialTxSink& line);
  void send_capsule(std::span<std::uint8_t> capsule, core::Timestamp t, hal::soft::SerialTxSink& line);
  // Range (mm) and quality of a beam at device angle angle_deg at time t (plus this sample's jitter in
  // scene mode); no range: no return.
  struct Echo {
    std::optional<double> range_mm;
    std::uint8_t quality = 0;
  };
  Echo echo(double angle_deg, core::Timestamp t);
  Echo sample_echo(double angle_deg, core::Timestamp t);  // echo(), its beam kept as last_beam_
  std::uint16_t with_noise(std::optional<double> range_mm);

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
  bool motor_enabled_ = false;  // MOTOCTL: DTR deasserted
  std::uint16_t pwm_ = kNominalPwm;
  double rotor_hz_ = 0.0;
  double rotor_turns_ = 0.0;  // turns done at rotor_time_
  core::Timestamp rotor_time_{};
  core::Timestamp motor_ready_at_{};
  core::Timestamp rebooting_until_{};
  Format format_ = Format::none;
  core::Duration sample_period_{};
  core::Timestamp next_sample_at_{};
  double prev_angle_deg_ = 0;
  bool first_capsule_ = true;
  std::array<std::uint8_t, 132> capsule_{};
  std::size_t capsule_samples_ = 0;
  std::array<std::uint16_t, 96> ultra_mm_{};  // a capsule's distances, encoded once the next one starts
  RplidarEmulatorCounters counters_;
  double jitter_deg_ = 0.0;  // this sample's (scene mode)
  // The sensor's pose at pose_time_ (scene mode): a sample's beams (the ultra modes' fixed-point steps)
  // share it.
  const Eigen::Isometry3d& pose_at(core::Timestamp t);
  core::Timestamp pose_time_{-1};
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  RplidarBeamTruth last_beam_;
};

}  // namespace strata::sim
