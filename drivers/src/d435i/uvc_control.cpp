#include "strata/drivers/d435i/uvc_control.hpp"

#include <array>
#include <cstring>

namespace strata::drivers::d435i {

namespace {
std::uint16_t rd16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t rd32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
void wr16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void wr32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
}  // namespace

void encode_stream_control(const StreamControl& c, std::span<std::uint8_t, kStreamControlBytes> o) {
  std::uint8_t* p = o.data();
  wr16(p + 0, c.hint);
  p[2] = c.format_index;
  p[3] = c.frame_index;
  wr32(p + 4, c.frame_interval_100ns);
  wr16(p + 8, c.key_frame_rate);
  wr16(p + 10, c.p_frame_rate);
  wr16(p + 12, c.comp_quality);
  wr16(p + 14, c.comp_window_size);
  wr16(p + 16, c.delay);
  wr32(p + 18, c.max_video_frame_size);
  wr32(p + 22, c.max_payload_transfer_size);
  wr32(p + 26, c.clock_frequency);
  p[30] = c.framing_info;
  p[31] = c.preferred_version;
  p[32] = c.min_version;
  p[33] = c.max_version;
}

core::Result<StreamControl> parse_stream_control(std::span<const std::uint8_t> b) {
  if (b.size() < 26) return core::Status{core::ErrorCode::corrupt_data, "UVC stream control < 26 bytes"};
  const std::uint8_t* p = b.data();
  StreamControl c;
  c.hint = rd16(p);
  c.format_index = p[2];
  c.frame_index = p[3];
  c.frame_interval_100ns = rd32(p + 4);
  c.key_frame_rate = rd16(p + 8);
  c.p_frame_rate = rd16(p + 10);
  c.comp_quality = rd16(p + 12);
  c.comp_window_size = rd16(p + 14);
  c.delay = rd16(p + 16);
  c.max_video_frame_size = rd32(p + 18);
  c.max_payload_transfer_size = rd32(p + 22);
  if (b.size() >= kStreamControlBytes) {
    c.clock_frequency = rd32(p + 26);
    c.framing_info = p[30];
    c.preferred_version = p[31];
    c.min_version = p[32];
    c.max_version = p[33];
  }
  return c;
}

namespace {
core::Result<StreamControl> set_get(hal::UsbDevice& dev, int intf, std::uint8_t selector, const StreamControl& c) {
  std::array<std::uint8_t, kStreamControlBytes> buf{};
  encode_stream_control(c, buf);
  hal::UsbSetup set{kClassOut, kUvcSetCur, static_cast<std::uint16_t>(selector << 8), static_cast<std::uint16_t>(intf)};
  const auto w = dev.control_transfer(set, buf, core::Duration::seconds(1));
  if (!w.ok()) return w.error();
  buf.fill(0);
  hal::UsbSetup get{kClassIn, kUvcGetCur, static_cast<std::uint16_t>(selector << 8), static_cast<std::uint16_t>(intf)};
  const auto r = dev.control_transfer(get, buf, core::Duration::seconds(1));
  if (!r.ok()) return r.error();
  return parse_stream_control(std::span<const std::uint8_t>(buf.data(), r.value()));
}
}  // namespace

core::Result<StreamControl> probe_and_commit(hal::UsbDevice& dev, int intf, const StreamControl& want,
                                             std::size_t expected_frame_bytes) {
  const auto probed = set_get(dev, intf, kVsProbe, want);
  if (!probed.ok()) return probed.error();
  if (probed.value().frame_interval_100ns != want.frame_interval_100ns ||
      probed.value().format_index != want.format_index || probed.value().frame_index != want.frame_index) {
    return core::Status{core::ErrorCode::config_error, "UVC probe: device changed the requested format"};
  }
  if (probed.value().max_video_frame_size != expected_frame_bytes) {
    return core::Status{core::ErrorCode::config_error, "UVC probe: dwMaxVideoFrameSize is not W*H*2"};
  }
  return set_get(dev, intf, kVsCommit, probed.value());
}

core::Result<std::size_t> build_hwm_command(const HwmCommand& cmd, std::span<std::uint8_t, kHwmBufferBytes> out) {
  if (cmd.data.size() > kHwmMaxData) return core::Status{core::ErrorCode::invalid_argument, "HWM data > 1000 bytes"};
  std::memset(out.data(), 0, out.size());
  const std::size_t total = kHwmHeaderBytes + cmd.data.size();
  wr16(&out[0], static_cast<std::uint16_t>(total - 4));
  wr16(&out[2], kHwmMagic);
  wr32(&out[4], cmd.opcode);
  for (int i = 0; i < 4; ++i) wr32(&out[8 + 4 * static_cast<std::size_t>(i)], cmd.param[i]);
  if (!cmd.data.empty()) std::memcpy(&out[kHwmHeaderBytes], cmd.data.data(), cmd.data.size());
  return total;
}

core::Result<std::span<const std::uint8_t>> parse_hwm_response(std::uint32_t opcode, std::span<const std::uint8_t> a) {
  if (a.size() < 4) return core::Status{core::ErrorCode::corrupt_data, "HWM answer < 4 bytes"};
  const auto echo = static_cast<std::int32_t>(rd32(a.data()));
  if (echo < 0) return core::Status{core::ErrorCode::io_error, "HWM command failed on the device", echo};
  if (static_cast<std::uint32_t>(echo) != opcode) {
    return core::Status{core::ErrorCode::corrupt_data, "HWM answer echoes another opcode"};
  }
  return a.subspan(4);
}

core::Result<std::span<const std::uint8_t>> execute_hwm(hal::UsbDevice& dev, int intf, const HwmCommand& cmd,
                                                         std::span<std::uint8_t, kHwmBufferBytes> answer, WaitFn wait,
                                                         void* wait_ctx) {
  std::array<std::uint8_t, kHwmBufferBytes> buf;
  const auto n = build_hwm_command(cmd, buf);
  if (!n.ok()) return n.error();
  const auto value = static_cast<std::uint16_t>(kXuHwMonitor << 8);
  const auto index = static_cast<std::uint16_t>((kDepthXuUnit << 8) | intf);
  const auto w = dev.control_transfer(hal::UsbSetup{kClassOut, kUvcSetCur, value, index}, buf, core::Duration::seconds(1));
  if (!w.ok()) return w.error();
  if (wait != nullptr) wait(wait_ctx, 20);
  const auto r = dev.control_transfer(hal::UsbSetup{kClassIn, kUvcGetCur, value, index}, answer, core::Duration::seconds(1));
  if (!r.ok()) return r.error();
  return parse_hwm_response(cmd.opcode, std::span<const std::uint8_t>(answer.data(), r.value()));
}

core::Result<std::uint32_t> read_depth_units_um(hal::UsbDevice& dev, int intf, WaitFn wait, void* wait_ctx) {
  HwmCommand cmd;
  cmd.opcode = static_cast<std::uint32_t>(HwmOpcode::get_adv);
  cmd.param[0] = kAdvDepthTableControl;
  cmd.param[1] = 0;
  std::array<std::uint8_t, kHwmBufferBytes> answer;
  const auto r = execute_hwm(dev, intf, cmd, answer, wait, wait_ctx);
  if (!r.ok()) return r.error();
  if (r.value().size() < 20) return core::Status{core::ErrorCode::corrupt_data, "depth table answer < 20 bytes"};
  const std::uint32_t units = rd32(r.value().data());
  if (units == 0) return core::Status{core::ErrorCode::corrupt_data, "depth units of 0"};
  return units;
}

core::Result<GvdInfo> parse_gvd(std::span<const std::uint8_t> g) {
  if (g.size() < 179) return core::Status{core::ErrorCode::corrupt_data, "GVD answer < 179 bytes"};
  GvdInfo info;
  std::memcpy(info.fw_version, &g[12], 4);
  info.imu_acc_chip_id = g[124];
  info.imu_present = g[178] != 0;
  return info;
}

}  // namespace strata::drivers::d435i
