#pragma once
// ioctl() restarted after a signal interrupts it (V4L2 and spidev may return EINTR).
#include <sys/ioctl.h>

#include <cerrno>

namespace strata::hal::linux_backend {

inline int ioctl_retry(int fd, unsigned long request, void* arg) {
  int rc = 0;
  do {
    rc = ::ioctl(fd, request, arg);
  } while (rc < 0 && errno == EINTR);
  return rc;
}

}  // namespace strata::hal::linux_backend
