#include "strata/sim/rplidar_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

namespace strata::sim {

namespace {
// The device's side of the protocol notes (§1.3), spelled out here rather than shared with the driver.
constexpr std::uint8_t kSync = 0xA5;
constexpr std::uint8_t kCmdStop = 0x25, kCmdReset = 0x40, kCmdScan = 0x20, kCmdForceScan = 0x21,
                       kCmdExpressScan = 0x82, kCmdGetInfo = 0x50, kCmdGetHealth = 0x52,
                       kCmdGetSampleRate = 0x59, kCmdGetLidarConf = 0x84, kCmdSetMotorPwm = 0xF0,
                       kCmdGetAccBoardFlag = 0xFF;
constexpr std::uint8_t kAnsInfo = 0x04, kAnsHealth = 0x06, kAnsSampleRate = 0x15, kAnsLidarConf = 0x20,
                       kAnsAccBoard = 0xFF, kAnsNode = 0x81, kAnsCapsule = 0x82, kAnsUltra = 0x84,
                       kAnsDense = 0x85;
constexpr std::uint32_t kConfDesiredRotFreq = 0x01, kConfModeCount = 0x70, kConfUsPerSample = 0x71,
                        kConfMaxDistance = 0x74, kConfAnswerType = 0x75, kConfTypical = 0x7C, kConfName = 0x7F;
constexpr std::uint16_t kMaxPwm = 1023;
constexpr std::size_t kUltraSamples = 96;

constexpr std::uint32_t q8(double us) { return static_cast<std::uint32_t>(us * 256.0); }
constexpr std::array<RplidarModeSpec, 5> kA2m8Modes{{{"Standard", q8(500), kAnsNode},
                                                     {"Express", q8(250), kAnsCapsule},
                                                     {"Boost", q8(125), kAnsUltra},
                                                     {"Sensitivity", q8(125), kAnsUltra},
                                                     {"Stability", q8(200), kAnsUltra}}};
constexpr std::array<RplidarModeSpec, 6> kA2m12Modes{{{"Standard", q8(500), kAnsNode},
                                                      {"Express", q8(250), kAnsCapsule},
                                                      {"Boost", q8(62.5), kAnsUltra},
                                                      {"Sensitivity", q8(62.5), kAnsUltra},
                                                      {"Stability", q8(100), kAnsUltra},
                                                      {"DenseBoost", q8(100), kAnsDense}}};
constexpr std::uint16_t kTypicalMode = 3;  // Sensitivity
constexpr std::uint16_t kFirmware = 0x011D;  // 1.29
constexpr std::uint32_t kQ6FullCircle = 360 * 64;
constexpr char kBanner[] = "RP LIDAR System.\r\nFirmware Ver 1.29 - rtm, HW Ver 5\r\nModel: 28\r\n";

void put_u16(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xFF);
  p[1] = static_cast<std::uint8_t>((v >> 8) & 0xFF);
}
void put_u32(std::uint8_t* p, std::uint32_t v) {
  put_u16(p, v & 0xFFFF);
  put_u16(p + 2, v >> 16);
}
std::uint32_t angle_q6(double angle_deg) {
  return static_cast<std::uint32_t>(std::lround(angle_deg * 64.0)) % kQ6FullCircle;
}

// Ultra capsules carry distances in "variable bit scale": 12-bit codes in bands whose step doubles.
struct Band {
  std::uint32_t first_mm, first_code, shift;
};
constexpr std::array<Band, 4> kBands{{{16384, 3328, 4}, {4096, 1792, 3}, {2048, 1280, 2}, {512, 512, 1}}};

std::uint32_t vbs_encode(std::uint32_t mm) {
  for (const Band& b : kBands) {
    if (mm >= b.first_mm) {
      const std::uint32_t code = b.first_code + ((mm - b.first_mm + (1u << b.shift) / 2) >> b.shift);
      return std::min<std::uint32_t>(code, 0xFFF);
    }
  }
  return mm;
}
struct Scaled {
  std::int32_t mm;
  std::uint32_t shift;
};
Scaled vbs_decode(std::uint32_t code) {
  for (const Band& b : kBands) {
    if (code >= b.first_code) return {static_cast<std::int32_t>(b.first_mm + ((code - b.first_code) << b.shift)), b.shift};
  }
  return {static_cast<std::int32_t>(code), 0};
}
// A 10-bit prediction of `mm` from `base`, in the base's steps; 511 says "no return" (also when the
// difference is beyond what 10 bits hold, as on the real device at a sharp edge).
std::uint32_t prediction(std::uint16_t mm, const Scaled& base) {
  constexpr std::uint32_t kNoReturn = 511;
  if (mm == 0) return kNoReturn;
  const long steps = std::lround(static_cast<double>(mm - base.mm) / static_cast<double>(1u << base.shift));
  if (steps < -511 || steps > 510) return kNoReturn;
  return static_cast<std::uint32_t>(steps) & 0x3FF;
}
// The SDK's optical model of the A2: the beam leaves at the encoder angle minus this (degrees).
double optical_offset_deg(double mm) {
  if (mm < 50.0) return 7.5;
  const double k = std::floor(98361.0 / (4.0 * mm));
  const double parallax_rad = (k * 64.0 + std::floor(k * k * k / 98304.0)) / 65536.0;
  return 8.0 - parallax_rad * 180.0 / std::numbers::pi;
}
}  // namespace

