#include "strata/sim/d435i_emulator.hpp"

#include "depth_error_model.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <cstring>

namespace strata::sim {

namespace {
constexpr std::uint8_t kPowerOn = 2;
constexpr std::uint8_t kPowerOff = 6;
constexpr std::size_t kReportBytes = 32;
constexpr std::size_t kFeatureBytes = 9;
constexpr double kG = 9.80665;
constexpr double kPi = 3.14159265358979323846;
constexpr double kAccelLsb = 0.001 * kG;          // m/s² per count
constexpr double kGyroLsb = 0.1 * kPi / 180.0;    // rad/s per count
constexpr double kAlign[3] = {-1.0, 1.0, -1.0};   // IMU↔depth, its own inverse

std::int16_t to_counts(double v, double lsb) {
  const double r = std::nearbyint(v / lsb);
  if (r > 32767.0) return 32767;
  if (r < -32768.0) return -32768;
  return static_cast<std::int16_t>(r);
}
void put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_float(std::uint8_t* p, double v) {
  const auto f = static_cast<float>(v);
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  put32(p, u);
}
// Column-major float3x3 of a diagonal matrix.
void put_diag3(std::uint8_t* p, double a, double b, double c) {
  const double m[9] = {a, 0, 0, 0, b, 0, 0, 0, c};
  for (int i = 0; i < 9; ++i) put_float(p + 4 * i, m[i]);
}
// Bitwise CRC-32 (IEEE), independent of the driver's table-driven one.
std::uint32_t crc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}
// {u16 version big-endian, u16 type, u32 size, u32 param, u32 crc of the `size` bytes that follow}.
void put_header(std::uint8_t* p, std::uint16_t version, std::uint16_t type, std::uint32_t size, std::uint32_t param) {
  p[0] = static_cast<std::uint8_t>(version >> 8);
  p[1] = static_cast<std::uint8_t>(version);
  put16(p + 2, type);
  put32(p + 4, size);
  put32(p + 8, param);
  put32(p + 12, crc32(p + 16, size));
}
constexpr std::uint16_t kRectSizes[16][2] = {{1920, 1080}, {1280, 720}, {640, 480}, {848, 480}, {640, 360},
                                             {424, 240},   {320, 240},  {480, 270}, {1280, 800}, {960, 540},
                                             {0, 0},       {0, 0},      {640, 400}, {576, 576},  {720, 720},
                                             {1152, 1152}};
constexpr std::size_t kCoefficientsBytes = 576;
constexpr std::size_t kEepromBytes = 520;
constexpr std::size_t kNormalTableSize = 1u << 14;

// §3.4 Linux table: report = 1000 / k, k from {63:1, 200:2, 250:3, 400:4}.
int rate_for(std::uint8_t id, std::uint16_t report) {
  if (id == 1) return report == 1000 ? 63 : report == 333 ? 250 : 0;
  return report == 500 ? 200 : report == 250 ? 400 : 0;
}
}  // namespace

D435iEmulator::D435iEmulator(const D435iEmulatorConfig& config)
    : config_(config), rng_(config.seed), depth_rng_(config.seed ^ 0xD3E7ull) {
  if (config_.scene && (config_.scene->scene.world == nullptr || config_.scene->scene.trajectory == nullptr)) {
    config_.scene.reset();  // an incomplete scene: the plane-and-box scene (scene_mode() tells)
  }
  if (config_.scene) {
    const std::size_t pixels = std::size_t{config_.width} * config_.height;
    truth_depth_m_.assign(pixels, 0.0f);
    truth_albedo_.assign(pixels, 0.0f);
    // Standard normal deviates drawn once and made exactly zero-mean and unit-variance: the per-pixel
    // noise picks them by random 14-bit indices, a few times cheaper than drawing each.
    normal_table_.resize(kNormalTableSize);
    double sum = 0.0, sum_sq = 0.0;
    for (float& v : normal_table_) {
      v = static_cast<float>(depth_rng_.normal());
      sum += static_cast<double>(v);
    }
    const double mean = sum / kNormalTableSize;
    for (float& v : normal_table_) {
      v = static_cast<float>(static_cast<double>(v) - mean);
      sum_sq += static_cast<double>(v) * static_cast<double>(v);
    }
    const double scale = 1.0 / std::sqrt(sum_sq / kNormalTableSize);
    for (float& v : normal_table_) v = static_cast<float>(static_cast<double>(v) * scale);
  }
  power_cycle(core::Timestamp{});
}

