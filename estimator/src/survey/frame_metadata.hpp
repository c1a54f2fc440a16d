#pragma once
// Inside survey/: one image's tags with both of its clocks, so that the folder scan can order every
// frame by one clock, and the file reading the scan and the image loader share.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include "strata/estimator/survey/image_folder.hpp"

namespace strata::estimator::survey::detail {

struct FrameMetadata {
  SurveyFrame frame;                           // capture_time and utc_time not yet chosen
  std::optional<core::Timestamp> utc;          // senseFly XMP UTCTime, else EXIF GPS date and time
  std::optional<core::Timestamp> camera_clock; // EXIF DateTimeOriginal (+ SubSecTimeOriginal)
};

FrameResult<FrameMetadata> read_frame_metadata(std::span<const std::uint8_t> bytes, const std::filesystem::path& path);

FrameResult<std::vector<std::uint8_t>> read_file_bytes(const std::filesystem::path& path);

}  // namespace strata::estimator::survey::detail
