#include "strata/core/clock.hpp"

#include <time.h>

namespace strata::core {

Timestamp MonotonicClock::now() const {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return Timestamp{static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec};
}

}  // namespace strata::core
