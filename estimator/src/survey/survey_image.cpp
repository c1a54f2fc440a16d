// One frame's pixels, decoded by OpenCV after the marker walk has checked the file is complete
// (OpenCV returns a partly grey image for a truncated JPEG rather than failing).
#include <cmath>
#include <cstring>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "frame_metadata.hpp"
#include "strata/estimator/survey/jpeg_structure.hpp"

namespace strata::estimator::survey {

namespace {

Image8 to_image8(const cv::Mat& m) {
  Image8 image;
  image.width = m.cols;
  image.height = m.rows;
  image.channels = m.channels();
  const std::size_t row_bytes = static_cast<std::size_t>(m.cols) * static_cast<std::size_t>(m.channels());
  image.pixels.resize(row_bytes * static_cast<std::size_t>(m.rows));
  for (int y = 0; y < m.rows; ++y) std::memcpy(image.pixels.data() + row_bytes * static_cast<std::size_t>(y), m.ptr(y), row_bytes);
  return image;
}

core::InitError error(const SurveyFrame& frame, const std::string& what, core::ErrorCode code = core::ErrorCode::corrupt_data) {
  return core::InitError{code, frame.image_path.string() + ": " + what};
}

}  // namespace

namespace {

// exact_width: resample to exactly max_width_px wide (INTER_AREA); otherwise the integer reduction.
core::InitResult<SurveyImage> load(const SurveyFrame& frame, int max_width_px, bool exact_width) {
  const auto bytes = detail::read_file_bytes(frame.image_path);
  if (!bytes.ok()) return core::InitError{core::ErrorCode::io_error, bytes.error().message};
  const auto structure = scan_jpeg_structure(bytes.value(), frame.image_path.string());
  if (!structure.ok()) return structure.error();
  const JpegStructure& jpeg = structure.value();
  if (jpeg.width_px != frame.camera.width_px || jpeg.height_px != frame.camera.height_px)
    return error(frame, "the file is now " + std::to_string(jpeg.width_px) + " x " + std::to_string(jpeg.height_px) +
                            " px, the frame was read as " + std::to_string(frame.camera.width_px) + " x " +
                            std::to_string(frame.camera.height_px) + " px");
  SurveyImage out;
  try {
    const cv::Mat buffer(1, static_cast<int>(bytes.value().size()), CV_8UC1, const_cast<std::uint8_t*>(bytes.value().data()));
    cv::Mat bgr = cv::imdecode(buffer, cv::IMREAD_COLOR | cv::IMREAD_IGNORE_ORIENTATION);
    if (bgr.empty()) return error(frame, "the JPEG does not decode");
    if (bgr.cols != jpeg.width_px || bgr.rows != jpeg.height_px)
      return error(frame, "decoded to " + std::to_string(bgr.cols) + " x " + std::to_string(bgr.rows) + " px, its header says " +
                              std::to_string(jpeg.width_px) + " x " + std::to_string(jpeg.height_px));
    const int k = max_width_px > 0 ? (bgr.cols + max_width_px - 1) / max_width_px : 1;
    out.scale = 1.0;
    if (exact_width && max_width_px > 0 && bgr.cols != max_width_px) {
      const int h = static_cast<int>(std::lround(static_cast<double>(bgr.rows) * max_width_px / bgr.cols));
      if (h < 1) return error(frame, "cannot be resampled to " + std::to_string(max_width_px) + " px wide", core::ErrorCode::invalid_argument);
      cv::Mat resampled;
      cv::resize(bgr, resampled, cv::Size(max_width_px, h), 0.0, 0.0, cv::INTER_AREA);
      out.scale = static_cast<double>(max_width_px) / bgr.cols;
      bgr = resampled;
    } else if (k > 1) {
      const int w = bgr.cols / k, h = bgr.rows / k;
      if (w < 1 || h < 1) return error(frame, "cannot be reduced to " + std::to_string(max_width_px) + " px wide", core::ErrorCode::invalid_argument);
      cv::Mat reduced;
      // INTER_AREA at an exact integer ratio is the mean of each k × k block.
      cv::resize(bgr(cv::Rect(0, 0, w * k, h * k)), reduced, cv::Size(w, h), 0.0, 0.0, cv::INTER_AREA);
      bgr = reduced;
    }
    cv::Mat rgb, grey;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    out.rgb = to_image8(rgb);
    out.grey = to_image8(grey);
    if (exact_width) {
      out.downscale = 0;
    } else {
      out.downscale = k;
      out.scale = 1.0 / k;
    }
  } catch (const cv::Exception& e) {
    return error(frame, std::string("OpenCV: ") + e.what());
  } catch (const std::exception& e) {
    return error(frame, e.what());
  }
  out.camera = frame.camera;
  out.camera.width_px = out.rgb.width;
  out.camera.height_px = out.rgb.height;
  out.camera.focal_px = frame.camera.focal_px * out.scale;
  return out;
}

}  // namespace

core::InitResult<SurveyImage> load_survey_image(const SurveyFrame& frame, int max_width_px) {
  return load(frame, max_width_px, false);
}

core::InitResult<SurveyImage> load_survey_image_at_width(const SurveyFrame& frame, int width_px) {
  if (width_px <= 0) return error(frame, "a width in pixels is needed", core::ErrorCode::invalid_argument);
  return load(frame, width_px, true);
}

}  // namespace strata::estimator::survey
