#pragma once
// Kernel time values → core::Timestamp (nanoseconds on CLOCK_MONOTONIC).
#include <sys/time.h>
#include <time.h>

#include "strata/core/time.hpp"

namespace strata::hal::linux_backend {

// For values that are already on CLOCK_MONOTONIC (gpio events, V4L2 monotonic buffers).
core::Timestamp timestamp_from(const timespec& ts);
core::Timestamp timestamp_from(const timeval& tv);

// A relative timeout for ppoll()-style calls; negative durations become zero.
timespec to_timespec(core::Duration d);

// CLOCK_MONOTONIC now (deadline bookkeeping when a wait is restarted after EINTR).
core::Timestamp monotonic_now();

// For CLOCK_REALTIME stamps (socket receive times): subtracts the current realtime − monotonic offset,
// read back to back. A wall-clock step between the stamp and this call moves the result by the step,
// so the result is clamped to "now" (a frame cannot have arrived in the future).
core::Timestamp monotonic_from_realtime(const timespec& realtime);

}  // namespace strata::hal::linux_backend
