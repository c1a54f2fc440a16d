// The build without OpenCV or exiv2 (the aarch64 cross build): the frames and the truth file can be
// planned, not encoded and tagged.
#include "strata/apps/sim_survey_images.hpp"

namespace strata::apps {

bool sim_survey_images_available() { return false; }

core::InitResult<SimSurveyImagesSummary> write_sim_survey_images(const SimScenario&, const SimSurveyImagesOptions& options,
                                                                 std::FILE*) {
  return core::InitError{core::ErrorCode::unsupported,
                         options.out_dir.string() + ": this build cannot write images (needs OpenCV and exiv2)"};
}

}  // namespace strata::apps
