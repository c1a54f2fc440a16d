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
                       kAnsAccBoard = 0xFF, kAnsNode = 0x81, kAnsCapsule = 0x82;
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
}  // namespace

RplidarEmulator::RplidarEmulator(const RplidarEmulatorConfig& config) : config_(config), rng_(config.seed) {}

std::uint32_t RplidarEmulator::device_baud() const {
  return config_.model == RplidarModel::a2m8 ? 115200u : 256000u;
}

core::Duration RplidarEmulator::sample_period() const {
  return core::Duration::microseconds(scan_ == Scan::express ? kExpressUsPerSample : kStandardUsPerSample);
}

void RplidarEmulator::on_modem_lines(bool dtr_asserted, bool /*rts_asserted*/, core::Timestamp now) {
  const bool on = !dtr_asserted;  // the A2's MOTOCTL follows !DTR on the Slamtec adapter
  if (on && !motor_on_) motor_ready_at_ = now + config_.spin_up;
  motor_on_ = on;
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
      scan_ = Scan::none;
      break;
    case kCmdReset: {
      ++counters_.resets;
      scan_ = Scan::none;
      rebooting_until_ = now + config_.reboot_time;
      if (config_.reset_clears_error) health_status_ = health_code_ = 0;
      queue(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(kBanner), sizeof kBanner - 1),
            rebooting_until_);
      break;
    }
    case kCmdScan:
    case kCmdForceScan:
      start_scan(Scan::standard, now);
      break;
    case kCmdExpressScan:
      if (payload.size() != 5) {
        ++counters_.bad_requests;
        break;
      }
      start_scan(Scan::express, now);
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
      const std::array<std::uint8_t, 4> p{0, 0, 0, 0};  // no PWM board: the motor follows DTR
      queue_answer(kAnsAccBoard, p, at);
      break;
    }
    case kCmdSetMotorPwm:
      if (payload.size() != 2) {
        ++counters_.bad_requests;
        break;
      }
      on_modem_lines((payload[0] | payload[1]) == 0, false, now);
      break;
    default:
      ++counters_.bad_requests;
      break;
  }
}

void RplidarEmulator::answer_lidar_conf(std::span<const std::uint8_t> payload, core::Timestamp at) {
  // Two modes: 0 "Standard" (SCAN, 0x81 nodes), 1 "Express" (legacy express capsules); typical 1.
  const std::uint32_t type = static_cast<std::uint32_t>(payload[0]) | (static_cast<std::uint32_t>(payload[1]) << 8) |
                             (static_cast<std::uint32_t>(payload[2]) << 16) |
                             (static_cast<std::uint32_t>(payload[3]) << 24);
  const int mode = payload.size() >= 6 ? payload[4] | (payload[5] << 8) : -1;
  std::array<std::uint8_t, 16> p{};
  put_u32(&p[0], type);
  std::size_t n = 4;
  const bool known_mode = mode == 0 || mode == 1;
  switch (type) {
    case 0x70: put_u16(&p[4], 2); n = 6; break;
    case 0x7C: put_u16(&p[4], 1); n = 6; break;
    case 0x71:
      if (known_mode) {
        put_u32(&p[4], static_cast<std::uint32_t>(mode == 0 ? kStandardUsPerSample : kExpressUsPerSample) << 8);
        n = 8;
      }
      break;
    case 0x74:
      if (known_mode) {
        put_u32(&p[4], static_cast<std::uint32_t>(config_.max_range_m * 256.0));
        n = 8;
      }
      break;
    case 0x75:
      if (known_mode) {
        p[4] = mode == 0 ? kAnsNode : kAnsCapsule;
        n = 5;
      }
      break;
    case 0x7F:
      if (known_mode) {
        const char* name = mode == 0 ? "Standard" : "Express";
        const std::size_t len = std::strlen(name) + 1;  // with its NUL
        std::memcpy(&p[4], name, len);
        n = 4 + len;
      }
      break;
    default:
      break;
  }
  queue_answer(kAnsLidarConf, std::span<const std::uint8_t>(p.data(), n), at);
}

