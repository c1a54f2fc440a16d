#include "strata/apps/progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>

namespace strata::apps {

namespace {
std::int64_t wall_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1'000'000'000LL + ts.tv_nsec;
}
}  // namespace

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), enabled_(isatty(STDOUT_FILENO) == 1), start_ns_(wall_ns()) {}

ProgressBar::~ProgressBar() {
  if (drawn_) {
    update(1.0);
    std::fputc('\n', stdout);
    std::fflush(stdout);
  }
}

void ProgressBar::update(double fraction) {
  if (!enabled_ || fraction < 0.0) return;
  const std::int64_t now = wall_ns();
  fraction = std::clamp(fraction, 0.0, 1.0);
  if (drawn_ && fraction < 1.0 && now - last_draw_ns_ < 100'000'000) return;
  last_draw_ns_ = now;
  drawn_ = true;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth + 0.5);
  char bar[kWidth + 1];
  for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
  bar[kWidth] = '\0';
  const double elapsed_s = static_cast<double>(now - start_ns_) * 1e-9;
  const double eta_s = fraction > 0.001 ? elapsed_s * (1.0 - fraction) / fraction : 0.0;
  std::printf("\r%s [%s] %5.1f%%  %.0fs elapsed, ~%.0fs left ", label_.c_str(), bar, 100.0 * fraction, elapsed_s, eta_s);
  std::fflush(stdout);
}

}  // namespace strata::apps
