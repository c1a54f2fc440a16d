#pragma once
// Linux UART backend: a tty in raw 8N1 mode (no flow control, CLOCAL) with any baud rate.
//  - The fd is non-blocking; read() waits with ppoll() and returns 0 when nothing came in time.
//  - write() returns how many bytes the kernel queue accepted (possibly 0 when it is full).
//  - A read that sees a hangup or EIO reports ErrorCode::device_gone (USB adapter unplugged).
//  - DTR/RTS: when the tty has no modem lines (a pty, some USB bridges) the first set_dtr/set_rts
//    fails with ENOTTY or EINVAL; the port remembers that, and this and later calls return ok
//    without touching the lines (has_modem_lines() tells).
//  - The port is opened with TIOCEXCL so a second open of the same tty fails (except for root).
#include <memory>

#include "strata/core/status.hpp"
#include "strata/hal/serial_port.hpp"

namespace strata::hal::linux_backend {

core::InitResult<std::unique_ptr<SerialPort>> open_serial(const SerialConfig& config);

// The modem-line probe result of a port opened by open_serial (false once an ioctl said "none").
bool has_modem_lines(const SerialPort& port);

}  // namespace strata::hal::linux_backend
