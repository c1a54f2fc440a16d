#include "strata/sim/dronecan_gimbal_emulator.hpp"

#include <array>
#include <cmath>

namespace strata::sim {

namespace {
constexpr std::uint16_t kNodeStatusId = 341;
constexpr std::uint64_t kNodeStatusSig = 0x0F0868D0C1A7C6F1ULL;
constexpr std::uint16_t kStatusId = 1044;
constexpr std::uint64_t kStatusSig = 0xB9F127865BE0D61EULL;
constexpr std::uint16_t kCommandId = 1040;
constexpr std::uint64_t kCommandSig = 0x4AF6E57B2B2BE29CULL;
constexpr std::uint8_t kPriority = 24;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// CRC-16/CCITT-FALSE by a 256-entry table built at compile time.
constexpr std::array<std::uint16_t, 256> make_crc_table() {
  std::array<std::uint16_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned r = i << 8;
    for (int k = 0; k < 8; ++k) r = (r & 0x8000u) ? ((r << 1) ^ 0x1021u) : (r << 1);
    table[i] = static_cast<std::uint16_t>(r & 0xFFFFu);
  }
  return table;
}
constexpr std::array<std::uint16_t, 256> kCrcTable = make_crc_table();

std::uint16_t crc_step(std::uint16_t crc, std::uint8_t byte) {
  return static_cast<std::uint16_t>((crc << 8) ^ kCrcTable[((crc >> 8) ^ byte) & 0xFFu]);
}
std::uint16_t signed_crc(std::uint64_t signature, const std::uint8_t* data, std::size_t size) {
  std::uint16_t crc = 0xFFFF;
  for (int i = 0; i < 8; ++i) crc = crc_step(crc, static_cast<std::uint8_t>((signature >> (8 * i)) & 0xFFu));
  for (std::size_t i = 0; i < size; ++i) crc = crc_step(crc, data[i]);
  return crc;
}

// float16 by scaling and rounding (round-half-even under the default rounding mode).
std::uint16_t to_half(double v) {
  if (std::isnan(v)) return 0x7E00;
  const std::uint16_t sign = std::signbit(v) ? 0x8000 : 0;
  const double a = std::fabs(v);
  if (a >= 65520.0) return static_cast<std::uint16_t>(sign | 0x7C00);
  if (a < std::ldexp(1.0, -14)) return static_cast<std::uint16_t>(sign | static_cast<unsigned>(std::nearbyint(std::ldexp(a, 24))));
  int e = 0;
  const double f = std::frexp(a, &e);  // a = f * 2^e, f in [0.5, 1)
  int exponent = e - 1;
  auto mantissa = static_cast<unsigned>(std::nearbyint((f * 2.0 - 1.0) * 1024.0));
  if (mantissa == 1024) {
    mantissa = 0;
    ++exponent;
  }
  return static_cast<std::uint16_t>(sign | (static_cast<unsigned>(exponent + 15) << 10) | mantissa);
}
double from_half(std::uint16_t h) {
  const int exponent = (h >> 10) & 0x1F;
  const int mantissa = h & 0x3FF;
  double v;
  if (exponent == 0) v = std::ldexp(mantissa, -24);
  else if (exponent == 31) v = mantissa == 0 ? HUGE_VAL : std::nan("");
  else v = std::ldexp(1024 + mantissa, exponent - 25);
  return (h & 0x8000) ? -v : v;
}

double qdot(const GimbalQuaternion& a, const GimbalQuaternion& b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }
GimbalQuaternion qnormalize(const GimbalQuaternion& q) {
  const double n = std::sqrt(qdot(q, q));
  return {q.x / n, q.y / n, q.z / n, q.w / n};
}
GimbalQuaternion qmul(const GimbalQuaternion& a, const GimbalQuaternion& b) {
  return {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}
// Moves a fraction u of the way from a to b along the great arc.
GimbalQuaternion qslerp(const GimbalQuaternion& a, GimbalQuaternion b, double u) {
  double c = qdot(a, b);
  if (c < 0) {
    b = {-b.x, -b.y, -b.z, -b.w};
    c = -c;
  }
  if (c > 0.99999) return qnormalize({a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), a.z + u * (b.z - a.z), a.w + u * (b.w - a.w)});
  const double angle = std::acos(c);
  const double ka = std::sin((1 - u) * angle) / std::sin(angle), kb = std::sin(u * angle) / std::sin(angle);
  return qnormalize({ka * a.x + kb * b.x, ka * a.y + kb * b.y, ka * a.z + kb * b.z, ka * a.w + kb * b.w});
}

GimbalQuaternion qconj(const GimbalQuaternion& q) { return {-q.x, -q.y, -q.z, q.w}; }

void put_half(std::uint8_t* p, double v) {
  const std::uint16_t h = to_half(v);
  p[0] = static_cast<std::uint8_t>(h & 0xFF);
  p[1] = static_cast<std::uint8_t>(h >> 8);
}
}  // namespace

