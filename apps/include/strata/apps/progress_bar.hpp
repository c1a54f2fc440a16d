#pragma once
// A one-line progress bar for long CLI work, drawn only when stdout is a terminal (so logs and pipes
// stay clean), redrawn at most every 100 ms.
#include <cstdint>
#include <string>

namespace strata::apps {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();  // finishes the line
  void update(double fraction);  // 0..1
  bool enabled() const { return enabled_; }

 private:
  std::string label_;
  bool enabled_;
  std::int64_t start_ns_;
  std::int64_t last_draw_ns_ = 0;
  bool drawn_ = false;
};

}  // namespace strata::apps
