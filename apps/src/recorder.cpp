#include "strata/apps/recorder.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "strata/core/cdr/mcap_ros2.hpp"

namespace strata::apps {

namespace {
// Channel indices travel in a slot's header as 16 bits, like MCAP channel ids.
constexpr std::size_t kMaxChannels = 256;
}  // namespace

core::InitResult<RecordStream*> Recorder::add_stream(std::string name, std::size_t slots, std::size_t slot_bytes) {
  auto stream = std::make_unique<RecordStream>(std::move(name));
  STRATA_CHECK(stream->init(slots, slot_bytes));
  streams_.push_back(std::move(stream));
  return streams_.back().get();
}

core::InitResult<std::uint16_t> Recorder::add_channel(std::string topic, std::string_view type_name, Metadata metadata) {
  for (const Channel& c : channels_) {
    if (c.topic == topic) {
      return core::InitError{core::ErrorCode::invalid_argument, "record: topic " + topic + " is used twice"};
    }
  }
  if (channels_.size() == kMaxChannels) {
    return core::InitError{core::ErrorCode::capacity_exceeded, "record: more than 256 channels"};
  }
  channels_.push_back(Channel{std::move(topic), type_name, std::move(metadata), 0});
  return static_cast<std::uint16_t>(channels_.size() - 1);
}

core::InitStatus Recorder::open() {
  const std::string path = config_.path.string();
  std::error_code ec;
  if (config_.path.has_parent_path()) std::filesystem::create_directories(config_.path.parent_path(), ec);
  if (ec) return core::InitError{core::ErrorCode::io_error, "log " + path + ": cannot create its directory: " + ec.message()};

  core::mcap::WriterOptions options;
  options.compression = config_.compression;
  options.chunk_size_bytes = config_.chunk_bytes;
  options.sync = core::mcap::SyncPolicy::every_chunk;
  options.max_channels = std::max<std::size_t>(channels_.size(), 1);
  std::size_t largest = 0;
  for (const auto& s : streams_) largest = std::max(largest, s->queue().slot_bytes());
  options.max_message_bytes = std::max(largest, std::size_t{1});
  STRATA_TRY(writer, core::mcap::McapWriter::open_file(path, options));
  writer_.emplace(std::move(writer));

  // One schema per type, shared by its channels; both in the order the devices asked for them.
  std::vector<std::pair<std::string_view, std::uint16_t>> schemas;
  for (Channel& c : channels_) {
    std::uint16_t schema_id = 0;
    for (const auto& [type, id] : schemas) schema_id = type == c.type_name ? id : schema_id;
    if (schema_id == 0) {
      const std::string definition = core::ros2::ros2msg_definition(c.type_name);
      STRATA_TRY(id, writer_->add_schema(c.type_name, "ros2msg",
                                         {reinterpret_cast<const std::uint8_t*>(definition.data()), definition.size()}));
      schemas.emplace_back(c.type_name, id);
      schema_id = id;
    }
    std::vector<core::mcap::McapWriter::MetadataEntry> extra;
    for (const auto& [key, value] : c.metadata) extra.emplace_back(key, value);
    STRATA_TRY(channel_id, core::ros2::add_channel(*writer_, schema_id, c.topic, extra));
    c.writer_id = channel_id;
  }
  return core::Ok{};
}

void Recorder::drain(RecordStream& stream, std::size_t limit) {
  RecordSlotQueue& queue = stream.queue();
  RecordSlot slot;
  for (std::size_t n = 0; n < limit && queue.peek(slot); ++n) {
    const core::Status written =
        writer_->write_message(channels_[slot.channel].writer_id, slot.log_time, slot.log_time, slot.payload);
    queue.release();
    auto& counter = written.ok() ? messages_ : write_errors_;
    counter.store(counter.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  const core::mcap::WriterCounters& c = writer_->counters();
  chunks_.store(c.chunks, std::memory_order_relaxed);
  bytes_.store(c.bytes, std::memory_order_relaxed);
}

void Recorder::step(core::Timestamp) {
  if (!writer_) return;
  for (const auto& s : streams_) drain(*s, s->queue().slots());
}

core::InitStatus Recorder::finish() {
  if (!writer_) return core::Ok{};
  for (const auto& s : streams_) drain(*s, SIZE_MAX);
  const core::InitStatus closed = writer_->close();
  const core::mcap::WriterCounters& c = writer_->counters();
  chunks_.store(c.chunks, std::memory_order_relaxed);
  bytes_.store(c.bytes, std::memory_order_relaxed);
  return closed;
}

RecordTotals Recorder::totals() const {
  RecordTotals t;
  t.messages = messages_.load(std::memory_order_relaxed);
  t.write_errors = write_errors_.load(std::memory_order_relaxed);
  t.chunks = chunks_.load(std::memory_order_relaxed);
  t.bytes = bytes_.load(std::memory_order_relaxed);
  for (const auto& s : streams_) t.drops += s->drops();
  return t;
}

}  // namespace strata::apps
