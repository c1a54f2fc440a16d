#pragma once
// CRC-32 as MCAP uses it (IEEE 802.3 polynomial, reflected, initial and final XOR 0xFFFFFFFF: the
// same value as zlib's crc32). ISA-L's carry-less-multiply code where the build has it, else
// slicing-by-8 tables (core/CMakeLists.txt says which and why).
#include <cstdint>
#include <span>

namespace strata::core::mcap {

class Crc32 {
 public:
  void update(std::span<const std::uint8_t> bytes);
  std::uint32_t value() const { return ~state_; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

inline std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  Crc32 crc;
  crc.update(bytes);
  return crc.value();
}

}  // namespace strata::core::mcap
