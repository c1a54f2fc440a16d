#include "strata/drivers/gimbal/gimbal_driver.hpp"

#include <array>
#include <cmath>

namespace strata::drivers::gimbal {

namespace {
constexpr double kPi = 3.14159265358979323846;
// Message frames (service bit clear) of one data type from any node.
constexpr std::uint32_t kTypeMask = (0xFFFFu << 8) | 0x80u;
hal::CanFilter type_filter(std::uint16_t data_type_id) {
  return hal::CanFilter{static_cast<std::uint32_t>(data_type_id) << 8, kTypeMask, true};
}
}  // namespace

GimbalDriver::GimbalDriver(std::string name, hal::CanBus& bus, const core::Clock& clock, const GimbalDriverConfig& config)
    : name_(std::move(name)), bus_(bus), clock_(clock), config_(config) {
  const Quaternion q = from_yaw_pitch(config_.target_yaw_deg * kPi / 180.0, config_.target_pitch_deg * kPi / 180.0);
  command_.gimbal_id = config_.gimbal_id;
  command_.mode = GimbalMode::orientation_fixed_frame;
  command_.quaternion = {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z), static_cast<float>(q.w)};
  if (config_.command_rate_hz > 0) command_period_ = core::Duration::from_seconds(1.0 / config_.command_rate_hz);
}

core::InitStatus GimbalDriver::start() {
  const auto bad_node = [](std::uint8_t id) { return id == 0 || id > 127; };
  if (bad_node(config_.local_node_id) || bad_node(config_.gimbal_node_id)) {
    return core::InitError{core::ErrorCode::config_error,
                           "gimbal " + name_ + ": node ids must be 1..127 (local " + std::to_string(config_.local_node_id) +
                               ", gimbal " + std::to_string(config_.gimbal_node_id) + ")"};
  }
  const std::array<hal::CanFilter, 2> filters{type_filter(kStatusDataTypeId), type_filter(kNodeStatusDataTypeId)};
  const core::Status s = bus_.set_filters(filters);
  if (!s.ok()) {
    return core::InitError{s.code(), "gimbal " + name_ + " on " + std::string(bus_.name()) +
                                         ": set CAN filters failed: " + s.what()};
  }
  start_time_ = clock_.now();
  next_heartbeat_ = start_time_;
  next_command_ = start_time_;
  started_ = true;
  return core::Ok{};
}

void GimbalDriver::step(core::Timestamp now) {
  if (!started_) return;
  hal::CanFrame frame;
  for (int i = 0; i < kMaxFramesPerStep; ++i) {
    const core::Result<bool> got = bus_.receive(frame, core::Duration{});
    if (!got.ok()) {
      ++rx_errors_;
      break;
    }
    if (!got.value()) break;
    handle_frame(frame);
  }
  reassembler_.expire(now);

  if (now >= next_heartbeat_) {
    send_heartbeat(now);
    next_heartbeat_ += config_.heartbeat_period;
    if (next_heartbeat_ <= now) next_heartbeat_ = now + config_.heartbeat_period;  // after a long gap: no burst
  }
  if (command_period_.ns > 0 && now >= next_command_) {
    send_command();
    next_command_ += command_period_;
    if (next_command_ <= now) next_command_ = now + command_period_;
  }
  if (link_ == GimbalLink::online && now - last_gimbal_heartbeat_ > config_.offline_after) {
    link_ = GimbalLink::offline;
    ++offline_events_;
  }
  store_counters();
}

void GimbalDriver::handle_frame(const hal::CanFrame& frame) {
  const std::optional<MessageId> id = frame.extended ? decode_message_id(frame.id) : std::nullopt;
  if (!id) {
    ++unknown_;
    return;
  }
  std::uint64_t signature = 0;
  if (id->data_type_id == kStatusDataTypeId) {
    signature = kStatusSignature;
  } else if (id->data_type_id == kNodeStatusDataTypeId) {
    signature = kNodeStatusSignature;
  } else {
    ++unknown_;
    return;
  }
  Transfer transfer;
  if (reassembler_.accept(frame, signature, transfer) != RxOutcome::complete) return;  // counted there
  if (transfer.id.source_node != config_.gimbal_node_id) {
    ++other_nodes_;
    return;
  }
  if (transfer.id.data_type_id == kStatusDataTypeId) {
    handle_status(transfer);
  } else {
    handle_node_status(transfer);
  }
}

void GimbalDriver::handle_status(const Transfer& t) {
  const core::Result<GimbalStatus> status = decode_status(t.payload.span());
  if (!status.ok()) {
    ++malformed_;
    return;
  }
  const GimbalStatus& s = status.value();
  if (s.gimbal_id != config_.gimbal_id) {
    ++other_nodes_;
    return;
  }
  const QuaternionXyzw& w = s.camera_orientation_in_body;
  const Quaternion q{static_cast<double>(w.x), static_cast<double>(w.y), static_cast<double>(w.z), static_cast<double>(w.w)};
  const double n = norm(q);
  // float16 keeps about three digits: a unit quaternion's norm is within 1e-2; anything else is bad data.
  if (!std::isfinite(n) || std::fabs(n - 1.0) > 0.02) {
    ++malformed_;
    return;
  }
  if (!samples_.empty() && t.time <= samples_.newest().time) {
    ++out_of_order_;
    return;
  }
  samples_.push(AttitudeSample{t.time, normalized(q), s.mode});
  ++status_;
}

void GimbalDriver::handle_node_status(const Transfer& t) {
  const core::Result<NodeStatus> ns = decode_node_status(t.payload.span());
  if (!ns.ok()) {
    ++malformed_;
    return;
  }
  ++heartbeats_rx_;
  last_gimbal_heartbeat_ = t.time;
  gimbal_health_ = ns.value().health;
  gimbal_uptime_ = ns.value().uptime_sec;
  link_ = GimbalLink::online;
}

