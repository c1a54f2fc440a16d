#pragma once
// A DroneCAN camera gimbal on a CAN bus. Each step it reads what has arrived, reassembles
// transfers, turns camera_gimbal.Status into attitude samples (camera in body, stamped with the CAN
// receive time of the transfer's first frame) kept in a fixed ring, and watches the gimbal's
// NodeStatus (offline after `offline_after` without one). It sends its own NodeStatus once per
// `heartbeat_period` and an AngularCommand holding nadir (fixed frame, pitch -90 deg) at
// `command_rate_hz`. attitude_at() slerps the buffered attitude to a frame time.
#include <atomic>
#include <cstdint>
#include <string>

#include "strata/core/clock.hpp"
#include "strata/core/ring_buffer.hpp"
#include "strata/core/status.hpp"
#include "strata/core/task.hpp"
#include "strata/drivers/gimbal/dronecan_transport.hpp"
#include "strata/drivers/gimbal/gimbal_messages.hpp"
#include "strata/drivers/gimbal/quaternion.hpp"
#include "strata/hal/can_bus.hpp"

namespace strata::drivers::gimbal {

struct GimbalDriverConfig {
  std::uint8_t local_node_id = 10;   // ours, 1..127
  std::uint8_t gimbal_node_id = 42;  // the gimbal's, 1..127
  std::uint8_t gimbal_id = 0;        // gimbal_id field of the messages
  double command_rate_hz = 10.0;     // AngularCommand rate; 0 sends none
  double target_pitch_deg = -90.0;   // nadir
  // The camera's heading in the fixed (NED) frame, degrees clockwise from north: at nadir the image's
  // top points opposite to it and its width across it. A survey flown on east-west lines sets 90 so
  // that the image's long side lies across the lines, as the survey planner assumes.
  double target_yaw_deg = 0.0;
  core::Duration heartbeat_period = core::Duration::seconds(1);
  core::Duration offline_after = core::Duration::seconds(3);
  // attitude_at() does not interpolate across a longer gap between samples (lost Status messages).
  core::Duration max_sample_gap = core::Duration::milliseconds(100);
};

struct AttitudeSample {
  core::Timestamp time;        // CAN receive time of the Status transfer
  Quaternion q_body_camera;    // camera orientation in the body frame (FRD), unit
  GimbalMode mode = GimbalMode::orientation_body_frame;
};

enum class GimbalLink : std::uint8_t { never_seen, online, offline };

struct GimbalStats {
  std::uint64_t status_messages = 0;   // Status transfers turned into samples
  std::uint64_t heartbeats_received = 0;
  std::uint64_t commands_sent = 0;
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t send_errors = 0;
  std::uint64_t receive_errors = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t toggle_errors = 0;
  std::uint64_t transfer_id_errors = 0;  // wrong id inside a transfer
  std::uint64_t transfer_id_gaps = 0;    // whole transfers missing between two received
  std::uint64_t missed_starts = 0;       // continuation frames whose first frame was lost
  std::uint64_t timeouts = 0;            // transfers not finished within 2 s
  std::uint64_t unknown_types = 0;       // data types (or service/anonymous frames) not handled
  std::uint64_t malformed = 0;           // transfers that reassembled but did not decode
  std::uint64_t other_nodes = 0;         // gimbal messages from another node or gimbal id
  std::uint64_t offline_events = 0;      // times the gimbal's heartbeat stopped for offline_after
  std::uint64_t samples_out_of_order = 0;
  GimbalLink link = GimbalLink::never_seen;
  NodeHealth gimbal_health = NodeHealth::ok;
  std::uint32_t gimbal_uptime_sec = 0;
  std::uint64_t errors() const {
    return crc_errors + toggle_errors + transfer_id_errors + timeouts + malformed + send_errors + receive_errors;
  }
};

class GimbalDriver final : public core::Task {
 public:
  static constexpr std::size_t kSampleCapacity = 256;  // 5 s at 50 Hz
  static constexpr int kMaxFramesPerStep = 64;

  GimbalDriver(std::string name, hal::CanBus& bus, const core::Clock& clock, const GimbalDriverConfig& config = {});

  // Start-up: installs the receive filters (Status and NodeStatus message frames).
  core::InitStatus start();
  std::string_view name() const override { return name_; }
  void step(core::Timestamp now) override;

  // The gimbal attitude at t, slerped between the two buffered samples around it; out_of_range when
  // t is outside the buffered span, not_found when those samples are more than max_sample_gap apart.
  // Call from the thread that runs step().
  core::Result<Quaternion> attitude_at(core::Timestamp t) const;
  const core::RingBuffer<AttitudeSample, kSampleCapacity>& samples() const { return samples_; }
  // Safe to call from any thread.
  GimbalStats stats() const;

 private:
  void handle_frame(const hal::CanFrame& frame);
  void handle_status(const Transfer& t);
  void handle_node_status(const Transfer& t);
  void send_heartbeat(core::Timestamp now);
  void send_command();
  void send_transfer(std::uint16_t data_type_id, std::uint8_t priority, std::uint8_t& transfer_id,
                     std::uint64_t signature, std::span<const std::uint8_t> payload);
  void store_counters();

  std::string name_;
  hal::CanBus& bus_;
  const core::Clock& clock_;
  GimbalDriverConfig config_;
  AngularCommand command_;
  Reassembler reassembler_;
  core::RingBuffer<AttitudeSample, kSampleCapacity> samples_;
  bool started_ = false;
  core::Timestamp start_time_{}, next_heartbeat_{}, next_command_{}, last_gimbal_heartbeat_{};
  core::Duration command_period_{};
  std::uint8_t heartbeat_tid_ = 0, command_tid_ = 0;
  GimbalLink link_ = GimbalLink::never_seen;
  NodeHealth gimbal_health_ = NodeHealth::ok;
  std::uint32_t gimbal_uptime_ = 0;
  std::uint64_t status_ = 0, heartbeats_rx_ = 0, commands_ = 0, heartbeats_tx_ = 0, send_errors_ = 0, rx_errors_ = 0,
                unknown_ = 0, malformed_ = 0, other_nodes_ = 0, offline_events_ = 0, out_of_order_ = 0;
  // Snapshot for other threads, written after each step.
  std::atomic<std::uint64_t> a_status_{0}, a_hb_rx_{0}, a_commands_{0}, a_hb_tx_{0}, a_send_errors_{0}, a_rx_errors_{0},
      a_crc_{0}, a_toggle_{0}, a_tid_errors_{0}, a_tid_gaps_{0}, a_missed_{0}, a_timeouts_{0}, a_unknown_{0},
      a_malformed_{0}, a_other_{0}, a_offline_{0}, a_out_of_order_{0};
  std::atomic<std::uint32_t> a_uptime_{0};
  std::atomic<std::uint8_t> a_health_{0};
  std::atomic<std::uint8_t> a_link_{0};
};

}  // namespace strata::drivers::gimbal
