// The build without OpenCV (the aarch64 cross build): no JPEG encoder.
#include "survey_jpeg.hpp"

namespace strata::apps {

core::InitStatus write_jpeg(const estimator::survey::Image8&, const std::filesystem::path& path, int) {
  return core::InitError{core::ErrorCode::unsupported, path.string() + ": this build cannot encode JPEG (needs OpenCV)"};
}

}  // namespace strata::apps
