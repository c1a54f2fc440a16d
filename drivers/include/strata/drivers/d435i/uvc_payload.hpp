#pragma once
// UVC payload header (UVC 1.5 §2.4.3.3) as the D435i sends it on its bulk depth endpoint:
//   byte 0 bHeaderLength, byte 1 bmHeaderInfo (bit0 FID, bit1 EOF, bit2 PTS, bit3 SCR, bit4 RES,
//   bit5 STI, bit6 ERR, bit7 EOH), then PTS (u32, if bit2), then SCR (6 bytes: u32 STC + u16 SOF, if
//   bit3), then vendor metadata (Intel md_* structs) up to bHeaderLength. Not decoded here: the
//   metadata bytes are exposed as a span.
#include <cstdint>
#include <span>

#include "strata/core/status.hpp"

namespace strata::drivers::d435i {

inline constexpr std::uint8_t kUvcFid = 0x01;
inline constexpr std::uint8_t kUvcEof = 0x02;
inline constexpr std::uint8_t kUvcPts = 0x04;
inline constexpr std::uint8_t kUvcScr = 0x08;
inline constexpr std::uint8_t kUvcStill = 0x20;
inline constexpr std::uint8_t kUvcError = 0x40;
inline constexpr std::uint8_t kUvcEoh = 0x80;

struct UvcPayloadHeader {
  std::uint8_t length = 0;  // bHeaderLength (payload data starts here)
  std::uint8_t info = 0;    // bmHeaderInfo
  bool fid = false, eof = false, has_pts = false, has_scr = false, still = false, error = false;
  std::uint32_t pts = 0;       // presentation time stamp, device clock (µs on the D435i)
  std::uint32_t scr_stc = 0;   // source clock: STC
  std::uint16_t scr_sof = 0;   // source clock: 11-bit USB SOF counter
  std::span<const std::uint8_t> metadata;  // header bytes after the standard fields
};

// corrupt_data when the payload is shorter than 2 bytes, bHeaderLength < 2, bHeaderLength exceeds the
// payload, or is too short for the PTS/SCR fields that bmHeaderInfo announces. The error bit does not
// fail parsing (the header is valid; the caller drops the frame).
core::Result<UvcPayloadHeader> parse_uvc_header(std::span<const std::uint8_t> payload);

}  // namespace strata::drivers::d435i
