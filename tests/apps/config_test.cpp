#include "strata/apps/config.hpp"

#include <gtest/gtest.h>

namespace strata::apps {
namespace {

using core::Duration;

std::string error_of(const std::string& yaml) {
  const auto r = parse_config(yaml, "test.yaml");
  return r.ok() ? std::string("(no error)") : r.error().message;
}

TEST(Config, ParsesEverySection) {
  const auto r = parse_config(R"(
backend: linux
output_dir: /tmp/x
run: {duration_s: 12.5, pace: realtime, seed: 7}
health: {period_ms: 250, print: false}
scheduler: {realtime: false, lock_memory: false, cpu: 1}
devices:
  - {name: lidar0, kind: rplidar, port: /dev/ttyUSB0, baud: 256000}
)",
                              "test.yaml");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const DaemonConfig& c = r.value();
  EXPECT_EQ(c.backend, Backend::linux_os);
  EXPECT_EQ(c.output_dir, "/tmp/x");
  EXPECT_EQ(c.run.duration, Duration::milliseconds(12500));
  EXPECT_EQ(c.run.pace, Pace::realtime);
  EXPECT_EQ(c.run.seed, 7u);
  EXPECT_EQ(c.health.period, Duration::milliseconds(250));
  EXPECT_FALSE(c.health.print);
  EXPECT_FALSE(c.scheduler.realtime);
  EXPECT_EQ(c.scheduler.cpu, 1);
  ASSERT_EQ(c.devices.size(), 1u);
  EXPECT_EQ(c.devices[0].kind, "rplidar");
  EXPECT_EQ(c.devices[0].settings["baud"].as<int>(), 256000);
  EXPECT_FALSE(c.devices[0].settings["name"]);
}

TEST(Config, DefaultsAreSafe) {
  const auto r = parse_config("output_dir: out\n", "test.yaml");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().backend, Backend::sim);
  EXPECT_EQ(r.value().run.duration.ns, 0);
  EXPECT_EQ(r.value().health.period, Duration::seconds(1));
}

TEST(Config, ErrorsNameFileKeyAndLine) {
  EXPECT_EQ(error_of("output_dir: o\nhealth:\n  period_ms: fast\n"),
            "config test.yaml: health.period_ms: expected a whole number, got 'fast' (line 3)");
  EXPECT_EQ(error_of("output_dir: o\nbackend: cuda\n"),
            "config test.yaml: backend: must be 'sim', 'linux' or 'replay', got 'cuda' (line 2)");
  EXPECT_EQ(error_of("output_dir: o\nhelth: {}\n"),
            "config test.yaml: helth: unknown key (known here: backend, output_dir, run, health, scheduler, "
            "devices, record, replay, sim, navigation, mapping) (line 2)");
  EXPECT_EQ(error_of("output_dir: o\nrun:\n  duration_s: -3\n"),
            "config test.yaml: run.duration_s: must be between 0 and 1e+07, got -3 (line 3)");
  EXPECT_EQ(error_of("backend: sim\n"), "config test.yaml: output_dir: missing (where health and outputs are written) (line 1)");
  EXPECT_EQ(error_of(""), "config test.yaml: file is empty");
}

TEST(Config, BrokenYamlAndDevices) {
  EXPECT_NE(error_of("output_dir: [unclosed\n").find("config test.yaml: not valid YAML"), std::string::npos);
  EXPECT_EQ(error_of("output_dir: o\ndevices:\n  - {kind: rplidar}\n"),
            "config test.yaml: devices[0].name: missing (line 3)");
  EXPECT_EQ(error_of("output_dir: o\ndevices:\n  - {name: a, kind: x}\n  - {name: a, kind: y}\n"),
            "config test.yaml: devices[1].name: 'a' is used twice (line 4)");
  EXPECT_EQ(error_of("output_dir: o\ndevices: {a: 1}\n"), "config test.yaml: devices: expected a list of devices (line 2)");
}

TEST(Config, MissingFileIsReportedWithErrno) {
  const auto r = load_config("/nonexistent/strata.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "config /nonexistent/strata.yaml: open failed: No such file or directory (errno 2)");
}

}  // namespace
}  // namespace strata::apps
