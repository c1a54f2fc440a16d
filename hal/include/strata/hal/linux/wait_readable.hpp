#pragma once
// Waits for a descriptor to become readable with nanosecond timeout resolution (ppoll), restarting
// after signals with the time that is left. No allocation, no locks.
#include <cstdint>

#include "strata/core/status.hpp"
#include "strata/core/time.hpp"

namespace strata::hal::linux_backend {

enum class Readiness : std::uint8_t {
  ready,      // data (or an error the next read will report) is waiting
  timed_out,  // nothing arrived within the timeout
  hangup,     // the other end went away and nothing is left to read
};

// timeout <= 0 checks once without waiting.
core::Result<Readiness> wait_readable(int fd, core::Duration timeout);

}  // namespace strata::hal::linux_backend
