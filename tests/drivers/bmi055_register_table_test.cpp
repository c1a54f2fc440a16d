#include "strata/drivers/bmi055/register_table.hpp"

#include <gtest/gtest.h>

#include <array>
#include <deque>
#include <vector>

#include "strata/drivers/bmi055/registers.hpp"

namespace strata::drivers::bmi055 {
namespace {

// A register file behind the BusDevice interface (I2C-style addressing), with scripted one-off read
// values (bus noise) and failures.
class FakeBus final : public hal::I2cDevice {
 public:
  std::string_view name() const override { return "fake:bmi055"; }
  std::uint8_t address() const override { return 0x18; }
  core::Status transfer(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv) override {
    if (fail_next > 0) {
      --fail_next;
      return core::Status{core::ErrorCode::io_error, "scripted failure"};
    }
    if (recv.empty()) {
      for (std::size_t i = 0; i + 1 < send.size(); i += 2)
        regs[send[i]] = static_cast<std::uint8_t>(send[i + 1] | read_only_set[send[i]]);
      return core::Status::success();
    }
    for (std::size_t i = 0; i < recv.size(); ++i) {
      const std::uint8_t reg = static_cast<std::uint8_t>(send[0] + i);
      reads.push_back(reg);
      if (!noise.empty()) {
        recv[i] = noise.front();
        noise.pop_front();
      } else {
        recv[i] = regs[reg];
      }
    }
    return core::Status::success();
  }

