#include "strata/apps/config.hpp"

#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "strata/apps/map_exports.hpp"

namespace strata::apps {

namespace {

using core::ErrorCode;
using core::InitError;

std::string line_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return "";
  return " (line " + std::to_string(mark.line + 1) + ")";
}

// The value at key, or an undefined node when the map or the key is absent (a default-constructed
// YAML::Node is a defined null, which would read as "present").
YAML::Node child(const YAML::Node& map, const std::string& key) {
  if (!map || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  return map[key];
}

}  // namespace

InitError ConfigReader::error(const YAML::Node& at, const std::string& key, const std::string& what) const {
  return InitError{ErrorCode::config_error,
                   "config " + source_.string() + ": " + key_path(key) + ": " + what + line_of(at)};
}

core::InitStatus ConfigReader::only_keys(const YAML::Node& map, const std::vector<std::string>& allowed) const {
  if (!map) return core::Ok{};
  if (!map.IsMap()) return error(map, "", "expected a mapping of keys to values");
  for (const auto& entry : map) {
    const std::string key = entry.first.as<std::string>();
    bool known = false;
    for (const std::string& a : allowed) known |= a == key;
    if (!known) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      return error(entry.first, key, "unknown key (known here: " + list + ")");
    }
  }
  return core::Ok{};
}

core::InitResult<std::string> ConfigReader::string_or(const YAML::Node& map, const std::string& key,
                                                      std::string fallback) const {
  const YAML::Node v = child(map, key);
  if (!v) return fallback;
  if (!v.IsScalar()) return error(v, key, "expected a string");
  return v.as<std::string>();
}

core::InitResult<double> ConfigReader::number_or(const YAML::Node& map, const std::string& key, double fallback,
                                                 double min, double max) const {
  const YAML::Node v = child(map, key);
  if (!v) return fallback;
  double value = 0;
  if (!v.IsScalar() || !YAML::convert<double>::decode(v, value) || value != value) {
    return error(v, key, "expected a number, got '" + (v.IsScalar() ? v.Scalar() : std::string("a structure")) + "'");
  }
  if (value < min || value > max) {
    std::ostringstream range;
    range << "must be between " << min << " and " << max << ", got " << v.Scalar();
    return error(v, key, range.str());
  }
  return value;
}

core::InitResult<std::int64_t> ConfigReader::integer_or(const YAML::Node& map, const std::string& key,
                                                        std::int64_t fallback, std::int64_t min,
                                                        std::int64_t max) const {
  const YAML::Node v = child(map, key);
  if (!v) return fallback;
  long long value = 0;
  if (!v.IsScalar() || !YAML::convert<long long>::decode(v, value)) {
    return error(v, key, "expected a whole number, got '" + (v.IsScalar() ? v.Scalar() : std::string("a structure")) + "'");
  }
  if (value < min || value > max) {
    return error(v, key, "must be between " + std::to_string(min) + " and " + std::to_string(max) + ", got " +
                             std::to_string(value));
  }
  return static_cast<std::int64_t>(value);
}

core::InitResult<bool> ConfigReader::bool_or(const YAML::Node& map, const std::string& key, bool fallback) const {
  const YAML::Node v = child(map, key);
  if (!v) return fallback;
  bool value = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, value)) {
    return error(v, key, "expected true or false, got '" + (v.IsScalar() ? v.Scalar() : std::string("a structure")) + "'");
  }
  return value;
}

