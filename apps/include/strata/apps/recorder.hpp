#pragma once
// The recording task: drains every device's RecordStream into one McapWriter, on a task of its own
// below every sensor task, so that the file writes (the only I/O of the record path) never run inside
// a sensor's deadline. Device factories add their streams and channels at start-up; open() then
// creates the log and registers one ros2msg schema per type and one CDR channel per topic.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "strata/apps/config.hpp"
#include "strata/apps/record_stream.hpp"
#include "strata/core/cdr/ros2_schemas.hpp"
#include "strata/core/mcap/writer.hpp"
#include "strata/core/task.hpp"

namespace strata::apps {

struct RecordTotals {
  std::uint64_t messages = 0;       // written into the log
  std::uint64_t drops = 0;          // lost in the slot queues (full or oversize), all streams
  std::uint64_t write_errors = 0;   // refused by the writer (e.g. the disk failed)
  std::uint64_t chunks = 0;
  std::uint64_t bytes = 0;
};

class Recorder final : public core::Task {
 public:
  explicit Recorder(const RecordConfig& config) : config_(config) {}

  // Start-up: a stream of `slots` (a power of two) slots of `slot_bytes` each, owned by the recorder.
  core::InitResult<RecordStream*> add_stream(std::string name, std::size_t slots, std::size_t slot_bytes);
  // Start-up: a channel on `topic` carrying ROS 2 type Msg; the index goes into RecordStream::record().
  template <typename Msg>
  core::InitResult<std::uint16_t> add_channel(std::string topic, std::vector<std::pair<std::string, std::string>> metadata = {}) {
    return add_channel(std::move(topic), core::ros2::MessageType<Msg>::name, std::move(metadata));
  }
  // `metadata` goes into the channel record (the device channels carry their device's configuration).
  using Metadata = std::vector<std::pair<std::string, std::string>>;
  core::InitResult<std::uint16_t> add_channel(std::string topic, std::string_view type_name, Metadata metadata = {});

  // Start-up, after every device: creates the log with its schemas and channels.
  core::InitStatus open();
  std::string_view name() const override { return "recorder"; }
  // Writes every message waiting in the streams (bounded: at most one queue's worth per stream).
  void step(core::Timestamp now) override;
  // After the tasks stopped: writes what is still queued and closes the log (summary, footer).
  core::InitStatus finish();

  const RecordConfig& config() const { return config_; }
  std::span<const std::unique_ptr<RecordStream>> streams() const { return streams_; }
  RecordTotals totals() const;

 private:
  struct Channel {
    std::string topic;
    std::string_view type_name;
    Metadata metadata;
    std::uint16_t writer_id = 0;
  };
  void drain(RecordStream& stream, std::size_t limit);

  RecordConfig config_;
  std::vector<std::unique_ptr<RecordStream>> streams_;
  std::vector<Channel> channels_;
  std::optional<core::mcap::McapWriter> writer_;
  std::atomic<std::uint64_t> messages_{0};
  std::atomic<std::uint64_t> write_errors_{0};
  std::atomic<std::uint64_t> chunks_{0};
  std::atomic<std::uint64_t> bytes_{0};
};

}  // namespace strata::apps