std::span<const RplidarModeSpec> rplidar_scan_modes(RplidarModel model) {
  if (model == RplidarModel::a2m8) return kA2m8Modes;
  return kA2m12Modes;
}

std::uint16_t rplidar_typical_mode(RplidarModel /*model*/) { return kTypicalMode; }

RplidarEmulator::RplidarEmulator(const RplidarEmulatorConfig& config) : config_(config), rng_(config.seed) {
  if (config_.scene && (config_.scene->scene.world == nullptr || config_.scene->scene.trajectory == nullptr)) {
    config_.scene.reset();  // an incomplete scene: the room (scene_mode() tells)
  }
}

std::uint32_t RplidarEmulator::device_baud() const {
  return config_.model == RplidarModel::a2m8 ? 115200u : 256000u;
}

void RplidarEmulator::on_modem_lines(bool dtr_asserted, bool /*rts_asserted*/, core::Timestamp now) {
  motor_enabled_ = !dtr_asserted;  // the A2's MOTOCTL follows !DTR on the Slamtec adapter
  update_rotor(now);
}

void RplidarEmulator::update_rotor(core::Timestamp now) {
  // The speed is proportional to the duty (10 Hz at 660 of 1023, ~60 %, as the datasheet's typical).
  const double duty = config_.pwm_board ? static_cast<double>(pwm_) / kNominalPwm : 1.0;
  const double hz = motor_enabled_ ? config_.rotation_hz * duty : 0.0;
  if (hz == rotor_hz_) return;
  rotor_turns_ += rotor_hz_ * (now - rotor_time_).to_seconds();
  rotor_time_ = now;
  if (rotor_hz_ == 0.0) motor_ready_at_ = now + config_.spin_up;
  rotor_hz_ = hz;
}

double RplidarEmulator::rotor_angle_deg(core::Timestamp t) const {
  const double turns = rotor_turns_ + rotor_hz_ * (t - rotor_time_).to_seconds();
  return (turns - std::floor(turns)) * 360.0;
}

