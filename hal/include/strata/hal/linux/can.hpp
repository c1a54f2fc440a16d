#pragma once
// Linux CAN backend: a SocketCAN raw socket bound to one interface (can0, vcan0, slcan0, ...).
//  - Receive times: the kernel stamps each frame (SO_TIMESTAMPNS) on CLOCK_REALTIME; receive()
//    converts the stamp to CLOCK_MONOTONIC with the realtime−monotonic offset read right after the
//    frame is taken off the socket. A wall-clock step between the two moves that one frame by the
//    step; results are clamped so no frame is stamped later than "now". A frame without a stamp gets
//    the monotonic time at which it was read.
//  - Error frames are not subscribed to; the interface's own transmissions are not received back.
//  - send() on a full transmit queue returns ErrorCode::would_block.
#include <memory>

#include "strata/core/status.hpp"
#include "strata/hal/can_bus.hpp"

namespace strata::hal::linux_backend {

core::InitResult<std::unique_ptr<CanBus>> open_can(const CanConfig& config);

}  // namespace strata::hal::linux_backend