  std::array<std::uint8_t, 256> regs{};
  std::array<std::uint8_t, 256> read_only_set{};
  std::deque<std::uint8_t> noise;  // replaces the next reads
  std::vector<std::uint8_t> reads;
  int fail_next = 0;
};

class Bmi055RegisterChecker : public ::testing::Test {
 protected:
  void SetUp() override {
    bus.read_only_set[gyro::BW] = gyro::kBwReadOnlyBit;
    ASSERT_TRUE(checker.write_all(bus).ok());
    RegisterMismatch m;
    ASSERT_TRUE(checker.verify_all(bus, m).ok());
    bus.reads.clear();
  }
  DieTables tables = make_register_tables(8);
  FakeBus bus;
  RegisterChecker checker{tables.gyro};
};

TEST_F(Bmi055RegisterChecker, WritesEveryEntryAndReadsItBack) {
  EXPECT_EQ(bus.regs[gyro::RANGE], 0x00);
  EXPECT_EQ(bus.regs[gyro::BW], 0x81);  // written 0x01; bit 7 reads 1 and is expected
  EXPECT_EQ(bus.regs[gyro::FIFO_CONFIG_0], 8);
  EXPECT_EQ(bus.regs[gyro::FIFO_CONFIG_1], kFifoModeFifo);
  EXPECT_EQ(bus.regs[gyro::FIFO_WM_ENABLE], 0x80);
}

TEST_F(Bmi055RegisterChecker, ReadOnlyBitMissingIsAMismatch) {
  bus.regs[gyro::BW] = 0x01;
  RegisterMismatch m;
  const core::Status s = checker.verify_all(bus, m);
  EXPECT_EQ(s.code(), core::ErrorCode::corrupt_data);
  EXPECT_EQ(m.reg, gyro::BW);
  EXPECT_EQ(m.expected, 0x81);
  EXPECT_EQ(m.actual, 0x01);
}

TEST_F(Bmi055RegisterChecker, RoundRobinOneRegisterPerCheck) {
  for (std::size_t i = 0; i < 2 * std::size(tables.gyro); ++i) EXPECT_EQ(checker.check_next(bus), CheckVerdict::ok);
  ASSERT_EQ(bus.reads.size(), 2 * std::size(tables.gyro));
  for (std::size_t i = 0; i < bus.reads.size(); ++i)
    EXPECT_EQ(bus.reads[i], tables.gyro[i % std::size(tables.gyro)].reg);
}

TEST_F(Bmi055RegisterChecker, OneNoisyReadIsNotBad) {
  bus.noise.push_back(0x01);  // the range register (first entry) reads ±1000 °/s once
  EXPECT_EQ(checker.check_next(bus), CheckVerdict::suspect);
  EXPECT_EQ(checker.last_mismatch().reg, gyro::RANGE);
  EXPECT_EQ(checker.check_next(bus), CheckVerdict::ok);  // the same register again, now good
  EXPECT_EQ(bus.reads[0], gyro::RANGE);
  EXPECT_EQ(bus.reads[1], gyro::RANGE);
  EXPECT_EQ(checker.check_next(bus), CheckVerdict::ok);
  EXPECT_EQ(bus.reads[2], gyro::BW);  // and on with the round
  EXPECT_EQ(checker.single_mismatches(), 1u);
}

TEST_F(Bmi055RegisterChecker, TwoConsecutiveMismatchesAreBad) {
  // A gyro range entry with a real mask catches what PX4's (set = 0, clear = 0) entry could not.
  bus.regs[gyro::RANGE] = 0x01;
  EXPECT_EQ(checker.check_next(bus), CheckVerdict::suspect);
  EXPECT_EQ(checker.check_next(bus), CheckVerdict::bad);
  EXPECT_EQ(checker.last_mismatch().reg, gyro::RANGE);
  EXPECT_EQ(checker.last_mismatch().expected, 0x00);
  EXPECT_EQ(checker.last_mismatch().actual, 0x01);
}

TEST_F(Bmi055RegisterChecker, MismatchesOnDifferentRegistersAreNotConsecutive) {
  bus.noise = {0x01, 0x00, 0x00};  // RANGE noisy, RANGE good, BW noisy (0x00 instead of 0x81)
  EXPECT_EQ(checker.check_next(bus), CheckVerdict::suspect);
  EXPECT_EQ(checker.check_next(bus), CheckVerdict::ok);
  EXPECT_EQ(checker.check_next(bus), CheckVerdict::suspect);
  EXPECT_EQ(checker.check_next(bus), CheckVerdict::ok);
}

TEST_F(Bmi055RegisterChecker, BitsOutsideTheMaskAreIgnored) {
  bus.regs[gyro::RANGE] = 0x80;  // bit 7 is not part of the range
  EXPECT_EQ(checker.check_next(bus), CheckVerdict::ok);
}

TEST_F(Bmi055RegisterChecker, TransferErrorRechecksTheSameRegister) {
  bus.fail_next = 1;
  EXPECT_EQ(checker.check_next(bus), CheckVerdict::transfer_error);
  EXPECT_EQ(checker.check_next(bus), CheckVerdict::ok);
  ASSERT_EQ(bus.reads.size(), 1u);
  EXPECT_EQ(bus.reads[0], gyro::RANGE);
}

TEST_F(Bmi055RegisterChecker, RestartBeginsAFreshRound) {
  bus.regs[gyro::RANGE] = 0x01;
  EXPECT_EQ(checker.check_next(bus), CheckVerdict::suspect);
  checker.restart();
  bus.regs[gyro::RANGE] = 0x00;
  EXPECT_EQ(checker.check_next(bus), CheckVerdict::ok);
}

TEST(Bmi055RegisterTables, ConfigurationMatchesTheDatasheetChoices) {
  const DieTables t = make_register_tables(8);
  EXPECT_EQ(t.accel[0].reg, accel::PMU_RANGE);
  EXPECT_EQ(t.accel[0].value, accel::kRange16g);
  EXPECT_EQ(t.accel[1].value, accel::kBw1000Hz);
  // Every entry checks at least one bit and expects only bits it checks.
  for (const RegisterSetting& s : t.accel) EXPECT_NE(s.mask, 0) << int(s.reg);
  for (const RegisterSetting& s : t.gyro) EXPECT_NE(s.mask, 0) << int(s.reg);
  // Watermarks are clamped to what each FIFO holds.
  EXPECT_EQ(make_register_tables(200).accel_watermark, 31);
  EXPECT_EQ(make_register_tables(200).gyro_watermark, 99);
  EXPECT_EQ(make_register_tables(0).accel_watermark, 1);
}

}  // namespace
}  // namespace strata::drivers::bmi055