void RplidarEmulator::on_host_bytes(std::span<const std::uint8_t> bytes, core::Timestamp now) {
  if (now < rebooting_until_) return;  // a rebooting device hears nothing
  for (const std::uint8_t b : bytes) {
    if (rx_len_ == 0) {
      if (b == kSync) rx_[rx_len_++] = b;
      continue;
    }
    rx_[rx_len_++] = b;
    if (rx_len_ == 2 && (b & 0x80) == 0) {
      rx_len_ = 0;
      handle_request(b, {}, now);
    } else if (rx_len_ >= 3 && rx_len_ == 4u + rx_[2]) {
      std::uint8_t x = 0;
      for (std::size_t i = 0; i + 1 < rx_len_; ++i) x ^= rx_[i];
      const std::size_t size = rx_[2];
      rx_len_ = 0;
      if (x != rx_[3 + size]) {
        ++counters_.bad_requests;
        continue;
      }
      handle_request(rx_[1], std::span<const std::uint8_t>(&rx_[3], size), now);
    }
  }
}

void RplidarEmulator::queue(std::span<const std::uint8_t> bytes, core::Timestamp at) {
  if (tx_len_ + bytes.size() > tx_.size() || segments_.full()) return;  // a host that never reads
  std::memcpy(&tx_[tx_len_], bytes.data(), bytes.size());
  (void)segments_.push_back(Segment{at, tx_len_, bytes.size()});
  tx_len_ += bytes.size();
}

void RplidarEmulator::queue_descriptor(std::uint32_t size, bool loop, std::uint8_t type, core::Timestamp at) {
  std::array<std::uint8_t, 7> d{kSync, 0x5A, 0, 0, 0, 0, type};
  put_u32(&d[2], (size & 0x3FFFFFFFu) | (loop ? 0x40000000u : 0u));
  queue(d, at);
}

void RplidarEmulator::queue_answer(std::uint8_t type, std::span<const std::uint8_t> payload, core::Timestamp at) {
  queue_descriptor(static_cast<std::uint32_t>(payload.size()), false, type, at);
  queue(payload, at);
}

void RplidarEmulator::handle_request(std::uint8_t cmd, std::span<const std::uint8_t> payload, core::Timestamp now) {
  ++counters_.requests;
  const core::Timestamp at = now + config_.answer_delay;
  switch (cmd) {
    case kCmdStop:
      format_ = Format::none;
      break;
    case kCmdReset: {
      ++counters_.resets;
      format_ = Format::none;
      rebooting_until_ = now + config_.reboot_time;
      if (config_.reset_clears_error) health_status_ = health_code_ = 0;
      queue(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(kBanner), sizeof kBanner - 1),
            rebooting_until_);
      break;
    }
    case kCmdScan:
    case kCmdForceScan:
      start_scan(Format::nodes, static_cast<std::uint32_t>(kStandardUsPerSample) << 8, now);
      break;
    case kCmdExpressScan:
      if (payload.size() != 5) {
        ++counters_.bad_requests;
        break;
      }
      express_scan(payload[0], now);
      break;
    case kCmdGetInfo: {
      std::array<std::uint8_t, 20> p{};
      p[0] = model_byte();
      put_u16(&p[1], kFirmware);
      p[3] = config_.model == RplidarModel::a2m8 ? 5 : 6;
      core::Rng serial_rng(config_.seed ^ 0x5E71A1ull);
      for (std::size_t i = 4; i < p.size(); ++i) p[i] = static_cast<std::uint8_t>(serial_rng.below(256));
      queue_answer(kAnsInfo, p, at);
      break;
    }
    case kCmdGetHealth: {
      std::array<std::uint8_t, 3> p{health_status_, 0, 0};
      put_u16(&p[1], health_code_);
      queue_answer(kAnsHealth, p, at);
      break;
    }
    case kCmdGetSampleRate: {
      std::array<std::uint8_t, 4> p{};
      put_u16(&p[0], kStandardUsPerSample);
      put_u16(&p[2], kExpressUsPerSample);
      queue_answer(kAnsSampleRate, p, at);
      break;
    }
    case kCmdGetLidarConf:
      if (payload.size() < 4) {
        ++counters_.bad_requests;
        break;
      }
      answer_lidar_conf(payload, at);
      break;
    case kCmdGetAccBoardFlag: {
      const std::array<std::uint8_t, 4> p{static_cast<std::uint8_t>(config_.pwm_board ? 1 : 0), 0, 0, 0};
      queue_answer(kAnsAccBoard, p, at);
      break;
    }
    case kCmdSetMotorPwm:
      if (payload.size() != 2) {
        ++counters_.bad_requests;
        break;
      }
      if (config_.pwm_board) {
        ++counters_.pwm_commands;
        pwm_ = std::min<std::uint16_t>(static_cast<std::uint16_t>(payload[0] | (payload[1] << 8)), kMaxPwm);
        update_rotor(now);
      }
      break;
    default:
      ++counters_.bad_requests;
      break;
  }
}

