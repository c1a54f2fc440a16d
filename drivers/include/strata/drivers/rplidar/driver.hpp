#pragma once
// RPLIDAR A2 driver: a non-blocking state machine advanced by step(). Start-up follows §1.7 of the
// protocol notes (STOP, flush, GET_INFO, GET_HEALTH with RESET on error, GET_SAMPLERATE, motor on by
// deasserting DTR, SCAN or EXPRESS_SCAN); every wait is a deadline on the Clock, so it runs the same
// under rtos_sim's virtual time and on Linux. Completed revolutions go into a lock-free queue for one
// consumer; counters are atomics, safe to read from another thread.
#include <atomic>
#include <cstdint>
#include <string_view>

#include "strata/core/clock.hpp"
#include "strata/core/spsc_queue.hpp"
#include "strata/core/static_vector.hpp"
#include "strata/core/task.hpp"
#include "strata/drivers/rplidar/decoder.hpp"
#include "strata/drivers/rplidar/protocol.hpp"
#include "strata/drivers/rplidar/scan.hpp"
#include "strata/hal/serial_port.hpp"

namespace strata::drivers::rplidar {

enum class ScanMode : std::uint8_t { standard, express };

struct DriverConfig {
  std::string_view task_name = "rplidar";  // must outlive the driver
  ScanMode mode = ScanMode::standard;
  core::Duration stop_settle = core::Duration::milliseconds(10);     // STOP needs >= 2 ms
  core::Duration answer_timeout = core::Duration::milliseconds(500);
  core::Duration reset_settle = core::Duration::milliseconds(1000);  // the device reboots
  core::Duration spin_up_timeout = core::Duration::seconds(3);       // scan start to first sample
  core::Duration data_timeout = core::Duration::seconds(1);          // then, between valid samples
  core::Duration retry_backoff = core::Duration::seconds(5);         // after repeated health errors
  // Fixed latency from a record's last byte arriving to the read that returns it (USB adapter, tty).
  core::Duration transport_latency = core::Duration::microseconds(500);
  // The line's rate, for the time a record spends on the wire (back-dated too).
  std::uint32_t baud = 115200;
  int max_resets = 3;  // consecutive RESETs for health error before backing off
};

enum class DriverState : std::uint8_t {
  stopping, await_info, await_health, resetting, await_samplerate, await_stream, scanning, backoff, stopped
};
const char* to_string(DriverState state);

struct DriverCounters {
  std::uint64_t samples = 0;
  std::uint64_t revolutions = 0;
  std::uint64_t revolution_drops = 0;  // queue full
  std::uint64_t protocol_errors = 0;   // checksum, check-bit and angle errors, unexpected answers
  std::uint64_t checksum_errors = 0;
  std::uint64_t check_bit_errors = 0;
  std::uint64_t resyncs = 0;
  std::uint64_t discarded_bytes = 0;
  std::uint64_t restarts = 0;          // start-up sequences begun after the first
  std::uint64_t timeouts = 0;          // answers or data that did not come in time
  std::uint64_t health_warnings = 0;
  std::uint64_t resets = 0;            // RESET commands sent for health errors
  std::uint64_t io_errors = 0;
  DriverState state = DriverState::stopping;
};

class RplidarDriver final : public core::Task, private DecoderListener {
 public:
  static constexpr std::size_t kQueueCapacity = 4;
  using RevolutionQueue = core::SpscQueue<Revolution, kQueueCapacity>;

  RplidarDriver(hal::SerialPort& port, const core::Clock& clock, const DriverConfig& config = {});

  std::string_view name() const override { return config_.task_name; }
  void step(core::Timestamp now) override;
  // Stops the scan and the motor (DTR asserted). Call after the task has stopped running.
  void shutdown();

  RevolutionQueue& revolutions() { return queue_; }
  DriverCounters counters() const;
  // Valid once the state has passed await_info (read from the driver's thread, or after it stopped).
  const DeviceInfo& device_info() const { return info_; }
  const Health& health() const { return health_; }
  const SampleRate& sample_rate() const { return rate_; }

 private:
  void on_answer(const Descriptor& descriptor, std::span<const std::uint8_t> payload) override;
  void on_stream(const Descriptor& descriptor) override;
  void on_sample(const Sample& sample) override;

  void begin_startup(core::Timestamp now);
  void send(std::span<const std::uint8_t> bytes);
  void request(Command cmd, DriverState next, core::Timestamp now);
  void start_scan(core::Timestamp now);
  void read_and_decode(core::Timestamp now);
  void timestamp_pending(core::Timestamp arrival);
  void publish_counters();
  void set_state(DriverState s) { state_ = s; }

  hal::SerialPort& port_;
  const core::Clock& clock_;
  DriverConfig config_;
  Decoder decoder_;
  DriverState state_ = DriverState::stopping;
  bool started_ = false;
  core::Timestamp deadline_{};
  core::Timestamp last_data_{};
  bool got_data_ = false;
  int resets_in_row_ = 0;
  DeviceInfo info_{};
  Health health_{};
  SampleRate rate_{};
  core::Duration per_sample_{};
  core::Duration decode_latency_{};
  core::StaticVector<Sample, 512> pending_;
  RevolutionBuilder builder_;
  RevolutionQueue queue_;
  std::uint64_t unexpected_answers_ = 0;
  std::uint64_t samples_ = 0;
  std::uint64_t revolutions_ = 0;
  std::uint64_t restarts_ = 0;
  std::uint64_t timeouts_ = 0;
  std::uint64_t health_warnings_ = 0;
  std::uint64_t resets_ = 0;
  std::uint64_t io_errors_ = 0;

  // The snapshot other threads read; written once per step.
  struct Shared {
    std::atomic<std::uint64_t> samples{0}, revolutions{0}, protocol_errors{0}, checksum_errors{0},
        check_bit_errors{0}, resyncs{0}, discarded_bytes{0}, restarts{0}, timeouts{0}, health_warnings{0},
        resets{0}, io_errors{0};
    std::atomic<std::uint8_t> state{0};
  };
  Shared shared_;
};

}  // namespace strata::drivers::rplidar
