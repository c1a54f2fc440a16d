#include "strata/hal/linux/wait_readable.hpp"

#include <poll.h>

#include <cerrno>

#include "strata/hal/linux/errno_status.hpp"
#include "strata/hal/linux/kernel_time.hpp"

namespace strata::hal::linux_backend {

core::Result<Readiness> wait_readable(int fd, core::Duration timeout) {
  const core::Timestamp deadline = monotonic_now() + timeout;
  core::Duration remaining = timeout;
  for (;;) {
    pollfd entry{fd, POLLIN, 0};
    const timespec wait = to_timespec(remaining);
    const int rc = ppoll(&entry, 1, &wait, nullptr);
    if (rc > 0) {
      if ((entry.revents & POLLNVAL) != 0) return core::Status(core::ErrorCode::not_open, "poll: descriptor not open");
      // Data first: a hangup with bytes still buffered is reported once they are read.
      if ((entry.revents & (POLLIN | POLLERR)) != 0) return Readiness::ready;
      if ((entry.revents & POLLHUP) != 0) return Readiness::hangup;
      return Readiness::ready;
    }
    if (rc == 0) return Readiness::timed_out;
    if (errno != EINTR) return errno_status(errno, "poll failed");
    remaining = deadline - monotonic_now();
  }
}

}  // namespace strata::hal::linux_backend
