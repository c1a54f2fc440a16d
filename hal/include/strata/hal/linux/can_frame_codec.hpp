#pragma once
// CanFrame / CanFilter ↔ SocketCAN's can_frame / can_filter (flag bits in the top of can_id).
#include <linux/can.h>

#include "strata/hal/can_bus.hpp"

namespace strata::hal::linux_backend {

// False for an id wider than its format (11 or 29 bits) or a dlc above 8; `out` is then unspecified.
bool encode_can_frame(const CanFrame& in, can_frame& out);
// Everything but the receive time. A dlc above 8 (not sent by classic CAN drivers) is cut to 8.
void decode_can_frame(const can_frame& in, CanFrame& out);
// The kernel passes a frame when (can_id & can_mask) == (filter.can_id & can_mask); the EFF flag is
// put in the mask so 11-bit filters never pass 29-bit frames and the other way round. RTR is left
// out of the mask: data and remote frames with a matching id both pass.
can_filter encode_can_filter(const CanFilter& filter);

}  // namespace strata::hal::linux_backend
