#pragma once
// The HAL's time service is core's Clock: CLOCK_MONOTONIC on Linux, rtos_sim's virtual time in the
// software backend.
#include "strata/core/clock.hpp"

namespace strata::hal {
using Clock = core::Clock;
}  // namespace strata::hal
