// The JPEG marker walk on hand-made marker sequences: the frame size, a complete file, and the
// truncated, malformed and non-JPEG inputs it must name.
#include <gtest/gtest.h>

#include <vector>

#include "strata/estimator/survey/jpeg_structure.hpp"

namespace strata::estimator::survey {
namespace {

using Bytes = std::vector<std::uint8_t>;

void append(Bytes& b, std::initializer_list<int> values) {
  for (const int v : values) b.push_back(static_cast<std::uint8_t>(v));
}

// SOI, an APP1 holding an embedded thumbnail's own SOI..EOI (which must not count as the end),
// SOF0 of width x height with 3 components, SOS, entropy data with a stuffed FF00 and a restart
// marker, and EOI unless `truncate`.
Bytes synthetic_jpeg(int width, int height, bool with_eoi = true) {
  Bytes b;
  append(b, {0xFF, 0xD8});
  append(b, {0xFF, 0xE1, 0x00, 0x0A, 'E', 'x', 0xFF, 0xD8, 0xFF, 0xD9, 0x00, 0x00});
  append(b, {0xFF, 0xC0, 0x00, 0x11, 8, height >> 8, height & 0xFF, width >> 8, width & 0xFF, 3,
             1, 0x22, 0, 2, 0x11, 1, 3, 0x11, 1});
  append(b, {0xFF, 0xDA, 0x00, 0x0C, 3, 1, 0x00, 2, 0x11, 3, 0x11, 0, 63, 0});
  append(b, {0x12, 0x34, 0xFF, 0x00, 0x56, 0xFF, 0xD0, 0x78, 0x9A});
  if (with_eoi) append(b, {0xFF, 0xD9});
  return b;
}

TEST(JpegStructure, FrameSizeAndCompleteFile) {
  const auto s = scan_jpeg_structure(synthetic_jpeg(1800, 1350), "a.jpg");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s.value().width_px, 1800);
  EXPECT_EQ(s.value().height_px, 1350);
  EXPECT_EQ(s.value().components, 3);
  EXPECT_EQ(s.value().scans, 1);
  EXPECT_FALSE(s.value().progressive);
}

TEST(JpegStructure, TruncatedFileIsNamed) {
  const Bytes full = synthetic_jpeg(64, 48);
  // Every proper prefix is truncated, however it is cut: in a segment, its length or the scan data.
  for (std::size_t n = 2; n < full.size(); ++n) {
    const auto s = scan_jpeg_structure(std::span(full.data(), n), "cut.jpg");
    ASSERT_FALSE(s.ok()) << n;
    EXPECT_EQ(s.error().code, core::ErrorCode::corrupt_data) << n;
    EXPECT_EQ(s.error().message.rfind("cut.jpg: ", 0), 0U) << s.error().message;
  }
  const auto s = scan_jpeg_structure(synthetic_jpeg(64, 48, false), "cut.jpg");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("truncated JPEG"), std::string::npos) << s.error().message;
}

TEST(JpegStructure, NotAJpeg) {
  const Bytes png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  const auto s = scan_jpeg_structure(png, "x.png");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, core::ErrorCode::unsupported);
  EXPECT_EQ(s.error().message, "x.png: not a JPEG file (it does not start with the SOI marker FF D8)");
  EXPECT_FALSE(scan_jpeg_structure({}, "empty.jpg").ok());
}

TEST(JpegStructure, MalformedStructure) {
  Bytes no_frame;
  append(no_frame, {0xFF, 0xD8, 0xFF, 0xD9});
  EXPECT_NE(scan_jpeg_structure(no_frame, "e.jpg").error().message.find("before any image data"), std::string::npos);
  Bytes zero_size = synthetic_jpeg(0, 48);
  EXPECT_NE(scan_jpeg_structure(zero_size, "z.jpg").error().message.find("0 x 48 px"), std::string::npos);
  Bytes bad_length;
  append(bad_length, {0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x01, 0xFF, 0xD9});
  EXPECT_NE(scan_jpeg_structure(bad_length, "l.jpg").error().message.find("segment length 1"), std::string::npos);
  Bytes garbage;
  append(garbage, {0xFF, 0xD8, 0x12, 0x34});
  EXPECT_NE(scan_jpeg_structure(garbage, "g.jpg").error().message.find("no marker at byte 2"), std::string::npos);
}

}  // namespace
}  // namespace strata::estimator::survey
