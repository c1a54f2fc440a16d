#pragma once
// ROS 2 channels in an MCAP log, as the ros2 profile asks: a "ros2msg" schema per type, channels with
// "cdr" message encoding and offered_qos_profiles metadata, and messages CDR-encoded straight into
// the writer's chunk (no intermediate buffer, no allocation).
#include <cstdint>
#include <string_view>

#include "strata/core/cdr/ros2_codec.hpp"
#include "strata/core/cdr/ros2_schemas.hpp"
#include "strata/core/mcap/writer.hpp"

namespace strata::core::ros2 {

// Start-up: the schema of T (register once per type and share it between channels).
template <typename T>
InitResult<std::uint16_t> add_schema(mcap::McapWriter& writer) {
  const std::string definition = ros2msg_definition<T>();
  return writer.add_schema(MessageType<T>::name, "ros2msg",
                           {reinterpret_cast<const std::uint8_t*>(definition.data()), definition.size()});
}

// Start-up: a CDR channel on `topic` with the default QoS ros2 bag records for a reliable,
// volatile publisher.
// `extra` metadata entries follow rosbag2's QoS entry.
InitResult<std::uint16_t> add_channel(mcap::McapWriter& writer, std::uint16_t schema_id, std::string_view topic,
                                      std::span<const mcap::McapWriter::MetadataEntry> extra = {});

// Run path: encodes msg into the log. log_time is when Strata received it, publish_time when the
// sample was taken (usually the header stamp).
template <typename T>
Status write(mcap::McapWriter& writer, std::uint16_t channel_id, Timestamp log_time, Timestamp publish_time,
             const T& msg) {
  return writer.write_message_in_place(channel_id, log_time, publish_time, encoded_size(msg),
                                       [&msg](std::span<std::uint8_t> out) -> Status {
                                         const auto written = encode(msg, out);
                                         return written.ok() ? Status::success() : written.error();
                                       });
}

}  // namespace strata::core::ros2
