#pragma once
// A JPEG's marker structure, walked without decoding: the real pixel size from the frame header
// (SOFn; EXIF's PixelXDimension and the makernotes' sizes are often stale after a resize or crop), and
// whether the file ends with the end-of-image marker after its scans. Decoders such as OpenCV's
// return a partly grey image for a truncated file without failing, so this is what catches it.
#include <cstdint>
#include <span>
#include <string>

#include "strata/core/status.hpp"

namespace strata::estimator::survey {

struct JpegStructure {
  int width_px = 0;
  int height_px = 0;
  int components = 0;      // 1 grey, 3 YCbCr, 4 CMYK
  bool progressive = false;
  int scans = 0;           // SOS segments before EOI
};

// Errors start with "<source>: ". ErrorCode::unsupported when the bytes are not a JPEG at all (no
// SOI marker), ErrorCode::corrupt_data for a JPEG that is truncated or malformed.
core::InitResult<JpegStructure> scan_jpeg_structure(std::span<const std::uint8_t> bytes, const std::string& source);

}  // namespace strata::estimator::survey
