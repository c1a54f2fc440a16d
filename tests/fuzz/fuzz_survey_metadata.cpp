// Any bytes as a survey image's file: the JPEG marker walk and exiv2's EXIF and XMP parsing behind
// survey_frame_from_bytes give a frame or a "<file>: ..." error, never a crash or an exception; a
// frame always has a plausible position, a positive size and finite numbers.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "strata/estimator/survey/image_folder.hpp"

namespace sv = strata::estimator::survey;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto frame = sv::survey_frame_from_bytes(std::span(data, size), "fuzz.jpg");
  if (!frame.ok()) {
    if (frame.error().message.rfind("fuzz.jpg: ", 0) != 0) __builtin_trap();
    return 0;
  }
  const sv::SurveyFrame& f = frame.value();
  if (!f.gps.valid || !(std::fabs(f.gps.latitude_deg) <= 90.0) || !(std::fabs(f.gps.longitude_deg) <= 180.0) ||
      !std::isfinite(f.gps.altitude_m))
    __builtin_trap();
  if (f.camera.width_px <= 0 || f.camera.height_px <= 0 || !std::isfinite(f.camera.focal_px) || f.camera.focal_px < 0.0)
    __builtin_trap();
  if (!std::isfinite(f.attitude.roll_deg) || !std::isfinite(f.attitude.pitch_deg) || !std::isfinite(f.attitude.yaw_deg))
    __builtin_trap();
  return 0;
}
