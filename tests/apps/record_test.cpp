// The record path: slot queues, the recorder task, the messages each device kind writes, and a
// simulated daemon run whose log is read back.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <numbers>

#include "record_test_support.hpp"
#include "strata/apps/record_messages.hpp"
#include "strata/apps/recorder.hpp"
#include "strata/core/cdr/ros2_codec.hpp"
#include "strata/core/mcap/reader.hpp"

namespace strata::apps {
namespace {

namespace ros2 = core::ros2;
using testing::fresh_dir;

template <typename T>
T decode_or_fail(std::span<const std::uint8_t> payload, std::vector<std::byte>& scratch_storage) {
  ros2::DecodeScratch scratch(scratch_storage);
  T out;
  const core::Status s = ros2::decode(payload, out, scratch);
  EXPECT_TRUE(s.ok()) << s.what();
  return out;
}

template <typename T>
std::vector<std::uint8_t> encode_or_fail(const T& msg) {
  std::vector<std::uint8_t> bytes(ros2::encoded_size(msg));
  EXPECT_TRUE(ros2::encode(msg, bytes).ok());
  return bytes;
}

TEST(RecordSlotQueue, WrapsAroundAndRefusesWhenFull) {
  RecordSlotQueue q;
  ASSERT_FALSE(q.init(3, 8, "q").ok());  // not a power of two
  ASSERT_TRUE(q.init(4, 8, "q").ok());
  for (int round = 0; round < 10; ++round) {
    for (int i = 0; i < 4; ++i) {
      const std::span<std::uint8_t> s = q.acquire();
      ASSERT_EQ(s.size(), 8u);
      s[0] = static_cast<std::uint8_t>(round * 4 + i);
      q.publish(static_cast<std::uint16_t>(i), core::Timestamp{round * 4 + i}, 1);
    }
    EXPECT_TRUE(q.acquire().empty());
    for (int i = 0; i < 4; ++i) {
      RecordSlot slot;
      ASSERT_TRUE(q.peek(slot));
      EXPECT_EQ(slot.channel, i);
      EXPECT_EQ(slot.log_time.ns, round * 4 + i);
      ASSERT_EQ(slot.payload.size(), 1u);
      EXPECT_EQ(slot.payload[0], round * 4 + i);
      q.release();
    }
    RecordSlot none;
    EXPECT_FALSE(q.peek(none));
  }
}

// A full slot queue and a message larger than its slot are both counted drops, and what was queued
// still reaches the log.
TEST(Recorder, OverflowIsCountedNeverSilent) {
  const auto dir = fresh_dir("overflow");
  RecordConfig config;
  config.path = dir / "overflow.mcap";
  Recorder recorder(config);
  const ros2::Imu sample = imu_message("imu", core::Timestamp{1000}, ImuField::angular_velocity, 1, 2, 3);
  auto stream = recorder.add_stream("t.imu", 2, ros2::encoded_size(sample));
  ASSERT_TRUE(stream.ok());
  auto tiny = recorder.add_stream("t.tiny", 2, 16);
  ASSERT_TRUE(tiny.ok());
  auto channel = recorder.add_channel<ros2::Imu>("/t/imu");
  ASSERT_TRUE(channel.ok());
  EXPECT_FALSE(recorder.add_channel<ros2::Imu>("/t/imu").ok());  // a topic once
  ASSERT_TRUE(recorder.open().ok());

  for (int i = 0; i < 5; ++i) stream.value()->record(channel.value(), core::Timestamp{1000 + i}, sample);
  EXPECT_EQ(stream.value()->queued(), 2u);
  EXPECT_EQ(stream.value()->full_drops(), 3u);
  tiny.value()->record(channel.value(), core::Timestamp{2000}, sample);
  EXPECT_EQ(tiny.value()->oversize_drops(), 1u);
  recorder.step(core::Timestamp{});
  stream.value()->record(channel.value(), core::Timestamp{3000}, sample);  // room again after the drain
  EXPECT_EQ(stream.value()->queued(), 3u);
  ASSERT_TRUE(recorder.finish().ok());
  const RecordTotals t = recorder.totals();
  EXPECT_EQ(t.messages, 3u);
  EXPECT_EQ(t.drops, 4u);
  EXPECT_EQ(t.write_errors, 0u);

  auto reader = core::mcap::McapReader::open_file(config.path.string());
  ASSERT_TRUE(reader.ok());
  EXPECT_TRUE(reader.value().damage().empty());
  EXPECT_EQ(reader.value().message_count(), 3u);
}

TEST(RecordMessages, ImuMarksTheFieldItDoesNotCarry) {
  std::vector<std::byte> scratch(1024);
  const auto bytes = encode_or_fail(imu_message("imu0", core::Timestamp{1'500'000'000}, ImuField::linear_acceleration,
                                                0.1, -0.2, 9.81));
  const auto m = decode_or_fail<ros2::Imu>(bytes, scratch);
  EXPECT_EQ(m.header.frame_id, "imu0");
  EXPECT_EQ(m.header.stamp.sec, 1);
  EXPECT_EQ(m.header.stamp.nanosec, 500'000'000u);
  EXPECT_EQ(m.linear_acceleration.z, 9.81);
  EXPECT_EQ(m.linear_acceleration.y, -0.2);
  EXPECT_EQ(m.angular_velocity_covariance[0], -1.0);
  EXPECT_EQ(m.orientation_covariance[0], -1.0);
  EXPECT_EQ(m.linear_acceleration_covariance[0], 0.0);
}

TEST(RecordMessages, FixCarriesPositionStatusAndAccuracy) {
  drivers::gnss::GnssFix fix;
  fix.time = core::Timestamp{2'000'000'000};
  fix.pvt.fix_type = drivers::gnss::FixType::fix_3d;
  fix.pvt.gnss_fix_ok = true;
  fix.pvt.carrier = drivers::gnss::CarrierSolution::rtk_fixed;
  fix.pvt.latitude_deg = 47.5;
  fix.pvt.longitude_deg = 8.25;
  fix.pvt.height_ellipsoid_m = 512.0;
  fix.pvt.horizontal_accuracy_m = 0.02;
  fix.pvt.vertical_accuracy_m = 0.05;
  std::vector<std::byte> scratch(1024);
  const auto m = decode_or_fail<ros2::NavSatFix>(encode_or_fail(fix_message("gnss0", fix)), scratch);
  EXPECT_EQ(m.latitude, 47.5);
  EXPECT_EQ(m.longitude, 8.25);
  EXPECT_EQ(m.altitude, 512.0);
  EXPECT_EQ(m.status.status, ros2::NavSatStatus::STATUS_GBAS_FIX);
  EXPECT_DOUBLE_EQ(m.position_covariance[0], 0.0004);
  EXPECT_DOUBLE_EQ(m.position_covariance[8], 0.0025);
  EXPECT_EQ(m.position_covariance_type, ros2::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN);
  fix.pvt.gnss_fix_ok = false;
  EXPECT_EQ(fix_message("gnss0", fix).status.status, ros2::NavSatStatus::STATUS_NO_FIX);
}

TEST(RecordMessages, ScanMarksNoReturnAndStampsItsFirstSample) {
  drivers::rplidar::Revolution rev;
  rev.count = 3;
  rev.points[0] = {core::Timestamp{1'000'000}, 0.5f, 1000.0f, 40};
  rev.points[1] = {core::Timestamp{1'500'000}, 180.5f, 0.0f, 0};
  rev.points[2] = {core::Timestamp{2'000'000}, 359.5f, 2500.0f, 20};
  std::array<float, 8> ranges{};
  std::array<float, 8> intensities{};
  std::vector<std::byte> scratch(1024);
  const auto m = decode_or_fail<ros2::LaserScan>(encode_or_fail(scan_message("lidar0", rev, ranges, intensities)), scratch);
  ASSERT_EQ(m.ranges.size(), 3u);
  EXPECT_FLOAT_EQ(m.ranges[0], 1.0f);
  EXPECT_TRUE(std::isinf(m.ranges[1]));
  EXPECT_FLOAT_EQ(m.ranges[2], 2.5f);
  EXPECT_FLOAT_EQ(m.intensities[0], 40.0f);
  EXPECT_EQ(m.header.stamp.nanosec, 1'000'000u);
  EXPECT_NEAR(m.angle_max - m.angle_min, 359.0 * std::numbers::pi / 180.0, 1e-5);
  EXPECT_NEAR(m.time_increment, 0.0005, 1e-9);
}

TEST(RecordMessages, ScanStartingAnywhereRunsItsAnglesOnPastTwoPi) {
  // The start flag fell at 350°: the revolution goes on through 0° to 305°.
  drivers::rplidar::Revolution rev;
  rev.count = 8;
  for (std::size_t i = 0; i < 8; ++i) {
    rev.points[i] = {core::Timestamp{static_cast<std::int64_t>(1'000'000 + 10'000 * i)},
                     static_cast<float>(std::fmod(350.0 + 45.0 * static_cast<double>(i), 360.0)), 1000.0f + static_cast<float>(i), 40};
  }
  std::array<float, 8> ranges{};
  std::array<float, 8> intensities{};
  std::vector<std::byte> scratch(1024);
  const auto m = decode_or_fail<ros2::LaserScan>(encode_or_fail(scan_message("lidar0", rev, ranges, intensities)), scratch);
  EXPECT_NEAR(m.angle_min, 350.0 * std::numbers::pi / 180.0, 1e-5);
  EXPECT_NEAR(m.angle_max, (350.0 + 7 * 45.0) * std::numbers::pi / 180.0, 1e-5);
  EXPECT_NEAR(m.angle_increment, 45.0 * std::numbers::pi / 180.0, 1e-5);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_FLOAT_EQ(m.ranges[i], 1.0f + 0.001f * static_cast<float>(i));
}

TEST(RecordMessages, ScanPutsEachSampleInTheBinOfItsOwnAngle) {
  // Ten samples 1° apart in encoder order; the fourth, a near return, left 1.6° earlier than the
  // encoder's progress (the A2's optical offset depends on range): it goes two bins back, where the
  // farther sample gives way to it, and the bin of its encoder order stays empty.
  drivers::rplidar::Revolution rev;
  rev.count = 10;
  for (std::size_t i = 0; i < 10; ++i) {
    rev.points[i] = {core::Timestamp{static_cast<std::int64_t>(1'000'000 + 1'000 * i)}, static_cast<float>(10.0 + static_cast<double>(i)), 5000.0f, 40};
  }
  rev.points[3].angle_deg = 11.4f;   // 13° by encoder order
  rev.points[3].distance_mm = 800.0f;
  std::array<float, 10> ranges{};
  std::array<float, 10> intensities{};
  std::vector<std::byte> scratch(1024);
  const auto m = decode_or_fail<ros2::LaserScan>(encode_or_fail(scan_message("lidar0", rev, ranges, intensities)), scratch);
  EXPECT_NEAR(m.angle_increment, 1.0 * std::numbers::pi / 180.0, 1e-6);
  EXPECT_FLOAT_EQ(m.ranges[1], 0.8f);  // 11.4° rounds to the bin at 11°
  EXPECT_TRUE(std::isinf(m.ranges[3]));
  EXPECT_FLOAT_EQ(m.ranges[2], 5.0f);
  EXPECT_FLOAT_EQ(m.ranges[4], 5.0f);
}

TEST(RecordMessages, ScanBinsStartAtTheSmallestAngle) {
  // A near first sample at 10°, then a far one that left before it, at 9.5° (its optical offset is
  // larger): the bins start at 9.5°, and the first sample has its own.
  drivers::rplidar::Revolution rev;
  rev.count = 4;
  rev.points[0] = {core::Timestamp{1'000'000}, 10.0f, 800.0f, 40};
  rev.points[1] = {core::Timestamp{1'001'000}, 9.5f, 9000.0f, 40};
  rev.points[2] = {core::Timestamp{1'002'000}, 11.0f, 5000.0f, 40};
  rev.points[3] = {core::Timestamp{1'003'000}, 12.5f, 5000.0f, 40};
  std::array<float, 4> ranges{};
  std::array<float, 4> intensities{};
  std::vector<std::byte> scratch(1024);
  const auto m = decode_or_fail<ros2::LaserScan>(encode_or_fail(scan_message("lidar0", rev, ranges, intensities)), scratch);
  EXPECT_NEAR(m.angle_min, 9.5 * std::numbers::pi / 180.0, 1e-6);
  EXPECT_NEAR(m.angle_increment, 1.0 * std::numbers::pi / 180.0, 1e-6);
  EXPECT_FLOAT_EQ(m.ranges[0], 9.0f);
  EXPECT_FLOAT_EQ(m.ranges[1], 0.8f);  // 10° rounds to the bin at 10.5° (0.5 bin: away from zero)
  EXPECT_FLOAT_EQ(m.ranges[2], 5.0f);
  EXPECT_FLOAT_EQ(m.ranges[3], 5.0f);
}

// --- a simulated daemon run with every device kind ---

struct Decoded {
  std::map<std::string, std::uint64_t> counts;
  std::map<std::string, std::string> schemas;
  double max_accel_error = 0;    // | |a| - g | over imu0's accelerometer messages
  double max_gyro_rad_s = 0;     // imu0 at rest
  std::uint64_t imu0_accel = 0, imu0_gyro = 0;
  double max_fix_offset_deg = 0;  // from gnss0's first fix
  std::uint64_t depth_bytes_ok = 0, cam_bytes_ok = 0;
  std::uint64_t scans_in_room = 0;
  double first_fix_lat = 0;
  bool time_ordered = true;
};

Decoded decode_log(const std::filesystem::path& path) {
  Decoded d;
  auto opened = core::mcap::McapReader::open_file(path.string());
  EXPECT_TRUE(opened.ok());
  if (!opened.ok()) return d;
  core::mcap::McapReader& reader = opened.value();
  EXPECT_TRUE(reader.damage().empty());
  for (const auto& c : reader.channels()) d.schemas[c.topic] = reader.schema(c.schema_id)->name;
  std::vector<std::byte> scratch_storage(64 * 1024);
  core::mcap::MessageView m;
  std::int64_t last = INT64_MIN;
  bool have_fix = false;
  double lat0 = 0, lon0 = 0;
  while (reader.next(m)) {
    const std::string& topic = m.channel->topic;
    ++d.counts[topic];
    d.time_ordered &= m.log_time.ns >= last;
    last = m.log_time.ns;
    if (topic == "/imu0/imu") {
      const auto imu = decode_or_fail<ros2::Imu>(m.data, scratch_storage);
      if (imu.angular_velocity_covariance[0] == -1.0) {
        ++d.imu0_accel;
        const auto& a = imu.linear_acceleration;
        d.max_accel_error = std::max(d.max_accel_error, std::abs(std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z) - 9.80665));
      } else {
        ++d.imu0_gyro;
        const auto& w = imu.angular_velocity;
        d.max_gyro_rad_s = std::max({d.max_gyro_rad_s, std::abs(w.x), std::abs(w.y), std::abs(w.z)});
      }
      EXPECT_EQ(ros2::from_ros_time(imu.header.stamp), m.log_time);
    } else if (topic == "/gnss0/fix") {
      const auto fix = decode_or_fail<ros2::NavSatFix>(m.data, scratch_storage);
      if (!have_fix) {
        lat0 = fix.latitude;
        lon0 = fix.longitude;
        d.first_fix_lat = fix.latitude;
        have_fix = true;
      }
      d.max_fix_offset_deg = std::max({d.max_fix_offset_deg, std::abs(fix.latitude - lat0), std::abs(fix.longitude - lon0)});
    } else if (topic == "/depth0/image") {
      const auto image = decode_or_fail<ros2::Image>(m.data, scratch_storage);
      d.depth_bytes_ok += image.width == 256 && image.height == 144 && image.encoding == "16UC1" && image.step == 512 &&
                          image.data.size() == 256u * 144 * 2;
    } else if (topic == "/cam0/image") {
      const auto image = decode_or_fail<ros2::Image>(m.data, scratch_storage);
      d.cam_bytes_ok += image.width == 64 && image.height == 48 && image.encoding == "rgb8" && image.data.size() == 64u * 48 * 3;
    } else if (topic == "/lidar0/scan") {
      const auto scan = decode_or_fail<ros2::LaserScan>(m.data, scratch_storage);
      bool in_room = scan.ranges.size() > 100;
      for (const float r : scan.ranges) in_room &= std::isinf(r) || (r > 0.0f && r < 10.0f);
      d.scans_in_room += in_room;
    }
  }
  return d;
}

std::map<std::string, std::uint64_t> device_samples(const std::string& summary_json) {
  std::map<std::string, std::uint64_t> out;
  for (const char* name : {"lidar0", "gnss0", "imu0", "depth0", "cam0"}) {
    const std::size_t at = summary_json.find(std::string("{\"name\": \"") + name + "\", \"kind\"");
    const std::size_t s = summary_json.find("\"samples\": ", at);
    if (at == std::string::npos || s == std::string::npos) continue;
    out[name] = std::stoull(summary_json.substr(s + 11));
  }
  return out;
}

constexpr double kRunSeconds = 3.0;
const std::string kRecord = "record: {path: log.mcap, compression: zstd, chunk_bytes: 262144}\n";

TEST(RecordDaemon, EverySampleOfEveryDeviceIsInTheLogWithoutAllocation) {
  const auto out = fresh_dir("every_device");
  const DaemonConfig config = testing::parse_or_fail(testing::every_device_yaml(out, kRunSeconds, kRecord));
  const RunSummary summary = testing::run_daemon(config);
  EXPECT_EQ(summary.allocations_after_startup, 0u);
  EXPECT_EQ(summary.deadline_misses, 0u);
  ASSERT_TRUE(summary.record.enabled);
  EXPECT_EQ(summary.record.drops, 0u);
  EXPECT_EQ(summary.record.write_errors, 0u);
  EXPECT_TRUE(summary.record.closed);
  EXPECT_GE(summary.record.chunks, 2u);

  const Decoded d = decode_log(out / "log.mcap");
  EXPECT_TRUE(d.time_ordered);
  const std::map<std::string, std::string> expected_schemas = {
      {"/lidar0/scan", "sensor_msgs/msg/LaserScan"},     {"/gnss0/fix", "sensor_msgs/msg/NavSatFix"},
      {"/imu0/imu", "sensor_msgs/msg/Imu"},              {"/depth0/imu", "sensor_msgs/msg/Imu"},
      {"/depth0/image", "sensor_msgs/msg/Image"},        {"/depth0/camera_info", "sensor_msgs/msg/CameraInfo"},
      {"/cam0/image", "sensor_msgs/msg/Image"},          {"/cam0/camera_info", "sensor_msgs/msg/CameraInfo"},
      {"/cam0/attitude", "geometry_msgs/msg/PoseStamped"}};
  // With record.device_io on (the default) each device interface has its device channel too.
  std::map<std::string, std::string> decoded_schemas, io_schemas;
  for (const auto& [topic, schema] : d.schemas) {
    (topic.find("/io/") == std::string::npos ? decoded_schemas : io_schemas)[topic] = schema;
  }
  EXPECT_EQ(decoded_schemas, expected_schemas);
  EXPECT_EQ(io_schemas.size(), 10u);
  for (const auto& [topic, schema] : io_schemas) EXPECT_EQ(schema, "strata_msgs/msg/DeviceIo") << topic;
  std::uint64_t total = 0;
  for (const auto& [topic, n] : d.counts) total += n;
  EXPECT_EQ(total, summary.record.messages);

  // Each device published `samples`; the recording holds all of them but what was still in a driver
  // queue when the run stopped (at most one consumer period's worth).
  const auto samples = device_samples(testing::read_text(out / "summary.json"));
  auto expect_recorded = [](const char* what, std::uint64_t recorded, std::uint64_t published, std::uint64_t slack) {
    EXPECT_LE(recorded, published) << what;
    EXPECT_GE(recorded + slack, published) << what;
  };
  // 10 ms of consumer period at 4 kHz, plus one watermark read of both FIFOs (8 frames each).
  expect_recorded("imu0", d.counts.at("/imu0/imu"), samples.at("imu0"), 56);
  EXPECT_EQ(d.imu0_accel + d.imu0_gyro, d.counts.at("/imu0/imu"));
  EXPECT_NEAR(static_cast<double>(d.imu0_accel), static_cast<double>(d.imu0_gyro), 40.0);
  expect_recorded("gnss0", d.counts.at("/gnss0/fix"), samples.at("gnss0"), 1);
  expect_recorded("depth0", d.counts.at("/depth0/imu") + d.counts.at("/depth0/image"), samples.at("depth0"), 15);
  expect_recorded("cam0", d.counts.at("/cam0/image"), samples.at("cam0"), 1);
  EXPECT_EQ(d.counts.at("/depth0/camera_info"), d.counts.at("/depth0/image"));
  EXPECT_EQ(d.counts.at("/cam0/camera_info"), d.counts.at("/cam0/image"));
  EXPECT_EQ(d.counts.at("/cam0/attitude"), d.counts.at("/cam0/image"));
  EXPECT_NEAR(static_cast<double>(d.counts.at("/gnss0/fix")), 5.0 * kRunSeconds, 2.0);
  EXPECT_NEAR(static_cast<double>(d.counts.at("/depth0/image")), 15.0 * kRunSeconds, 3.0);
  EXPECT_GE(d.counts.at("/lidar0/scan"), 10u);

  // Values: the IMU at rest reads gravity and no rotation, the receiver stays put, the images have
  // their configured shapes, every scan sees the walls of the simulated room.
  EXPECT_LT(d.max_accel_error, 0.5);
  EXPECT_LT(d.max_gyro_rad_s, 0.05);
  EXPECT_LT(d.max_fix_offset_deg, 1e-3);
  EXPECT_NE(d.first_fix_lat, 0.0);
  EXPECT_EQ(d.depth_bytes_ok, d.counts.at("/depth0/image"));
  EXPECT_EQ(d.cam_bytes_ok, d.counts.at("/cam0/image"));
  EXPECT_EQ(d.scans_in_room, d.counts.at("/lidar0/scan"));

  // Drops are reported per device in health and summary, and the totals in the summary.
  const std::string health = testing::read_text(out / "health.jsonl");
  EXPECT_NE(health.find("\"name\":\"imu0\""), std::string::npos);
  EXPECT_EQ(health.find("\"record_drops\":1"), std::string::npos);
  EXPECT_NE(health.find("\"record_drops\":0}"), std::string::npos);
  const std::string json = testing::read_text(out / "summary.json");
  EXPECT_NE(json.find("\"record\": {\"path\": "), std::string::npos) << json;
  EXPECT_NE(json.find("\"record_drops\": 0}"), std::string::npos) << json;
}

TEST(RecordDaemon, SameConfigAndSeedGiveTheSameBytes) {
  std::vector<std::uint8_t> logs[2];
  for (int i = 0; i < 2; ++i) {
    const auto out = fresh_dir("determinism" + std::to_string(i));
    const RunSummary s =
        testing::run_daemon(testing::parse_or_fail(testing::every_device_yaml(out, 2.0, kRecord)));
    EXPECT_GT(s.record.messages, 0u);
    logs[i] = testing::read_bytes(out / "log.mcap");
  }
  ASSERT_GT(logs[0].size(), 1000u);
  EXPECT_EQ(logs[0].size(), logs[1].size());
  EXPECT_TRUE(logs[0] == logs[1]);
}

TEST(RecordDaemon, EveryCompressionReadsBack) {
  for (const char* compression : {"none", "lz4"}) {
    const auto out = fresh_dir(std::string("compression_") + compression);
    const std::string record = std::string("record: {path: sub/log.mcap, compression: ") + compression + ", chunk_bytes: 65536}\n";
    const RunSummary s = testing::run_daemon(testing::parse_or_fail(testing::every_device_yaml(out, 1.0, record)));
    EXPECT_EQ(s.allocations_after_startup, 0u) << compression;
    auto reader = core::mcap::McapReader::open_file((out / "sub/log.mcap").string());
    ASSERT_TRUE(reader.ok()) << compression;
    EXPECT_TRUE(reader.value().damage().empty()) << compression;
    EXPECT_EQ(reader.value().message_count(), s.record.messages) << compression;
    ASSERT_FALSE(reader.value().chunks().empty());
    EXPECT_EQ(reader.value().chunks()[0].compression,
              std::string(compression) == "lz4" ? core::mcap::Compression::lz4 : core::mcap::Compression::none);
  }
}

}  // namespace
}  // namespace strata::apps
