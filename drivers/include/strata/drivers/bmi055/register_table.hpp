#pragma once
// Declarative configuration of one BMI055 die as {reg, mask, value} entries (flight-software-notes §2):
// write every entry, read every entry back, then re-check one entry per tick round-robin. A register is
// declared bad only after two consecutive mismatches, so one noisy transfer does not reset a healthy
// IMU (ArduPilot #16421). A (mask, value) pair always checks something, unlike PX4's (set, clear) entry
// for the gyro range that had both zero.
#include <cstddef>
#include <cstdint>
#include <span>

#include "strata/core/status.hpp"
#include "strata/hal/bus_device.hpp"

namespace strata::drivers::bmi055 {

struct RegisterSetting {
  std::uint8_t reg = 0;
  std::uint8_t mask = 0xFF;        // bits that are checked
  std::uint8_t value = 0;          // what is written
  std::uint8_t reads_as_set = 0;   // read-only bits that read back as 1 (gyro BW bit 7)
  constexpr std::uint8_t expected() const { return static_cast<std::uint8_t>((value | reads_as_set) & mask); }
  constexpr bool matches(std::uint8_t actual) const { return (actual & mask) == expected(); }
};

struct RegisterMismatch {
  std::uint8_t reg = 0;
  std::uint8_t expected = 0;  // under the mask
  std::uint8_t actual = 0;    // as read, unmasked
};

enum class CheckVerdict : std::uint8_t {
  ok,              // the register read back as configured
  suspect,         // first mismatch: re-read the same register next time before judging
  bad,             // second consecutive mismatch: the die must be reset
  transfer_error,  // the read failed; the same register is re-checked next time
};

class RegisterChecker {
 public:
  explicit RegisterChecker(std::span<const RegisterSetting> table) : table_(table) {}

  std::span<const RegisterSetting> table() const { return table_; }

  // Writes every entry in table order; stops at the first failed transfer.
  core::Status write_all(hal::BusDevice& bus) const;
  // Reads every entry back. A mismatch is reported in `mismatch` with code corrupt_data.
  core::Status verify_all(hal::BusDevice& bus, RegisterMismatch& mismatch) const;
  // Re-checks one entry: the next in round-robin order, or the same one again after a mismatch or a
  // failed transfer.
  CheckVerdict check_next(hal::BusDevice& bus);
  // Starts a fresh round (after a reset and configure).
  void restart() {
    next_ = 0;
    suspect_ = false;
  }

  const RegisterMismatch& last_mismatch() const { return last_mismatch_; }
  std::uint64_t single_mismatches() const { return single_mismatches_; }  // cleared by a good re-read

 private:
  std::span<const RegisterSetting> table_;
  std::size_t next_ = 0;
  bool suspect_ = false;
  RegisterMismatch last_mismatch_;
  std::uint64_t single_mismatches_ = 0;
};

// The configuration the driver writes: ±16 g, 2 kHz ODR, FIFO mode with a watermark on INT1 (accel);
// ±2000 °/s, 2 kHz ODR with the 230 Hz filter, FIFO mode with a watermark on INT3 (gyro).
// watermark_frames is clamped to what each FIFO supports.
struct DieTables {
  RegisterSetting accel[7];
  RegisterSetting gyro[8];
  std::uint8_t accel_watermark = 0;  // frames, as written
  std::uint8_t gyro_watermark = 0;
};
DieTables make_register_tables(std::uint8_t watermark_frames);

}  // namespace strata::drivers::bmi055
