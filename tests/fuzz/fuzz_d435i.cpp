// Any bytes into the D435i parsers: IMU input and feature reports, the UVC payload header, frame
// assembly (small frames so that whole payloads are reachable), HW-monitor answers and the UVC stream
// control block. No crash, no out-of-bounds access, every payload accounted for by a counter.
#include <cstddef>
#include <cstdint>
#include <span>

#include "strata/drivers/d435i/depth_stream.hpp"
#include "strata/drivers/d435i/hid_imu.hpp"
#include "strata/drivers/d435i/uvc_control.hpp"
#include "strata/drivers/d435i/uvc_payload.hpp"

namespace d = strata::drivers::d435i;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  (void)d::parse_imu_report(in);
  (void)d::parse_feature_report(in);
  (void)d::parse_stream_control(in);
  (void)d::parse_gvd(in);
  if (size >= 4) (void)d::parse_hwm_response(static_cast<std::uint32_t>(data[0]), in);
  const auto h = d::parse_uvc_header(in);
  if (h.ok() && (h.value().metadata.data() < data || h.value().metadata.data() + h.value().metadata.size() > data + size)) {
    __builtin_trap();
  }
  static strata::core::BufferPool pool;
  static bool ready = false;
  d::DepthStreamConfig config;
  config.width = 4;
  config.height = 2;
  if (!ready) ready = pool.init(2, config.frame_bytes(), "fuzz").ok();
  d::DepthFrameAssembler a(config, pool);
  // The input split into payloads: each starts with a length byte.
  std::size_t off = 0;
  std::uint64_t payloads = 0;
  while (off < size) {
    const std::size_t n = data[off] < size - off - 1 ? data[off] : size - off - 1;
    a.on_payload(in.subspan(off + 1, n), strata::core::Timestamp{});
    ++payloads;
    off += 1 + n;
    d::DepthFrame f;
    while (a.frames().try_pop(f)) (void)pool.release(f.buffer);
  }
  const d::DepthStreamStats& s = a.counters();
  if (s.frames + s.short_frames + s.oversize_frames + s.error_frames + s.bad_headers + s.pool_exhausted + s.queue_drops !=
      payloads) {
    __builtin_trap();
  }
  return 0;
}
