#include "strata/estimator/survey/incremental_reconstruction.hpp"

namespace strata::estimator::survey {

const char* to_string(GeoreferenceMode mode) {
  switch (mode) {
    case GeoreferenceMode::refined: return "refined";
    case GeoreferenceMode::fixed: return "fixed";
  }
  return "?";
}

bool parse_georeference_mode(const std::string& text, GeoreferenceMode& out) {
  for (const GeoreferenceMode m : {GeoreferenceMode::refined, GeoreferenceMode::fixed}) {
    if (text == to_string(m)) {
      out = m;
      return true;
    }
  }
  return false;
}

const char* to_string(FramePlacement placement) {
  switch (placement) {
    case FramePlacement::placed_pnp: return "placed_pnp";
    case FramePlacement::placed_relative: return "placed_relative";
    case FramePlacement::first_frame: return "first_frame";
    case FramePlacement::no_features: return "no_features";
    case FramePlacement::no_match: return "no_match";
    case FramePlacement::pose_failed: return "pose_failed";
    case FramePlacement::capacity: return "capacity";
  }
  return "?";
}

}  // namespace strata::estimator::survey
