#include "strata/apps/replay_session.hpp"

#include <algorithm>
#include <charconv>
#include <set>

#include <yaml-cpp/yaml.h>

namespace strata::apps {

namespace {
// A channel's replay queues when its metadata does not say (a log written before it did).
constexpr std::size_t kDefaultQueueBytes = 8u << 20;
constexpr std::size_t kMinQueueBytes = 64u << 10;
constexpr std::size_t kMaxQueueBytes = 512u << 20;
// Transactions are the host's requests and their answers, never a frame: a control transfer's data
// stage is at most 64 KiB.
constexpr std::size_t kTransactionQueueBytes = 1u << 20;

std::optional<std::int64_t> metadata_number(const core::mcap::ChannelInfo& c, std::string_view key) {
  for (const auto& [k, value] : c.metadata) {
    if (k != key) continue;
    std::int64_t n = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
    if (ec == std::errc{} && end == value.data() + value.size()) return n;
  }
  return std::nullopt;
}
}  // namespace

std::string device_io_topic(std::string_view device, std::string_view interface_name) {
  return "/" + std::string(device) + "/io/" + std::string(interface_name);
}

core::InitResult<std::vector<DeviceConfig>> recorded_devices(const std::filesystem::path& log_path) {
  const std::string log = log_path.string();
  namespace keys = device_channel_keys;
  STRATA_TRY(reader, core::mcap::McapReader::open_file(log));
  std::vector<DeviceConfig> devices;
  std::set<std::string> seen;
  for (const core::mcap::ChannelInfo& c : reader.channels()) {
    std::string name, kind, settings;
    for (const auto& [key, value] : c.metadata) {
      if (key == keys::kDevice) name = value;
      if (key == keys::kKind) kind = value;
      if (key == keys::kSettings) settings = value;
    }
    if (name.empty() || !seen.insert(name).second) continue;
    YAML::Node node;
    try {
      node = YAML::Load(settings);
    } catch (const YAML::Exception& e) {  // start-up only
      return core::InitError{core::ErrorCode::corrupt_data,
                             "log " + log + ": channel " + c.topic + ": device settings are not YAML: " + e.msg};
    }
    if (!node.IsMap()) node = YAML::Node(YAML::NodeType::Map);
    devices.push_back(DeviceConfig{name, kind, node});
  }
  if (devices.empty()) {
    return core::InitError{core::ErrorCode::not_found,
                           "log " + log + ": no device channels (recorded with record.device_io off, or not by Strata)"};
  }
  return devices;
}

core::InitResult<std::unique_ptr<ReplaySession>> ReplaySession::open(const std::filesystem::path& log,
                                                                     const core::Clock& clock) {
  STRATA_TRY(feed, hal::io_log::LogFeed::open(log));
  std::unique_ptr<ReplaySession> session(new ReplaySession(std::move(feed)));
  hal::io_log::LogFeed& f = *session->feed_;
  for (const core::mcap::ChannelInfo& c : f.reader().channels()) {
    if (!f.is_device_channel(c)) continue;
    const std::int64_t stated = metadata_number(c, device_channel_keys::kQueueBytes).value_or(kDefaultQueueBytes);
    const auto bytes = std::clamp<std::size_t>(static_cast<std::size_t>(std::max<std::int64_t>(stated, 0)),
                                               kMinQueueBytes, kMaxQueueBytes);
    auto channel = std::make_unique<hal::io_log::ReplayChannel>("replay:" + c.topic, clock, f);
    STRATA_CHECK(channel->init(bytes, std::min(bytes, kTransactionQueueBytes)));
    STRATA_CHECK(f.attach(c.topic, *channel));
    session->channels_.push_back(std::move(channel));
    session->topics_.push_back(c.topic);
  }
  if (session->channels_.empty()) {
    return core::InitError{core::ErrorCode::not_found,
                           "log " + log.string() + ": has no device channels to replay (recorded with record.device_io off?)"};
  }
  f.start();
  return session;
}

core::InitResult<hal::io_log::ReplayChannel*> ReplaySession::channel(std::string_view device,
                                                                    std::string_view interface_name) {
  const std::string topic = device_io_topic(device, interface_name);
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    if (topics_[i] == topic) return channels_[i].get();
  }
  return core::InitError{core::ErrorCode::not_found, "log " + feed_->reader().name() + ": no device channel " + topic};
}

core::Timestamp ReplaySession::clock_start() const {
  // The earliest start any device channel states; without one, the log's first message.
  std::int64_t start = feed_->reader().message_start().ns;
  for (const core::mcap::ChannelInfo& c : feed_->reader().channels()) {
    if (const auto ns = metadata_number(c, device_channel_keys::kClockStart)) start = std::min(start, *ns);
  }
  return core::Timestamp{start};
}

}  // namespace strata::apps
