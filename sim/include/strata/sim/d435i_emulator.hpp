#pragma once
// An Intel RealSense D435i for the software HAL.
//  * IMU: behind hal::soft::HidEmulator. Feature reports 1 (accel) and 2 (gyro) power a sensor on
//    (power = 2) at the rate their `report` field names (§3.4 table); enabled sensors stream 32-byte
//    input reports at that rate, stamped with a µs device counter that the test can make wrap
//    (set_device_counter near 2^32), jump (inject_counter_jump) or repeat (repeat_next_timestamps).
//    The camera sits level and still: the accelerometer reads the reaction to gravity, −9.80665 m/s²
//    on the depth frame's y axis (y points down), stored in IMU axes via diag(−1, 1, −1); plus
//    Gaussian noise and a constant gyro bias.
//  * Depth: behind hal::soft::UsbEmulator. Bulk IN on kDepthEndpoint returns one UVC payload per frame
//    period (12-byte header with PTS/SCR + W·H·2 bytes of Z16): a plane at 2 m with a box at 1.5 m in
//    the middle third. Control transfers: VS probe/commit (class SET_CUR/GET_CUR, selectors 1/2, the
//    34-byte UVC 1.1 block; the device fills dwMaxVideoFrameSize = W·H·2), CLEAR_FEATURE(ENDPOINT_HALT)
//    on the depth endpoint (as a control transfer or the host's clear_halt), and HW-monitor commands on the depth XU (unit 3, selector 1): GVD (fw
//    5.16.0.1 @12, BMI055 id 0xFA @124, IMU present @178), GET_ADV depth table (9) with depth units
//    1000 µm, GETINTCAL 25 (the 576-byte coefficients table) and MMER (the 520-byte depth-module-v2 IMU
//    EEPROM), both in the firmware's format with valid CRC-32s (the IMU table laid out as Intel's
//    rs-imu-calibration tool writes it: 0xFF fill, extrinsics left invalid); other opcodes answer −1.
//    With require_commit the bulk endpoint stays silent until a commit.
//  * Scene mode (D435iEmulatorConfig::scene): the depth frames are rendered from a World at the depth
//    camera's pose on a Trajectory and pass through the D435i error model (D435iScene); the IMU follows
//    the trajectory through its own mount.
//  * Calibration: the IMU reports carry the scale and bias errors of `imu_errors` (raw = (true + b) ⊘ s,
//    per depth-frame axis) and the EEPROM holds S = diag(s) and b, so that S·raw − b gives back the truth.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "strata/core/random.hpp"
#include "strata/hal/soft/soft_hid_device.hpp"
#include "strata/hal/soft/soft_usb_device.hpp"
#include "strata/sim/sensor_mount.hpp"

