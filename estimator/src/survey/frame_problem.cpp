#include "strata/estimator/survey/image_folder.hpp"

namespace strata::estimator::survey {

const char* to_string(FrameProblem problem) {
  switch (problem) {
    case FrameProblem::unreadable_file: return "unreadable file";
    case FrameProblem::not_a_jpeg: return "not a JPEG";
    case FrameProblem::corrupt_jpeg: return "corrupt JPEG";
    case FrameProblem::bad_metadata: return "unreadable metadata";
    case FrameProblem::no_gps: return "no GPS";
    case FrameProblem::no_capture_time: return "no capture time";
    case FrameProblem::duplicate: return "duplicate";
  }
  return "unknown";
}

}  // namespace strata::estimator::survey
