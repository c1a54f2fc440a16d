#include "strata/drivers/d435i/uvc_payload.hpp"

namespace strata::drivers::d435i {

namespace {
std::uint32_t rd32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
}  // namespace

core::Result<UvcPayloadHeader> parse_uvc_header(std::span<const std::uint8_t> p) {
  if (p.size() < 2) return core::Status{core::ErrorCode::corrupt_data, "UVC payload shorter than its header"};
  UvcPayloadHeader h;
  h.length = p[0];
  h.info = p[1];
  if (h.length < 2) return core::Status{core::ErrorCode::corrupt_data, "UVC bHeaderLength < 2"};
  if (h.length > p.size()) return core::Status{core::ErrorCode::corrupt_data, "UVC header longer than payload"};
  h.fid = (h.info & kUvcFid) != 0;
  h.eof = (h.info & kUvcEof) != 0;
  h.has_pts = (h.info & kUvcPts) != 0;
  h.has_scr = (h.info & kUvcScr) != 0;
  h.still = (h.info & kUvcStill) != 0;
  h.error = (h.info & kUvcError) != 0;
  std::size_t off = 2;
  const std::size_t need = off + (h.has_pts ? 4u : 0u) + (h.has_scr ? 6u : 0u);
  if (need > h.length) return core::Status{core::ErrorCode::corrupt_data, "UVC header too short for PTS/SCR"};
  if (h.has_pts) {
    h.pts = rd32(&p[off]);
    off += 4;
  }
  if (h.has_scr) {
    h.scr_stc = rd32(&p[off]);
    h.scr_sof = static_cast<std::uint16_t>((p[off + 4] | (p[off + 5] << 8)) & 0x7FF);
    off += 6;
  }
  h.metadata = p.subspan(off, h.length - off);
  return h;
}

}  // namespace strata::drivers::d435i