void RplidarEmulator::answer_lidar_conf(std::span<const std::uint8_t> payload, core::Timestamp at) {
  const std::uint32_t type = static_cast<std::uint32_t>(payload[0]) | (static_cast<std::uint32_t>(payload[1]) << 8) |
                             (static_cast<std::uint32_t>(payload[2]) << 16) |
                             (static_cast<std::uint32_t>(payload[3]) << 24);
  const std::span<const RplidarModeSpec> modes = rplidar_scan_modes(config_.model);
  const std::size_t mode = payload.size() >= 6 ? static_cast<std::size_t>(payload[4] | (payload[5] << 8)) : modes.size();
  const bool known_mode = mode < modes.size();
  std::array<std::uint8_t, 32> p{};
  put_u32(&p[0], type);
  std::size_t n = 4;  // an unknown type or mode gets the echo alone
  switch (type) {
    case kConfDesiredRotFreq:
      put_u16(&p[4], static_cast<std::uint32_t>(std::lround(config_.rotation_hz * 60.0)));
      put_u16(&p[6], kNominalPwm);
      n = 8;
      break;
    case kConfModeCount: put_u16(&p[4], static_cast<std::uint32_t>(modes.size())); n = 6; break;
    case kConfTypical:
      put_u16(&p[4], config_.typical_mode.value_or(rplidar_typical_mode(config_.model)));
      n = 6;
      break;
    case kConfUsPerSample:
      if (known_mode) {
        put_u32(&p[4], modes[mode].us_per_sample_q8);
        n = 8;
      }
      break;
    case kConfMaxDistance:
      if (known_mode) {
        put_u32(&p[4], static_cast<std::uint32_t>(config_.max_range_m * 256.0));
        n = 8;
      }
      break;
    case kConfAnswerType:
      if (known_mode) {
        p[4] = modes[mode].answer_type;
        n = 5;
      }
      break;
    case kConfName:
      if (known_mode) {
        const std::size_t len = std::strlen(modes[mode].name) + 1;  // with its NUL
        std::memcpy(&p[4], modes[mode].name, len);
        n = 4 + len;
      }
      break;
    default:
      break;
  }
  queue_answer(kAnsLidarConf, std::span<const std::uint8_t>(p.data(), n), at);
}

void RplidarEmulator::express_scan(std::uint8_t working_mode, core::Timestamp now) {
  // Working mode 0 is the legacy request (express capsules); others are the ids GET_LIDAR_CONF lists.
  if (working_mode == 0) {
    start_scan(Format::express, static_cast<std::uint32_t>(kExpressUsPerSample) << 8, now);
    return;
  }
  const std::span<const RplidarModeSpec> modes = rplidar_scan_modes(config_.model);
  if (working_mode >= modes.size()) {
    ++counters_.bad_requests;
    return;
  }
  const RplidarModeSpec& m = modes[working_mode];
  const Format f = m.answer_type == kAnsCapsule ? Format::express
                   : m.answer_type == kAnsUltra ? Format::ultra
                   : m.answer_type == kAnsDense ? Format::dense
                                                : Format::nodes;
  start_scan(f, m.us_per_sample_q8, now);
}

