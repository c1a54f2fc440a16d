#pragma once
// Wall-clock time of the survey's stages, for its report (the survey runs outside rtos_sim; its
// outputs never depend on these times).
#include <chrono>

namespace strata::apps {

using StageClock = std::chrono::steady_clock;

inline double seconds_since(StageClock::time_point t0) {
  return std::chrono::duration<double>(StageClock::now() - t0).count();
}

}  // namespace strata::apps
