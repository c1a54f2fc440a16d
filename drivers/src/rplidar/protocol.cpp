#include "strata/drivers/rplidar/protocol.hpp"

namespace strata::drivers::rplidar {

std::size_t encode_request(Command cmd, std::span<const std::uint8_t> payload, std::span<std::uint8_t> out) {
  const auto code = static_cast<std::uint8_t>(cmd);
  const bool with_payload = (code & 0x80) != 0;
  if (!with_payload) {
    if (!payload.empty() || out.size() < 2) return 0;
    out[0] = kRequestSync;
    out[1] = code;
    return 2;
  }
  if (payload.size() > 255 || out.size() < payload.size() + 4) return 0;
  out[0] = kRequestSync;
  out[1] = code;
  out[2] = static_cast<std::uint8_t>(payload.size());
  std::uint8_t checksum = static_cast<std::uint8_t>(out[0] ^ out[1] ^ out[2]);
  for (std::size_t i = 0; i < payload.size(); ++i) {
    out[3 + i] = payload[i];
    checksum ^= payload[i];
  }
  out[3 + payload.size()] = checksum;
  return payload.size() + 4;
}

std::size_t encode_request(Command cmd, std::span<std::uint8_t> out) { return encode_request(cmd, {}, out); }

std::size_t encode_express_scan(std::uint8_t working_mode, std::span<std::uint8_t> out) {
  const std::array<std::uint8_t, 5> payload{working_mode, 0, 0, 0, 0};
  return encode_request(Command::express_scan, payload, out);
}

std::size_t encode_lidar_conf(std::uint32_t type, std::optional<std::uint16_t> scan_mode, std::span<std::uint8_t> out) {
  std::array<std::uint8_t, 6> payload{static_cast<std::uint8_t>(type), static_cast<std::uint8_t>(type >> 8),
                                      static_cast<std::uint8_t>(type >> 16), static_cast<std::uint8_t>(type >> 24),
                                      0, 0};
  std::size_t n = 4;
  if (scan_mode) {
    payload[4] = static_cast<std::uint8_t>(*scan_mode);
    payload[5] = static_cast<std::uint8_t>(*scan_mode >> 8);
    n = 6;
  }
  return encode_request(Command::get_lidar_conf, std::span<const std::uint8_t>(payload.data(), n), out);
}

std::size_t encode_motor_pwm(std::uint16_t pwm, std::span<std::uint8_t> out) {
  const std::array<std::uint8_t, 2> payload{static_cast<std::uint8_t>(pwm), static_cast<std::uint8_t>(pwm >> 8)};
  return encode_request(Command::set_motor_pwm, payload, out);
}

std::optional<Descriptor> parse_descriptor(std::span<const std::uint8_t> bytes) {
  if (bytes.size() != kDescriptorBytes || bytes[0] != kAnswerSync1 || bytes[1] != kAnswerSync2) return std::nullopt;
  const std::uint32_t word = read_u32le(&bytes[2]);
  return Descriptor{word & 0x3FFFFFFFu, (word & 0x40000000u) != 0, bytes[6]};
}

std::optional<DeviceInfo> parse_device_info(std::span<const std::uint8_t> payload) {
  if (payload.size() != 20) return std::nullopt;
  DeviceInfo info;
  info.model = payload[0];
  info.firmware_version = read_u16le(&payload[1]);
  info.hardware_version = payload[3];
  for (std::size_t i = 0; i < info.serial.size(); ++i) info.serial[i] = payload[4 + i];
  return info;
}

std::optional<Health> parse_health(std::span<const std::uint8_t> payload) {
  if (payload.size() != 3 || payload[0] > 2) return std::nullopt;
  return Health{static_cast<HealthStatus>(payload[0]), read_u16le(&payload[1])};
}

std::optional<SampleRate> parse_samplerate(std::span<const std::uint8_t> payload) {
  if (payload.size() != 4) return std::nullopt;
  return SampleRate{read_u16le(&payload[0]), read_u16le(&payload[2])};
}

std::optional<AccBoardFlag> parse_acc_board_flag(std::span<const std::uint8_t> payload) {
  if (payload.size() != 4) return std::nullopt;
  return AccBoardFlag{read_u32le(payload.data())};
}

std::optional<LidarConf> parse_lidar_conf(std::span<const std::uint8_t> payload) {
  if (payload.size() < 4) return std::nullopt;
  return LidarConf{read_u32le(payload.data()), payload.subspan(4)};
}

std::optional<std::uint16_t> LidarConf::as_u16() const {
  if (payload.size() < 2) return std::nullopt;
  return read_u16le(payload.data());
}
std::optional<std::uint32_t> LidarConf::as_u32() const {
  if (payload.size() < 4) return std::nullopt;
  return read_u32le(payload.data());
}
std::optional<std::uint8_t> LidarConf::as_u8() const {
  if (payload.empty()) return std::nullopt;
  return payload[0];
}
std::optional<double> LidarConf::as_q8() const {
  const auto v = as_u32();
  if (!v) return std::nullopt;
  return static_cast<double>(*v) / 256.0;
}
std::string_view LidarConf::as_string() const {
  std::size_t n = 0;
  while (n < payload.size() && payload[n] != 0) ++n;
  return {reinterpret_cast<const char*>(payload.data()), n};
}

}  // namespace strata::drivers::rplidar
