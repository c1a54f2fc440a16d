#include "strata/apps/daemon.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace strata::apps {
namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / ("strata_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

DaemonConfig sim_config(const std::filesystem::path& out, double seconds) {
  const std::string yaml = "backend: sim\noutput_dir: " + out.string() + "\nrun: {duration_s: " +
                           std::to_string(seconds) + ", seed: 3}\nhealth: {period_ms: 1000, print: false}\n";
  auto r = parse_config(yaml, "daemon_test.yaml");
  EXPECT_TRUE(r.ok());
  return r.value();
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The foundation's promise: a simulated daemon run of 60 s allocates nothing after start-up.
TEST(Daemon, SixtySimulatedSecondsWithoutAllocation) {
  const auto out = fresh_dir("daemon60");
  auto daemon = Daemon::create(sim_config(out, 60.0));
  ASSERT_TRUE(daemon.ok()) << daemon.error().message;
  std::atomic<bool> stop{false};
  const auto summary = daemon.value()->run(stop);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_EQ(summary.value().allocations_after_startup, 0u);
  EXPECT_EQ(summary.value().ran_for, core::Duration::seconds(60));
  EXPECT_EQ(summary.value().deadline_misses, 0u);
  EXPECT_GE(summary.value().health_reports, 59u);

  const std::string health = read_file(out / "health.jsonl");
  std::size_t lines = 0;
  for (char c : health) lines += c == '\n';
  EXPECT_EQ(lines, summary.value().health_reports);
  EXPECT_NE(health.find("\"allocations_after_startup\":0}"), std::string::npos);
  const std::string json = read_file(out / "summary.json");
  EXPECT_NE(json.find("\"allocations_after_startup\": 0"), std::string::npos);
  EXPECT_NE(json.find("\"name\": \"health\""), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out / "summary.json.tmp"));
}

// The same promise with a device: the RPLIDAR A2 driver against its emulator for 60 simulated seconds.
TEST(Daemon, SixtySimulatedSecondsWithRplidarWithoutAllocation) {
  const auto out = fresh_dir("daemon60_rplidar");
  auto config = sim_config(out, 60.0);
  YAML::Node settings = YAML::Load("{model: a2m8, mode: standard, period_ms: 5}");
  config.devices.push_back(DeviceConfig{"lidar0", "rplidar", settings});
  auto daemon = Daemon::create(config);
  ASSERT_TRUE(daemon.ok()) << daemon.error().message;
  std::atomic<bool> stop{false};
  const auto summary = daemon.value()->run(stop);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_EQ(summary.value().allocations_after_startup, 0u);
  EXPECT_EQ(summary.value().ran_for, core::Duration::seconds(60));
  EXPECT_EQ(summary.value().deadline_misses, 0u);
  const std::string json = read_file(out / "summary.json");
  EXPECT_NE(json.find("lidar0"), std::string::npos);
  EXPECT_NE(json.find("\"allocations_after_startup\": 0"), std::string::npos);
}

// The shipped simulated default, every emulated device in it, for its full 60 s: each device at its
// rate, nothing allocated after start-up, no deadline missed, no error, and no drop but the one camera
// frame captured before the gimbal's first attitude sample.
TEST(Daemon, ShippedSimDefaultRunsEveryDeviceAtItsRate) {
  auto loaded = load_config(STRATA_SOURCE_DIR "/apps/configs/sim-devices.yaml");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  DaemonConfig config = loaded.value();
  config.output_dir = fresh_dir("daemon_sim_default");
  config.health.print = false;
  ASSERT_EQ(config.devices.size(), 5u);
  auto daemon = Daemon::create(config);
  ASSERT_TRUE(daemon.ok()) << daemon.error().message;
  std::atomic<bool> stop{false};
  const auto summary = daemon.value()->run(stop);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_EQ(summary.value().ran_for, core::Duration::seconds(60));
  EXPECT_EQ(summary.value().allocations_after_startup, 0u);
  EXPECT_EQ(summary.value().deadline_misses, 0u);
  // The last health line has every device's rate over its last second.
  const std::string health = read_file(config.output_dir / "health.jsonl");
  const std::string last = health.substr(health.rfind('\n', health.size() - 2) + 1);
  EXPECT_NE(last.find("{\"name\":\"lidar0\",\"rate_hz\":2000.000"), std::string::npos) << last;
  EXPECT_NE(last.find("{\"name\":\"gnss0\",\"rate_hz\":5.000"), std::string::npos) << last;
  EXPECT_NE(last.find("{\"name\":\"cam0\",\"rate_hz\":2.000"), std::string::npos) << last;
  EXPECT_NE(last.find("{\"name\":\"imu0\",\"rate_hz\":4000.000"), std::string::npos) << last;  // 2 kHz per die
  // D435i: 250 Hz accel + 400 Hz gyro + 30 depth frames.
  EXPECT_NE(last.find("{\"name\":\"depth0\",\"rate_hz\":680.000"), std::string::npos) << last;
  const std::string json = read_file(config.output_dir / "summary.json");
  auto device_line = [&json](const std::string& name) {
    const std::size_t at = json.find("{\"name\": \"" + name + "\"");
    return at == std::string::npos ? std::string() : json.substr(at, json.find('}', at) - at + 1);
  };
  EXPECT_NE(device_line("lidar0").find("\"drops\": 0, \"errors\": 0, \"connected\": true"), std::string::npos)
      << device_line("lidar0");
  EXPECT_NE(device_line("gnss0").find("\"samples\": 300, \"drops\": 0, \"errors\": 0, \"connected\": true"),
            std::string::npos) << device_line("gnss0");
  EXPECT_NE(device_line("cam0").find("\"samples\": 119, \"drops\": 1, \"errors\": 0, \"connected\": true"),
            std::string::npos) << device_line("cam0");
  EXPECT_NE(device_line("depth0").find("\"drops\": 0, \"errors\": 0, \"connected\": true"), std::string::npos)
      << device_line("depth0");
  EXPECT_NE(device_line("imu0").find("\"drops\": 0, \"errors\": 0, \"connected\": true"), std::string::npos)
      << device_line("imu0");
}

TEST(Daemon, SameSeedSameHealthLogWithRplidar) {
  auto run_once = [](const std::string& name) {
    const auto out = fresh_dir(name);
    auto config = sim_config(out, 5.0);
    config.devices.push_back(DeviceConfig{"lidar0", "rplidar", YAML::Load("{mode: express}")});
    auto daemon = Daemon::create(config);
    EXPECT_TRUE(daemon.ok());
    std::atomic<bool> stop{false};
    EXPECT_TRUE(daemon.value()->run(stop).ok());
    return read_file(out / "health.jsonl");
  };
  const std::string a = run_once("det_lidar_a");
  EXPECT_NE(a.find("lidar0"), std::string::npos);
  EXPECT_EQ(a, run_once("det_lidar_b"));
}

TEST(Daemon, RplidarSettingsAreChecked) {
  const auto out = fresh_dir("daemon_rplidar_bad");
  auto config = sim_config(out, 1.0);
  config.devices.push_back(DeviceConfig{"lidar0", "rplidar", YAML::Load("{mode: turbo}")});
  auto bad_mode = Daemon::create(config);
  ASSERT_FALSE(bad_mode.ok());
  EXPECT_NE(bad_mode.error().message.find("mode"), std::string::npos);
  config.devices.back().settings = YAML::Load("{bauds: 115200}");
  auto typo = Daemon::create(config);
  ASSERT_FALSE(typo.ok());
  EXPECT_NE(typo.error().message.find("bauds"), std::string::npos);
}

TEST(Daemon, StopRequestEndsAnUnboundedRun) {
  const auto out = fresh_dir("daemon_stop");
  auto daemon = Daemon::create(sim_config(out, 0.0));  // no duration: runs until asked to stop
  ASSERT_TRUE(daemon.ok());
  std::atomic<bool> stop{false};
  int slices = 0;
  const auto summary = daemon.value()->run(stop, [&](double fraction) {
    EXPECT_LT(fraction, 0.0);  // unknown when unbounded
    if (++slices == 25) stop = true;  // as a signal handler would
  });
  ASSERT_TRUE(summary.ok());
  EXPECT_EQ(summary.value().ran_for, core::Duration::milliseconds(2500));
  EXPECT_TRUE(std::filesystem::exists(out / "summary.json"));
}

TEST(Daemon, SameSeedSameHealthLog) {
  auto run_once = [](const std::string& name) {
    const auto out = fresh_dir(name);
    auto daemon = Daemon::create(sim_config(out, 10.0));
    std::atomic<bool> stop{false};
    EXPECT_TRUE(daemon.value()->run(stop).ok());
    return read_file(out / "health.jsonl");
  };
  EXPECT_EQ(run_once("det_a"), run_once("det_b"));
}

TEST(Daemon, UnwritableOutputDirIsNamed) {
  auto config = sim_config("/proc/strata_cannot_write_here", 1.0);
  const auto daemon = Daemon::create(config);
  ASSERT_FALSE(daemon.ok());
  EXPECT_NE(daemon.error().message.find("/proc/strata_cannot_write_here"), std::string::npos);
}

TEST(Daemon, UnknownDeviceKindIsAConfigError) {
  const auto out = fresh_dir("daemon_kind");
  auto config = sim_config(out, 1.0);
  config.devices.push_back(DeviceConfig{"cam0", "thermal", YAML::Node(YAML::NodeType::Map)});
  const auto daemon = Daemon::create(config);
  ASSERT_FALSE(daemon.ok());
  EXPECT_EQ(daemon.error().code, core::ErrorCode::config_error);
  EXPECT_NE(daemon.error().message.find("device 'cam0': kind 'thermal' is not supported"), std::string::npos);
}

}  // namespace
}  // namespace strata::apps
