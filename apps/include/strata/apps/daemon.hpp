#pragma once
// The job stratad does, as a library so that tests and `strata run` drive exactly the same code:
// open the configured devices on the chosen backend, run their tasks and the health task, stop on
// request or after the configured duration, shut the devices down and write the run summary.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "strata/apps/config.hpp"
#include "strata/core/status.hpp"
#include "strata/core/time.hpp"

namespace strata::apps {

struct RecordSummary {
  bool enabled = false;
  std::string path;
  std::uint64_t messages = 0;      // written into the log
  std::uint64_t drops = 0;         // refused by a full slot queue or too large for a slot
  std::uint64_t write_errors = 0;  // refused by the writer
  std::uint64_t chunks = 0;
  std::uint64_t bytes = 0;
  bool closed = false;  // summary and footer written (the reason is in warnings when not)
  std::vector<std::pair<std::string, std::uint64_t>> stream_drops;  // the streams that dropped, and how many
};

// `navigation:` - how the inertial navigation ran.
struct NavigationSummary {
  bool enabled = false;
  bool aligned = false;
  double aligned_at_s = 0.0;  // run time of the alignment
  std::uint64_t imu_samples = 0, imu_rejected = 0;
  std::uint64_t fixes = 0, fixes_unusable = 0, fixes_fused = 0, fixes_rejected = 0, fixes_gated = 0;
  std::uint64_t input_drops = 0, poses = 0;
  bool gyro_calibrated = false;  // the gyroscope offset was measured at rest before the alignment
  double gyro_still_s = 0.0;
};

// `mapping:` - what the mapper took and made, and the exports at shutdown.
struct MappingSummary {
  bool enabled = false;
  std::string dir;
  std::uint64_t poses = 0, scans = 0, depth_frames = 0, camera_frames = 0;
  std::uint64_t input_drops = 0, no_pose = 0, pose_too_old = 0, pose_gap = 0, bad_frames = 0;
  std::uint64_t rays = 0, depth_points = 0, ortho_cells = 0, ortho_frames_without_dsm = 0;
  std::uint64_t cell_updates = 0, cell_updates_deferred = 0;
  std::uint64_t tiles_stored = 0, tiles_evicted = 0, tile_write_failures = 0, tiles_damaged = 0;
  std::size_t tile_slots = 0, resident_bytes = 0;
  bool flushed = false;                // every tile on disk at the end
  std::string exported_to;             // empty: no export configured
  bool exported = false;
};

// backend: replay - how the log answered the drivers, all devices together.
struct ReplaySummary {
  bool enabled = false;
  std::uint64_t data_events = 0;   // data handed to the drivers
  std::uint64_t transactions = 0;  // calls answered from the log
  std::uint64_t divergences = 0;   // calls that differ from the logged ones
  std::uint64_t log_exhausted = 0; // calls made after the log's last answer for their interface
  std::uint64_t undecodable = 0;   // device messages that are not DeviceIo
  std::uint64_t refused = 0;       // events a full replay queue refused
};

struct RunSummary {
  core::Duration ran_for{};
  std::uint64_t allocations_after_startup = 0;  // must stay 0: the steady state allocates nothing
  std::uint64_t health_reports = 0;
  std::uint64_t deadline_misses = 0;
  std::vector<std::string> warnings;  // e.g. SCHED_FIFO not permitted
  RecordSummary record;
  ReplaySummary replay;
  NavigationSummary navigation;
  MappingSummary mapping;
};

// Called from the main thread after each slice of a simulated run: the fraction done in [0, 1], or
// -1 when the run has no fixed duration.
using ProgressFn = std::function<void(double fraction)>;

class Daemon {
 public:
  static core::InitResult<std::unique_ptr<Daemon>> create(const DaemonConfig& config);
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  // Runs until stop_requested becomes true or the configured duration has passed. Writes
  // output_dir/health.jsonl while running and output_dir/summary.json at the end; with `record:`
  // also the MCAP log, closed (summary and footer) when the run ends; with `mapping:` the map
  // directory, flushed when the run ends, and its exports when configured.
  core::InitResult<RunSummary> run(const std::atomic<bool>& stop_requested, const ProgressFn& progress = {});

 private:
  struct Impl;
  explicit Daemon(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace strata::apps