namespace strata::sim {

// The emulator encodes its reports itself (it shares no code with the driver, so a codec bug cannot
// hide in both).
struct D435iVec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

// Scale and bias errors of the emulated IMU (depth frame), the same values the EEPROM table holds.
struct D435iImuErrors {
  D435iVec3 accel_scale{1.0, 1.0, 1.0};
  D435iVec3 accel_bias_mps2{0.0, 0.0, 0.0};
  D435iVec3 gyro_scale{1.0, 1.0, 1.0};
  bool calibrated = true;  // the EEPROM's intrinsic_valid flag
};

// Rectified depth optics written into the coefficients table: f_px = focal_px_at_1280 · max(W/1280,
// H/800), principal point at the centre plus the offsets; the baseline as the firmware stores it (the
// IR1→IR2 translation x, negative).
struct D435iDepthOptics {
  double focal_px_at_1280 = 637.9;
  double ppx_offset_px = 1.5, ppy_offset_px = -0.75;
  double baseline_mm = -50.07;
};

enum class D435iTable : std::uint8_t { depth_coefficients, imu_eeprom };
enum class D435iTableFault : std::uint8_t { none, bad_crc, wrong_type, short_read, blank };

// Scene mode. A frame captured at t (its PTS; the exposure is taken as instantaneous) is rendered at
// T_world_depth = T_world_body(t + offset) ∘ T_body_depth with the rectified intrinsics the coefficients
// table advertises for the stream's resolution, then:
//  * RMS depth error σ_z = z² · subpixel_rms_px / (f_px · baseline_m), Intel's formula ("Tuning depth
//    cameras for best performance", RealSense D400 whitepaper); 0.08 px is its typical subpixel figure;
//  * invalid (0): z < min_depth_m or z > max_depth_m; albedo < dark_albedo_per_m2 · z² (the projector's
//    and the scene's returns fall with z², so dark surfaces fail first far away); depth discontinuities
//    (the farther side of a jump: a 4-neighbour nearer by more than edge_jump_fraction · z);
//    and the left-edge band the right imager does not see: column u < f_px · baseline_m / z (Intel's
//    invalid-band width, same whitepaper).
// The IMU's truth is the specific force and rate at imu_mount, whose axes are those the emulator's IMU
// values use everywhere (the depth frame's, stored in IMU axes by diag(−1, 1, −1) in the reports).
struct D435iScene {
  SceneRef scene;  // both set
  SensorMount depth_mount;  // sensor frame: the depth optical frame (x right, y down, z forward)
  SensorMount imu_mount;
  Eigen::Vector3d gravity_world_m_s2 = Eigen::Vector3d(0.0, 0.0, -9.80665);
  double subpixel_rms_px = 0.08;
  // The 0.3–10 m (the D435 datasheet gives a Min-Z of about 0.28 m at 1280 × 720).
  double min_depth_m = 0.3, max_depth_m = 10.0;
  double dark_albedo_per_m2 = 0.0015;
  double edge_jump_fraction = 0.05;
  bool left_band = true;
};

struct D435iEmulatorConfig {
  D435iVec3 specific_force{0.0, -9.80665, 0.0};  // m/s², depth frame (level, still: reaction to gravity)
  D435iVec3 angular_rate{0.0, 0.0, 0.0};         // rad/s, depth frame
  D435iVec3 gyro_bias{0.002, -0.001, 0.0005};    // rad/s (the EEPROM stores it in °/s)
  D435iImuErrors imu_errors;
  double accel_noise = 0.02;   // m/s² (1σ)
  double gyro_noise = 0.002;   // rad/s (1σ)
  std::uint64_t seed = 7;
  std::uint32_t initial_counter_us = 1'000'000;
  // Depth
  std::uint16_t width = 640, height = 480;
  int fps = 30;
  std::uint16_t plane_mm = 2000, box_mm = 1500;  // depth units 1 mm (default 1000 µm)
  bool require_commit = false;
  std::uint32_t depth_units_um = 1000;
  D435iDepthOptics optics;
  std::optional<D435iScene> scene;  // instead of the plane and box, and the constant IMU values
};

class D435iEmulator final : public hal::soft::HidEmulator, public hal::soft::UsbEmulator {
 public:
  static constexpr std::uint8_t kDepthEndpoint = 0x82;  // bulk IN of the depth streaming interface
  static constexpr std::size_t kDepthHeaderBytes = 12;

  explicit D435iEmulator(const D435iEmulatorConfig& config = {});

  // HidEmulator
  void produce_reports(core::Timestamp now, hal::soft::HidReportSink& sink) override;
  core::Status set_feature(std::span<const std::uint8_t> report, core::Timestamp now) override;
  core::Result<std::size_t> get_feature(std::span<std::uint8_t> buf, core::Timestamp now) override;

  // UsbEmulator
  core::Result<std::size_t> control(const hal::UsbSetup& setup, std::span<std::uint8_t> data,
                                    core::Timestamp now) override;
  core::Result<std::size_t> bulk(std::uint8_t endpoint, std::span<std::uint8_t> data, core::Timestamp now) override;
  core::Result<std::size_t> interrupt(std::uint8_t endpoint, std::span<std::uint8_t> data,
                                      core::Timestamp now) override;
  core::Status clear_halt(std::uint8_t endpoint, core::Timestamp now) override;
  void on_reenumerated(core::Timestamp now) override;

  // Fault injection on the device clock (applies to IMU reports and depth PTS).
  void set_device_counter(std::uint32_t us, core::Timestamp at);  // e.g. 0xFFFFFFFF − 500000 to force a wrap
  void inject_counter_jump(core::Duration d);                     // counter leaps by d from now on
  void repeat_next_timestamps(int n);                             // the next n IMU reports repeat a stamp
  // Depth faults: the next payload is cut short / the next n frames are skipped (FID keeps toggling).
  void truncate_next_payload(std::size_t bytes) { truncate_next_ = bytes; }
  void skip_next_frames(int n) { skip_frames_ = n; }
  void set_error_bit_next() { error_next_ = true; }
  // The depth endpoint halts (bulk IN fails as a stall) until CLEAR_FEATURE(ENDPOINT_HALT).
  // halt_clears() counts every clear of it, halted or not.
  void halt_depth_endpoint() { halted_ = true; }
  // The firmware stops sending depth payloads until the stream is committed again.
  void freeze_depth_stream() { frozen_ = true; }
  // Serve a damaged calibration table from now on (D435iTableFault::none restores it).
  void set_table_fault(D435iTable table, D435iTableFault fault) { table_faults_[static_cast<int>(table)] = fault; }
  // Power-on state (the re-plugged device): both sensors off, counter restarts.
  void power_cycle(core::Timestamp now);

