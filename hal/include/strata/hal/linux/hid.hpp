#pragma once
// Linux HID backend on hidapi's libusb flavour (hidapi-libusb), which also reaches interfaces that
// have no hidraw node.
//  - hidapi keeps one process-wide libusb context: open_hid() initialises it on first use and it is
//    never torn down (another HidDevice may still use it). Opens are serialised by a mutex.
//  - Device-gone detection: hidapi-libusb reports only -1 on failure. The backend then checks whether
//    the device's usbfs node (/dev/bus/usb/BBB/DDD, from hidapi's "bus:address:interface" path) still
//    exists; a vanished node means ErrorCode::device_gone and connected() turns false for good.
//    An input-report read failure counts as device_gone too when the node cannot be checked, since
//    hidapi-libusb only fails reads after its reader thread has stopped.
//  - hidapi-libusb queues input reports from its own reader thread; read_input_report() takes that
//    queue's mutex, which is hidapi's and outside Strata's no-lock rule.
#include <memory>

#include "strata/core/status.hpp"
#include "strata/hal/hid_device.hpp"

namespace strata::hal::linux_backend {

core::InitResult<std::unique_ptr<HidDevice>> open_hid(const HidConfig& config);

}  // namespace strata::hal::linux_backend
