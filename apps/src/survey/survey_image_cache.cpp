#include "survey_image_cache.hpp"

#include <algorithm>

namespace strata::apps {

const estimator::survey::SurveyImage* SurveyImageCache::get(std::size_t index, std::string& error) {
  const auto it = images_.find(index);
  if (it != images_.end()) {
    it->second.last_use = ++uses_;
    return &it->second.image;
  }
  auto loaded = estimator::survey::load_survey_image_at_width(frames_[index], width_px_);
  if (!loaded.ok()) {
    error = loaded.error().message;
    return nullptr;
  }
  if (images_.size() >= capacity_) {
    images_.erase(std::min_element(images_.begin(), images_.end(),
                                   [](const auto& a, const auto& b) { return a.second.last_use < b.second.last_use; }));
  }
  Entry& e = images_[index];
  e.image = std::move(loaded.value());
  e.last_use = ++uses_;
  return &e.image;
}

}  // namespace strata::apps
