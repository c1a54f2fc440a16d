#pragma once
// stratad's configuration: loaded and checked once at start-up. Every error names the file, the key
// and, where yaml-cpp knows it, the line. The schema is documented in docs/configuration.md.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "strata/core/mcap/format.hpp"
#include "strata/core/status.hpp"
#include "strata/core/time.hpp"

namespace strata::apps {

// replay: the drivers run on simulated time against a log's device channels (docs/recording.md).
enum class Backend : std::uint8_t { sim, linux_os, replay };
const char* to_string(Backend backend);  // as the config spells it: sim, linux, replay
// Backends whose time is simulated (rtos_sim), as opposed to the wall clock.
inline bool simulated_time(Backend b) { return b != Backend::linux_os; }
enum class Pace : std::uint8_t { fast, realtime };

struct RunConfig {
  core::Duration duration{};  // 0: until SIGINT/SIGTERM
  Pace pace = Pace::fast;     // sim backend: as fast as possible, or paced to the wall clock
  double speed = 1.0;         // pace realtime: simulated seconds per wall-clock second
  std::uint64_t seed = 1;     // sim backend: seeds every random choice (noise, faults)
};

struct HealthConfig {
  core::Duration period = core::Duration::seconds(1);
  bool print = true;  // the health line on stdout (it is always written to health.jsonl)
};

struct SchedulerConfig {
  bool realtime = true;     // linux backend: SCHED_FIFO when permitted
  bool lock_memory = true;  // linux backend: mlockall when permitted
  int cpu = -1;             // linux backend: pin every task to this CPU (-1: any)
};

// `record:` - every typed sample of every device also goes into one MCAP log (docs/recording.md).
struct RecordConfig {
  std::filesystem::path path;  // empty: no recording; a relative path is relative to output_dir
  core::mcap::Compression compression = core::mcap::Compression::zstd;
  std::size_t chunk_bytes = 1u << 20;  // a chunk is written (and synced) once its records reach this
  bool device_io = true;  // also the device channels: every call at each device's HAL boundary
  bool enabled() const { return !path.empty(); }
};

// `sim:` - the world and flight the emulators follow (sim backend only; apps/sim_scenario.hpp).
struct ScenarioConfig {
  std::string world;   // mine | field | room; empty: no scenario (each emulator's own fixed scene)
  std::string flight;  // e.g. roadway, survey-100, hover; empty: the world's default flight
  bool enabled() const { return !world.empty(); }
};

// `navigation:` - the inertial navigation in the daemon: an IMU and a GNSS receiver fused by the
// estimator (apps/navigation/navigation_task.hpp).
struct NavigationConfig {
  std::string imu;   // a bmi055 device; empty: no navigation
  std::string gnss;  // a gnss device
  // The local frame's origin (WGS84, ellipsoidal height); without one, the first good fix.
  bool has_origin = false;
  double origin_latitude_deg = 0.0, origin_longitude_deg = 0.0, origin_height_m = 0.0;
  double pose_rate_hz = 50.0;  // the pose stream (/navigation/pose in the log)
  double align_speed_m_s = 3.0;  // heading is taken from the GNSS course once faster than this
  bool enabled() const { return !imu.empty(); }
};

// `mapping:` - the tiled map the daemon builds in flight (apps/mapping/mapping_task.hpp), from the
// named devices' samples at the poses of `pose`.
enum class MapPoseSource : std::uint8_t {
  navigation,  // the daemon's navigation (needs `navigation:`)
  truth,       // the simulated flight's true pose (backend sim with `sim:`): the mapper's own error
};

struct MapExportConfig {
  std::filesystem::path to;         // empty: no export at shutdown; relative to output_dir
  std::vector<std::string> layers;  // empty: every layer the map and the build can give
};

struct MappingConfig {
  std::filesystem::path dir;  // the map directory (tiles + map.txt); empty: no mapping
  double resolution_m = 0.1;
  std::size_t budget_mib = 64;
  MapPoseSource pose = MapPoseSource::navigation;
  std::string lidar, depth, camera;  // rplidar, d435i and gimbal devices feeding the map (each optional)
  // Where the DSM has no height the orthophoto drapes onto the plane at this world height (NaN: only
  // onto the DSM). A flat-ground survey without a surface model.
  double ground_height_m = std::numeric_limits<double>::quiet_NaN();
  // Depth points higher than the camera by more than this give no height (a ceiling or a roof is not
  // the surface seen from above); they still mark obstacles.
  double depth_height_above_camera_m = 0.0;
  double prefetch_radius_m = 0.0;  // 0: from the sensors (the camera's footprint, the depth/lidar range)
  double flush_period_s = 5.0;     // dirty tiles go to disk at least this often (what a power cut can lose)
  MapExportConfig exports;
  bool enabled() const { return !dir.empty(); }
};

// `replay:` (backend: replay) - the log whose device channels answer the drivers.
struct ReplayConfig {
  std::filesystem::path log;
};

// One configured device. Its kind-specific settings stay a YAML node until the driver for that kind
// parses them (each driver checks its own keys).
struct DeviceConfig {
  std::string name;  // unique, used in health lines and errors
  std::string kind;  // e.g. rplidar
  YAML::Node settings;
};

struct DaemonConfig {
  std::filesystem::path source;      // the file it came from
  Backend backend = Backend::sim;
  std::filesystem::path output_dir;  // relative paths are relative to the working directory
  RunConfig run;
  HealthConfig health;
  SchedulerConfig scheduler;
  RecordConfig record;
  ReplayConfig replay;
  ScenarioConfig sim;
  NavigationConfig navigation;
  MappingConfig mapping;
  std::vector<DeviceConfig> devices;
};

core::InitResult<DaemonConfig> load_config(const std::filesystem::path& file);
core::InitResult<DaemonConfig> parse_config(const std::string& yaml_text, const std::filesystem::path& source);

// Helpers for kind-specific parsers: errors read "config FILE: KEY ...: ... (line N)".
class ConfigReader {
 public:
  ConfigReader(const std::filesystem::path& source, std::string prefix) : source_(source), prefix_(std::move(prefix)) {}
  core::InitError error(const YAML::Node& at, const std::string& key, const std::string& what) const;
  // Fails on keys not in `allowed`, so that a typo is never silently ignored.
  core::InitStatus only_keys(const YAML::Node& map, const std::vector<std::string>& allowed) const;
  core::InitResult<std::string> string_or(const YAML::Node& map, const std::string& key, std::string fallback) const;
  core::InitResult<double> number_or(const YAML::Node& map, const std::string& key, double fallback, double min,
                                     double max) const;
  core::InitResult<std::int64_t> integer_or(const YAML::Node& map, const std::string& key, std::int64_t fallback,
                                            std::int64_t min, std::int64_t max) const;
  core::InitResult<bool> bool_or(const YAML::Node& map, const std::string& key, bool fallback) const;
  std::string key_path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  const std::filesystem::path& source() const { return source_; }

 private:
  std::filesystem::path source_;
  std::string prefix_;
};

}  // namespace strata::apps
