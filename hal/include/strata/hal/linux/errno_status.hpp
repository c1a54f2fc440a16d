#pragma once
// Runtime errno → core::Status mapping shared by the fd-based backends. `what` must be a string
// literal (Status keeps the pointer).
#include "strata/core/status.hpp"

namespace strata::hal::linux_backend {

// ENODEV, ENXIO and ESHUTDOWN mean the device went away (device_gone); EAGAIN is would_block,
// ETIMEDOUT is timeout, anything else io_error. The errno is kept in the Status.
core::Status errno_status(int sys_errno, const char* what);

}  // namespace strata::hal::linux_backend
