#pragma once
// A DroneCAN camera gimbal node on the software CAN bus: NodeStatus once a second, 
// camera_gimbal.Status (multi-frame, with a diagonal covariance tail) at 50 Hz, and it follows
// AngularCommand orientations with a first-order lag along the great arc towards the target. The
// camera's frame is FRD-like (x along the optical axis) and its attitude is reported in the body frame
// (FRD). A body-frame command (mode 2) lags in the body frame; a fixed-frame command (mode 1, NED) is
// held in NED, its lag running there and the vehicle's motion compensated: with a trajectory set
// (its body FLU in ENU, time = the emulator's clock) the body-frame attitude then follows the vehicle;
// without one the vehicle is level and facing north, where the two frames coincide. The
// reported attitude carries a small seeded jitter; truth_at() gives the noiseless truth. Fault hooks:
// stop the heartbeat, corrupt the CRC of the next Status transfers. Its framing, CRC and float16
// code are written independently of the driver's.
#include <cstdint>

#include "strata/core/random.hpp"
#include "strata/core/ring_buffer.hpp"
#include "strata/core/time.hpp"
#include "strata/hal/soft/soft_can_bus.hpp"
#include "strata/sim/trajectory.hpp"

namespace strata::sim {

struct GimbalQuaternion {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};

struct GimbalEmulatorConfig {
  std::uint8_t node_id = 42;
  std::uint8_t gimbal_id = 0;
  double status_rate_hz = 50.0;
  core::Duration heartbeat_period = core::Duration::seconds(1);
  double time_constant_s = 0.15;   // first-order attitude lag
  double jitter_deg = 0.05;        // 1-sigma per axis on the reported attitude
  int covariance_entries = 3;      // 0, 1, 3 or 9 float16s in the Status tail
  GimbalQuaternion initial;        // level, looking forward (body frame)
  std::uint64_t seed = 1;
  const Trajectory* trajectory = nullptr;  // the vehicle carrying the gimbal; must outlive the emulator
};

class DroneCanGimbalEmulator final : public hal::soft::CanNodeEmulator {
 public:
  explicit DroneCanGimbalEmulator(const GimbalEmulatorConfig& config = {});

  void on_frame(const hal::CanFrame& frame, core::Timestamp now) override;
  void produce_frames(core::Timestamp now, hal::soft::CanFrameSink& bus) override;

  // Fault hooks.
  void set_heartbeat_enabled(bool enabled) { heartbeat_enabled_ = enabled; }
  void corrupt_next_status_crcs(std::uint32_t count) { corrupt_crcs_ = count; }

  // The true camera orientation in body at t (no jitter); exact for t after the 32nd-latest change
  // of target.
  GimbalQuaternion truth_at(core::Timestamp t) const;
  std::uint64_t status_sent() const { return status_sent_; }
  std::uint64_t heartbeats_sent() const { return heartbeats_sent_; }
  std::uint64_t commands_received() const { return commands_; }
  std::uint64_t command_errors() const { return command_errors_; }  // bad CRC, toggle or layout

 private:
  struct Segment {  // from `start` the attitude moves from `from` towards `target`, both in the
                   // body frame or, for a fixed-frame command, in NED
    core::Timestamp start;
    GimbalQuaternion from, target;
    bool fixed_frame = false;
  };
  GimbalQuaternion q_ned_body(core::Timestamp t) const;  // the vehicle's attitude (FRD in NED)
  void emit_status(core::Timestamp t, hal::soft::CanFrameSink& bus);
  void emit_heartbeat(core::Timestamp t, hal::soft::CanFrameSink& bus);
  void emit_transfer(std::uint16_t data_type_id, std::uint64_t signature, const std::uint8_t* payload,
                     std::size_t size, std::uint8_t& transfer_id, bool corrupt_crc, core::Timestamp t,
                     hal::soft::CanFrameSink& bus);
  void on_command(const std::uint8_t* payload, std::size_t size, core::Timestamp now);

  GimbalEmulatorConfig config_;
  core::Rng rng_;
  core::RingBuffer<Segment, 32> segments_;
  bool running_ = false;
  bool heartbeat_enabled_ = true;
  std::uint32_t corrupt_crcs_ = 0;
  core::Timestamp start_{}, next_status_{}, next_heartbeat_{};
  core::Duration status_period_{};
  std::uint8_t status_tid_ = 0, heartbeat_tid_ = 0;
  // Reassembly of the host's AngularCommand (10 bytes: two frames).
  std::uint8_t rx_[16]{};
  std::size_t rx_size_ = 0;
  bool rx_active_ = false;
  bool rx_toggle_ = false;
  std::uint8_t rx_tid_ = 0;
  std::uint8_t rx_source_ = 0;
  std::uint64_t status_sent_ = 0, heartbeats_sent_ = 0, commands_ = 0, command_errors_ = 0;
};

}  // namespace strata::sim
