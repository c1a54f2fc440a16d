// Hardware-in-loop replay (issue 4): a simulated run recorded with its device channels, replayed
// through the same drivers on the replay backend, must publish exactly what the drivers published
// when it was recorded; two replays agree bit for bit; a changed driver configuration is detected as
// divergence; a log cut short replays up to the cut.
#include <gtest/gtest.h>

#include <map>

#include "record_test_support.hpp"
#include "strata/apps/replay_session.hpp"
#include "strata/core/mcap/reader.hpp"

namespace strata::apps {
namespace {

using testing::fresh_dir;

// Every decoded (not /io/) message of a log, per topic: (log time, payload).
using Messages = std::map<std::string, std::vector<std::pair<std::int64_t, std::vector<std::uint8_t>>>>;
Messages decoded_messages(const std::filesystem::path& log) {
  auto reader = core::mcap::McapReader::open_file(log.string());
  EXPECT_TRUE(reader.ok()) << (reader.ok() ? "" : reader.error().message);
  Messages out;
  if (!reader.ok()) return out;
  reader.value().seek(core::Timestamp{0});
  core::mcap::MessageView m;
  while (reader.value().next(m)) {
    if (m.channel->topic.find("/io/") != std::string::npos) continue;
    out[m.channel->topic].emplace_back(m.log_time.ns, std::vector<std::uint8_t>(m.data.begin(), m.data.end()));
  }
  return out;
}

DaemonConfig replay_config(const std::filesystem::path& log, const std::filesystem::path& out,
                           const std::filesystem::path& record) {
  DaemonConfig c;
  c.source = log;
  c.backend = Backend::replay;
  c.output_dir = out;
  c.replay.log = log;
  c.health.print = false;
  c.record.path = record;
  c.record.device_io = false;
  auto devices = recorded_devices(log);
  EXPECT_TRUE(devices.ok()) << (devices.ok() ? "" : devices.error().message);
  if (devices.ok()) c.devices = devices.value();
  return c;
}

class ReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(fresh_dir("replay"));
    const DaemonConfig c = testing::parse_or_fail(testing::every_device_yaml(*dir_ / "rec", 3.0, "record: {path: rec.mcap}\n"));
    const RunSummary s = testing::run_daemon(c);
    ASSERT_TRUE(s.record.closed);
    ASSERT_EQ(s.record.drops, 0u);
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  static std::filesystem::path log() { return *dir_ / "rec" / "rec.mcap"; }
  static std::filesystem::path* dir_;
};
std::filesystem::path* ReplayTest::dir_ = nullptr;

TEST_F(ReplayTest, LogNamesEveryDeviceInterfaceWithItsSettings) {
  auto devices = recorded_devices(log());
  ASSERT_TRUE(devices.ok()) << devices.error().message;
  ASSERT_EQ(devices.value().size(), 5u);
  EXPECT_EQ(devices.value()[0].name, "lidar0");
  EXPECT_EQ(devices.value()[0].kind, "rplidar");
  EXPECT_EQ(devices.value()[0].settings["mode"].as<std::string>(), "standard");
  EXPECT_EQ(devices.value()[3].settings["width"].as<int>(), 256);
  auto reader = core::mcap::McapReader::open_file(log().string());
  ASSERT_TRUE(reader.ok());
  std::vector<std::string> io_topics;
  for (const auto& c : reader.value().channels()) {
    if (c.topic.find("/io/") != std::string::npos) io_topics.push_back(c.topic);
  }
  EXPECT_EQ(io_topics, (std::vector<std::string>{"/lidar0/io/serial", "/gnss0/io/serial", "/imu0/io/accel",
                                                 "/imu0/io/gyro", "/imu0/io/int1", "/imu0/io/int3", "/depth0/io/hid",
                                                 "/depth0/io/usb", "/cam0/io/can", "/cam0/io/video"}));
}

TEST_F(ReplayTest, ReplayThroughTheDriversPublishesWhatTheRecordingDid) {
  const RunSummary s = testing::run_daemon(replay_config(log(), *dir_ / "replay1", *dir_ / "replay1.mcap"));
  EXPECT_TRUE(s.replay.enabled);
  EXPECT_EQ(s.replay.divergences, 0u);
  EXPECT_EQ(s.replay.refused, 0u);
  EXPECT_EQ(s.replay.undecodable, 0u);
  EXPECT_GT(s.replay.data_events, 1000u);
  EXPECT_GT(s.replay.transactions, 1000u);
  EXPECT_EQ(s.allocations_after_startup, 0u);  // the log reader's buffers are sized at start-up
  const Messages original = decoded_messages(log());
  const Messages replayed = decoded_messages(*dir_ / "replay1.mcap");
  ASSERT_EQ(original.size(), 9u);  // scan, fix, two imu, image + info twice, attitude
  ASSERT_EQ(replayed.size(), original.size());
  for (const auto& [topic, messages] : original) {
    ASSERT_TRUE(replayed.count(topic)) << topic;
    const auto& again = replayed.at(topic);
    ASSERT_EQ(again.size(), messages.size()) << topic;
    for (std::size_t i = 0; i < messages.size(); ++i) {
      ASSERT_EQ(again[i].first, messages[i].first) << topic << " message " << i;
      ASSERT_EQ(again[i].second, messages[i].second) << topic << " message " << i;
    }
  }
}

TEST_F(ReplayTest, TwoReplaysAreBitIdentical) {
  testing::run_daemon(replay_config(log(), *dir_ / "a", *dir_ / "a.mcap"));
  testing::run_daemon(replay_config(log(), *dir_ / "b", *dir_ / "b.mcap"));
  const auto a = testing::read_bytes(*dir_ / "a.mcap");
  ASSERT_GT(a.size(), 10000u);
  EXPECT_EQ(a, testing::read_bytes(*dir_ / "b.mcap"));
}

TEST_F(ReplayTest, AChangedDriverConfigurationIsReportedAsDivergence) {
  DaemonConfig c = replay_config(log(), *dir_ / "changed", *dir_ / "changed.mcap");
  c.devices[0].settings["mode"] = "express";  // the lidar driver now asks for another scan
  const RunSummary s = testing::run_daemon(c);
  EXPECT_GT(s.replay.divergences, 0u);
  bool warned = false;
  for (const std::string& w : s.warnings) warned = warned || w.find("differed from the log") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST_F(ReplayTest, ALogCutShortReplaysUpToTheCut) {
  const auto bytes = testing::read_bytes(log());
  const std::filesystem::path cut = *dir_ / "cut.mcap";
  {
    std::ofstream out(cut, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size() / 2));
  }
  const RunSummary s = testing::run_daemon(replay_config(cut, *dir_ / "cutrun", *dir_ / "cutrun.mcap"));
  EXPECT_EQ(s.replay.divergences, 0u);
  const Messages replayed = decoded_messages(*dir_ / "cutrun.mcap");
  const Messages original = decoded_messages(log());
  // The IMU's samples up to the cut come out as they were recorded.
  ASSERT_TRUE(replayed.count("/imu0/imu"));
  const auto& imu = replayed.at("/imu0/imu");
  ASSERT_GT(imu.size(), 100u);
  EXPECT_LT(imu.size(), original.at("/imu0/imu").size());
  for (std::size_t i = 0; i < imu.size(); ++i) ASSERT_EQ(imu[i], original.at("/imu0/imu")[i]) << i;
}

TEST(ReplayConfig, BackendReplayNeedsALog) {
  auto r = parse_config("backend: replay\noutput_dir: out\ndevices: []\n", "replay.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("replay"), std::string::npos) << r.error().message;
  auto stray = parse_config("backend: sim\noutput_dir: out\nreplay: {log: a.mcap}\n", "replay.yaml");
  ASSERT_FALSE(stray.ok());
  auto ok = parse_config("backend: replay\noutput_dir: out\nreplay: {log: a.mcap}\n", "replay.yaml");
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  EXPECT_EQ(ok.value().replay.log, "a.mcap");
}

TEST(ReplayConfig, ALogWithoutDeviceChannelsIsAClearError) {
  const auto dir = fresh_dir("replay_nodev");
  const DaemonConfig c = testing::parse_or_fail(
      testing::every_device_yaml(dir, 1.0, "record: {path: plain.mcap, device_io: false}\n"));
  testing::run_daemon(c);
  auto devices = recorded_devices(dir / "plain.mcap");
  ASSERT_FALSE(devices.ok());
  EXPECT_NE(devices.error().message.find("no device channels"), std::string::npos) << devices.error().message;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace strata::apps
