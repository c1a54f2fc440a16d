#include "strata/hal/linux/v4l2_frame_copy.hpp"

#include <algorithm>
#include <cstring>

namespace strata::hal::linux_backend {

std::size_t copy_packed_frame(std::span<const std::byte> source, std::size_t bytes_per_line, const VideoFormat& format,
                              std::span<std::byte> destination) {
  const std::size_t frame_bytes = std::min(format.frame_bytes(), destination.size());
  const std::size_t row_bytes = format.height == 0 ? 0 : format.frame_bytes() / format.height;
  if (row_bytes == 0 || bytes_per_line <= row_bytes) {
    // No padding: one copy.
    const std::size_t n = std::min(source.size(), frame_bytes);
    std::memcpy(destination.data(), source.data(), n);
    return n;
  }
  std::size_t rows = std::min<std::size_t>(format.height, frame_bytes / row_bytes);
  // A short last row still counts when its pixels are there (padding may be cut off).
  const std::size_t rows_in_source = source.size() < row_bytes ? 0 : (source.size() - row_bytes) / bytes_per_line + 1;
  rows = std::min(rows, rows_in_source);
  for (std::size_t r = 0; r < rows; ++r) {
    std::memcpy(destination.data() + r * row_bytes, source.data() + r * bytes_per_line, row_bytes);
  }
  return rows * row_bytes;
}

}  // namespace strata::hal::linux_backend
