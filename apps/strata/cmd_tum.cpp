// strata tum LOG --topic TOPIC [--out FILE]: writes a pose channel of a log (PoseStamped, e.g.
// /navigation/pose or /truth/pose) as a TUM trajectory, one line "t tx ty tz qx qy qz qw" per message,
// for `strata eval` and the TUM/evo tools. Exit 0, 1 when the log cannot be read or the topic has no
// poses, 2 on usage errors.
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "strata/core/cdr/ros2_codec.hpp"
#include "strata/core/mcap/reader.hpp"

namespace strata::cli {

namespace {
int usage(FILE* out) {
  std::fputs("usage: strata tum LOG --topic TOPIC [--out FILE]\n"
             "Writes the geometry_msgs/msg/PoseStamped messages of TOPIC as a TUM trajectory (stdout by default).\n",
             out);
  return out == stdout ? 0 : 2;
}
}  // namespace

int cmd_tum(int argc, char** argv) {
  std::string log, topic, out_path;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") return usage(stdout);
    if ((arg == "--topic" || arg == "--out") && i + 1 < argc) {
      (arg == "--topic" ? topic : out_path) = argv[++i];
    } else if (arg.rfind("--", 0) != 0 && log.empty()) {
      log = arg;
    } else {
      std::fprintf(stderr, "strata tum: unexpected argument '%s'\n", arg.c_str());
      return usage(stderr);
    }
  }
  if (log.empty() || topic.empty()) return usage(stderr);
  auto reader = core::mcap::McapReader::open_file(log);
  if (!reader.ok()) {
    std::fprintf(stderr, "strata tum: %s\n", reader.error().message.c_str());
    return 1;
  }
  std::vector<std::uint16_t> ids;
  for (const auto& c : reader.value().channels()) {
    const auto* s = reader.value().schema(c.schema_id);
    if (c.topic == topic && s != nullptr && s->name == "geometry_msgs/msg/PoseStamped") ids.push_back(c.id);
  }
  if (ids.empty()) {
    std::fprintf(stderr, "strata tum: %s: no geometry_msgs/msg/PoseStamped channel %s\n", log.c_str(), topic.c_str());
    return 1;
  }
  FILE* out = out_path.empty() ? stdout : std::fopen(out_path.c_str(), "w");
  if (out == nullptr) {
    std::fprintf(stderr, "strata tum: %s: cannot create\n", out_path.c_str());
    return 1;
  }
  reader.value().seek(core::Timestamp{0}, core::mcap::McapReader::kEndOfTime, ids);
  core::mcap::MessageView m;
  core::ros2::DecodeScratch scratch({});
  std::size_t written = 0, undecodable = 0;
  while (reader.value().next(m)) {
    core::ros2::PoseStamped p;
    if (!core::ros2::decode(m.data, p, scratch).ok()) {
      ++undecodable;
      continue;
    }
    const double t = core::ros2::from_ros_time(p.header.stamp).to_seconds();
    std::fprintf(out, "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", t, p.pose.position.x, p.pose.position.y,
                 p.pose.position.z, p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z, p.pose.orientation.w);
    ++written;
  }
  if (out != stdout && std::fclose(out) != 0) {
    std::fprintf(stderr, "strata tum: %s: write failed\n", out_path.c_str());
    return 1;
  }
  for (const auto& d : reader.value().damage()) std::fprintf(stderr, "strata tum: %s\n", reader.value().describe(d).c_str());
  if (undecodable > 0) std::fprintf(stderr, "strata tum: %zu messages did not decode as PoseStamped\n", undecodable);
  std::fprintf(stderr, "strata tum: %zu poses\n", written);
  return written > 0 ? 0 : 1;
}

}  // namespace strata::cli