namespace {

core::InitStatus read_run(const ConfigReader& r, const YAML::Node& node, RunConfig& out) {
  STRATA_CHECK(r.only_keys(node, {"duration_s", "pace", "speed", "seed"}));
  STRATA_TRY(duration_s, r.number_or(node, "duration_s", 0.0, 0.0, 1e7));
  STRATA_TRY(pace, r.string_or(node, "pace", "fast"));
  STRATA_TRY(seed, r.integer_or(node, "seed", 1, 0, INT64_MAX));
  if (pace != "fast" && pace != "realtime") return r.error(node["pace"], "pace", "must be 'fast' or 'realtime', got '" + pace + "'");
  out.duration = core::Duration::from_seconds(duration_s);
  out.pace = pace == "fast" ? Pace::fast : Pace::realtime;
  out.seed = static_cast<std::uint64_t>(seed);
  STRATA_TRY(speed, r.number_or(node, "speed", 1.0, 0.01, 1000.0));
  out.speed = speed;
  return core::Ok{};
}

core::InitStatus read_health(const ConfigReader& r, const YAML::Node& node, HealthConfig& out) {
  STRATA_CHECK(r.only_keys(node, {"period_ms", "print"}));
  STRATA_TRY(period_ms, r.integer_or(node, "period_ms", 1000, 10, 3'600'000));
  STRATA_TRY(print, r.bool_or(node, "print", true));
  out.period = core::Duration::milliseconds(period_ms);
  out.print = print;
  return core::Ok{};
}

core::InitStatus read_scheduler(const ConfigReader& r, const YAML::Node& node, SchedulerConfig& out) {
  STRATA_CHECK(r.only_keys(node, {"realtime", "lock_memory", "cpu"}));
  STRATA_TRY(realtime, r.bool_or(node, "realtime", true));
  STRATA_TRY(lock_memory, r.bool_or(node, "lock_memory", true));
  STRATA_TRY(cpu, r.integer_or(node, "cpu", -1, -1, 1023));
  out = SchedulerConfig{realtime, lock_memory, static_cast<int>(cpu)};
  return core::Ok{};
}

core::InitStatus read_record(const ConfigReader& r, const YAML::Node& node, const std::filesystem::path& output_dir,
                             RecordConfig& out) {
  if (!node) return core::Ok{};
  STRATA_CHECK(r.only_keys(node, {"path", "compression", "chunk_bytes", "device_io"}));
  STRATA_TRY(path, r.string_or(node, "path", ""));
  if (path.empty()) return r.error(node, "path", "missing (the MCAP log to write, relative to output_dir or absolute)");
  STRATA_TRY(compression, r.string_or(node, "compression", "zstd"));
  const std::optional<core::mcap::Compression> c =
      compression == "none" ? std::optional(core::mcap::Compression::none) : core::mcap::compression_from_name(compression);
  if (compression.empty() || !c) {
    return r.error(node["compression"], "compression", "must be 'zstd', 'lz4' or 'none', got '" + compression + "'");
  }
  STRATA_TRY(chunk_bytes, r.integer_or(node, "chunk_bytes", 1 << 20, 4096, 64 << 20));
  const std::filesystem::path p(path);
  out.path = p.is_absolute() ? p : output_dir / p;
  out.compression = *c;
  out.chunk_bytes = static_cast<std::size_t>(chunk_bytes);
  STRATA_TRY(device_io, r.bool_or(node, "device_io", true));
  out.device_io = device_io;
  return core::Ok{};
}

core::InitStatus read_scenario(const ConfigReader& r, const YAML::Node& node, Backend backend, ScenarioConfig& out) {
  if (!node) return core::Ok{};
  if (backend != Backend::sim) return r.error(node, "", "only with backend: sim");
  if (!node.IsMap()) return r.error(node, "", "expected a mapping with 'world' (e.g. sim: {world: mine, flight: roadway})");
  STRATA_CHECK(r.only_keys(node, {"world", "flight"}));
  STRATA_TRY(world, r.string_or(node, "world", ""));
  if (world != "mine" && world != "field" && world != "room") {
    return r.error(node["world"], "world", "must be 'mine', 'field' or 'room', got '" + world + "'");
  }
  STRATA_TRY(flight, r.string_or(node, "flight", ""));
  out.world = world;
  out.flight = flight;  // checked against the world's flights when the scenario is built
  return core::Ok{};
}

core::InitStatus read_navigation(const ConfigReader& r, const YAML::Node& node, const std::vector<DeviceConfig>& devices,
                                 NavigationConfig& out) {
  if (!node) return core::Ok{};
  if (!node.IsMap()) return r.error(node, "", "expected a mapping with 'imu' and 'gnss' (device names)");
  STRATA_CHECK(r.only_keys(node, {"imu", "gnss", "origin", "pose_rate_hz", "align_speed_m_s"}));
  const auto device_of_kind = [&](const std::string& key, const char* kind) -> core::InitResult<std::string> {
    STRATA_TRY(name, r.string_or(node, key, ""));
    if (name.empty()) return r.error(node, key, std::string("missing (the name of a ") + kind + " device)");
    for (const DeviceConfig& d : devices) {
      if (d.name != name) continue;
      if (d.kind != kind) return r.error(node[key], key, "'" + name + "' is a " + d.kind + " device, not " + kind);
      return name;
    }
    return r.error(node[key], key, "no device named '" + name + "'");
  };
  STRATA_TRY(imu, device_of_kind("imu", "bmi055"));
  STRATA_TRY(gnss, device_of_kind("gnss", "gnss"));
  out.imu = imu;
  out.gnss = gnss;
  if (const YAML::Node origin = node["origin"]) {
    const ConfigReader o(r.source(), r.key_path("origin"));
    if (!origin.IsMap()) return r.error(origin, "origin", "expected {latitude_deg, longitude_deg, height_m}");
    STRATA_CHECK(o.only_keys(origin, {"latitude_deg", "longitude_deg", "height_m"}));
    STRATA_TRY(lat, o.number_or(origin, "latitude_deg", 0.0, -80.0, 84.0));
    STRATA_TRY(lon, o.number_or(origin, "longitude_deg", 0.0, -180.0, 180.0));
    STRATA_TRY(h, o.number_or(origin, "height_m", 0.0, -500.0, 9000.0));
    out.has_origin = true;
    out.origin_latitude_deg = lat;
    out.origin_longitude_deg = lon;
    out.origin_height_m = h;
  }
  STRATA_TRY(rate, r.number_or(node, "pose_rate_hz", 50.0, 1.0, 400.0));
  STRATA_TRY(align, r.number_or(node, "align_speed_m_s", 3.0, 0.5, 50.0));
  out.pose_rate_hz = rate;
  out.align_speed_m_s = align;
  return core::Ok{};
}

core::InitStatus read_mapping(const ConfigReader& r, const YAML::Node& node, const DaemonConfig& config, MappingConfig& out) {
  if (!node) return core::Ok{};
  if (!node.IsMap()) return r.error(node, "", "expected a mapping with at least 'dir' (e.g. mapping: {dir: map, depth: depth0})");
  STRATA_CHECK(r.only_keys(node, {"dir", "resolution_m", "budget_mib", "pose", "lidar", "depth", "camera", "ground_height_m",
                                  "depth_height_above_camera_m", "prefetch_radius_m", "flush_period_s", "export"}));
  STRATA_TRY(dir, r.string_or(node, "dir", ""));
  if (dir.empty()) return r.error(node, "dir", "missing (the map directory, relative to output_dir or absolute)");
  const std::filesystem::path d(dir);
  out.dir = d.is_absolute() ? d : config.output_dir / d;
  STRATA_TRY(resolution, r.number_or(node, "resolution_m", 0.1, 0.01, 10.0));
  STRATA_TRY(budget, r.integer_or(node, "budget_mib", 64, 16, 16384));
  out.resolution_m = resolution;
  out.budget_mib = static_cast<std::size_t>(budget);
  STRATA_TRY(pose, r.string_or(node, "pose", "navigation"));
  if (pose == "navigation") {
    if (!config.navigation.enabled()) return r.error(node, "pose", "'navigation' needs a navigation: section (or pose: truth in simulation)");
    out.pose = MapPoseSource::navigation;
  } else if (pose == "truth") {
    if (!config.sim.enabled()) return r.error(node["pose"], "pose", "'truth' needs backend: sim with a sim: flight");
    out.pose = MapPoseSource::truth;
  } else {
    return r.error(node["pose"], "pose", "must be 'navigation' or 'truth', got '" + pose + "'");
  }
  const auto device_of_kind = [&](const std::string& key, const char* kind, std::string& name_out) -> core::InitStatus {
    STRATA_TRY(name, r.string_or(node, key, ""));
    if (name.empty()) return core::Ok{};
    for (const DeviceConfig& dev : config.devices) {
      if (dev.name != name) continue;
      if (dev.kind != kind) return r.error(node[key], key, "'" + name + "' is a " + dev.kind + " device, not " + kind);
      name_out = name;
      return core::Ok{};
    }
    return r.error(node[key], key, "no device named '" + name + "'");
  };
  STRATA_CHECK(device_of_kind("lidar", "rplidar", out.lidar));
  STRATA_CHECK(device_of_kind("depth", "d435i", out.depth));
  STRATA_CHECK(device_of_kind("camera", "gimbal", out.camera));
  if (out.lidar.empty() && out.depth.empty() && out.camera.empty()) {
    return r.error(node, "", "names no device to map from (lidar, depth or camera)");
  }
  if (node["ground_height_m"]) {
    STRATA_TRY(ground, r.number_or(node, "ground_height_m", 0.0, -1000.0, 9000.0));
    out.ground_height_m = ground;
  }
  STRATA_TRY(above, r.number_or(node, "depth_height_above_camera_m", 0.0, -10.0, 1000.0));
  out.depth_height_above_camera_m = above;
  STRATA_TRY(prefetch, r.number_or(node, "prefetch_radius_m", 0.0, 0.0, 5000.0));
  STRATA_TRY(flush, r.number_or(node, "flush_period_s", 5.0, 0.1, 3600.0));
  out.prefetch_radius_m = prefetch;
  out.flush_period_s = flush;
  if (const YAML::Node e = node["export"]) {
    const ConfigReader x(r.source(), r.key_path("export"));
    if (!e.IsMap()) return r.error(e, "export", "expected {to: DIR, layers: [dsm-tif, ortho-tif, ...]}");
    STRATA_CHECK(x.only_keys(e, {"to", "layers"}));
    STRATA_TRY(to, x.string_or(e, "to", ""));
    if (to.empty()) return x.error(e, "to", "missing (the export directory, relative to output_dir or absolute)");
    const std::filesystem::path t(to);
    out.exports.to = t.is_absolute() ? t : config.output_dir / t;
    if (const YAML::Node layers = e["layers"]) {
      if (!layers.IsSequence()) return x.error(layers, "layers", "expected a list of layers");
      for (const auto& l : layers) out.exports.layers.push_back(l.as<std::string>());
      MapLayers known;
      std::string unknown;
      if (!add_map_layers(out.exports.layers, known, unknown)) {
        return x.error(layers, "layers", "unknown layer '" + unknown + "' (known: " + map_layer_names() + ")");
      }
    }
  }
  return core::Ok{};
}

core::InitStatus read_replay(const ConfigReader& r, const YAML::Node& node, Backend backend, ReplayConfig& out) {
  if (backend != Backend::replay) {
    if (node) return r.error(node, "", "only with backend: replay");
    return core::Ok{};
  }
  if (!node || !node.IsMap()) return r.error(node, "", "missing (backend: replay needs replay: {log: FILE.mcap})");
  STRATA_CHECK(r.only_keys(node, {"log"}));
  STRATA_TRY(log, r.string_or(node, "log", ""));
  if (log.empty()) return r.error(node, "log", "missing (the MCAP log whose device channels are replayed)");
  out.log = log;
  return core::Ok{};
}

core::InitStatus read_devices(const std::filesystem::path& source, const YAML::Node& node,
                              std::vector<DeviceConfig>& out) {
  const ConfigReader top(source, "");
  if (!node) return core::Ok{};
  if (!node.IsSequence()) return top.error(node, "devices", "expected a list of devices");
  std::set<std::string> names;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node d = node[i];
    const ConfigReader r(source, "devices[" + std::to_string(i) + "]");
    if (!d.IsMap()) return r.error(d, "", "expected a mapping with at least 'name' and 'kind'");
    STRATA_TRY(name, r.string_or(d, "name", ""));
    STRATA_TRY(kind, r.string_or(d, "kind", ""));
    if (name.empty()) return r.error(d, "name", "missing");
    if (kind.empty()) return r.error(d, "kind", "missing");
    if (!names.insert(name).second) return r.error(d["name"], "name", "'" + name + "' is used twice");
    YAML::Node settings(YAML::NodeType::Map);
    for (const auto& entry : d) {
      const std::string key = entry.first.as<std::string>();
      if (key != "name" && key != "kind") settings[key] = entry.second;
    }
    out.push_back(DeviceConfig{name, kind, settings});
  }
  return core::Ok{};
}

}  // namespace

