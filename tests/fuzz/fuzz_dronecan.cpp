// Any sequence of CAN frames into the DroneCAN reassembler, and every transfer it completes into the
// gimbal message decoders: no crash, no out-of-bounds access, payloads within their bound.
// Input: records of [flags: bits 0..3 dlc (clamped to 8), bit 4 standard id, bit 5 remote]
// [id: 4 bytes LE] [dlc data bytes] [time step: 1 byte, x 10 ms].
#include <cstddef>
#include <cstdint>

#include "strata/drivers/gimbal/dronecan_transport.hpp"
#include "strata/drivers/gimbal/float16.hpp"
#include "strata/drivers/gimbal/gimbal_messages.hpp"

namespace gimbal = strata::drivers::gimbal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gimbal::Reassembler reassembler;
  gimbal::Transfer transfer;
  strata::core::Timestamp now{};
  std::size_t at = 0;
  while (at + 5 <= size) {
    strata::hal::CanFrame f;
    const std::uint8_t flags = data[at];
    f.dlc = static_cast<std::uint8_t>((flags & 0x0F) > 8 ? 8 : (flags & 0x0F));
    f.extended = (flags & 0x10) == 0;
    f.remote = (flags & 0x20) != 0;
    f.id = static_cast<std::uint32_t>(data[at + 1]) | (static_cast<std::uint32_t>(data[at + 2]) << 8) |
           (static_cast<std::uint32_t>(data[at + 3]) << 16) | (static_cast<std::uint32_t>(data[at + 4]) << 24);
    at += 5;
    for (std::size_t i = 0; i < f.dlc && at < size; ++i) f.data[i] = data[at++];
    if (at < size) now += strata::core::Duration::milliseconds(10 * data[at++]);
    f.time = now;
    const auto id = gimbal::decode_message_id(f.id);
    const std::uint64_t signature =
        id && id->data_type_id == gimbal::kNodeStatusDataTypeId ? gimbal::kNodeStatusSignature : gimbal::kStatusSignature;
    if (reassembler.accept(f, signature, transfer) == gimbal::RxOutcome::complete) {
      if (transfer.payload.size() > gimbal::kMaxTransferPayload) __builtin_trap();
      (void)gimbal::decode_status(transfer.payload.span());
      (void)gimbal::decode_node_status(transfer.payload.span());
    }
    reassembler.expire(now);
    // float16: every half survives a trip through float.
    const auto h = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
    const float v = gimbal::half_to_float(h);
    if (v == v && gimbal::float_to_half(v) != h) __builtin_trap();
  }
  return 0;
}
