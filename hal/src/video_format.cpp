#include "strata/hal/video_source.hpp"

namespace strata::hal {

std::size_t VideoFormat::frame_bytes() const {
  std::size_t bytes_per_pixel = 2;  // YUYV, Z16
  if (pixel_format == fourcc('G', 'R', 'E', 'Y')) bytes_per_pixel = 1;
  if (pixel_format == fourcc('R', 'G', 'B', '3')) bytes_per_pixel = 3;
  return static_cast<std::size_t>(width) * height * bytes_per_pixel;
}

}  // namespace strata::hal