void RplidarEmulator::start_scan(Scan scan, core::Timestamp now) {
  scan_ = scan;
  const core::Timestamp at = now + config_.answer_delay;
  queue_descriptor(scan == Scan::express ? 84 : 5, true, scan == Scan::express ? kAnsCapsule : kAnsNode, at);
  next_sample_at_ = at + core::Duration::milliseconds(1);
  prev_angle_deg_ = angle_deg_at(next_sample_at_);
  first_capsule_ = true;
  capsule_samples_ = 0;
  capsule_.fill(0);
}

double RplidarEmulator::angle_deg_at(core::Timestamp t) const {
  const double turns = config_.rotation_hz * t.to_seconds();
  return (turns - std::floor(turns)) * 360.0;
}

std::uint16_t RplidarEmulator::measure_mm(double angle_deg) {
  const double bearing = config_.pose.yaw_rad - angle_deg * std::numbers::pi / 180.0;
  const auto range = config_.room.range_m(config_.pose.x_m, config_.pose.y_m, bearing);
  const double noise_mm = rng_.normal(0.0, config_.range_noise_mm);
  if (!range || *range > config_.max_range_m) return 0;
  const double mm = std::clamp(*range * 1000.0 + noise_mm, 1.0, 16383.0);
  return static_cast<std::uint16_t>(std::lround(mm));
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
  if (scan_ == Scan::none || !motor_on_) return;
  if (next_sample_at_ < motor_ready_at_) next_sample_at_ = motor_ready_at_;  // no samples while spinning up
  const core::Duration period = sample_period();
  while (next_sample_at_ <= now) {
    const core::Timestamp t = next_sample_at_;
    const double raw_deg = angle_deg_at(t);
    if (scan_ == Scan::standard) {
      const bool start = raw_deg < prev_angle_deg_;
      prev_angle_deg_ = raw_deg;
      const std::uint16_t mm = measure_mm(raw_deg);
      const std::uint32_t q2 = std::min<std::uint32_t>(static_cast<std::uint32_t>(mm) * 4u, 0xFFFFu);
      const std::uint8_t quality = mm > 0 ? 47 : 0;
      const std::uint32_t a = angle_q6(raw_deg);
      std::array<std::uint8_t, 5> node{};
      node[0] = static_cast<std::uint8_t>((quality << 2) | (start ? 0x01 : 0x02));
      node[1] = static_cast<std::uint8_t>(((a << 1) | 1u) & 0xFF);
      node[2] = static_cast<std::uint8_t>((a >> 7) & 0xFF);
      put_u16(&node[3], q2);
      line.send(node, t);
    } else {
      const std::size_t k = capsule_samples_;
      if (k == 0) put_u16(&capsule_[2], angle_q6(raw_deg) | (first_capsule_ ? 0x8000u : 0u));
      // Each sample carries an angle correction (q3 degrees, 6 bits): it was taken at raw − dθ.
      const std::uint32_t dtheta_q3 = static_cast<std::uint32_t>((k * 3) % 16);
      const std::uint16_t mm = measure_mm(raw_deg - static_cast<double>(dtheta_q3) / 8.0);
      std::uint8_t* cabin = &capsule_[4 + (k / 2) * 5];
      put_u16(cabin + (k % 2) * 2, (static_cast<std::uint32_t>(mm) << 2) | ((dtheta_q3 >> 4) & 3u));
      if (k % 2 == 0) {
        cabin[4] = static_cast<std::uint8_t>((cabin[4] & 0xF0) | (dtheta_q3 & 0x0F));
      } else {
        cabin[4] = static_cast<std::uint8_t>((cabin[4] & 0x0F) | ((dtheta_q3 & 0x0F) << 4));
      }
      if (++capsule_samples_ == 32) {
        std::uint8_t x = 0;
        for (std::size_t i = 2; i < capsule_.size(); ++i) x ^= capsule_[i];
        capsule_[0] = static_cast<std::uint8_t>(0xA0 | (x & 0x0F));
        capsule_[1] = static_cast<std::uint8_t>(0x50 | (x >> 4));
        line.send(capsule_, t + period);
        ++counters_.capsules;
        first_capsule_ = false;
        capsule_samples_ = 0;
        capsule_.fill(0);
      }
    }
    ++counters_.samples;
    next_sample_at_ = t + period;
  }
}

}  // namespace strata::sim
