#pragma once
// The survey's input stage: a folder of geotagged JPEGs as SurveyFrames in capture order, and one
// frame's pixels (docs/survey.md, "Input: geotagged images"). Offline tooling: allocates freely.
//
// Tags are read with exiv2: EXIF GPS, focal length and focal-plane resolution, DateTimeOriginal;
// senseFly's and DJI's XMP attitude (and their XMP position where EXIF has none); a UTC time from
// senseFly's XMP UTCTime or EXIF's GPS date and time stamps. The pixel size is the JPEG frame
// header's. A file that cannot be used is reported with its name and the reason, counted and skipped.
// Nothing here throws: exiv2's and OpenCV's exceptions are caught and become errors.
//
// The build needs OpenCV and exiv2; without them (the aarch64 cross build) every call returns
// "this build has no survey pipeline (needs OpenCV and exiv2)".
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "strata/core/status.hpp"
#include "strata/estimator/survey/posed_view.hpp"
#include "strata/estimator/survey/survey_frame.hpp"

namespace strata::estimator::survey {

bool survey_input_available();

// Why a file was not made a frame.
enum class FrameProblem : std::uint8_t {
  unreadable_file,   // the OS would not read it, or this build cannot
  not_a_jpeg,
  corrupt_jpeg,      // truncated or malformed marker structure, or pixels that do not decode
  bad_metadata,      // exiv2 could not parse the tags, or a tag is malformed
  no_gps,            // no usable position (missing, malformed, out of range or 0°, 0°)
  no_capture_time,   // neither DateTimeOriginal nor a UTC time
  duplicate,         // same capture time, position and size as a frame already kept
};
constexpr std::size_t kFrameProblemCount = 7;
const char* to_string(FrameProblem problem);

struct FrameError {
  FrameProblem problem = FrameProblem::unreadable_file;
  std::string message;  // "<file name>: what was wrong"
};
template <typename T>
using FrameResult = core::Result<T, FrameError>;

// One image's frame. capture_time is the UTC time when the tags give one, else the camera clock.
FrameResult<SurveyFrame> read_survey_frame(const std::filesystem::path& path);
// The same from the file's bytes (the fuzz target's entry); `path` only names the frame.
FrameResult<SurveyFrame> survey_frame_from_bytes(std::span<const std::uint8_t> bytes, const std::filesystem::path& path);

struct SkippedFile {
  std::filesystem::path path;
  FrameProblem problem = FrameProblem::unreadable_file;
  std::string message;
};

struct ImageFolder {
  // In capture order: by UTC when every frame has a UTC time, else all by the camera clock (then
  // every frame's utc_time is false); equal times by file name.
  std::vector<SurveyFrame> frames;
  bool utc_time = false;
  std::vector<SkippedFile> skipped;                      // in file-name order
  std::array<std::uint64_t, kFrameProblemCount> skipped_by_problem{};  // indexed by FrameProblem

  std::uint64_t skipped_count(FrameProblem p) const { return skipped_by_problem[static_cast<std::size_t>(p)]; }
};

// Every regular file of `dir` whose name does not start with '.' (not recursive). An error only
// when the folder cannot be listed; a folder without a usable image gives no frames.
core::InitResult<ImageFolder> scan_image_folder(const std::filesystem::path& dir);

struct SurveyImage {
  Image8 grey;               // one channel
  Image8 rgb;                // three channels, R G B
  // Each output pixel is the mean of a downscale × downscale block of stored pixels (the right and
  // bottom remainders are cropped), so pixel-centre coordinates map as u' = (u + 0.5) / k - 0.5 and
  // the focal length in pixels divides by k.
  int downscale = 1;          // 0 after load_survey_image_at_width
  double scale = 1.0;         // output pixels per stored pixel
  NominalCamera camera;      // the frame's, for the output size
};

// The frame's pixels (EXIF orientation ignored: intrinsics are those of the stored pixels), reduced
// by the smallest integer factor that brings the width to at most max_width_px (0: full size).
// A truncated or undecodable file, or one whose size no longer matches the frame, is an error
// naming the file.
core::InitResult<SurveyImage> load_survey_image(const SurveyFrame& frame, int max_width_px = 0);
// The same, resampled (area average) to exactly width_px wide and the height that keeps the aspect
// ratio: frames of one camera stored at different sizes (Seneca's first) then share one camera model.
// Pixel centres map as u' = (u + 0.5) * scale - 0.5; the focal length in pixels scales by `scale`.
core::InitResult<SurveyImage> load_survey_image_at_width(const SurveyFrame& frame, int width_px);

}  // namespace strata::estimator::survey
