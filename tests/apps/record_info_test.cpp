// `strata info`'s analysis: channels, rates, gaps and damage, on a recorded log and on copies of it
// cut short the way a crash leaves a file.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "record_test_support.hpp"
#include "strata/apps/record_info.hpp"
#include "strata/core/cdr/mcap_ros2.hpp"
#include "strata/core/mcap/byte_source.hpp"

namespace strata::apps {
namespace {

using core::mcap::McapReader;

struct Recorded {
  std::vector<std::uint8_t> bytes;
  std::uint64_t messages = 0;
};

const Recorded& recorded_log() {
  static const Recorded log = [] {
    const auto out = testing::fresh_dir("info");
    const std::string record = "record: {path: log.mcap, compression: zstd, chunk_bytes: 16384}\n";
    const RunSummary s = testing::run_daemon(testing::parse_or_fail(testing::every_device_yaml(out, 2.0, record)));
    return Recorded{testing::read_bytes(out / "log.mcap"), s.record.messages};
  }();
  return log;
}

LogInfo info_of(std::span<const std::uint8_t> bytes) {
  auto reader = McapReader::open(std::make_unique<core::mcap::MemorySource>(bytes), "cut.mcap");
  EXPECT_TRUE(reader.ok());
  return summarize_log(reader.value(), bytes.size());
}

TEST(RecordInfo, GoodLogListsEveryChannelWithRatesAndNoDamage) {
  const Recorded& log = recorded_log();
  ASSERT_GT(log.messages, 0u);
  const LogInfo info = info_of(log.bytes);
  EXPECT_TRUE(info.indexed);
  EXPECT_TRUE(info.damage.empty());
  EXPECT_EQ(info.messages, log.messages);
  EXPECT_EQ(info.channels.size(), 19u);  // 9 decoded channels and 10 device channels
  std::map<std::string, const LogChannelInfo*> by_topic;
  for (const LogChannelInfo& c : info.channels) by_topic[c.topic] = &c;
  ASSERT_TRUE(by_topic.count("/imu0/imu"));
  const LogChannelInfo& imu = *by_topic["/imu0/imu"];
  EXPECT_EQ(imu.schema_name, "sensor_msgs/msg/Imu");
  EXPECT_EQ(imu.message_encoding, "cdr");
  EXPECT_NEAR(imu.mean_rate_hz, 4000.0, 40.0);  // both dies at 2 kHz
  EXPECT_NEAR(by_topic["/gnss0/fix"]->mean_rate_hz, 5.0, 0.1);
  EXPECT_NEAR(by_topic["/depth0/image"]->mean_rate_hz, 15.0, 0.5);
  EXPECT_LE(info.start, imu.first);
  EXPECT_LE(imu.last, info.end);
  EXPECT_LT(info.end.ns, 2'100'000'000);

  const std::string text = format_log_info(info);
  EXPECT_NE(text.find("/lidar0/scan"), std::string::npos) << text;
  EXPECT_NE(text.find("sensor_msgs/msg/LaserScan"), std::string::npos) << text;
  EXPECT_NE(text.find("damage: none"), std::string::npos) << text;
  EXPECT_EQ(text.find("DAMAGED"), std::string::npos) << text;
  const std::string json = format_log_info_json(info);
  EXPECT_NE(json.find("\"damaged\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("{\"topic\": \"/gnss0/fix\", \"schema\": \"sensor_msgs/msg/NavSatFix\""), std::string::npos) << json;
}

// Cut anywhere, the log still opens: damage is reported, and each channel keeps a prefix of its
// messages (sequence numbers 1..n without a hole).
TEST(RecordInfo, TruncatedCopiesReportDamageAndListWhatIsReadable) {
  const Recorded& log = recorded_log();
  const std::size_t size = log.bytes.size();
  for (const std::size_t cut : {std::size_t{5}, std::size_t{200}, size / 4, size / 2, size * 3 / 4, size - 30, size - 1}) {
    SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(size));
    const std::span<const std::uint8_t> prefix(log.bytes.data(), cut);
    auto reader = McapReader::open(std::make_unique<core::mcap::MemorySource>(prefix), "cut.mcap");
    ASSERT_TRUE(reader.ok());
    std::map<std::uint16_t, std::vector<std::uint32_t>> sequences;
    core::mcap::MessageView m;
    reader.value().seek(core::Timestamp{0});
    while (reader.value().next(m)) sequences[m.channel->id].push_back(m.sequence);
    for (auto& [id, seq] : sequences) {
      std::sort(seq.begin(), seq.end());
      for (std::size_t i = 0; i < seq.size(); ++i) ASSERT_EQ(seq[i], i + 1) << "channel " << id;
    }

    const LogInfo info = info_of(prefix);
    EXPECT_FALSE(info.damage.empty());
    EXPECT_FALSE(info.indexed);
    EXPECT_LE(info.messages, log.messages);
    if (cut >= size / 4) {
      EXPECT_GT(info.messages, 0u);
      // Every chunk repeats the channels of its messages, so each channel read has its topic.
      std::size_t with_messages = 0;
      for (const LogChannelInfo& c : info.channels) with_messages += c.messages > 0;
      EXPECT_EQ(with_messages, sequences.size());
    }
    if (cut >= size - 30) {
      EXPECT_EQ(info.messages, log.messages);  // only the summary or footer is lost
    }
    const std::string text = format_log_info(info);
    EXPECT_NE(text.find("DAMAGED: "), std::string::npos) << text;
    EXPECT_NE(text.find("log cut.mcap: byte "), std::string::npos) << text;
    EXPECT_NE(format_log_info_json(info).find("\"damaged\": true"), std::string::npos);
  }
}

// A hole in a steady stream is a gap: longer than 5x the median interval, listed with its start
// and length, and the list is capped.
TEST(RecordInfo, GapsAreFoundAndTheListIsCapped) {
  auto sink_record = std::make_shared<std::vector<std::uint8_t>>();
  struct VectorSink final : core::mcap::FileSink {
    explicit VectorSink(std::shared_ptr<std::vector<std::uint8_t>> b) : bytes(std::move(b)) {}
    core::Status write(std::span<const std::uint8_t> data) override {
      bytes->insert(bytes->end(), data.begin(), data.end());
      return core::Status::success();
    }
    core::Status sync() override { return core::Status::success(); }
    std::shared_ptr<std::vector<std::uint8_t>> bytes;
  };
  auto writer = core::mcap::McapWriter::open(std::make_unique<VectorSink>(sink_record), "gaps.mcap", {});
  ASSERT_TRUE(writer.ok());
  auto schema = core::ros2::add_schema<core::ros2::Imu>(writer.value());
  ASSERT_TRUE(schema.ok());
  auto steady = core::ros2::add_channel(writer.value(), schema.value(), "/steady");
  auto holes = core::ros2::add_channel(writer.value(), schema.value(), "/holes");
  ASSERT_TRUE(steady.ok() && holes.ok());
  const std::uint8_t payload[4] = {0, 1, 0, 0};
  std::int64_t t = 0;
  for (int i = 0; i < 1000; ++i) {
    ASSERT_TRUE(writer.value().write_message(steady.value(), core::Timestamp{i * 10'000'000LL}, {}, payload).ok());
  }
  for (int i = 0; i < 400; ++i) {
    t += (i % 25 == 24) ? 100'000'000 : 10'000'000;  // 10 ms, every 25th interval 100 ms: 16 gaps
    ASSERT_TRUE(writer.value().write_message(holes.value(), core::Timestamp{t}, {}, payload).ok());
  }
  ASSERT_TRUE(writer.value().close().ok());
  const LogInfo info = info_of(*sink_record);
  ASSERT_EQ(info.channels.size(), 2u);
  EXPECT_EQ(info.channels[0].gap_count, 0u);
  EXPECT_NEAR(info.channels[0].mean_rate_hz, 100.0, 1e-6);
  const LogChannelInfo& h = info.channels[1];
  EXPECT_EQ(h.median_interval, core::Duration::milliseconds(10));
  EXPECT_EQ(h.gap_count, 16u);
  ASSERT_EQ(h.gaps.size(), kMaxListedGaps);
  EXPECT_EQ(h.gaps[0].length, core::Duration::milliseconds(100));
  EXPECT_EQ(h.gaps[0].start.ns, 240'000'000);  // after the 24 steps of 10 ms
  const std::string text = format_log_info(info);
  EXPECT_NE(text.find("/holes: at 0.240000000 s, 0.100000 s long"), std::string::npos) << text;
  EXPECT_NE(text.find("/holes: and 6 more"), std::string::npos) << text;
}

}  // namespace
}  // namespace strata::apps