  int accel_rate_hz() const { return sensors_[0].rate_hz; }
  int gyro_rate_hz() const { return sensors_[1].rate_hz; }
  bool accel_on() const { return sensors_[0].on; }
  bool gyro_on() const { return sensors_[1].on; }
  std::uint64_t reports_sent() const { return reports_sent_; }
  std::uint64_t frames_sent() const { return frames_sent_; }
  bool committed() const { return committed_; }
  std::uint64_t commits() const { return commits_; }
  std::uint64_t halt_clears() const { return halt_clears_; }
  bool depth_halted() const { return halted_; }
  std::uint64_t hwm_commands() const { return hwm_commands_; }
  std::size_t depth_payload_bytes() const { return kDepthHeaderBytes + std::size_t{config_.width} * config_.height * 2; }
  // Expected depth (mm) of the plane-and-box scene at pixel (u, v).
  std::uint16_t scene_depth_mm(std::uint16_t u, std::uint16_t v) const;

  // Scene mode: the rectified intrinsics of the stream, the depth camera's and the IMU's truth at time
  // t, and the noiseless depth (m, 0 where nothing was hit) of the last frame sent, captured at
  // last_frame_time().
  world::PinholeIntrinsics depth_intrinsics() const;
  bool scene_mode() const { return config_.scene.has_value(); }
  Eigen::Isometry3d T_world_depth(core::Timestamp t) const;
  ImuTruth imu_truth(core::Timestamp t) const;  // depth-frame axes, before biases, noise and errors
  std::span<const float> last_truth_depth_m() const { return truth_depth_m_; }
  core::Timestamp last_frame_time() const { return last_frame_time_; }
  // The depth path alone: renders the frame captured at t and writes its W·H Z16 pixels (the error
  // model applied) to out. Scene mode only.
  core::Status render_scene_frame(core::Timestamp t, std::span<std::uint8_t> z16_out);

 private:
  struct Feature {
    std::uint8_t report_id = 0, connection_type = 1, sensor_state = 1, power = 6, min_report = 1;
    std::uint16_t report = 0, unknown = 0;
  };
  struct Sensor {
    Feature feature;
    bool on = false;
    int rate_hz = 0;
    core::Timestamp next{};
  };
  std::uint32_t counter_at(core::Timestamp t) const;
  void emit(int index, core::Timestamp t, hal::soft::HidReportSink& sink);

  D435iEmulatorConfig config_;
  core::Rng rng_;
  Sensor sensors_[2];
  core::Timestamp counter_epoch_{};
  std::uint64_t counter_base_us_ = 0;
  std::int64_t jump_us_ = 0;
  int repeats_left_ = 0;
  std::uint64_t last_stamp_[2]{};
  std::uint64_t reports_sent_ = 0;
  // Depth
  bool depth_started_ = false;
  core::Timestamp next_frame_{};
  std::uint64_t frame_index_ = 0;
  std::uint64_t frames_sent_ = 0;
  std::size_t truncate_next_ = 0;
  int skip_frames_ = 0;
  bool error_next_ = false;
  // Control plane
  std::array<std::uint8_t, 34> probe_{};
  std::array<std::uint8_t, 34> commit_{};
  bool committed_ = false;
  std::array<std::uint8_t, 1024> hwm_answer_{};
  std::size_t hwm_answer_len_ = 0;
  std::uint64_t hwm_commands_ = 0;
  bool halted_ = false, frozen_ = false;
  std::uint64_t commits_ = 0, halt_clears_ = 0;
  D435iTableFault table_faults_[2]{};
  // Scene mode: the rendered truth, and the noise source of the depth path (its own sequence).
  std::vector<float> truth_depth_m_, truth_albedo_;
  std::vector<float> normal_table_;
  core::Rng depth_rng_;
  core::Timestamp last_frame_time_{};
  bool clear_depth_halt(std::uint16_t endpoint);  // false: not an endpoint of this device
  void run_hwm(std::span<const std::uint8_t> cmd);
  // Writes the table's answer after the opcode echo; returns its length (fault applied).
  std::size_t write_coefficients_table(std::span<std::uint8_t> out) const;
  std::size_t write_imu_eeprom(std::span<std::uint8_t> out, std::uint32_t offset, std::uint32_t size) const;
};

}  // namespace strata::sim
