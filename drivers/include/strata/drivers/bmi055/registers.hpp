#pragma once
// Bosch BMI055 register map (sensor-protocols.md §4): the accelerometer is a BMA2x2 die, the gyroscope
// a BMG160 die, each with its own chip select (SPI) or address (I2C).
#include <cstddef>
#include <cstdint>

namespace strata::drivers::bmi055 {

inline constexpr std::uint8_t kSoftResetCommand = 0xB6;
inline constexpr std::uint8_t kFifoModeFifo = 0x40;  // FIFO_CONFIG_1 bits7..6 = 01: stop when full, flag overrun
inline constexpr std::uint8_t kFifoOverrunBit = 0x80;
inline constexpr std::uint8_t kFifoFrameCountMask = 0x7F;
inline constexpr std::uint8_t kFrameBytes = 6;  // X, Y, Z as LSB/MSB pairs on both dies

namespace accel {
inline constexpr std::uint8_t kChipIdValue = 0xFA;
inline constexpr std::size_t kFifoFrames = 32;
inline constexpr std::uint8_t CHIP_ID = 0x00;
inline constexpr std::uint8_t ACCD_X_LSB = 0x02;
inline constexpr std::uint8_t ACCD_TEMP = 0x08;        // s8, 0.5 K/LSB, 0 = 23 °C
inline constexpr std::uint8_t INT_STATUS_1 = 0x0A;
inline constexpr std::uint8_t FIFO_STATUS = 0x0E;      // bit7 overrun, bits6..0 frame count
inline constexpr std::uint8_t PMU_RANGE = 0x0F;
inline constexpr std::uint8_t PMU_BW = 0x10;
inline constexpr std::uint8_t PMU_LPW = 0x11;
inline constexpr std::uint8_t ACCD_HBW = 0x13;
inline constexpr std::uint8_t BGW_SOFTRESET = 0x14;
inline constexpr std::uint8_t INT_EN_0 = 0x16;
inline constexpr std::uint8_t INT_EN_1 = 0x17;
inline constexpr std::uint8_t INT_MAP_0 = 0x19;
inline constexpr std::uint8_t INT_MAP_1 = 0x1A;
inline constexpr std::uint8_t INT_MAP_2 = 0x1B;
inline constexpr std::uint8_t INT_OUT_CTRL = 0x20;
inline constexpr std::uint8_t INT_RST_LATCH = 0x21;
inline constexpr std::uint8_t FIFO_CONFIG_0 = 0x30;    // watermark level; writing clears the FIFO
inline constexpr std::uint8_t FIFO_CONFIG_1 = 0x3E;    // mode; writing clears the FIFO and overrun
inline constexpr std::uint8_t FIFO_DATA = 0x3F;

inline constexpr std::uint8_t kRange2g = 0x03;
inline constexpr std::uint8_t kRange4g = 0x05;
inline constexpr std::uint8_t kRange8g = 0x08;
inline constexpr std::uint8_t kRange16g = 0x0C;
inline constexpr std::uint8_t kRangeMask = 0x0F;
inline constexpr std::uint8_t kPowerSuspend = 0x80;    // PMU_LPW
inline constexpr std::uint8_t kBw1000Hz = 0x0F;        // filter bandwidth 1 kHz, ODR 2 kHz
inline constexpr std::uint8_t kBwMask = 0x1F;
inline constexpr std::uint8_t kIntEn1FifoWatermark = 0x40;
inline constexpr std::uint8_t kIntMap1Int1FifoWatermark = 0x02;
inline constexpr std::uint8_t kIntOutInt1ActiveHigh = 0x01;  // bit1 = 0: push-pull
inline constexpr std::uint8_t kWatermarkMask = 0x3F;
inline constexpr std::uint8_t kFifoConfig1Mask = 0xC3; // mode bits and data select
inline constexpr double kTemperatureOffsetC = 23.0;
inline constexpr double kTemperatureKPerLsb = 0.5;

// LSB per g of the 12-bit output for a PMU_RANGE code, 0 for a code the chip does not define.
constexpr double lsb_per_g(std::uint8_t range_code) {
  switch (range_code & kRangeMask) {
    case kRange2g: return 1024.0;
    case kRange4g: return 512.0;
    case kRange8g: return 256.0;
    case kRange16g: return 128.0;
    default: return 0.0;
  }
}
}  // namespace accel

namespace gyro {
inline constexpr std::uint8_t kChipIdValue = 0x0F;
inline constexpr std::size_t kFifoFrames = 100;
inline constexpr std::uint8_t CHIP_ID = 0x00;
inline constexpr std::uint8_t RATE_X_LSB = 0x02;
inline constexpr std::uint8_t INT_STATUS_1 = 0x0A;
inline constexpr std::uint8_t FIFO_STATUS = 0x0E;
inline constexpr std::uint8_t RANGE = 0x0F;
inline constexpr std::uint8_t BW = 0x10;               // bit7 is read-only and reads 1
inline constexpr std::uint8_t LPM1 = 0x11;
inline constexpr std::uint8_t RATE_HBW = 0x13;
inline constexpr std::uint8_t BGW_SOFTRESET = 0x14;
inline constexpr std::uint8_t INT_EN_0 = 0x15;
inline constexpr std::uint8_t INT_EN_1 = 0x16;
inline constexpr std::uint8_t INT_MAP_0 = 0x17;
inline constexpr std::uint8_t INT_MAP_1 = 0x18;
inline constexpr std::uint8_t INT_MAP_2 = 0x19;
inline constexpr std::uint8_t FIFO_WM_ENABLE = 0x1E;
inline constexpr std::uint8_t INT_RST_LATCH = 0x21;
inline constexpr std::uint8_t FIFO_CONFIG_0 = 0x3D;    // bit7 tag, bits6..0 watermark
inline constexpr std::uint8_t FIFO_CONFIG_1 = 0x3E;
inline constexpr std::uint8_t FIFO_DATA = 0x3F;

inline constexpr std::uint8_t kRange2000dps = 0x00;
inline constexpr std::uint8_t kRangeMask = 0x07;
inline constexpr std::uint8_t kPowerSuspend = 0x80;    // LPM1
inline constexpr std::uint8_t kBw2000Hz230Hz = 0x01;   // ODR 2 kHz, filter 230 Hz
inline constexpr std::uint8_t kBwReadOnlyBit = 0x80;
inline constexpr std::uint8_t kIntEn0FifoEnable = 0x40;
inline constexpr std::uint8_t kIntEn1Int1ActiveHigh = 0x01;  // bit1 = 0: push-pull
inline constexpr std::uint8_t kIntMap1Int1Fifo = 0x04;
inline constexpr std::uint8_t kFifoWatermarkEnable = 0x80;
inline constexpr std::uint8_t kWatermarkMask = 0x7F;
inline constexpr std::uint8_t kFifoConfig1Mask = 0xC3;

// LSB per °/s for a RANGE code (Linux bmg160 and the Bosch header; PX4's 250/125 codes are off by
// one), 0 for a code the chip does not define.
constexpr double lsb_per_dps(std::uint8_t range_code) {
  switch (range_code & kRangeMask) {
    case 0: return 16.4;
    case 1: return 32.8;
    case 2: return 65.6;
    case 3: return 131.2;
    case 4: return 262.4;
    default: return 0.0;
  }
}
// Output data rate and filter bandwidth for a BW code (bits 2..0).
struct BwSetting {
  double odr_hz;
  double filter_hz;
};
constexpr BwSetting bandwidth(std::uint8_t bw_code) {
  constexpr BwSetting table[8] = {{2000, 523}, {2000, 230}, {1000, 116}, {400, 47},
                                  {200, 23},   {100, 12},   {200, 64},   {100, 32}};
  return table[bw_code & 0x07];
}
}  // namespace gyro

}  // namespace strata::drivers::bmi055