void RplidarEmulator::start_scan(Format format, std::uint32_t us_per_sample_q8, core::Timestamp now) {
  format_ = format;
  sample_period_ = core::Duration::nanoseconds(static_cast<std::int64_t>(us_per_sample_q8) * 1000 / 256);
  const core::Timestamp at = now + config_.answer_delay;
  switch (format) {
    case Format::express: queue_descriptor(84, true, kAnsCapsule, at); break;
    case Format::ultra: queue_descriptor(132, true, kAnsUltra, at); break;
    case Format::dense: queue_descriptor(84, true, kAnsDense, at); break;
    default: queue_descriptor(5, true, kAnsNode, at); break;
  }
  next_sample_at_ = at + core::Duration::milliseconds(1);
  prev_angle_deg_ = rotor_angle_deg(next_sample_at_);
  first_capsule_ = true;
  capsule_samples_ = 0;
  capsule_.fill(0);
}

RplidarBeamTruth RplidarEmulator::beam_truth(core::Timestamp t, double angle_deg) const {
  return beam_truth(T_world_sensor(*config_.scene->scene.trajectory, config_.scene->mount, t.to_seconds()), angle_deg);
}

const Eigen::Isometry3d& RplidarEmulator::pose_at(core::Timestamp t) {
  if (t != pose_time_) {
    pose_ = T_world_sensor(*config_.scene->scene.trajectory, config_.scene->mount, t.to_seconds());
    pose_time_ = t;
  }
  return pose_;
}

RplidarBeamTruth RplidarEmulator::beam_truth(const Eigen::Isometry3d& T_world_sensor, double angle_deg) const {
  const RplidarScene& sc = *config_.scene;
  RplidarBeamTruth b;
  b.T_world_sensor = T_world_sensor;
  const double theta = angle_deg * std::numbers::pi / 180.0;
  b.direction_world = b.T_world_sensor.linear() * Eigen::Vector3d(std::cos(theta), -std::sin(theta), 0.0);
  b.hit = sc.scene.world->raycast(b.T_world_sensor.translation(), b.direction_world, config_.max_range_m);
  if (!b.hit || b.hit->range_m < sc.min_range_m) return b;
  const double r = b.hit->range_m;
  const double cos_incidence = std::abs(b.hit->normal_world.dot(b.direction_world));
  const double signal = b.hit->albedo * cos_incidence * (config_.max_range_m / r) * (config_.max_range_m / r) / sc.min_signal;
  if (signal < 1.0) return b;
  b.range_m = r;
  b.quality = static_cast<std::uint8_t>(std::clamp(std::lround(15.0 + 8.0 * std::log2(signal)), 1L, 63L));
  return b;
}

RplidarEmulator::Echo RplidarEmulator::echo(double angle_deg, core::Timestamp t) {
  if (config_.scene) {
    const RplidarBeamTruth b = beam_truth(pose_at(t), angle_deg + jitter_deg_);
    if (b.quality == 0) return {};
    return {b.range_m * 1000.0, b.quality};
  }
  const double bearing = config_.pose.yaw_rad - angle_deg * std::numbers::pi / 180.0;
  const auto range = config_.room.range_m(config_.pose.x_m, config_.pose.y_m, bearing);
  if (!range || *range > config_.max_range_m) return {};
  return {*range * 1000.0, 47};
}

RplidarEmulator::Echo RplidarEmulator::sample_echo(double angle_deg, core::Timestamp t) {
  if (!config_.scene) return echo(angle_deg, t);
  last_beam_ = beam_truth(pose_at(t), angle_deg + jitter_deg_);
  if (last_beam_.quality == 0) return {};
  return {last_beam_.range_m * 1000.0, last_beam_.quality};
}

std::uint16_t RplidarEmulator::with_noise(std::optional<double> range) {
  const double noise_mm = rng_.normal(0.0, config_.range_noise_mm);  // drawn for every sample: a fixed sequence
  if (!range) return 0;
  return static_cast<std::uint16_t>(std::lround(std::clamp(*range + noise_mm, 1.0, 16383.0)));
}

