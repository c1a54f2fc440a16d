#pragma once
// Reads the device channels of an MCAP log (strata_msgs/msg/DeviceIo, one channel per tapped
// interface) in log-time order and delivers each event to the ReplayChannel attached to its topic.
// Events of topics nobody attached are skipped; a message that does not decode is counted and
// skipped, and so is one a full queue refused (both reported by counters() and describe()).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "strata/core/mcap/reader.hpp"
#include "strata/hal/io_log/replay_devices.hpp"

namespace strata::hal::io_log {

struct LogFeedCounters {
  std::uint64_t delivered = 0;
  std::uint64_t undecodable = 0;  // not a DeviceIo payload, or an unknown call
  std::uint64_t refused = 0;      // a replay queue was full
};

// The type name of every device channel.
inline constexpr std::string_view kDeviceIoType = "strata_msgs/msg/DeviceIo";

class LogFeed final : public IoFeed {
 public:
  static core::InitResult<std::unique_ptr<LogFeed>> open(const std::filesystem::path& path);

  // Start-up: events logged on `topic` go to `channel`. not_found when the log has no such channel.
  core::InitStatus attach(std::string_view topic, ReplayChannel& channel);
  // Start-up, after every attach: reading starts at the log's first message.
  void start();

  void fill_until(core::Timestamp t) override;
  bool fill_next(core::Timestamp limit) override;

  const core::mcap::McapReader& reader() const { return reader_; }
  // A channel of the log's that carries DeviceIo (a device channel).
  bool is_device_channel(const core::mcap::ChannelInfo& channel) const;
  const LogFeedCounters& counters() const { return counters_; }
  // The topics of the log's device channels (their type is kDeviceIoType).
  std::vector<std::string> device_topics() const;

 private:
  explicit LogFeed(core::mcap::McapReader reader) : reader_(std::move(reader)) {}
  bool load_pending();  // reads the next message of an attached channel into pending_
  void deliver_pending();

  core::mcap::McapReader reader_;
  std::vector<std::pair<std::uint16_t, ReplayChannel*>> routes_;  // channel id -> queue
  std::vector<std::uint16_t> channel_ids_;
  core::mcap::MessageView pending_{};
  ReplayChannel* pending_channel_ = nullptr;
  bool has_pending_ = false;
  bool ended_ = false;
  LogFeedCounters counters_;
};

}  // namespace strata::hal::io_log
