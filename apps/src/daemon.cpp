#include "strata/apps/daemon.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <optional>

#include "strata/apps/device_runtime.hpp"
#include "strata/apps/health_task.hpp"
#include "strata/apps/map_exports.hpp"
#include "strata/apps/mapping/mapping_task.hpp"
#include "strata/apps/navigation/navigation_task.hpp"
#include "strata/apps/recorder.hpp"
#include "strata/apps/replay_session.hpp"
#include "strata/apps/sim_scenario.hpp"
#include "strata/apps/truth_task.hpp"
#include "strata/apps/run_summary_json.hpp"
#include "strata/apps/sd_notify.hpp"
#include "strata/core/alloc_guard.hpp"
#include "strata/core/clock.hpp"
#include "strata/rtos_sim/sim_executive.hpp"
#include "strata/rtos_sim/thread_executive.hpp"

namespace strata::apps {

namespace {

using core::Duration;

// The simulated run advances in slices so the main thread can notice a stop request and report
// progress; a slice is short enough to stop promptly and long enough to cost nothing.
constexpr Duration kSimSlice = Duration::milliseconds(100);
constexpr Duration kLinuxPoll = Duration::milliseconds(100);
constexpr int kHealthPriority = 1;  // below every device task
constexpr Duration kHealthModelledCost = Duration::microseconds(40);
// The recorder runs below every task, health included: a slow disk delays only the log. Its period
// sizes the devices' slot queues (each holds well over one period of its stream).
constexpr int kRecorderPriority = 0;
constexpr Duration kRecorderPeriod = Duration::milliseconds(20);
constexpr Duration kRecorderModelledCost = Duration::microseconds(500);
// The navigation runs after the devices' consumers have handed their samples over, above health.
constexpr int kNavigationPriority = 5;
constexpr Duration kNavigationPeriod = Duration::milliseconds(10);
constexpr Duration kNavigationModelledCost = Duration::microseconds(400);
// The mapper runs after the navigation has published the poses it needs; its tile I/O below every
// task, with the recorder (on threads it blocks on the disk, holding up nothing).
constexpr int kMappingPriority = 3;
constexpr Duration kMappingPeriod = Duration::milliseconds(20);
constexpr Duration kMappingModelledCost = Duration::milliseconds(2);
constexpr int kTileIoPriority = 0;
constexpr Duration kTileIoPeriod = Duration::milliseconds(20);
constexpr Duration kTileIoModelledCost = Duration::microseconds(300);
// Simulation only: the truth poses go to the log beside the sensors, below them.
constexpr int kTruthPriority = 1;
constexpr Duration kTruthModelledCost = Duration::microseconds(5);

void sleep_for(Duration d) {
  timespec ts{static_cast<time_t>(d.ns / 1'000'000'000), static_cast<long>(d.ns % 1'000'000'000)};
  while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
  }
}

}  // namespace

struct Daemon::Impl {
  DaemonConfig config;
  core::SimulatedClock sim_clock;
  core::MonotonicClock linux_clock;
  std::unique_ptr<rtos_sim::SimExecutive> sim;
  std::unique_ptr<rtos_sim::ThreadExecutive> threads;
  rtos_sim::Executive* executive = nullptr;
  std::vector<std::unique_ptr<DeviceRuntime>> devices;
  SystemdNotifier notifier;
  std::unique_ptr<HealthTask> health;
  std::unique_ptr<Recorder> recorder;  // with `record:` only
  std::unique_ptr<ReplaySession> replay;  // backend: replay only
  std::unique_ptr<SimScenario> scenario;  // sim backend with `sim:` only
  std::unique_ptr<TruthTask> truth;       // with `sim:`, and `record:` or `mapping: {pose: truth}`
  std::unique_ptr<NavigationTask> navigation;  // with `navigation:`
  std::unique_ptr<MappingTask> mapping;        // with `mapping:`
  int health_fd = -1;
  std::int64_t run_start_ns = 0;  // the clock when the tasks started

  ~Impl() {
    if (health_fd >= 0) ::close(health_fd);
  }
  const core::Clock& clock() const {
    return simulated_time(config.backend) ? static_cast<const core::Clock&>(sim_clock) : linux_clock;
  }
  core::InitStatus init();
  void run_sim(const std::atomic<bool>& stop, const ProgressFn& progress);
  void run_linux(const std::atomic<bool>& stop);
  MappingSummary finish_mapping(std::vector<std::string>& warnings);
};

