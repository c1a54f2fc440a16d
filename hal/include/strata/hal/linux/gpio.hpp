#pragma once
// Linux GPIO backend on libgpiod v1 (the character device, not sysfs): one input line requested for
// edge events. Edge timestamps are taken by the kernel in the interrupt handler; since Linux 5.7 they
// are CLOCK_MONOTONIC and are passed through unchanged (older kernels stamped CLOCK_REALTIME and are
// not supported). Events queue in the kernel, so edges that come while nobody waits are not lost
// until its buffer (16 events) overflows.
#include <memory>

#include "strata/core/status.hpp"
#include "strata/hal/gpio_line.hpp"

namespace strata::hal::linux_backend {

core::InitResult<std::unique_ptr<GpioLine>> open_gpio_line(const GpioConfig& config);

}  // namespace strata::hal::linux_backend
