#include "survey_jpeg.hpp"

#include <fstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace strata::apps {

core::InitStatus write_jpeg(const estimator::survey::Image8& image, const std::filesystem::path& path, int quality) {
  if (image.empty() || (image.channels != 1 && image.channels != 3)) {
    return core::InitError{core::ErrorCode::invalid_argument, path.string() + ": no image to encode"};
  }
  // OpenCV reads the pixels in place; they are not written.
  const cv::Mat pixels(image.height, image.width, image.channels == 3 ? CV_8UC3 : CV_8UC1,
                       const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat bgr;
  if (image.channels == 3) cv::cvtColor(pixels, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> jpeg;
  if (!cv::imencode(".jpg", image.channels == 3 ? bgr : pixels, jpeg, {cv::IMWRITE_JPEG_QUALITY, quality})) {
    return core::InitError{core::ErrorCode::io_error, path.string() + ": OpenCV could not encode the JPEG"};
  }
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(jpeg.data()), static_cast<std::streamsize>(jpeg.size()));
  out.close();
  if (!out) return core::InitError{core::ErrorCode::io_error, path.string() + ": cannot write"};
  return core::Ok{};
}

}  // namespace strata::apps