void RplidarEmulator::produce(core::Timestamp now, hal::soft::SerialTxSink& line) {
  std::size_t sent = 0;
  while (sent < segments_.size() && segments_[sent].at <= now) {
    const Segment& s = segments_[sent];
    line.send(std::span<const std::uint8_t>(&tx_[s.begin], s.size), s.at);
    ++sent;
  }
  if (sent > 0) {
    // Keep the later segments, moved to the front.
    std::size_t kept_bytes = 0;
    for (std::size_t i = sent; i < segments_.size(); ++i) {
      std::memmove(&tx_[kept_bytes], &tx_[segments_[i].begin], segments_[i].size);
      segments_[i - sent] = Segment{segments_[i].at, kept_bytes, segments_[i].size};
      kept_bytes += segments_[i].size;
    }
    for (std::size_t i = 0; i < sent; ++i) segments_.pop_back();
    tx_len_ = kept_bytes;
  }
  generate(now, line);
}

void RplidarEmulator::generate(core::Timestamp now, hal::soft::SerialTxSink& line) {
  if (format_ == Format::none || !motor_on()) return;
  if (next_sample_at_ < motor_ready_at_) next_sample_at_ = motor_ready_at_;  // no samples while spinning up
  while (next_sample_at_ <= now) {
    const core::Timestamp t = next_sample_at_;
    const double raw_deg = rotor_angle_deg(t);
    if (config_.scene) jitter_deg_ = rng_.normal(0.0, config_.scene->angular_jitter_deg);
    switch (format_) {
      case Format::express: add_express_sample(raw_deg, t, line); break;
      case Format::ultra: add_ultra_sample(raw_deg, t, line); break;
      case Format::dense: add_dense_sample(raw_deg, t, line); break;
      default: emit_node(raw_deg, t, line); break;
    }
    ++counters_.samples;
    next_sample_at_ = t + sample_period_;
  }
}

void RplidarEmulator::emit_node(double raw_deg, core::Timestamp t, hal::soft::SerialTxSink& line) {
  const bool start = raw_deg < prev_angle_deg_;
  prev_angle_deg_ = raw_deg;
  const Echo e = sample_echo(raw_deg, t);
  const std::uint16_t mm = with_noise(e.range_mm);
  const std::uint32_t q2 = std::min<std::uint32_t>(static_cast<std::uint32_t>(mm) * 4u, 0xFFFFu);
  const std::uint8_t quality = mm > 0 ? e.quality : 0;
  const std::uint32_t a = angle_q6(raw_deg);
  std::array<std::uint8_t, 5> node{};
  node[0] = static_cast<std::uint8_t>((quality << 2) | (start ? 0x01 : 0x02));
  node[1] = static_cast<std::uint8_t>(((a << 1) | 1u) & 0xFF);
  node[2] = static_cast<std::uint8_t>((a >> 7) & 0xFF);
  put_u16(&node[3], q2);
  line.send(node, t);
}

void RplidarEmulator::send_capsule(std::span<std::uint8_t> capsule, core::Timestamp t, hal::soft::SerialTxSink& line) {
  std::uint8_t x = 0;
  for (std::size_t i = 2; i < capsule.size(); ++i) x ^= capsule[i];
  capsule[0] = static_cast<std::uint8_t>(0xA0 | (x & 0x0F));
  capsule[1] = static_cast<std::uint8_t>(0x50 | (x >> 4));
  line.send(capsule, t);
  ++counters_.capsules;
  first_capsule_ = false;
}

