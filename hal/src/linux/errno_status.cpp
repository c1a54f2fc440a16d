#include "strata/hal/linux/errno_status.hpp"

#include <cerrno>

namespace strata::hal::linux_backend {

core::Status errno_status(int sys_errno, const char* what) {
  switch (sys_errno) {
    case ENODEV:
    case ENXIO:
    case ESHUTDOWN:
      return core::Status(core::ErrorCode::device_gone, what, sys_errno);
    case EAGAIN:
      return core::Status(core::ErrorCode::would_block, what, sys_errno);
    case ETIMEDOUT:
      return core::Status(core::ErrorCode::timeout, what, sys_errno);
    default:
      return core::Status(core::ErrorCode::io_error, what, sys_errno);
  }
}

}  // namespace strata::hal::linux_backend
