#pragma once
// Linux camera backend: V4L2 single-planar capture with 4 mmap buffers, streaming from open.
//  - The requested size may be adjusted by the driver (format() tells); a different pixel format is
//    an open error. When the driver has no frame-rate control, format().fps stays as requested.
//  - grab() copies each frame into a buffer from the caller's pool, packed (row padding removed), and
//    hands the V4L2 buffer straight back to the driver. A full pool, or a buffer the driver flagged
//    as damaged, drops the frame and counts it in dropped_frames().
//  - capture_time is the driver's timestamp when it is CLOCK_MONOTONIC (V4L2_BUF_FLAG_TIMESTAMP_
//    MONOTONIC), otherwise the monotonic time of dequeueing. sequence is the driver's 32-bit frame
//    counter extended to 64 bits.
#include <memory>

#include "strata/core/status.hpp"
#include "strata/hal/video_source.hpp"

namespace strata::hal::linux_backend {

core::InitResult<std::unique_ptr<VideoSource>> open_video(const VideoConfig& config);

}  // namespace strata::hal::linux_backend
