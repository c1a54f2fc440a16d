#include "strata/estimator/stereo/stereo_frontend.hpp"

namespace strata::estimator::stereo {

const char* to_string(FeatureKind kind) {
  switch (kind) {
    case FeatureKind::sift: return "sift";
    case FeatureKind::orb: return "orb";
    case FeatureKind::akaze: return "akaze";
  }
  return "?";
}

bool parse_feature_kind(std::string_view text, FeatureKind& out) {
  for (const FeatureKind k : {FeatureKind::sift, FeatureKind::orb, FeatureKind::akaze}) {
    if (text == to_string(k)) {
      out = k;
      return true;
    }
  }
  return false;
}

}  // namespace strata::estimator::stereo
