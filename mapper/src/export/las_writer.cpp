#include "las_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace strata::mapper::exporting {

namespace {

constexpr std::size_t kHeaderSize = 375;     // LAS 1.4
constexpr std::size_t kVlrHeaderSize = 54;
constexpr std::uint8_t kPointFormat = 7;     // XYZ, RGB, GPS time, the 1.4 flags
constexpr std::size_t kPointSize = 36;
constexpr std::uint16_t kGlobalEncodingWkt = 1u << 4;  // formats 6-10 must describe their CRS in WKT
constexpr std::uint16_t kWktRecordId = 2112;

// Little-endian fields at fixed offsets (every offset below is the specification's).
template <typename T>
void put(std::vector<std::uint8_t>& buf, std::size_t at, T value) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::memcpy(buf.data() + at, &value, sizeof value);  // host is little-endian (tile.hpp asserts it)
}
void put_text(std::vector<std::uint8_t>& buf, std::size_t at, std::size_t width, const char* text) {
  std::memcpy(buf.data() + at, text, std::min(width, std::strlen(text)));  // null-padded
}

core::InitError io_error(const std::filesystem::path& path, const char* what) {
  return core::InitError{core::ErrorCode::io_error, "export " + path.string() + ": " + what + ": " + std::strerror(errno)};
}

}  // namespace

core::InitResult<std::unique_ptr<LasWriter>> LasWriter::create(const std::filesystem::path& path, const LasLayout& layout) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return io_error(path, "cannot create");
  std::unique_ptr<LasWriter> writer(new LasWriter(path, file, layout));
  std::vector<std::uint8_t> records;
  if (!layout.wkt.empty()) {
    const std::size_t length = layout.wkt.size() + 1;  // null-terminated
    records.assign(kVlrHeaderSize + length, 0);
    put_text(records, 2, 16, "LASF_Projection");
    put<std::uint16_t>(records, 18, kWktRecordId);
    put<std::uint16_t>(records, 20, static_cast<std::uint16_t>(length));
    put_text(records, 22, 32, "OGC coordinate system WKT");
    std::memcpy(records.data() + kVlrHeaderSize, layout.wkt.data(), layout.wkt.size());
  }
  writer->point_offset_ = static_cast<std::uint32_t>(kHeaderSize + records.size());
  const std::vector<std::uint8_t> head = writer->header();
  // No WKT record (a map without anchor): nothing after the header (fwrite must not see a null buffer).
  if (std::fwrite(head.data(), 1, head.size(), file) != head.size() ||
      (!records.empty() && std::fwrite(records.data(), 1, records.size(), file) != records.size()))
    return io_error(path, "cannot write");
  return writer;
}

LasWriter::LasWriter(std::filesystem::path path, std::FILE* file, const LasLayout& layout)
    : path_(std::move(path)), file_(file), layout_(layout) {
  min_.fill(std::numeric_limits<std::int32_t>::max());
  max_.fill(std::numeric_limits<std::int32_t>::min());
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
}

LasWriter::~LasWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

bool LasWriter::add(double x_m, double y_m, double z_m, const std::array<std::uint8_t, 3>& rgb) {
  const std::array<double, 3> xyz{x_m, y_m, z_m};
  std::array<std::int32_t, 3> q{};
  for (std::size_t k = 0; k < 3; ++k) {
    const double steps = std::nearbyint((xyz[k] - layout_.offset_m[k]) / layout_.scale_m);
    if (!(std::fabs(steps) <= static_cast<double>(std::numeric_limits<std::int32_t>::max()))) return false;
    q[k] = static_cast<std::int32_t>(steps);
  }
  std::array<std::uint8_t, kPointSize> record{};
  std::memcpy(record.data(), q.data(), 12);
  record[14] = 0x11;  // return 1 of 1 (the top surface)
  // Classification 0 (never classified), scan angle, user data, point source and GPS time stay 0: a DSM
  // cell is fused from many samples at different times.
  for (std::size_t b = 0; b < 3; ++b) {
    const auto c16 = static_cast<std::uint16_t>(rgb[b] * 257);  // 8 to 16 bits, 255 -> 65535
    std::memcpy(record.data() + 30 + 2 * b, &c16, 2);
  }
  if (std::fwrite(record.data(), 1, record.size(), file_) != record.size()) write_failed_ = true;
  for (std::size_t k = 0; k < 3; ++k) {
    min_[k] = std::min(min_[k], q[k]);
    max_[k] = std::max(max_[k], q[k]);
  }
  ++summary_.points;
  return true;
}

std::vector<std::uint8_t> LasWriter::header() const {
  std::vector<std::uint8_t> h(kHeaderSize, 0);
  put_text(h, 0, 4, "LASF");
  put<std::uint16_t>(h, 6, kGlobalEncodingWkt);
  h[24] = 1;  // version 1.4
  h[25] = 4;
  put_text(h, 26, 32, "OTHER");  // a DSM derived from fused samples, not one sensor's returns
  put_text(h, 58, 32, "strata export");
  put<std::uint16_t>(h, 90, layout_.creation_day_of_year);
  put<std::uint16_t>(h, 92, layout_.creation_year);
  put<std::uint16_t>(h, 94, static_cast<std::uint16_t>(kHeaderSize));
  put<std::uint32_t>(h, 96, point_offset_);
  put<std::uint32_t>(h, 100, layout_.wkt.empty() ? 0u : 1u);
  h[104] = kPointFormat;
  put<std::uint16_t>(h, 105, static_cast<std::uint16_t>(kPointSize));
  // The legacy point counts (107, 111) must be 0 for formats 6-10.
  for (std::size_t k = 0; k < 3; ++k) {
    put<double>(h, 131 + 8 * k, layout_.scale_m);
    put<double>(h, 155 + 8 * k, layout_.offset_m[k]);
    put<double>(h, 179 + 16 * k, summary_.max_m[k]);  // max x, min x, max y, min y, max z, min z
    put<double>(h, 187 + 16 * k, summary_.min_m[k]);
  }
  put<std::uint64_t>(h, 247, summary_.points);
  put<std::uint64_t>(h, 255, summary_.points);  // every point is a first return
  return h;
}

core::InitResult<LasSummary> LasWriter::finish() {
  if (summary_.points > 0) {
    for (std::size_t k = 0; k < 3; ++k) {
      summary_.min_m[k] = layout_.offset_m[k] + min_[k] * layout_.scale_m;
      summary_.max_m[k] = layout_.offset_m[k] + max_[k] * layout_.scale_m;
    }
  }
  const std::vector<std::uint8_t> head = header();
  const bool ok = !write_failed_ && std::fflush(file_) == 0 && std::fseek(file_, 0, SEEK_SET) == 0 &&
                  std::fwrite(head.data(), 1, head.size(), file_) == head.size();
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) return io_error(path_, "cannot write");
  return summary_;
}

}  // namespace strata::mapper::exporting
