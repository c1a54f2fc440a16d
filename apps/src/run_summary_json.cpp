#include "strata/apps/run_summary_json.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <sstream>

namespace strata::apps {

std::string json_quote(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
          out += escaped;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

core::InitStatus write_run_summary(const DaemonConfig& config, const rtos_sim::Executive& executive,
                                   std::span<const std::unique_ptr<DeviceRuntime>> devices, const RunSummary& summary) {
  std::ostringstream j;
  j.precision(9);
  j << "{\n  \"config\": " << json_quote(config.source.string()) << ",\n"
    << "  \"backend\": \"" << to_string(config.backend) << "\",\n"
    << "  \"seed\": " << config.run.seed << ",\n"
    << "  \"ran_for_s\": " << summary.ran_for.to_seconds() << ",\n"
    << "  \"allocations_after_startup\": " << summary.allocations_after_startup << ",\n"
    << "  \"health_reports\": " << summary.health_reports << ",\n"
    << "  \"deadline_misses\": " << summary.deadline_misses << ",\n  \"warnings\": [";
  for (std::size_t i = 0; i < summary.warnings.size(); ++i) j << (i ? ", " : "") << json_quote(summary.warnings[i]);
  j << "],\n  \"tasks\": [";
  for (std::size_t i = 0; i < executive.task_count(); ++i) {
    const auto id = static_cast<core::TaskId>(i);
    const rtos_sim::TaskStats s = executive.stats(id);
    j << (i ? "," : "") << "\n    {\"name\": " << json_quote(executive.task_name(id)) << ", \"releases\": " << s.releases
      << ", \"completions\": " << s.completions << ", \"deadline_misses\": " << s.deadline_misses
      << ", \"skipped_releases\": " << s.skipped_releases << ", \"utilisation\": " << s.utilisation(summary.ran_for)
      << ", \"worst_response_ms\": " << s.worst_response.to_milliseconds()
      << ", \"mean_response_ms\": " << s.mean_response().to_milliseconds()
      << ", \"start_jitter_ms\": " << s.start_jitter.to_milliseconds() << "}";
  }
  j << "\n  ],\n  \"devices\": [";
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const DeviceHealth h = devices[i]->health();
    j << (i ? "," : "") << "\n    {\"name\": " << json_quote(devices[i]->name()) << ", \"kind\": "
      << json_quote(devices[i]->kind()) << ", \"samples\": " << h.samples << ", \"drops\": " << h.drops
      << ", \"errors\": " << h.errors << ", \"connected\": " << (h.connected ? "true" : "false")
      << ", \"record_drops\": " << h.record_drops << "}";
  }
  j << "\n  ]";
  const RecordSummary& r = summary.record;
  if (r.enabled) {
    j << ",\n  \"record\": {\"path\": " << json_quote(r.path) << ", \"messages\": " << r.messages
      << ", \"drops\": " << r.drops << ", \"write_errors\": " << r.write_errors << ", \"chunks\": " << r.chunks
      << ", \"bytes\": " << r.bytes << ", \"closed\": " << (r.closed ? "true" : "false") << ", \"stream_drops\": {";
    for (std::size_t i = 0; i < r.stream_drops.size(); ++i) {
      j << (i ? ", " : "") << json_quote(r.stream_drops[i].first) << ": " << r.stream_drops[i].second;
    }
    j << "}}";
  }
  const NavigationSummary& n = summary.navigation;
  if (n.enabled) {
    j << ",\n  \"navigation\": {\"aligned\": " << (n.aligned ? "true" : "false") << ", \"aligned_at_s\": " << n.aligned_at_s
      << ", \"imu_samples\": " << n.imu_samples << ", \"imu_rejected\": " << n.imu_rejected << ", \"fixes\": " << n.fixes
      << ", \"fixes_unusable\": " << n.fixes_unusable << ", \"fixes_fused\": " << n.fixes_fused
      << ", \"fixes_rejected\": " << n.fixes_rejected << ", \"fixes_gated\": " << n.fixes_gated
      << ", \"input_drops\": " << n.input_drops << ", \"poses\": " << n.poses
      << ", \"gyro_calibrated\": " << (n.gyro_calibrated ? "true" : "false") << ", \"gyro_still_s\": " << n.gyro_still_s << "}";
  }
  const MappingSummary& m = summary.mapping;
  if (m.enabled) {
    j << ",\n  \"mapping\": {\"dir\": " << json_quote(m.dir) << ", \"poses\": " << m.poses << ", \"scans\": " << m.scans
      << ", \"depth_frames\": " << m.depth_frames << ", \"camera_frames\": " << m.camera_frames
      << ", \"input_drops\": " << m.input_drops << ", \"no_pose\": " << m.no_pose << ", \"pose_too_old\": " << m.pose_too_old
      << ", \"pose_gap\": " << m.pose_gap << ", \"bad_frames\": " << m.bad_frames << ", \"rays\": " << m.rays
      << ", \"depth_points\": " << m.depth_points << ", \"ortho_cells\": " << m.ortho_cells
      << ", \"ortho_frames_without_dsm\": " << m.ortho_frames_without_dsm << ", \"cell_updates\": " << m.cell_updates
      << ", \"cell_updates_deferred\": " << m.cell_updates_deferred << ", \"tiles_stored\": " << m.tiles_stored
      << ", \"tiles_evicted\": " << m.tiles_evicted << ", \"tile_write_failures\": " << m.tile_write_failures
      << ", \"tiles_damaged\": " << m.tiles_damaged << ", \"tile_slots\": " << m.tile_slots
      << ", \"resident_bytes\": " << m.resident_bytes << ", \"flushed\": " << (m.flushed ? "true" : "false");
    if (!m.exported_to.empty()) {
      j << ", \"exported_to\": " << json_quote(m.exported_to) << ", \"exported\": " << (m.exported ? "true" : "false");
    }
    j << "}";
  }
  const ReplaySummary& p = summary.replay;
  if (p.enabled) {
    j << ",\n  \"replay\": {\"log\": " << json_quote(config.replay.log.string()) << ", \"data_events\": " << p.data_events
      << ", \"transactions\": " << p.transactions << ", \"divergences\": " << p.divergences
      << ", \"log_exhausted\": " << p.log_exhausted << ", \"undecodable\": " << p.undecodable
      << ", \"refused\": " << p.refused << "}";
  }
  j << "\n}\n";

  const std::filesystem::path final_path = config.output_dir / "summary.json";
  const std::filesystem::path temp_path = config.output_dir / "summary.json.tmp";
  const std::string text = j.str();
  const int fd = ::open(temp_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return core::os_error("summary " + temp_path.string(), "open", errno);
  const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  const int saved_errno = errno;
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (!written || !synced) return core::os_error("summary " + temp_path.string(), "write", saved_errno);
  if (::rename(temp_path.c_str(), final_path.c_str()) != 0) {
    return core::os_error("summary " + final_path.string(), "rename", errno);
  }
  return core::Ok{};
}

}  // namespace strata::apps
