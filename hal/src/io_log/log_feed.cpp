#include "strata/hal/io_log/log_feed.hpp"

#include "strata/core/cdr/ros2_codec.hpp"

namespace strata::hal::io_log {

core::InitResult<std::unique_ptr<LogFeed>> LogFeed::open(const std::filesystem::path& path) {
  STRATA_TRY(reader, core::mcap::McapReader::open_file(path.string()));
  return std::unique_ptr<LogFeed>(new LogFeed(std::move(reader)));
}

bool LogFeed::is_device_channel(const core::mcap::ChannelInfo& channel) const {
  const core::mcap::SchemaInfo* s = reader_.schema(channel.schema_id);
  return s != nullptr && s->name == kDeviceIoType;
}

std::vector<std::string> LogFeed::device_topics() const {
  std::vector<std::string> topics;
  for (const core::mcap::ChannelInfo& c : reader_.channels()) {
    if (is_device_channel(c)) topics.push_back(c.topic);
  }
  return topics;
}

core::InitStatus LogFeed::attach(std::string_view topic, ReplayChannel& channel) {
  for (const core::mcap::ChannelInfo& c : reader_.channels()) {
    if (c.topic != topic || !is_device_channel(c)) continue;
    routes_.emplace_back(c.id, &channel);
    channel_ids_.push_back(c.id);
    return core::Ok{};
  }
  return core::InitError{core::ErrorCode::not_found,
                         "log " + reader_.name() + ": no device channel " + std::string(topic) +
                             " (was the device recorded with its HAL traffic?)"};
}

void LogFeed::start() {
  reader_.seek(core::Timestamp{0}, core::mcap::McapReader::kEndOfTime, channel_ids_);
  has_pending_ = false;
  ended_ = false;
}

bool LogFeed::load_pending() {
  if (has_pending_) return true;
  while (!ended_) {
    if (!reader_.next(pending_)) {
      ended_ = true;
      return false;
    }
    for (const auto& [id, channel] : routes_) {
      if (pending_.channel != nullptr && pending_.channel->id == id) {
        pending_channel_ = channel;
        has_pending_ = true;
        return true;
      }
    }
  }
  return false;
}

void LogFeed::deliver_pending() {
  has_pending_ = false;
  core::ros2::DeviceIo msg;
  core::ros2::DecodeScratch scratch({});
  if (!core::ros2::decode(pending_.data, msg, scratch).ok() || !is_known(msg.call)) {
    ++counters_.undecodable;
    return;
  }
  const IoEvent event{core::ros2::from_ros_time(msg.stamp), static_cast<IoCall>(msg.call), msg.tag, msg.result,
                      msg.request, msg.response};
  if (pending_channel_->deliver(event)) {
    ++counters_.delivered;
  } else {
    ++counters_.refused;
  }
}

void LogFeed::fill_until(core::Timestamp t) {
  // Messages come in log time, which is each event's stamp.
  while (load_pending() && pending_.log_time <= t) deliver_pending();
}

bool LogFeed::fill_next(core::Timestamp limit) {
  if (!load_pending() || pending_.log_time > limit) return false;
  deliver_pending();
  return true;
}

}  // namespace strata::hal::io_log
