#pragma once
// Linux I2C backend: one 7-bit target on an i2c-dev adapter (/dev/i2c-N). Open binds the address with
// I2C_SLAVE, which fails with EBUSY when a kernel driver already owns it. transfer() issues one
// I2C_RDWR with a write message and a read message, i.e. a repeated start and no stop in between.
#include <memory>

#include "strata/core/status.hpp"
#include "strata/hal/bus_device.hpp"

namespace strata::hal::linux_backend {

core::InitResult<std::unique_ptr<I2cDevice>> open_i2c(const I2cConfig& config);

}  // namespace strata::hal::linux_backend
