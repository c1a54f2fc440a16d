#include "strata/drivers/bmi055/register_table.hpp"

#include <algorithm>

#include "strata/drivers/bmi055/registers.hpp"

namespace strata::drivers::bmi055 {

core::Status RegisterChecker::write_all(hal::BusDevice& bus) const {
  for (const RegisterSetting& s : table_) {
    const core::Status st = bus.write_register(s.reg, s.value);
    if (!st.ok()) return st;
  }
  return core::Status::success();
}

core::Status RegisterChecker::verify_all(hal::BusDevice& bus, RegisterMismatch& mismatch) const {
  for (const RegisterSetting& s : table_) {
    const core::Result<std::uint8_t> r = bus.read_register(s.reg);
    if (!r.ok()) return r.error();
    if (!s.matches(r.value())) {
      mismatch = RegisterMismatch{s.reg, s.expected(), r.value()};
      return core::Status{core::ErrorCode::corrupt_data, "register read back differs from what was written"};
    }
  }
  return core::Status::success();
}

CheckVerdict RegisterChecker::check_next(hal::BusDevice& bus) {
  if (table_.empty()) return CheckVerdict::ok;
  const RegisterSetting& s = table_[next_];
  const core::Result<std::uint8_t> r = bus.read_register(s.reg);
  if (!r.ok()) return CheckVerdict::transfer_error;  // same entry next time
  if (s.matches(r.value())) {
    suspect_ = false;
    next_ = (next_ + 1) % table_.size();
    return CheckVerdict::ok;
  }
  last_mismatch_ = RegisterMismatch{s.reg, s.expected(), r.value()};
  if (!suspect_) {
    suspect_ = true;
    ++single_mismatches_;
    return CheckVerdict::suspect;
  }
  suspect_ = false;
  return CheckVerdict::bad;
}

DieTables make_register_tables(std::uint8_t watermark_frames) {
  const auto accel_wm = static_cast<std::uint8_t>(std::clamp<int>(watermark_frames, 1, 31));
  const auto gyro_wm = static_cast<std::uint8_t>(std::clamp<int>(watermark_frames, 1, 99));
  return DieTables{
      .accel =
          {
              {accel::PMU_RANGE, accel::kRangeMask, accel::kRange16g, 0},
              {accel::PMU_BW, accel::kBwMask, accel::kBw1000Hz, 0},
              {accel::INT_EN_1, 0xFF, accel::kIntEn1FifoWatermark, 0},
              {accel::INT_MAP_1, 0xFF, accel::kIntMap1Int1FifoWatermark, 0},
              {accel::INT_OUT_CTRL, 0x0F, accel::kIntOutInt1ActiveHigh, 0},
              {accel::FIFO_CONFIG_0, accel::kWatermarkMask, accel_wm, 0},
              {accel::FIFO_CONFIG_1, accel::kFifoConfig1Mask, kFifoModeFifo, 0},
          },
      .gyro =
          {
              {gyro::RANGE, gyro::kRangeMask, gyro::kRange2000dps, 0},
              {gyro::BW, 0xFF, gyro::kBw2000Hz230Hz, gyro::kBwReadOnlyBit},
              {gyro::INT_EN_0, 0xFF, gyro::kIntEn0FifoEnable, 0},
              {gyro::INT_EN_1, 0x0F, gyro::kIntEn1Int1ActiveHigh, 0},
              {gyro::INT_MAP_1, 0xFF, gyro::kIntMap1Int1Fifo, 0},
              {gyro::FIFO_WM_ENABLE, 0x80, gyro::kFifoWatermarkEnable, 0},
              {gyro::FIFO_CONFIG_0, 0xFF, gyro_wm, 0},
              {gyro::FIFO_CONFIG_1, gyro::kFifoConfig1Mask, kFifoModeFifo, 0},
          },
      .accel_watermark = accel_wm,
      .gyro_watermark = gyro_wm,
  };
}

}  // namespace strata::drivers::bmi055
