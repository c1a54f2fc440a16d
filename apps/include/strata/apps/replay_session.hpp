#pragma once
// The replay backend's side of the daemon: the log being replayed, and one ReplayChannel per device
// channel in it, all created and started when the log is opened (a driver talks to its device as
// soon as it is constructed, before the next device exists). Device factories look theirs up.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "strata/apps/config.hpp"
#include "strata/core/status.hpp"
#include "strata/hal/io_log/log_feed.hpp"

namespace strata::apps {

// The metadata keys of a device channel, which let `strata replay` rebuild the devices of a log.
namespace device_channel_keys {
inline constexpr const char* kDevice = "strata.device";        // the device's name
inline constexpr const char* kKind = "strata.kind";            // its kind (rplidar, bmi055, ...)
inline constexpr const char* kInterface = "strata.interface";  // which of its HAL interfaces
inline constexpr const char* kSettings = "strata.settings";    // its configuration, as YAML
inline constexpr const char* kClockStart = "strata.clock_start_ns";  // the host clock when it was created
inline constexpr const char* kQueueBytes = "strata.replay_queue_bytes";  // what replay must buffer for it
}  // namespace device_channel_keys

// The topic of a device interface's channel: /<device>/io/<interface>.
std::string device_io_topic(std::string_view device, std::string_view interface_name);

// The devices a log recorded, with their settings, from its device channels' metadata (the order
// they were configured in): what `strata replay` runs again.
core::InitResult<std::vector<DeviceConfig>> recorded_devices(const std::filesystem::path& log);

class ReplaySession {
 public:
  static core::InitResult<std::unique_ptr<ReplaySession>> open(const std::filesystem::path& log, const core::Clock& clock);

  // Start-up: the channel replaying /<device>/io/<interface>; not_found when the log has none.
  core::InitResult<hal::io_log::ReplayChannel*> channel(std::string_view device, std::string_view interface_name);

  // Where the recording's clock stood when its devices were created (the replay starts there).
  core::Timestamp clock_start() const;
  core::Timestamp log_end() const { return feed_->reader().message_end(); }
  const hal::io_log::LogFeed& feed() const { return *feed_; }
  std::span<const std::unique_ptr<hal::io_log::ReplayChannel>> channels() const { return channels_; }

 private:
  explicit ReplaySession(std::unique_ptr<hal::io_log::LogFeed> feed) : feed_(std::move(feed)) {}
  std::unique_ptr<hal::io_log::LogFeed> feed_;
  std::vector<std::unique_ptr<hal::io_log::ReplayChannel>> channels_;
  std::vector<std::string> topics_;  // of channels_, index for index
};

}  // namespace strata::apps
