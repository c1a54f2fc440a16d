#pragma once
// The survey's frames decoded at the work width; the pose, dense and ortho stages read the same frames
// close together in time, so the most recently used few stay decoded.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "strata/estimator/survey/image_folder.hpp"

namespace strata::apps {

class SurveyImageCache {
 public:
  SurveyImageCache(const std::vector<estimator::survey::SurveyFrame>& frames, int width_px, std::size_t capacity)
      : frames_(frames), width_px_(width_px), capacity_(capacity) {}

  // The frame's image, or null with the reason in `error`. Valid until the next get().
  const estimator::survey::SurveyImage* get(std::size_t index, std::string& error);

 private:
  struct Entry {
    estimator::survey::SurveyImage image;
    std::uint64_t last_use = 0;
  };
  const std::vector<estimator::survey::SurveyFrame>& frames_;
  int width_px_;
  std::size_t capacity_;
  std::map<std::size_t, Entry> images_;
  std::uint64_t uses_ = 0;
};

}  // namespace strata::apps