void RplidarEmulator::add_express_sample(double raw_deg, core::Timestamp t, hal::soft::SerialTxSink& line) {
  const std::size_t k = capsule_samples_;
  if (k == 0) put_u16(&capsule_[2], angle_q6(raw_deg) | (first_capsule_ ? 0x8000u : 0u));
  // Each sample carries an angle correction (q3 degrees, 6 bits): it was taken at raw − dθ.
  const std::uint32_t dtheta_q3 = static_cast<std::uint32_t>((k * 3) % 16);
  const std::uint16_t mm = with_noise(sample_echo(raw_deg - static_cast<double>(dtheta_q3) / 8.0, t).range_mm);
  std::uint8_t* cabin = &capsule_[4 + (k / 2) * 5];
  put_u16(cabin + (k % 2) * 2, (static_cast<std::uint32_t>(mm) << 2) | ((dtheta_q3 >> 4) & 3u));
  if (k % 2 == 0) {
    cabin[4] = static_cast<std::uint8_t>((cabin[4] & 0xF0) | (dtheta_q3 & 0x0F));
  } else {
    cabin[4] = static_cast<std::uint8_t>((cabin[4] & 0x0F) | ((dtheta_q3 & 0x0F) << 4));
  }
  if (++capsule_samples_ == 32) {
    send_capsule(std::span<std::uint8_t>(capsule_.data(), 84), t + sample_period_, line);
    capsule_samples_ = 0;
    capsule_.fill(0);
  }
}

void RplidarEmulator::add_dense_sample(double raw_deg, core::Timestamp t, hal::soft::SerialTxSink& line) {
  const std::size_t k = capsule_samples_;
  if (k == 0) put_u16(&capsule_[2], angle_q6(raw_deg) | (first_capsule_ ? 0x8000u : 0u));
  put_u16(&capsule_[4 + 2 * k], with_noise(sample_echo(raw_deg, t).range_mm));
  if (++capsule_samples_ == 40) {
    send_capsule(std::span<std::uint8_t>(capsule_.data(), 84), t + sample_period_, line);
    capsule_samples_ = 0;
    capsule_.fill(0);
  }
}

void RplidarEmulator::add_ultra_sample(double raw_deg, core::Timestamp t, hal::soft::SerialTxSink& line) {
  // The beam direction depends on the distance it finds: a few fixed-point steps settle it.
  double beam_deg = raw_deg - optical_offset_deg(0.0);
  for (int i = 0; i < 3; ++i) beam_deg = raw_deg - optical_offset_deg(echo(beam_deg, t).range_mm.value_or(0.0));
  const std::uint16_t mm = with_noise(sample_echo(beam_deg, t).range_mm);
  // The last cabin's third sample is predicted from the next capsule's first: send it only now.
  if (capsule_samples_ == kUltraSamples) {
    send_ultra_capsule(mm, t, line);
    capsule_samples_ = 0;
    capsule_.fill(0);
  }
  if (capsule_samples_ == 0) put_u16(&capsule_[2], angle_q6(raw_deg) | (first_capsule_ ? 0x8000u : 0u));
  ultra_mm_[capsule_samples_++] = mm;
}

void RplidarEmulator::send_ultra_capsule(std::uint16_t next_first_mm, core::Timestamp t, hal::soft::SerialTxSink& line) {
  constexpr std::size_t kCabins = kUltraSamples / 3;
  for (std::size_t c = 0; c < kCabins; ++c) {
    const std::uint16_t next_mm = c + 1 < kCabins ? ultra_mm_[3 * c + 3] : next_first_mm;
    const std::uint32_t major_code = vbs_encode(ultra_mm_[3 * c]);
    const std::uint32_t next_code = vbs_encode(next_mm);
    const Scaled major = vbs_decode(major_code);
    const Scaled next = vbs_decode(next_code);
    // Without a major return, the first prediction is made from the next major.
    const Scaled base1 = (major.mm == 0 && next.mm != 0) ? next : major;
    const std::uint32_t word = major_code | (prediction(ultra_mm_[3 * c + 1], base1) << 12) |
                               (prediction(ultra_mm_[3 * c + 2], next) << 22);
    put_u32(&capsule_[4 + 4 * c], word);
  }
  send_capsule(std::span<std::uint8_t>(capsule_.data(), 132), t, line);
}

}  // namespace strata::sim
