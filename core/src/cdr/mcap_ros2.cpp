#include "strata/core/cdr/mcap_ros2.hpp"

#include <array>
#include <vector>

namespace strata::core::ros2 {
namespace {

// rosbag2's YAML for one publisher: keep-last, reliable, volatile, liveliness automatic, no deadline,
// lifespan or lease (the "infinite" durations rmw reports).
constexpr std::string_view kDefaultQos =
    "- history: 3\n"
    "  depth: 0\n"
    "  reliability: 1\n"
    "  durability: 2\n"
    "  deadline:\n"
    "    sec: 2147483647\n"
    "    nsec: 4294967295\n"
    "  lifespan:\n"
    "    sec: 2147483647\n"
    "    nsec: 4294967295\n"
    "  liveliness: 1\n"
    "  liveliness_lease_duration:\n"
    "    sec: 2147483647\n"
    "    nsec: 4294967295\n"
    "  avoid_ros_namespace_conventions: false";

}  // namespace

InitResult<std::uint16_t> add_channel(mcap::McapWriter& writer, std::uint16_t schema_id, std::string_view topic,
                                      std::span<const mcap::McapWriter::MetadataEntry> extra) {
  std::vector<mcap::McapWriter::MetadataEntry> metadata{{"offered_qos_profiles", kDefaultQos}};
  metadata.insert(metadata.end(), extra.begin(), extra.end());
  return writer.add_channel(schema_id, topic, "cdr", metadata);
}

}  // namespace strata::core::ros2
