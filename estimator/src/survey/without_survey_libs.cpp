// The build without OpenCV or exiv2 (the aarch64 cross build): the survey types and the tag and
// JPEG-structure parsers are there, reading a folder of images is not.
#include "strata/estimator/survey/image_folder.hpp"

namespace strata::estimator::survey {

namespace {
constexpr const char* kMissing = "this build has no survey pipeline (needs OpenCV and exiv2)";
}

bool survey_input_available() { return false; }

FrameResult<SurveyFrame> survey_frame_from_bytes(std::span<const std::uint8_t>, const std::filesystem::path& path) {
  return FrameError{FrameProblem::unreadable_file, path.string() + ": " + kMissing};
}

FrameResult<SurveyFrame> read_survey_frame(const std::filesystem::path& path) { return survey_frame_from_bytes({}, path); }

core::InitResult<ImageFolder> scan_image_folder(const std::filesystem::path& dir) {
  return core::InitError{core::ErrorCode::unsupported, dir.string() + ": " + kMissing};
}

core::InitResult<SurveyImage> load_survey_image(const SurveyFrame& frame, int) {
  return core::InitError{core::ErrorCode::unsupported, frame.image_path.string() + ": " + kMissing};
}

core::InitResult<SurveyImage> load_survey_image_at_width(const SurveyFrame& frame, int) {
  return core::InitError{core::ErrorCode::unsupported, frame.image_path.string() + ": " + kMissing};
}

}  // namespace strata::estimator::survey
