#pragma once
// How the taps pack the fields of a call that do not fit IoEvent's tag and byte spans, and how
// replay unpacks them; one place so the two cannot drift apart.
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>

#include "strata/core/mcap/byte_io.hpp"
#include "strata/hal/can_bus.hpp"
#include "strata/hal/usb_device.hpp"
#include "strata/hal/video_source.hpp"

namespace strata::hal::io_log::encoding {

// CAN: the id with its flags in the top bits.
constexpr std::uint32_t kCanExtendedBit = 1u << 31;
constexpr std::uint32_t kCanRemoteBit = 1u << 30;
inline std::uint32_t can_tag(const CanFrame& f) {
  return f.id | (f.extended ? kCanExtendedBit : 0u) | (f.remote ? kCanRemoteBit : 0u);
}
inline void can_from_tag(std::uint32_t tag, CanFrame& f) {
  f.id = tag & ~(kCanExtendedBit | kCanRemoteBit);
  f.extended = (tag & kCanExtendedBit) != 0;
  f.remote = (tag & kCanRemoteBit) != 0;
}

// USB control: the SETUP packet (wLength = the data stage's size) before an OUT data stage.
constexpr std::size_t kSetupBytes = 8;
inline std::array<std::uint8_t, kSetupBytes> setup_bytes(const UsbSetup& s, std::size_t length) {
  std::array<std::uint8_t, kSetupBytes> out{};
  core::mcap::LeWriter w(out);
  w.u8(s.request_type);
  w.u8(s.request);
  w.u16(s.value);
  w.u16(s.index);
  w.u16(static_cast<std::uint16_t>(length));
  return out;
}

// Video: the frame's metadata; the pixels are the response.
constexpr std::size_t kFrameInfoBytes = 32;
inline std::array<std::uint8_t, kFrameInfoBytes> frame_info(const VideoFrame& f) {
  std::array<std::uint8_t, kFrameInfoBytes> out{};
  core::mcap::LeWriter w(out);
  w.u64(static_cast<std::uint64_t>(f.capture_time.ns));
  w.u64(f.sequence);
  w.u32(f.format.width);
  w.u32(f.format.height);
  w.u32(f.format.pixel_format);
  w.u32(f.format.fps);
  return out;
}
inline bool read_frame_info(std::span<const std::uint8_t> in, VideoFrame& f) {
  core::mcap::LeReader r(in);
  std::uint64_t capture_ns = 0;
  const bool ok = r.u64(capture_ns) && r.u64(f.sequence) && r.u32(f.format.width) && r.u32(f.format.height) &&
                  r.u32(f.format.pixel_format) && r.u32(f.format.fps);
  f.capture_time = core::Timestamp{static_cast<std::int64_t>(capture_ns)};
  return ok;
}

// CAN filters: id, mask, extended, 9 bytes each, the first kMaxLoggedFilters of them.
constexpr std::size_t kFilterBytes = 9;
constexpr std::size_t kMaxLoggedFilters = 32;
using PackedFilters = std::array<std::uint8_t, kFilterBytes * kMaxLoggedFilters>;
inline std::span<const std::uint8_t> pack_filters(std::span<const CanFilter> filters, PackedFilters& out) {
  core::mcap::LeWriter w(out);
  const std::size_t n = std::min(filters.size(), kMaxLoggedFilters);
  for (std::size_t i = 0; i < n; ++i) {
    w.u32(filters[i].id);
    w.u32(filters[i].mask);
    w.u8(filters[i].extended ? 1 : 0);
  }
  return std::span<const std::uint8_t>(out.data(), w.size());
}

}  // namespace strata::hal::io_log::encoding