void GimbalDriver::send_transfer(std::uint16_t data_type_id, std::uint8_t priority, std::uint8_t& transfer_id,
                                 std::uint64_t signature, std::span<const std::uint8_t> payload) {
  std::array<hal::CanFrame, 2> frames;
  const MessageId id{priority, data_type_id, config_.local_node_id};
  const std::size_t n = encode_transfer(id, transfer_id, signature, payload, frames);
  transfer_id = static_cast<std::uint8_t>((transfer_id + 1) & 0x1F);
  for (std::size_t i = 0; i < n; ++i) {
    if (!bus_.send(frames[i]).ok()) {
      ++send_errors_;
      return;
    }
  }
}

void GimbalDriver::send_heartbeat(core::Timestamp now) {
  NodeStatus ns;
  ns.uptime_sec = static_cast<std::uint32_t>((now - start_time_).ns / core::Duration::seconds(1).ns);
  ns.health = NodeHealth::ok;
  ns.mode = static_cast<std::uint8_t>(NodeMode::operational);
  std::array<std::uint8_t, kNodeStatusBytes> payload;
  encode_node_status(ns, payload);
  send_transfer(kNodeStatusDataTypeId, kPriorityLow, heartbeat_tid_, kNodeStatusSignature, payload);
  ++heartbeats_tx_;
}

void GimbalDriver::send_command() {
  std::array<std::uint8_t, kAngularCommandBytes> payload;
  encode_angular_command(command_, payload);
  send_transfer(kAngularCommandDataTypeId, kPriorityMedium, command_tid_, kAngularCommandSignature, payload);
  ++commands_;
}

core::Result<Quaternion> GimbalDriver::attitude_at(core::Timestamp t) const {
  if (samples_.empty() || t < samples_.oldest().time || t > samples_.newest().time) {
    return core::Status{core::ErrorCode::out_of_range, "gimbal attitude: time outside the buffered samples"};
  }
  // Binary search for the last sample at or before t.
  std::size_t lo = 0, hi = samples_.size() - 1;
  while (lo < hi) {
    const std::size_t mid = (lo + hi + 1) / 2;
    if (samples_[mid].time <= t) lo = mid; else hi = mid - 1;
  }
  const AttitudeSample& a = samples_[lo];
  if (a.time == t || lo + 1 == samples_.size()) return a.q_body_camera;
  const AttitudeSample& b = samples_[lo + 1];
  if (b.time - a.time > config_.max_sample_gap) {
    return core::Status{core::ErrorCode::not_found, "gimbal attitude: Status messages missing around that time"};
  }
  const double u = static_cast<double>((t - a.time).ns) / static_cast<double>((b.time - a.time).ns);
  return slerp(a.q_body_camera, b.q_body_camera, u);
}

void GimbalDriver::store_counters() {
  const ReassemblerCounters& r = reassembler_.counters();
  const auto put = [](std::atomic<std::uint64_t>& a, std::uint64_t v) { a.store(v, std::memory_order_relaxed); };
  put(a_status_, status_);
  put(a_hb_rx_, heartbeats_rx_);
  put(a_commands_, commands_);
  put(a_hb_tx_, heartbeats_tx_);
  put(a_send_errors_, send_errors_);
  put(a_rx_errors_, rx_errors_);
  put(a_crc_, r.crc_errors);
  put(a_toggle_, r.toggle_errors);
  put(a_tid_errors_, r.transfer_id_errors);
  put(a_tid_gaps_, r.transfer_id_gaps);
  put(a_missed_, r.missed_start);
  put(a_timeouts_, r.timeouts);
  put(a_unknown_, unknown_ + r.not_message);
  put(a_malformed_, malformed_ + r.malformed + r.too_long);
  put(a_other_, other_nodes_);
  put(a_offline_, offline_events_);
  put(a_out_of_order_, out_of_order_);
  a_uptime_.store(gimbal_uptime_, std::memory_order_relaxed);
  a_health_.store(static_cast<std::uint8_t>(gimbal_health_), std::memory_order_relaxed);
  a_link_.store(static_cast<std::uint8_t>(link_), std::memory_order_release);
}

GimbalStats GimbalDriver::stats() const {
  GimbalStats s;
  s.link = static_cast<GimbalLink>(a_link_.load(std::memory_order_acquire));
  const auto get = [](const std::atomic<std::uint64_t>& a) { return a.load(std::memory_order_relaxed); };
  s.status_messages = get(a_status_);
  s.heartbeats_received = get(a_hb_rx_);
  s.commands_sent = get(a_commands_);
  s.heartbeats_sent = get(a_hb_tx_);
  s.send_errors = get(a_send_errors_);
  s.receive_errors = get(a_rx_errors_);
  s.crc_errors = get(a_crc_);
  s.toggle_errors = get(a_toggle_);
  s.transfer_id_errors = get(a_tid_errors_);
  s.transfer_id_gaps = get(a_tid_gaps_);
  s.missed_starts = get(a_missed_);
  s.timeouts = get(a_timeouts_);
  s.unknown_types = get(a_unknown_);
  s.malformed = get(a_malformed_);
  s.other_nodes = get(a_other_);
  s.offline_events = get(a_offline_);
  s.samples_out_of_order = get(a_out_of_order_);
  s.gimbal_uptime_sec = a_uptime_.load(std::memory_order_relaxed);
  s.gimbal_health = static_cast<NodeHealth>(a_health_.load(std::memory_order_relaxed));
  return s;
}

}  // namespace strata::drivers::gimbal
