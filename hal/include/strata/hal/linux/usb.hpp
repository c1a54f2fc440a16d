#pragma once
// Linux USB backend on libusb-1.0 (synchronous API, one libusb context per device object).
//  - Kernel drivers are detached automatically when an interface is claimed and re-attached when it
//    is released.
//  - Timeouts: a transfer that moved nothing before its timeout returns ErrorCode::timeout; one that
//    moved some bytes returns that count (ok). A successful zero-length packet is ok with 0.
//    Timeouts are rounded up to whole milliseconds, at least 1 ms (libusb reads 0 as "forever").
//  - LIBUSB_ERROR_NO_DEVICE returns ErrorCode::device_gone and clears connected(); every later
//    transfer returns device_gone without touching libusb until reconnect() succeeds. reconnect()
//    enumerates again, opens the first match and claims the interfaces that were claimed before.
//  - libusb's synchronous transfers allocate a transfer internally; Strata's code around them does not.
#include <memory>

#include "strata/core/status.hpp"
#include "strata/hal/usb_device.hpp"

namespace strata::hal::linux_backend {

core::InitResult<std::unique_ptr<UsbDevice>> open_usb(const UsbConfig& config);

}  // namespace strata::hal::linux_backend