void D435iEmulator::power_cycle(core::Timestamp now) {
  for (int i = 0; i < 2; ++i) {
    Sensor& s = sensors_[i];
    s = Sensor{};
    s.feature.report_id = static_cast<std::uint8_t>(i + 1);
    s.feature.power = kPowerOff;
    s.feature.report = i == 0 ? std::uint16_t{1000} : std::uint16_t{500};
  }
  counter_epoch_ = now;
  counter_base_us_ = config_.initial_counter_us;
  jump_us_ = 0;
  repeats_left_ = 0;
  depth_started_ = false;
  committed_ = false;
  halted_ = false;
  frozen_ = false;
}

std::uint32_t D435iEmulator::counter_at(core::Timestamp t) const {
  const std::int64_t elapsed_us = (t - counter_epoch_).ns / 1000;
  return static_cast<std::uint32_t>(static_cast<std::int64_t>(counter_base_us_) + elapsed_us + jump_us_);
}

void D435iEmulator::set_device_counter(std::uint32_t us, core::Timestamp at) {
  counter_base_us_ = us;
  counter_epoch_ = at;
  jump_us_ = 0;
}

void D435iEmulator::inject_counter_jump(core::Duration dur) { jump_us_ += dur.ns / 1000; }

void D435iEmulator::repeat_next_timestamps(int n) { repeats_left_ = n; }

void D435iEmulator::emit(int index, core::Timestamp t, hal::soft::HidReportSink& sink) {
  D435iVec3 v;
  double lsb;
  D435iVec3 specific_force = config_.specific_force, angular_rate = config_.angular_rate;
  if (config_.scene) {
    const ImuTruth truth = imu_truth(t);
    specific_force = {truth.accel_body_m_s2.x(), truth.accel_body_m_s2.y(), truth.accel_body_m_s2.z()};
    angular_rate = {truth.gyro_body_rad_s.x(), truth.gyro_body_rad_s.y(), truth.gyro_body_rad_s.z()};
  }
  if (index == 0) {
    v = specific_force;
    v.x += rng_.normal(0.0, config_.accel_noise);
    v.y += rng_.normal(0.0, config_.accel_noise);
    v.z += rng_.normal(0.0, config_.accel_noise);
    const D435iImuErrors& e = config_.imu_errors;
    v = {(v.x + e.accel_bias_mps2.x) / e.accel_scale.x, (v.y + e.accel_bias_mps2.y) / e.accel_scale.y,
         (v.z + e.accel_bias_mps2.z) / e.accel_scale.z};
    lsb = kAccelLsb;
  } else {
    v.x = angular_rate.x + config_.gyro_bias.x + rng_.normal(0.0, config_.gyro_noise);
    v.y = angular_rate.y + config_.gyro_bias.y + rng_.normal(0.0, config_.gyro_noise);
    v.z = angular_rate.z + config_.gyro_bias.z + rng_.normal(0.0, config_.gyro_noise);
    const D435iVec3& k = config_.imu_errors.gyro_scale;
    v = {v.x / k.x, v.y / k.y, v.z / k.z};
    lsb = kGyroLsb;
  }
  std::uint64_t stamp = counter_at(t);
  if (repeats_left_ > 0 && last_stamp_[index] != 0) {
    stamp = last_stamp_[index];
    --repeats_left_;
  }
  last_stamp_[index] = stamp;
  std::array<std::uint8_t, kReportBytes> b{};
  b[0] = static_cast<std::uint8_t>(index + 1);
  for (int i = 0; i < 8; ++i) b[2 + i] = static_cast<std::uint8_t>(stamp >> (8 * i));
  put16(&b[10], static_cast<std::uint16_t>(to_counts(kAlign[0] * v.x, lsb)));
  put16(&b[12], static_cast<std::uint16_t>(to_counts(kAlign[1] * v.y, lsb)));
  put16(&b[14], static_cast<std::uint16_t>(to_counts(kAlign[2] * v.z, lsb)));
  sink.report(b, t);
  ++reports_sent_;
}

