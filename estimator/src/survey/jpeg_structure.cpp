#include "strata/estimator/survey/jpeg_structure.hpp"

namespace strata::estimator::survey {

namespace {

constexpr std::uint8_t kSoi = 0xD8, kEoi = 0xD9, kSos = 0xDA, kDht = 0xC4, kJpg = 0xC8, kDac = 0xCC;

bool is_sof(std::uint8_t m) { return m >= 0xC0 && m <= 0xCF && m != kDht && m != kJpg && m != kDac; }
bool is_rst(std::uint8_t m) { return m >= 0xD0 && m <= 0xD7; }

core::InitError corrupt(const std::string& source, const std::string& what) {
  return core::InitError{core::ErrorCode::corrupt_data, source + ": " + what};
}

}  // namespace

core::InitResult<JpegStructure> scan_jpeg_structure(std::span<const std::uint8_t> bytes, const std::string& source) {
  if (bytes.size() < 2 || bytes[0] != 0xFF || bytes[1] != kSoi)
    return core::InitError{core::ErrorCode::unsupported, source + ": not a JPEG file (it does not start with the SOI marker FF D8)"};
  JpegStructure s;
  bool have_frame = false;
  std::size_t pos = 2;
  const std::size_t n = bytes.size();
  while (pos < n) {
    if (bytes[pos] != 0xFF) return corrupt(source, "corrupt JPEG: no marker at byte " + std::to_string(pos));
    while (pos < n && bytes[pos] == 0xFF) ++pos;  // fill bytes
    if (pos >= n) break;
    const std::uint8_t marker = bytes[pos++];
    if (marker == kEoi) {
      if (!have_frame || s.scans == 0) return corrupt(source, "corrupt JPEG: end-of-image marker before any image data");
      return s;
    }
    if (marker == 0x01 || is_rst(marker)) continue;  // markers without a length
    if (marker == 0x00 || marker == kSoi) return corrupt(source, "corrupt JPEG: unexpected marker at byte " + std::to_string(pos - 1));
    if (pos + 2 > n) break;
    const std::size_t length = static_cast<std::size_t>(bytes[pos]) << 8 | bytes[pos + 1];
    if (length < 2) return corrupt(source, "corrupt JPEG: segment length " + std::to_string(length) + " at byte " + std::to_string(pos));
    if (pos + length > n) break;
    const std::uint8_t* segment = bytes.data() + pos + 2;
    if (is_sof(marker) && !have_frame) {
      if (length < 8) return corrupt(source, "corrupt JPEG: frame header too short");
      s.height_px = segment[1] << 8 | segment[2];
      s.width_px = segment[3] << 8 | segment[4];
      s.components = segment[5];
      s.progressive = marker == 0xC2 || marker == 0xC6 || marker == 0xCA || marker == 0xCE;
      if (s.width_px == 0 || s.height_px == 0 || s.components == 0)
        return corrupt(source, "corrupt JPEG: frame header gives " + std::to_string(s.width_px) + " x " +
                                   std::to_string(s.height_px) + " px, " + std::to_string(s.components) + " components");
      have_frame = true;
    }
    pos += length;
    if (marker != kSos) continue;
    if (!have_frame) return corrupt(source, "corrupt JPEG: scan data before the frame header");
    ++s.scans;
    // Entropy-coded data runs to the next marker that is neither a stuffed 0xFF00 nor a restart.
    while (pos + 1 < n && !(bytes[pos] == 0xFF && bytes[pos + 1] != 0x00 && !is_rst(bytes[pos + 1]))) ++pos;
    if (pos + 1 >= n) break;
  }
  return corrupt(source, "truncated JPEG: the file ends (" + std::to_string(n) + " bytes) before the end-of-image marker");
}

}  // namespace strata::estimator::survey
