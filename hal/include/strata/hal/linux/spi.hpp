#pragma once
// Linux SPI backend: one spidev node (/dev/spidevB.C), i.e. one chip select. Mode, 8-bit words and the
// clock are set at open and repeated in every transfer. transfer() sends and then receives in one
// SPI_IOC_MESSAGE with chip select held across both parts.
#include <memory>

#include "strata/core/status.hpp"
#include "strata/hal/bus_device.hpp"

namespace strata::hal::linux_backend {

core::InitResult<std::unique_ptr<SpiDevice>> open_spi(const SpiConfig& config);

}  // namespace strata::hal::linux_backend