void D435iEmulator::produce_reports(core::Timestamp now, hal::soft::HidReportSink& sink) {
  const core::Duration max_backlog = core::Duration::seconds(1);
  for (Sensor& s : sensors_) {
    if (s.on && s.next < now - max_backlog) s.next = now - max_backlog;
  }
  for (;;) {
    int pick = -1;
    for (int i = 0; i < 2; ++i) {
      const Sensor& s = sensors_[i];
      if (!s.on || s.next > now) continue;
      if (pick < 0 || s.next < sensors_[pick].next) pick = i;
    }
    if (pick < 0) return;
    Sensor& s = sensors_[pick];
    emit(pick, s.next, sink);
    s.next += core::Duration::nanoseconds(1'000'000'000 / s.rate_hz);
  }
}

core::Status D435iEmulator::set_feature(std::span<const std::uint8_t> r, core::Timestamp now) {
  if (r.size() < kFeatureBytes) return core::Status{core::ErrorCode::invalid_argument, "feature report < 9 bytes"};
  const std::uint8_t id = r[0];
  if (id != 1 && id != 2) return core::Status{core::ErrorCode::invalid_argument, "no such feature report"};
  Sensor& s = sensors_[id - 1];
  const auto report = static_cast<std::uint16_t>(r[5] | (r[6] << 8));
  const int rate = rate_for(id, report);
  if (rate == 0) return core::Status{core::ErrorCode::invalid_argument, "unsupported report interval"};
  s.feature.power = r[3];
  s.feature.report = report;
  const bool was_on = s.on;
  s.on = s.feature.power == kPowerOn;
  s.rate_hz = rate;
  if (s.on && !was_on) s.next = now + core::Duration::nanoseconds(1'000'000'000 / rate);
  return core::Status::success();
}

core::Result<std::size_t> D435iEmulator::get_feature(std::span<std::uint8_t> buf, core::Timestamp /*now*/) {
  if (buf.size() < kFeatureBytes) return core::Status{core::ErrorCode::invalid_argument, "buffer < 9 bytes"};
  const std::uint8_t id = buf[0];
  if (id != 1 && id != 2) return core::Status{core::ErrorCode::invalid_argument, "no such feature report"};
  const Feature& f = sensors_[id - 1].feature;
  buf[1] = f.connection_type;
  buf[2] = f.sensor_state;
  buf[3] = f.power;
  buf[4] = f.min_report;
  put16(&buf[5], f.report);
  put16(&buf[7], f.unknown);
  return kFeatureBytes;
}

std::uint16_t D435iEmulator::scene_depth_mm(std::uint16_t u, std::uint16_t v) const {
  const bool in_box = u >= config_.width / 3 && u < 2 * config_.width / 3 && v >= config_.height / 3 &&
                      v < 2 * config_.height / 3;
  return in_box ? config_.box_mm : config_.plane_mm;
}

world::PinholeIntrinsics D435iEmulator::depth_intrinsics() const {
  const double w = config_.width, h = config_.height;
  const D435iDepthOptics& o = config_.optics;
  // As the coefficients table's rectified entry for this resolution.
  const double f = static_cast<double>(static_cast<float>(o.focal_px_at_1280 * std::max(w / 1280.0, h / 800.0)));
  world::PinholeIntrinsics k;
  k.width_px = config_.width;
  k.height_px = config_.height;
  k.fx_px = k.fy_px = f;
  k.cx_px = static_cast<double>(static_cast<float>(w / 2.0 + o.ppx_offset_px));
  k.cy_px = static_cast<double>(static_cast<float>(h / 2.0 + o.ppy_offset_px));
  return k;
}

Eigen::Isometry3d D435iEmulator::T_world_depth(core::Timestamp t) const {
  return T_world_sensor(*config_.scene->scene.trajectory, config_.scene->depth_mount, t.to_seconds());
}

ImuTruth D435iEmulator::imu_truth(core::Timestamp t) const {
  const D435iScene& sc = *config_.scene;
  return imu_truth_at_mount(*sc.scene.trajectory, sc.imu_mount, t.to_seconds(), sc.gravity_world_m_s2);
}

core::Status D435iEmulator::render_scene_frame(core::Timestamp t, std::span<std::uint8_t> z16_out) {
  if (!config_.scene) return core::Status{core::ErrorCode::invalid_argument, "D435i emulator: not in scene mode"};
  const std::size_t w = config_.width, h = config_.height;
  if (z16_out.size() < w * h * 2) return core::Status{core::ErrorCode::capacity_exceeded, "D435i emulator: Z16 buffer too small"};
  const D435iScene& sc = *config_.scene;
  const world::PinholeIntrinsics k = depth_intrinsics();
  // The corner ray is the longest: render far enough that every depth up to max_depth_m is seen.
  const double corner_x = std::max(k.cx_px, static_cast<double>(w) - k.cx_px) / k.fx_px;
  const double corner_y = std::max(k.cy_px, static_cast<double>(h) - k.cy_px) / k.fy_px;
  const double max_range_m = sc.max_depth_m * std::sqrt(1.0 + corner_x * corner_x + corner_y * corner_y);
  last_frame_time_ = t;
  const double f_b = k.fx_px * std::abs(config_.optics.baseline_mm) * 1e-3;
  // The rules in float, as the image is.
  DepthErrorRules rules;
  rules.min_depth_m = static_cast<float>(sc.min_depth_m);
  rules.max_depth_m = static_cast<float>(sc.max_depth_m);
  rules.dark_albedo_per_m2 = static_cast<float>(sc.dark_albedo_per_m2);
  rules.near_fraction = static_cast<float>(1.0 - sc.edge_jump_fraction);
  rules.band_f_b_px_m = sc.left_band ? static_cast<float>(f_b) : 0.0f;
  rules.sigma_per_z2 = static_cast<float>(sc.subpixel_rms_px / f_b);
  rules.counts_per_m = static_cast<float>(1e6 / static_cast<double>(config_.depth_units_um));
  // In bands of rows, each rendered and then given its errors while it is still in the cache (a row's
  // errors need the row below: the band's last row waits for the next band). A band is the frame's
  // intrinsics with the principal point moved up; pixel rays are (c - cx, r - cy), the same numbers.
  const Eigen::Isometry3d T_world_camera = T_world_depth(t);
  constexpr std::size_t kBandRows = 16;
  std::size_t errors_done = 0;
  for (std::size_t band = 0; band < h; band += kBandRows) {
    const std::size_t rows = std::min(kBandRows, h - band);
    world::PinholeIntrinsics band_k = k;
    band_k.height_px = static_cast<int>(rows);
    band_k.cy_px = k.cy_px - static_cast<double>(band);
    const std::span<float> depth = std::span<float>(truth_depth_m_).subspan(band * w, rows * w);
    const std::span<float> albedo = std::span<float>(truth_albedo_).subspan(band * w, rows * w);
    // The error model only compares the albedo with its dark limit, up to max_depth_m.
    if (const core::Status status = sc.scene.world->render_depth(
            T_world_camera, band_k, max_range_m, {depth, albedo, sc.dark_albedo_per_m2, sc.max_depth_m});
        !status.ok()) {
      return status;
    }
    const std::size_t ready = band + rows == h ? h : band + rows - 1;
    apply_depth_errors(rules, truth_depth_m_, truth_albedo_, w, h, errors_done, ready, normal_table_, depth_rng_,
                       z16_out.data());
    errors_done = ready;
  }
  return core::Status::success();
}

std::size_t D435iEmulator::write_coefficients_table(std::span<std::uint8_t> out) const {
  const D435iTableFault fault = table_faults_[static_cast<int>(D435iTable::depth_coefficients)];
  std::uint8_t* t = out.data();
  std::memset(t, 0, kCoefficientsBytes);
  if (fault == D435iTableFault::blank) {
    std::memset(t, 0xFF, kCoefficientsBytes);
    return kCoefficientsBytes;
  }
  const D435iDepthOptics& o = config_.optics;
  const double fx_norm = o.focal_px_at_1280 / 640.0;  // normalised to the 1280×800 imager: f / (W/2)
  const double fy_norm = o.focal_px_at_1280 / 400.0;
  for (int side = 0; side < 2; ++side) {
    std::uint8_t* k = t + 16 + 36 * side;  // intrinsic_left, intrinsic_right
    put_diag3(k, fx_norm, fy_norm, 1.0);
    put_float(k + 24, o.ppx_offset_px / 640.0);  // column 2: principal point, normalised
    put_float(k + 28, o.ppy_offset_px / 400.0);
    put_diag3(t + 88 + 36 * side, 1.0, 1.0, 1.0);  // world2left_rot, world2right_rot
  }
  put_float(t + 160, o.baseline_mm);
  put32(t + 164, 1);  // Brown model
  for (int i = 0; i < 16; ++i) {
    const double w = kRectSizes[i][0], h = kRectSizes[i][1];
    if (w == 0) continue;
    const double f = o.focal_px_at_1280 * std::max(w / 1280.0, h / 800.0);
    std::uint8_t* r = t + 256 + 16 * i;
    put_float(r, f);
    put_float(r + 4, f);
    put_float(r + 8, w / 2.0 + o.ppx_offset_px);
    put_float(r + 12, h / 2.0 + o.ppy_offset_px);
  }
  put_header(t, 0x0201, fault == D435iTableFault::wrong_type ? 31 : 25, kCoefficientsBytes - 16, 0);
  if (fault == D435iTableFault::bad_crc) t[300] ^= 0x10;
  return fault == D435iTableFault::short_read ? 100 : kCoefficientsBytes;
}

std::size_t D435iEmulator::write_imu_eeprom(std::span<std::uint8_t> out, std::uint32_t offset, std::uint32_t size) const {
  const D435iTableFault fault = table_faults_[static_cast<int>(D435iTable::imu_eeprom)];
  std::array<std::uint8_t, kEepromBytes> e;
  e.fill(0xFF);  // the calibration tool's fill: unused fields (here the extrinsics) read as NaN
  if (fault != D435iTableFault::blank) {
    const D435iImuErrors& err = config_.imu_errors;
    std::uint8_t* d = e.data() + 48;  // dm_v2_calibration_table data
    d[0] = 0;                          // extrinsic_valid
    d[1] = err.calibrated ? 1 : 0;     // intrinsic_valid
    d[2] = d[3] = 0;
    put_diag3(d + 52, err.accel_scale.x, err.accel_scale.y, err.accel_scale.z);
    put_float(d + 88, err.accel_bias_mps2.x);
    put_float(d + 92, err.accel_bias_mps2.y);
    put_float(d + 96, err.accel_bias_mps2.z);
    put_diag3(d + 100, err.gyro_scale.x, err.gyro_scale.y, err.gyro_scale.z);
    constexpr double kRadToDeg = 180.0 / kPi;
    put_float(d + 136, config_.gyro_bias.x * kRadToDeg);
    put_float(d + 140, config_.gyro_bias.y * kRadToDeg);
    put_float(d + 144, config_.gyro_bias.z * kRadToDeg);
    put_header(e.data() + 32, 0x0201, 0x20, 244, 0xFFFFFFFFu);  // D435 IMU calibration table
    put_header(e.data() + 16, 0x0200, 0x20, 292, 0xFFFFFFFFu);  // calibration info (+ serial table)
    put_header(e.data(), 0x0101 /* the dm_v2_eeprom id */, fault == D435iTableFault::wrong_type ? 0x02 : 0x09, kEepromBytes - 16, 0xFFFFFFFFu);
    if (fault == D435iTableFault::bad_crc) e[140] ^= 0x01;
  }
  const std::size_t available = fault == D435iTableFault::short_read ? 200 : kEepromBytes;
  if (offset >= available) return 0;
  const std::size_t n = std::min({static_cast<std::size_t>(size), available - offset, out.size()});
  std::memcpy(out.data(), e.data() + offset, n);
  return n;
}

void D435iEmulator::run_hwm(std::span<const std::uint8_t> cmd) {
  ++hwm_commands_;
  hwm_answer_.fill(0);
  auto get32 = [&](std::size_t off) {
    return static_cast<std::uint32_t>(cmd[off]) | (static_cast<std::uint32_t>(cmd[off + 1]) << 8) |
           (static_cast<std::uint32_t>(cmd[off + 2]) << 16) | (static_cast<std::uint32_t>(cmd[off + 3]) << 24);
  };
  if (cmd.size() < 24 || cmd[2] != 0xAB || cmd[3] != 0xCD) {
    put32(hwm_answer_.data(), 0xFFFFFFFFu);
    hwm_answer_len_ = 4;
    return;
  }
  const std::uint32_t opcode = get32(4);
  const std::uint32_t p1 = get32(8);
  const std::uint32_t p2 = get32(12);
  std::uint8_t* data = hwm_answer_.data() + 4;
  const std::span<std::uint8_t> room(data, hwm_answer_.size() - 4);
  put32(hwm_answer_.data(), opcode);
  if (opcode == 0x10) {  // GVD
    data[12] = 5;
    data[13] = 16;
    data[14] = 0;
    data[15] = 1;
    data[124] = 0xFA;
    data[178] = 1;
    hwm_answer_len_ = 4 + 256;
  } else if (opcode == 0x2C && p1 == 9) {  // GET_ADV depth table control
    put32(data, config_.depth_units_um);
    put32(data + 4, 0);
    put32(data + 8, 65535);
    put32(data + 12, 0);
    put32(data + 16, 0);
    hwm_answer_len_ = 4 + 20;
  } else if (opcode == 0x15 && p1 == 25) {  // GETINTCAL coefficients table
    hwm_answer_len_ = 4 + write_coefficients_table(room);
  } else if (opcode == 0x4F) {  // MMER: p1 offset, p2 size
    hwm_answer_len_ = 4 + write_imu_eeprom(room, p1, p2);
  } else {
    put32(hwm_answer_.data(), 0xFFFFFFFFu);  // −1: not supported by this emulator
    hwm_answer_len_ = 4;
  }
}

core::Result<std::size_t> D435iEmulator::control(const hal::UsbSetup& setup, std::span<std::uint8_t> data,
                                                 core::Timestamp /*now*/) {
  const std::uint8_t selector = static_cast<std::uint8_t>(setup.value >> 8);
  const std::uint8_t unit = static_cast<std::uint8_t>(setup.index >> 8);
  if (setup.request_type == 0x02 && setup.request == 0x01 && setup.value == 0) {  // CLEAR_FEATURE(ENDPOINT_HALT)
    // A request error on endpoint zero is a stall.
    if (!clear_depth_halt(setup.index)) return core::Status{core::ErrorCode::io_error, "D435i emulator: no such endpoint"};
    return std::size_t{0};
  }
  const bool set = setup.request_type == 0x21 && setup.request == 0x01;
  const bool get = setup.request_type == 0xA1 && setup.request == 0x81;
  if (!set && !get) return core::Status{core::ErrorCode::unsupported, "D435i emulator: request not emulated"};
  if (unit == 3 && selector == 1) {  // depth XU: HW monitor
    if (set) {
      run_hwm(data);
      return data.size();
    }
    const std::size_t n = std::min(data.size(), hwm_answer_len_);
    std::memcpy(data.data(), hwm_answer_.data(), n);
    return n;
  }
  if (unit == 0 && (selector == 1 || selector == 2)) {  // VS probe / commit
    std::array<std::uint8_t, 34>& block = selector == 1 ? probe_ : commit_;
    if (set) {
      const std::size_t n = std::min(data.size(), block.size());
      block.fill(0);
      std::memcpy(block.data(), data.data(), n);
      // The device decides dwMaxVideoFrameSize and dwMaxPayloadTransferSize.
      const std::uint32_t frame = static_cast<std::uint32_t>(config_.width) * config_.height * 2;
      const std::uint32_t payload = frame + static_cast<std::uint32_t>(kDepthHeaderBytes);
      for (int i = 0; i < 4; ++i) {
        block[18 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(frame >> (8 * i));
        block[22 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(payload >> (8 * i));
      }
      if (selector == 2) {
        committed_ = true;
        frozen_ = false;
        depth_started_ = false;
        ++commits_;
      }
      return n;
    }
    const std::size_t n = std::min(data.size(), block.size());
    std::memcpy(data.data(), block.data(), n);
    return n;
  }
  return core::Status{core::ErrorCode::unsupported, "D435i emulator: control not emulated"};
}

core::Result<std::size_t> D435iEmulator::interrupt(std::uint8_t /*endpoint*/, std::span<std::uint8_t> /*data*/,
                                                   core::Timestamp /*now*/) {
  return std::size_t{0};
}

core::Status D435iEmulator::clear_halt(std::uint8_t endpoint, core::Timestamp /*now*/) {
  // What libusb_clear_halt answers for an endpoint that does not exist (LIBUSB_ERROR_NOT_FOUND).
  if (!clear_depth_halt(endpoint)) return core::Status{core::ErrorCode::not_found, "D435i emulator: no such endpoint"};
  return core::Status::success();
}

bool D435iEmulator::clear_depth_halt(std::uint16_t endpoint) {
  if (endpoint != kDepthEndpoint) return false;
  halted_ = false;
  ++halt_clears_;
  return true;
}

void D435iEmulator::on_reenumerated(core::Timestamp now) { power_cycle(now); }

core::Result<std::size_t> D435iEmulator::bulk(std::uint8_t endpoint, std::span<std::uint8_t> data, core::Timestamp now) {
  if (endpoint != kDepthEndpoint) return core::Status{core::ErrorCode::invalid_argument, "no such bulk endpoint"};
  if (halted_) return core::Status{core::ErrorCode::io_error, "usb endpoint stalled"};
  if ((config_.require_commit && !committed_) || frozen_) return std::size_t{0};
  const core::Duration period = core::Duration::nanoseconds(1'000'000'000 / config_.fps);
  if (!depth_started_) {
    depth_started_ = true;
    next_frame_ = now + period;
    frame_index_ = 0;
  }
  if (now < next_frame_) return std::size_t{0};
  // Frames the host did not collect in time are gone; the FID keeps toggling per frame produced.
  const std::int64_t behind = (now - next_frame_).ns / period.ns;
  frame_index_ += static_cast<std::uint64_t>(behind);
  const core::Timestamp frame_time = next_frame_ + period * behind;
  next_frame_ = frame_time + period;
  const std::uint64_t index = frame_index_++;
  if (skip_frames_ > 0) {
    --skip_frames_;
    return std::size_t{0};
  }
  const std::size_t total = depth_payload_bytes();
  if (data.size() < total) return core::Status{core::ErrorCode::capacity_exceeded, "bulk buffer too small"};
  std::uint8_t* p = data.data();
  p[0] = static_cast<std::uint8_t>(kDepthHeaderBytes);
  std::uint8_t info = 0x80 | 0x08 | 0x04 | 0x02 | ((index & 1u) ? 0x01 : 0x00);  // EOH SCR PTS EOF FID
  if (error_next_) {
    info |= 0x40;
    error_next_ = false;
  }
  p[1] = info;
  const std::uint32_t pts = counter_at(frame_time);
  const std::uint32_t stc = counter_at(now);
  const auto sof = static_cast<std::uint16_t>((now.ns / 1'000'000) & 0x7FF);
  for (int i = 0; i < 4; ++i) p[2 + i] = static_cast<std::uint8_t>(pts >> (8 * i));
  for (int i = 0; i < 4; ++i) p[6 + i] = static_cast<std::uint8_t>(stc >> (8 * i));
  p[10] = static_cast<std::uint8_t>(sof);
  p[11] = static_cast<std::uint8_t>(sof >> 8);
  std::uint8_t* px = p + kDepthHeaderBytes;
  if (config_.scene) {
    const std::span<std::uint8_t> pixels(px, total - kDepthHeaderBytes);
    if (const core::Status status = render_scene_frame(frame_time, pixels); !status.ok()) return status;
  } else {
    for (std::uint16_t v = 0; v < config_.height; ++v) {
      for (std::uint16_t u = 0; u < config_.width; ++u) {
        const std::uint16_t z = scene_depth_mm(u, v);
        *px++ = static_cast<std::uint8_t>(z);
        *px++ = static_cast<std::uint8_t>(z >> 8);
      }
    }
  }
  ++frames_sent_;
  if (truncate_next_ > 0) {
    const std::size_t n = std::min(truncate_next_, total);
    truncate_next_ = 0;
    return n;
  }
  return total;
}

}  // namespace strata::sim
