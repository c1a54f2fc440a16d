#pragma once
// A frame's pixels as a JPEG file (the survey mesh's view textures). OpenCV encodes it where the
// build has the survey input; elsewhere the call says it cannot.
#include <filesystem>

#include "strata/core/status.hpp"
#include "strata/estimator/survey/posed_view.hpp"

namespace strata::apps {

// image: one (grey) or three (R G B) channels; quality 0..100.
core::InitStatus write_jpeg(const estimator::survey::Image8& image, const std::filesystem::path& path, int quality = 90);

}  // namespace strata::apps
