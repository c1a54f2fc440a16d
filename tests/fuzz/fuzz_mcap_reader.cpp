// Any bytes as an MCAP log: McapReader must open it (summary or recovery scan), report damage and
// yield messages without crashing or reading out of bounds, and every payload is also decoded as
// the recorded ROS 2 types so the CDR reader meets the same bytes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "strata/core/cdr/ros2_codec.hpp"
#include "strata/core/mcap/reader.hpp"

namespace {

namespace mcap = strata::core::mcap;
namespace ros2 = strata::core::ros2;

template <typename T>
void decode_as(std::span<const std::uint8_t> payload, ros2::DecodeScratch& scratch) {
  T msg;
  scratch.reset();
  (void)ros2::decode(payload, msg, scratch);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mcap::ReaderOptions options;
  options.max_chunk_bytes = 8u << 20;  // keeps a forged chunk size from asking for gigabytes
  auto opened = mcap::McapReader::open(std::make_unique<mcap::MemorySource>(std::span(data, size)), "fuzz.mcap", options);
  if (!opened.ok()) __builtin_trap();  // only an unopenable file may fail, and memory always opens
  mcap::McapReader& reader = opened.value();
  for (const mcap::Damage& d : reader.damage()) (void)reader.describe(d);

  static std::array<std::byte, 1u << 16> storage;
  ros2::DecodeScratch scratch(storage);
  mcap::MessageView m;
  while (reader.next(m)) {
    if (m.channel == nullptr) __builtin_trap();
    decode_as<ros2::Imu>(m.data, scratch);
    decode_as<ros2::LaserScan>(m.data, scratch);
    decode_as<ros2::Image>(m.data, scratch);
    decode_as<ros2::CameraInfo>(m.data, scratch);
    decode_as<ros2::NavSatFix>(m.data, scratch);
    decode_as<ros2::Odometry>(m.data, scratch);
    decode_as<ros2::DeviceIo>(m.data, scratch);
  }
  // A second pass from the middle of the time span, on the first channel only.
  if (!reader.channels().empty()) {
    const std::array<std::uint16_t, 1> first{reader.channels().front().id};
    const auto mid = strata::core::Timestamp::from_ns(reader.message_start().ns / 2 + reader.message_end().ns / 2);
    reader.seek(mid, mcap::McapReader::kEndOfTime, first);
    // Log times are uint64 in the file: compare them as such.
    const std::uint64_t from = mid.ns < 0 ? 0 : static_cast<std::uint64_t>(mid.ns);
    while (reader.next(m)) {
      if (m.channel->id != first[0] || static_cast<std::uint64_t>(m.log_time.ns) < from) __builtin_trap();
    }
  }
  return 0;
}