DroneCanGimbalEmulator::DroneCanGimbalEmulator(const GimbalEmulatorConfig& config)
    : config_(config), rng_(config.seed) {
  segments_.push(Segment{core::Timestamp{}, qnormalize(config_.initial), qnormalize(config_.initial), false});
  status_period_ = core::Duration::from_seconds(1.0 / (config_.status_rate_hz > 0 ? config_.status_rate_hz : 50.0));
}

GimbalQuaternion DroneCanGimbalEmulator::q_ned_body(core::Timestamp t) const {
  if (config_.trajectory == nullptr) return {};
  // R_ned_frd = R_ned_enu · R_world_body · R_flu_frd.
  const Eigen::Matrix3d R_ned_enu = (Eigen::Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished();
  const Eigen::Matrix3d R_flu_frd = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  const Eigen::Matrix3d R = R_ned_enu * config_.trajectory->at(t.to_seconds()).q_world_body.toRotationMatrix() * R_flu_frd;
  const Eigen::Quaterniond q(R);
  return {q.x(), q.y(), q.z(), q.w()};
}

GimbalQuaternion DroneCanGimbalEmulator::truth_at(core::Timestamp t) const {
  std::size_t i = segments_.size() - 1;
  while (i > 0 && segments_[i].start > t) --i;
  const Segment& s = segments_[i];
  const double u = t <= s.start ? 0.0 : 1.0 - std::exp(-(t - s.start).to_seconds() / config_.time_constant_s);
  const GimbalQuaternion q = u == 0.0 ? s.from : qslerp(s.from, s.target, u);
  return s.fixed_frame ? qnormalize(qmul(qconj(q_ned_body(t)), q)) : q;
}

void DroneCanGimbalEmulator::on_frame(const hal::CanFrame& frame, core::Timestamp now) {
  if (!frame.extended || frame.dlc < 1) return;
  const std::uint32_t id = frame.id;
  if ((id & 0x80u) != 0 || ((id >> 8) & 0xFFFFu) != kCommandId || (id & 0x7Fu) == 0) return;
  const std::uint8_t tail = frame.data[frame.dlc - 1];
  const bool sot = tail & 0x80, eot = tail & 0x40, toggle = tail & 0x20;
  const std::uint8_t tid = tail & 0x1F, source = id & 0x7Fu;
  const std::size_t n = frame.dlc - 1u;
  if (sot) {
    if (toggle) ++command_errors_;
    rx_active_ = !toggle;
    rx_size_ = 0;
    rx_tid_ = tid;
    rx_source_ = source;
    rx_toggle_ = false;
  } else if (!rx_active_ || tid != rx_tid_ || source != rx_source_ || toggle != rx_toggle_) {
    rx_active_ = false;
    ++command_errors_;
    return;
  }
  if (!rx_active_) return;
  if (rx_size_ + n > sizeof(rx_)) {
    rx_active_ = false;
    ++command_errors_;
    return;
  }
  for (std::size_t i = 0; i < n; ++i) rx_[rx_size_++] = frame.data[i];
  rx_toggle_ = !rx_toggle_;
  if (!eot) return;
  rx_active_ = false;
  if (sot) {  // single frame: no CRC; an AngularCommand never fits
    ++command_errors_;
    return;
  }
  const auto crc = static_cast<std::uint16_t>(rx_[0] | (rx_[1] << 8));
  if (rx_size_ < 2 || signed_crc(kCommandSig, rx_ + 2, rx_size_ - 2) != crc) {
    ++command_errors_;
    return;
  }
  on_command(rx_ + 2, rx_size_ - 2, now);
}

void DroneCanGimbalEmulator::on_command(const std::uint8_t* p, std::size_t size, core::Timestamp now) {
  // gimbal_id, mode, float16 x, y, z, w
  if (size != 10 || (p[1] != 1 && p[1] != 2)) {  // rate mode (0) and POI (3) are not emulated
    ++command_errors_;
    return;
  }
  ++commands_;
  if (p[0] != config_.gimbal_id) return;
  const auto h = [&](int at) { return from_half(static_cast<std::uint16_t>(p[at] | (p[at + 1] << 8))); };
  const GimbalQuaternion target = qnormalize({h(2), h(4), h(6), h(8)});
  const bool fixed_frame = p[1] == 1;
  const Segment& last = segments_.newest();
  // Same target in the same frame: the lag continues.
  if (last.fixed_frame == fixed_frame && std::fabs(qdot(target, last.target)) > 1.0 - 1e-12) return;
  const GimbalQuaternion from_body = truth_at(now);
  const GimbalQuaternion from = fixed_frame ? qnormalize(qmul(q_ned_body(now), from_body)) : from_body;
  segments_.push(Segment{now, from, target, fixed_frame});
}

void DroneCanGimbalEmulator::produce_frames(core::Timestamp now, hal::soft::CanFrameSink& bus) {
  if (!running_) {
    running_ = true;
    start_ = now;
    next_heartbeat_ = now + core::Duration::microseconds(500);
    next_status_ = now + core::Duration::milliseconds(3);
  }
  while (next_status_ <= now || next_heartbeat_ <= now) {
    if (next_heartbeat_ <= next_status_) {
      if (heartbeat_enabled_) emit_heartbeat(next_heartbeat_, bus);
      next_heartbeat_ += config_.heartbeat_period;
    } else {
      emit_status(next_status_, bus);
      next_status_ += status_period_;
    }
  }
}

void DroneCanGimbalEmulator::emit_heartbeat(core::Timestamp t, hal::soft::CanFrameSink& bus) {
  std::uint8_t p[7];
  const auto uptime = static_cast<std::uint32_t>((t - start_).ns / 1'000'000'000);
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((uptime >> (8 * i)) & 0xFFu);
  p[4] = 0;  // health OK (bits 7..6), mode OPERATIONAL (5..3), sub-mode 0 (2..0)
  p[5] = 0x34;  // vendor-specific status code 0x1234
  p[6] = 0x12;
  emit_transfer(kNodeStatusId, kNodeStatusSig, p, sizeof(p), heartbeat_tid_, false, t, bus);
  ++heartbeats_sent_;
}

void DroneCanGimbalEmulator::emit_status(core::Timestamp t, hal::soft::CanFrameSink& bus) {
  const double sigma = config_.jitter_deg * kDegToRad;
  const GimbalQuaternion noise = qnormalize({rng_.normal(0.0, sigma) / 2, rng_.normal(0.0, sigma) / 2, rng_.normal(0.0, sigma) / 2, 1.0});
  const GimbalQuaternion q = qmul(truth_at(t), noise);
  std::uint8_t p[28];
  p[0] = config_.gimbal_id;
  p[1] = 2;  // ORIENTATION_BODY_FRAME: the gimbal reports in body
  put_half(p + 2, q.x);
  put_half(p + 4, q.y);
  put_half(p + 6, q.z);
  put_half(p + 8, q.w);
  std::size_t size = 10;
  const int entries = config_.covariance_entries;
  const double variance = sigma * sigma;
  for (int i = 0; i < entries && i < 9; ++i) {
    const bool diagonal = entries != 9 || i % 4 == 0;  // full 3x3: diagonal at 0, 4, 8
    put_half(p + size, diagonal ? variance : 0.0);
    size += 2;
  }
  const bool corrupt = corrupt_crcs_ > 0;
  if (corrupt) --corrupt_crcs_;
  emit_transfer(kStatusId, kStatusSig, p, size, status_tid_, corrupt, t, bus);
  ++status_sent_;
}

void DroneCanGimbalEmulator::emit_transfer(std::uint16_t data_type_id, std::uint64_t signature, const std::uint8_t* payload,
                                           std::size_t size, std::uint8_t& transfer_id, bool corrupt_crc, core::Timestamp t,
                                           hal::soft::CanFrameSink& bus) {
  hal::CanFrame f;
  f.extended = true;
  f.id = (static_cast<std::uint32_t>(kPriority) << 24) | (static_cast<std::uint32_t>(data_type_id) << 8) | config_.node_id;
  const std::uint8_t tid = transfer_id & 0x1F;
  transfer_id = static_cast<std::uint8_t>((transfer_id + 1) & 0x1F);
  if (size <= 7) {
    for (std::size_t i = 0; i < size; ++i) f.data[i] = payload[i];
    f.data[size] = static_cast<std::uint8_t>(0xC0 | tid);
    f.dlc = static_cast<std::uint8_t>(size + 1);
    bus.transmit(f, t);
    return;
  }
  std::uint8_t stream[2 + 28];
  std::uint16_t crc = signed_crc(signature, payload, size);
  if (corrupt_crc) crc = static_cast<std::uint16_t>(crc ^ 0x0101);
  stream[0] = static_cast<std::uint8_t>(crc & 0xFF);
  stream[1] = static_cast<std::uint8_t>(crc >> 8);
  for (std::size_t i = 0; i < size; ++i) stream[2 + i] = payload[i];
  const std::size_t total = size + 2;
  bool toggle = false;
  for (std::size_t at = 0; at < total; at += 7) {
    const std::size_t n = total - at < 7 ? total - at : 7;
    for (std::size_t i = 0; i < n; ++i) f.data[i] = stream[at + i];
    std::uint8_t tail = tid;
    if (at == 0) tail |= 0x80;
    if (at + n == total) tail |= 0x40;
    if (toggle) tail |= 0x20;
    f.data[n] = tail;
    f.dlc = static_cast<std::uint8_t>(n + 1);
    bus.transmit(f, t);
    toggle = !toggle;
  }
}

}  // namespace strata::sim