core::InitStatus Daemon::Impl::init() {
  std::error_code ec;
  std::filesystem::create_directories(config.output_dir, ec);
  if (ec) {
    return core::InitError{core::ErrorCode::io_error,
                           "output_dir " + config.output_dir.string() + ": cannot create: " + ec.message()};
  }
  const std::filesystem::path health_path = config.output_dir / "health.jsonl";
  health_fd = ::open(health_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (health_fd < 0) return core::os_error("health log " + health_path.string(), "open", errno);

  if (config.backend == Backend::replay) {
    // The replay's clock starts where the recording's did, so the tasks run on the same schedule.
    STRATA_TRY(session, ReplaySession::open(config.replay.log, sim_clock));
    replay = std::move(session);
    sim_clock.advance_to(replay->clock_start());
  }
  if (simulated_time(config.backend)) {
    sim = std::make_unique<rtos_sim::SimExecutive>(sim_clock, config.run.seed);
    executive = sim.get();
  } else {
    threads = std::make_unique<rtos_sim::ThreadExecutive>(
        linux_clock, rtos_sim::ThreadOptions{config.scheduler.realtime, config.scheduler.lock_memory, 0});
    executive = threads.get();
  }

  if (config.record.enabled()) recorder = std::make_unique<Recorder>(config.record);
  if (config.sim.enabled()) {
    STRATA_TRY(built, SimScenario::create(config.sim, config.run.seed));
    scenario = std::move(built);
    // Without a duration the run flies the whole flight.
    if (config.run.duration.ns == 0) config.run.duration = Duration::from_seconds(scenario->duration_s());
  }
  if (config.navigation.enabled()) {
    STRATA_TRY(task, NavigationTask::create(config.navigation));
    navigation = std::move(task);
    if (recorder) STRATA_CHECK(navigation->attach_recorder(*recorder));
  }
  if (scenario && (recorder || (config.mapping.enabled() && config.mapping.pose == MapPoseSource::truth))) {
    truth = std::make_unique<TruthTask>(*scenario);
    if (recorder) STRATA_CHECK(truth->attach_recorder(*recorder));
  }
  if (config.mapping.enabled()) {
    // The map frame is the navigation's world: local ENU at its origin, anchored there.
    std::optional<mapper::GeodeticAnchor> anchor;
    if (config.navigation.has_origin) {
      anchor = mapper::GeodeticAnchor{config.navigation.origin_latitude_deg, config.navigation.origin_longitude_deg,
                                      config.navigation.origin_height_m};
    }
    STRATA_TRY(task, MappingTask::create(config.mapping, anchor));
    mapping = std::move(task);
    if (config.mapping.pose == MapPoseSource::truth) {
      truth->set_pose_output(mapping->pose_input());
    } else {
      navigation->set_pose_output(mapping->pose_input());
    }
  }
  const DeviceContext context{config.backend,   &clock(),          config.run.seed, config.source,
                              recorder.get(),   replay.get(),      scenario.get(),  navigation.get(),
                              config.navigation, mapping.get(),    config.mapping};
  for (const DeviceConfig& d : config.devices) {
    STRATA_TRY(device, make_device(d, context));
    STRATA_CHECK(device->register_tasks(*executive));
    devices.push_back(std::move(device));
  }
  if (replay) {
    // Without a duration the replay runs to the end of the log.
    if (config.run.duration.ns == 0) config.run.duration = Duration{replay->log_end().ns - sim_clock.now().ns + 1};
  }

  // The watchdog is fed on every health run, so the task runs at least twice per watchdog interval.
  Duration health_period = config.health.period;
  const Duration watchdog = notifier.watchdog_interval();
  if (watchdog.ns > 0 && watchdog / 2 < health_period) health_period = watchdog / 2;
  health = std::make_unique<HealthTask>(*executive, devices, notifier, health_fd,
                                        config.health.print ? STDOUT_FILENO : -1, health_period, config.health.period);
  auto add_task = [&](core::Task* task, Duration period, int priority, Duration cost) {
    rtos_sim::TaskSpec spec;
    spec.task = task;
    spec.period = period;
    spec.priority = priority;
    spec.cost = cost;
    spec.cpu = config.scheduler.cpu;
    return executive->add_task(spec);
  };
  STRATA_CHECK(add_task(health.get(), health_period, kHealthPriority, kHealthModelledCost));
  if (navigation) {
    STRATA_CHECK(add_task(navigation.get(), kNavigationPeriod, kNavigationPriority, kNavigationModelledCost));
  }
  if (truth) STRATA_CHECK(add_task(truth.get(), TruthTask::kPeriod, kTruthPriority, kTruthModelledCost));
  if (mapping) {
    STRATA_CHECK(add_task(mapping.get(), kMappingPeriod, kMappingPriority, kMappingModelledCost));
    STRATA_CHECK(add_task(&mapping->io_task(), kTileIoPeriod, kTileIoPriority, kTileIoModelledCost));
  }
  if (recorder) {
    STRATA_CHECK(recorder->open());
    STRATA_CHECK(add_task(recorder.get(), kRecorderPeriod, kRecorderPriority, kRecorderModelledCost));
  }
  return core::Ok{};
}

void Daemon::Impl::run_sim(const std::atomic<bool>& stop, const ProgressFn& progress) {
  const Duration duration = config.run.duration;
  timespec wall_start{};
  clock_gettime(CLOCK_MONOTONIC, &wall_start);
  const std::int64_t wall_start_ns = wall_start.tv_sec * 1'000'000'000LL + wall_start.tv_nsec;
  while (!stop.load(std::memory_order_relaxed)) {
    const Duration elapsed = sim->elapsed();
    if (duration.ns > 0 && elapsed >= duration) break;
    Duration slice = kSimSlice;
    if (duration.ns > 0 && duration - elapsed < slice) slice = duration - elapsed;
    sim->run_for(slice);
    if (config.run.pace == Pace::realtime) {
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      const std::int64_t wall_elapsed = now.tv_sec * 1'000'000'000LL + now.tv_nsec - wall_start_ns;
      const auto due_ns = static_cast<std::int64_t>(static_cast<double>(sim->elapsed().ns) / config.run.speed);
      if (due_ns > wall_elapsed) sleep_for(Duration{due_ns - wall_elapsed});
    }
    if (progress) progress(duration.ns > 0 ? sim->elapsed().to_seconds() / duration.to_seconds() : -1.0);
  }
}

// After the tasks have stopped: the last samples in, every tile on disk, then the configured exports.
MappingSummary Daemon::Impl::finish_mapping(std::vector<std::string>& warnings) {
  MappingSummary m;
  m.enabled = true;
  m.dir = config.mapping.dir.string();
  const core::InitStatus flushed = mapping->finish();
  m.flushed = flushed.ok();
  if (!flushed.ok()) warnings.push_back("mapping: " + flushed.error().message);
  const MappingStatus s = mapping->status();
  m.poses = s.poses;
  m.scans = s.scans;
  m.depth_frames = s.depth_frames;
  m.camera_frames = s.camera_frames;
  m.input_drops = s.input_drops;
  m.no_pose = s.no_pose;
  m.pose_too_old = s.pose_too_old;
  m.pose_gap = s.pose_gap;
  m.bad_frames = s.bad_frames;
  m.rays = s.map.rays_integrated;
  m.depth_points = s.map.depth_points_used;
  m.ortho_cells = s.map.ortho_cells_written;
  m.ortho_frames_without_dsm = s.map.ortho_frames_without_dsm;
  m.cell_updates = s.map.cell_updates;
  m.cell_updates_deferred = s.map.cell_updates_deferred;
  m.tiles_evicted = s.pool.tiles_evicted;
  m.tile_write_failures = s.pool.write_failures;
  m.tiles_damaged = s.pool.loads_damaged;
  m.tile_slots = s.tile_slots;
  m.resident_bytes = s.resident_bytes;
  mapper::TileStore& store = mapping->store();
  m.tiles_stored = store.list_tiles().size();
  if (s.no_pose > 0 && s.poses == 0) warnings.push_back("mapping: no pose ever came (navigation never aligned?): nothing was mapped");
  if (config.mapping.exports.to.empty()) return m;
  m.exported_to = config.mapping.exports.to.string();
  MapLayers layers;
  std::string unknown;  // checked when the config was read
  if (config.mapping.exports.layers.empty()) {
    layers = default_map_layers(store, stdout);
  } else {
    (void)add_map_layers(config.mapping.exports.layers, layers, unknown);
  }
  const std::vector<std::string> failures = export_map_layers(store, config.mapping.exports.to, layers, MapExportOptions{}, stdout);
  m.exported = failures.empty();
  for (const std::string& f : failures) warnings.push_back("mapping export: " + f);
  return m;
}

void Daemon::Impl::run_linux(const std::atomic<bool>& stop) {
  const Duration duration = config.run.duration;
  while (!stop.load(std::memory_order_relaxed)) {
    if (duration.ns > 0 && threads->elapsed() >= duration) break;
    sleep_for(kLinuxPoll);
  }
  threads->request_stop();
  threads->join();
}

Daemon::Daemon(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Daemon::~Daemon() = default;

core::InitResult<std::unique_ptr<Daemon>> Daemon::create(const DaemonConfig& config) {
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  STRATA_CHECK(impl->init());
  return std::unique_ptr<Daemon>(new Daemon(std::move(impl)));
}

core::InitResult<RunSummary> Daemon::run(const std::atomic<bool>& stop_requested, const ProgressFn& progress) {
  Impl& d = *impl_;
  RunSummary summary;
  if (d.threads) {
    STRATA_CHECK(d.threads->start());
    summary.warnings = d.threads->warnings();
  }
  d.run_start_ns = d.clock().now().ns;
  // Start-up is over: from here on the steady state must not touch the heap.
  core::AllocationGuard::freeze();
  d.notifier.ready();
  if (d.sim) {
    d.run_sim(stop_requested, progress);
  } else {
    d.run_linux(stop_requested);
  }
  summary.allocations_after_startup = core::AllocationGuard::allocations_since_freeze();
  core::AllocationGuard::thaw();
  d.notifier.stopping();

  summary.ran_for = d.executive->elapsed();
  summary.health_reports = d.health->reports();
  for (std::size_t i = 0; i < d.executive->task_count(); ++i) {
    summary.deadline_misses += d.executive->stats(static_cast<core::TaskId>(i)).deadline_misses;
  }
  if (::fsync(d.health_fd) != 0 && errno != EINVAL) {
    return core::os_error("health log " + (d.config.output_dir / "health.jsonl").string(), "fsync", errno);
  }
  if (d.recorder) {
    // The tasks have stopped: what is still queued goes into the log, then its summary and footer.
    const core::InitStatus closed = d.recorder->finish();
    const RecordTotals t = d.recorder->totals();
    summary.record = RecordSummary{true, d.config.record.path.string(), t.messages, t.drops, t.write_errors, t.chunks,
                                   t.bytes, closed.ok(), {}};
    for (const auto& stream : d.recorder->streams()) {
      if (stream->drops() > 0) summary.record.stream_drops.emplace_back(std::string(stream->name()), stream->drops());
    }
    if (!closed.ok()) summary.warnings.push_back(closed.error().message);
  }
  if (d.replay) {
    ReplaySummary& r = summary.replay;
    r.enabled = true;
    for (const auto& channel : d.replay->channels()) {
      const hal::io_log::ReplayCounters& c = channel->counters();
      r.data_events += c.data_events;
      r.transactions += c.transactions;
      r.divergences += c.divergences;
      r.log_exhausted += c.log_exhausted;
      r.refused += channel->overflows();
    }
    r.undecodable = d.replay->feed().counters().undecodable;
    r.refused += d.replay->feed().counters().refused;
    if (r.divergences > 0) {
      summary.warnings.push_back("replay: " + std::to_string(r.divergences) +
                                 " driver calls differed from the log (the drivers or their configuration changed?)");
    }
  }
  if (d.navigation) {
    const NavigationStatus n = d.navigation->status();
    const double aligned_at_s = n.aligned ? (n.aligned_at.ns - d.run_start_ns) * 1e-9 : 0.0;
    summary.navigation = NavigationSummary{true,          n.aligned,     aligned_at_s,     n.imu_samples,    n.imu_rejected,
                                           n.fixes,       n.fixes_unusable, n.fixes_fused, n.fixes_rejected, n.fixes_gated,
                                           n.input_drops, n.poses,   n.gyro_calibrated, n.gyro_still_s};
    if (!n.aligned) summary.warnings.push_back("navigation: never aligned (the vehicle did not fly steadily faster than align_speed_m_s)");
    if (n.aligned && !n.gyro_calibrated) {
      summary.warnings.push_back("navigation: started in the air (no 3 s at rest before moving): the gyroscope offset was "
                                 "learnt in flight, and the heading wanders on straight lines until the first turns");
    }
  }
  if (d.mapping) summary.mapping = d.finish_mapping(summary.warnings);
  // The summary records the devices as they ran; then they are put in a safe state.
  const core::InitStatus written = write_run_summary(d.config, *d.executive, d.devices, summary);
  for (auto& device : d.devices) device->shutdown();
  if (!written.ok()) return written.error();
  return summary;
}

}  // namespace strata::apps
