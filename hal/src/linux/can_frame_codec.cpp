#include "strata/hal/linux/can_frame_codec.hpp"

#include <cstring>

namespace strata::hal::linux_backend {

namespace {
constexpr std::uint8_t kMaxDlc = 8;
}  // namespace

bool encode_can_frame(const CanFrame& in, can_frame& out) {
  const canid_t id_mask = in.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
  if ((in.id & ~id_mask) != 0 || in.dlc > kMaxDlc) return false;
  out = can_frame{};
  out.can_id = in.id | (in.extended ? CAN_EFF_FLAG : 0U) | (in.remote ? CAN_RTR_FLAG : 0U);
  out.len = in.dlc;  // a remote frame carries the requested length and no data
  if (!in.remote) std::memcpy(out.data, in.data.data(), in.dlc);
  return true;
}

void decode_can_frame(const can_frame& in, CanFrame& out) {
  out.extended = (in.can_id & CAN_EFF_FLAG) != 0;
  out.remote = (in.can_id & CAN_RTR_FLAG) != 0;
  out.id = in.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  out.dlc = in.len > kMaxDlc ? kMaxDlc : in.len;
  out.data = {};
  if (!out.remote) std::memcpy(out.data.data(), in.data, out.dlc);
}

can_filter encode_can_filter(const CanFilter& filter) {
  const canid_t id_mask = filter.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
  can_filter out{};
  out.can_id = (filter.id & id_mask) | (filter.extended ? CAN_EFF_FLAG : 0U);
  out.can_mask = (filter.mask & id_mask) | CAN_EFF_FLAG;
  return out;
}

}  // namespace strata::hal::linux_backend