const char* to_string(Backend backend) {
  switch (backend) {
    case Backend::sim: return "sim";
    case Backend::linux_os: return "linux";
    case Backend::replay: return "replay";
  }
  return "unknown";
}

core::InitResult<DaemonConfig> parse_config(const std::string& yaml_text, const std::filesystem::path& source) {
  YAML::Node loaded;
  try {
    loaded = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {  // start-up only: yaml-cpp reports syntax errors by exception
    return InitError{ErrorCode::config_error, "config " + source.string() + ": not valid YAML: " + e.msg +
                                                  " (line " + std::to_string(e.mark.line + 1) + ", column " +
                                                  std::to_string(e.mark.column + 1) + ")"};
  }
  // const: yaml-cpp's non-const operator[] would insert the keys it is asked about.
  const YAML::Node& root = loaded;
  const ConfigReader r(source, "");
  if (!root || root.IsNull()) return InitError{ErrorCode::config_error, "config " + source.string() + ": file is empty"};
  try {
    STRATA_CHECK(r.only_keys(root, {"backend", "output_dir", "run", "health", "scheduler", "devices", "record", "replay", "sim",
                              "navigation", "mapping"}));
    DaemonConfig config;
    config.source = source;
    STRATA_TRY(backend, r.string_or(root, "backend", "sim"));
    if (backend == "sim") {
      config.backend = Backend::sim;
    } else if (backend == "linux") {
      config.backend = Backend::linux_os;
    } else if (backend == "replay") {
      config.backend = Backend::replay;
    } else {
      return r.error(root["backend"], "backend", "must be 'sim', 'linux' or 'replay', got '" + backend + "'");
    }
    STRATA_TRY(output_dir, r.string_or(root, "output_dir", ""));
    if (output_dir.empty()) return r.error(root, "output_dir", "missing (where health and outputs are written)");
    config.output_dir = output_dir;
    STRATA_CHECK(read_run(ConfigReader(source, "run"), root["run"], config.run));
    STRATA_CHECK(read_health(ConfigReader(source, "health"), root["health"], config.health));
    STRATA_CHECK(read_scheduler(ConfigReader(source, "scheduler"), root["scheduler"], config.scheduler));
    if (root["record"] && !root["record"].IsMap()) {
      return r.error(root["record"], "record", "expected a mapping with at least 'path' (e.g. record: {path: run.mcap})");
    }
    STRATA_CHECK(read_record(ConfigReader(source, "record"), root["record"], config.output_dir, config.record));
    STRATA_CHECK(read_replay(ConfigReader(source, "replay"), root["replay"], config.backend, config.replay));
    STRATA_CHECK(read_scenario(ConfigReader(source, "sim"), root["sim"], config.backend, config.sim));
    STRATA_CHECK(read_devices(source, root["devices"], config.devices));
    STRATA_CHECK(read_navigation(ConfigReader(source, "navigation"), root["navigation"], config.devices, config.navigation));
    STRATA_CHECK(read_mapping(ConfigReader(source, "mapping"), root["mapping"], config, config.mapping));
    return config;
  } catch (const YAML::Exception& e) {
    return InitError{ErrorCode::config_error, "config " + source.string() + ": " + e.msg + " (line " +
                                                  std::to_string(e.mark.line + 1) + ")"};
  }
}

core::InitResult<DaemonConfig> load_config(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return core::os_error("config " + file.string(), "open", errno, ErrorCode::not_found);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return core::os_error("config " + file.string(), "read", errno);
  return parse_config(text.str(), file);
}

}  // namespace strata::apps
