#include "strata/hal/soft/soft_bus_device.hpp"

#include <gtest/gtest.h>

#include <array>

namespace strata::hal::soft {
namespace {

// A minimal register file: address bit 7 selects read on SPI; auto-increment on bursts.
class RegisterFile final : public BusEmulator {
 public:
  std::array<std::uint8_t, 128> regs{};
  core::Status transaction(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv,
                           core::Timestamp) override {
    if (send.empty()) return core::Status{core::ErrorCode::invalid_argument, "no address"};
    const std::uint8_t reg = send[0] & 0x7F;
    if (recv.empty()) {  // write: address then data bytes
      for (std::size_t i = 1; i < send.size(); ++i) regs[(reg + i - 1) & 0x7F] = send[i];
    } else {
      for (std::size_t i = 0; i < recv.size(); ++i) recv[i] = regs[(reg + i) & 0x7F];
    }
    return core::Status::success();
  }
  core::Status full_duplex(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx, core::Timestamp now) override {
    rx[0] = 0xFF;
    return transaction(tx.first(1), rx.subspan(1), now);
  }
};

TEST(SoftBusDevice, SpiRegisterHelpersSetTheReadBit) {
  core::SimulatedClock clock;
  RegisterFile chip;
  chip.regs[0x00] = 0xFA;
  SoftSpiDevice spi("soft:spi0.0", clock, chip);
  const auto id = spi.read_register(0x00);
  ASSERT_TRUE(id.ok());
  EXPECT_EQ(id.value(), 0xFA);
  ASSERT_TRUE(spi.write_register(0x0F, 0x0C).ok());
  EXPECT_EQ(chip.regs[0x0F], 0x0C);
  std::array<std::uint8_t, 3> tx{0x80 | 0x0F, 0, 0}, rx{};
  ASSERT_TRUE(spi.transfer_fullduplex(tx, rx).ok());
  EXPECT_EQ(rx[1], 0x0C);
}

TEST(SoftBusDevice, I2cBurstRead) {
  core::SimulatedClock clock;
  RegisterFile chip;
  for (int i = 0; i < 6; ++i) chip.regs[0x02 + i] = static_cast<std::uint8_t>(10 + i);
  SoftI2cDevice i2c("soft:i2c-1@0x18", 0x18, clock, chip);
  std::array<std::uint8_t, 6> out{};
  ASSERT_TRUE(i2c.read_registers(0x02, out).ok());
  EXPECT_EQ(out[5], 15);
  EXPECT_EQ(i2c.address(), 0x18);
}

TEST(SoftBusDevice, InjectedFaultsFailOrCorruptTransfers) {
  core::SimulatedClock clock;
  RegisterFile chip;
  chip.regs[0] = 0xFA;
  FaultPlan plan;
  plan.drop_probability = 0.1;
  plan.corrupt_probability = 0.1;
  SoftSpiDevice spi("soft:spi", clock, chip, plan);
  int failed = 0, wrong = 0;
  for (int i = 0; i < 2000; ++i) {
    const auto v = spi.read_register(0);
    if (!v.ok()) {
      EXPECT_EQ(v.error().code(), core::ErrorCode::io_error);
      ++failed;
    } else if (v.value() != 0xFA) {
      ++wrong;
    }
  }
  EXPECT_NEAR(failed, 200, 60);
  EXPECT_NEAR(wrong, 180, 60);
  EXPECT_EQ(spi.counters().failed, static_cast<std::uint64_t>(failed));
}

}  // namespace
}  // namespace strata::hal::soft
