// A folder of geotagged JPEGs as frames in capture order; what cannot be used is reported and skipped.
#include "strata/estimator/survey/image_folder.hpp"

#include <algorithm>
#include <system_error>

#include "frame_metadata.hpp"

namespace strata::estimator::survey {

namespace {

namespace fs = std::filesystem;

// A single frame's time: UTC when it has one.
SurveyFrame with_best_time(detail::FrameMetadata m) {
  m.frame.utc_time = m.utc.has_value();
  m.frame.capture_time = m.utc ? *m.utc : *m.camera_clock;
  return std::move(m.frame);
}

bool same_shot(const SurveyFrame& a, const SurveyFrame& b) {
  return a.capture_time == b.capture_time && a.gps.latitude_deg == b.gps.latitude_deg &&
         a.gps.longitude_deg == b.gps.longitude_deg && a.gps.altitude_m == b.gps.altitude_m &&
         a.camera.width_px == b.camera.width_px && a.camera.height_px == b.camera.height_px;
}

}  // namespace

bool survey_input_available() { return true; }

FrameResult<SurveyFrame> survey_frame_from_bytes(std::span<const std::uint8_t> bytes, const fs::path& path) {
  auto m = detail::read_frame_metadata(bytes, path);
  if (!m.ok()) return m.error();
  return with_best_time(std::move(m).value());
}

FrameResult<SurveyFrame> read_survey_frame(const fs::path& path) {
  const auto bytes = detail::read_file_bytes(path);
  if (!bytes.ok()) return bytes.error();
  return survey_frame_from_bytes(bytes.value(), path);
}

core::InitResult<ImageFolder> scan_image_folder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return core::InitError{core::ErrorCode::not_found, dir.string() + ": not a folder of images" + (ec ? ": " + ec.message() : "")};
  std::vector<fs::path> files;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::error_code type_ec;
    if (name.empty() || name.front() == '.' || !it->is_regular_file(type_ec)) continue;
    files.push_back(it->path());
  }
  if (ec) return core::InitError{core::ErrorCode::io_error, dir.string() + ": cannot list the folder: " + ec.message()};
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });

  ImageFolder folder;
  const auto skip = [&folder](const fs::path& path, const FrameError& e) {
    folder.skipped.push_back(SkippedFile{path, e.problem, e.message});
    ++folder.skipped_by_problem[static_cast<std::size_t>(e.problem)];
  };
  std::vector<detail::FrameMetadata> read;
  for (const fs::path& path : files) {
    const auto bytes = detail::read_file_bytes(path);
    auto m = bytes.ok() ? detail::read_frame_metadata(bytes.value(), path) : FrameResult<detail::FrameMetadata>(bytes.error());
    if (m.ok()) read.push_back(std::move(m).value());
    else skip(path, m.error());
  }

  // One clock for all: UTC only if every frame has it, otherwise the camera clock, which a frame
  // tagged with UTC alone lacks.
  folder.utc_time = !read.empty() && std::all_of(read.begin(), read.end(), [](const auto& m) { return m.utc.has_value(); });
  std::vector<SurveyFrame> frames;
  for (auto& m : read) {
    if (!folder.utc_time && !m.camera_clock) {
      skip(m.frame.image_path, FrameError{FrameProblem::no_capture_time,
                                          m.frame.image_path.string() + ": no DateTimeOriginal, and not every image has a UTC time to order by"});
      continue;
    }
    m.frame.utc_time = folder.utc_time;
    m.frame.capture_time = folder.utc_time ? *m.utc : *m.camera_clock;
    frames.push_back(std::move(m.frame));
  }
  std::stable_sort(frames.begin(), frames.end(), [](const SurveyFrame& a, const SurveyFrame& b) {
    return a.capture_time != b.capture_time ? a.capture_time < b.capture_time : a.name < b.name;
  });
  for (auto& f : frames) {
    // Only the last kept frames can share f's time: search back while the time is the same.
    const auto earlier = std::find_if(folder.frames.rbegin(), folder.frames.rend(),
                                      [&f](const SurveyFrame& kept) { return kept.capture_time != f.capture_time || same_shot(kept, f); });
    if (earlier != folder.frames.rend() && same_shot(*earlier, f)) {
      skip(f.image_path, FrameError{FrameProblem::duplicate, f.image_path.string() + ": same capture time, position and size as " + earlier->name});
      continue;
    }
    folder.frames.push_back(std::move(f));
  }
  std::stable_sort(folder.skipped.begin(), folder.skipped.end(),
                   [](const SkippedFile& a, const SkippedFile& b) { return a.path.filename() < b.path.filename(); });
  return folder;
}

}  // namespace strata::estimator::survey
