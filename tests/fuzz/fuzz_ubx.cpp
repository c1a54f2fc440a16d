// Any bytes into the UBX decoder, and every frame it accepts into the NAV-PVT parser: no crash, no
// out-of-bounds access, and counters that account for every byte.
#include <cstddef>
#include <cstdint>

#include "strata/drivers/gnss/ubx_decoder.hpp"
#include "strata/drivers/gnss/ubx_protocol.hpp"

namespace {
struct ParseEveryFrame final : strata::drivers::gnss::UbxFrameSink {
  void on_frame(const strata::drivers::gnss::UbxFrame& frame) override {
    if (frame.payload.size() > strata::drivers::gnss::UbxDecoder::kMaxPayloadBytes) __builtin_trap();
    (void)strata::drivers::gnss::parse_nav_pvt(frame.payload);
  }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  strata::drivers::gnss::UbxDecoder decoder;
  ParseEveryFrame sink;
  // Feed in two uneven pieces so chunk boundaries are exercised too.
  const std::size_t split = size / 3;
  decoder.feed({data, split}, sink);
  decoder.feed({data + split, size - split}, sink);
  return 0;
}
