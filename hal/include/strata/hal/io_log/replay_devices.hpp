#pragma once
// The replay backend: device interfaces that answer the drivers from a log of their HAL boundary
// (io_event.hpp) under simulated time, so the real drivers run again on a recorded flight.
//  - Data the device delivered (serial bytes, reports, IN payloads, CAN frames, edges, camera frames)
//    is handed over once the clock reaches its logged time.
//  - Transactions are answered in logged order; a call that differs from the logged one (another
//    call, address or request bytes) is a divergence: counted, and answered with an io_error.
//  - When the log has no more answers the device reports device_gone ("the log has ended").
// Everything runs on the replay's single thread; nothing allocates after init().
#include <string>

#include "strata/core/clock.hpp"
#include "strata/hal/bus_device.hpp"
#include "strata/hal/can_bus.hpp"
#include "strata/hal/gpio_line.hpp"
#include "strata/hal/hid_device.hpp"
#include "strata/hal/io_log/io_queue.hpp"
#include "strata/hal/serial_port.hpp"
#include "strata/hal/usb_device.hpp"
#include "strata/hal/video_source.hpp"

namespace strata::hal::io_log {

// The source of logged events (the log reader, log_feed.hpp): it routes each event to its
// interface's ReplayChannel.
class IoFeed {
 public:
  virtual ~IoFeed() = default;
  // Delivers every logged event with time <= t.
  virtual void fill_until(core::Timestamp t) = 0;
  // Delivers the next logged event if its time is at most `limit`; false when it is later or the
  // log has ended.
  virtual bool fill_next(core::Timestamp limit) = 0;
};

struct ReplayCounters {
  std::uint64_t data_events = 0;    // data handed to the driver
  std::uint64_t transactions = 0;   // calls answered from the log
  std::uint64_t divergences = 0;    // calls that differ from the logged ones
  std::uint64_t log_exhausted = 0;  // calls made after the log's last answer
};

// One logged interface: its two queues (data by time, transactions in order) and counters.
class ReplayChannel {
 public:
  ReplayChannel(std::string name, const core::Clock& clock, IoFeed& feed) : name_(std::move(name)), clock_(clock), feed_(feed) {}
  core::InitStatus init(std::size_t data_bytes, std::size_t transaction_bytes);
  // The feed's side.
  bool deliver(const IoEvent& event) { return (is_data(event) ? data_ : transactions_).push(event); }

  // The devices' side. The next data event that is due by now, or null.
  const IoEvent* due_data();
  void pop_data() {
    data_.pop();
    ++counters_.data_events;
  }
  // The logged answer to the call the driver is making, or null (a divergence or the end of the log,
  // counted; *failure says which).
  const IoEvent* answer(IoCall call, std::uint32_t tag, std::span<const std::uint8_t> request,
                        std::span<const std::uint8_t> data_stage, core::Status* failure);
  void pop_answer() { transactions_.pop(); }

  const std::string& name() const { return name_; }
  const core::Clock& clock() const { return clock_; }
  const ReplayCounters& counters() const { return counters_; }
  std::uint64_t overflows() const { return data_.overflows() + transactions_.overflows(); }

 private:
  std::string name_;
  const core::Clock& clock_;
  IoFeed& feed_;
  IoQueue data_, transactions_;
  ReplayCounters counters_;
};

class ReplaySerialPort final : public SerialPort {
 public:
  explicit ReplaySerialPort(ReplayChannel& channel) : ch_(channel) {}
  std::string_view name() const override { return ch_.name(); }
  core::Result<std::size_t> read(std::span<std::uint8_t> buf, core::Duration timeout) override;
  core::Result<std::size_t> write(std::span<const std::uint8_t> bytes) override;
  core::Status set_baud(std::uint32_t baud) override;
  core::Status set_dtr(bool asserted) override;
  core::Status set_rts(bool asserted) override;
  core::Status flush_input() override;

 private:
  ReplayChannel& ch_;
  std::size_t consumed_ = 0;  // bytes of the front read already handed over
};

class ReplayBusDevice final : public BusDevice {
 public:
  ReplayBusDevice(ReplayChannel& channel, std::uint8_t read_flag) : ch_(channel), read_flag_(read_flag) {}
  std::string_view name() const override { return ch_.name(); }
  core::Status transfer(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv) override;

 protected:
  std::uint8_t read_flag() const override { return read_flag_; }

 private:
  ReplayChannel& ch_;
  std::uint8_t read_flag_;
};

class ReplayGpioLine final : public GpioLine {
 public:
  explicit ReplayGpioLine(ReplayChannel& channel) : ch_(channel) {}
  std::string_view name() const override { return ch_.name(); }
  core::Result<bool> wait_edge(GpioEdge& out, core::Duration timeout) override;
  core::Result<bool> read_level() override;

 private:
  ReplayChannel& ch_;
};

class ReplayHidDevice final : public HidDevice {
 public:
  explicit ReplayHidDevice(ReplayChannel& channel) : ch_(channel) {}
  std::string_view name() const override { return ch_.name(); }
  core::Result<std::size_t> read_input_report(std::span<std::uint8_t> buf, core::Duration timeout) override;
  core::Status set_feature_report(std::span<const std::uint8_t> report) override;
  core::Result<std::size_t> get_feature_report(std::span<std::uint8_t> buf) override;
  bool connected() const override { return true; }

 private:
  ReplayChannel& ch_;
};

class ReplayUsbDevice final : public UsbDevice {
 public:
  explicit ReplayUsbDevice(ReplayChannel& channel) : ch_(channel) {}
  std::string_view name() const override { return ch_.name(); }
  core::Result<std::size_t> control_transfer(const UsbSetup& setup, std::span<std::uint8_t> data,
                                             core::Duration timeout) override;
  core::Result<std::size_t> bulk_transfer(std::uint8_t endpoint, std::span<std::uint8_t> data,
                                          core::Duration timeout) override;
  core::Result<std::size_t> interrupt_transfer(std::uint8_t endpoint, std::span<std::uint8_t> data,
                                               core::Duration timeout) override;
  core::Status clear_halt(std::uint8_t endpoint) override;
  core::Status claim_interface(int interface_number) override;
  core::Status release_interface(int interface_number) override;
  bool connected() const override { return true; }
  core::InitStatus reconnect() override;

 private:
  core::Result<std::size_t> endpoint_transfer(IoCall call, std::uint8_t endpoint, std::span<std::uint8_t> data);
  ReplayChannel& ch_;
};

class ReplayCanBus final : public CanBus {
 public:
  explicit ReplayCanBus(ReplayChannel& channel) : ch_(channel) {}
  std::string_view name() const override { return ch_.name(); }
  core::Status send(const CanFrame& frame) override;
  core::Result<bool> receive(CanFrame& out, core::Duration timeout) override;
  core::Status set_filters(std::span<const CanFilter> filters) override;

 private:
  ReplayChannel& ch_;
};

// The negotiated format is the configured one (the log's frames carry theirs and are checked).
class ReplayVideoSource final : public VideoSource {
 public:
  ReplayVideoSource(ReplayChannel& channel, const VideoFormat& format) : ch_(channel), format_(format) {}
  std::string_view name() const override { return ch_.name(); }
  const VideoFormat& format() const override { return format_; }
  core::Result<bool> grab(VideoFrame& out, core::BufferPool& pool, core::Duration timeout) override;
  std::uint64_t dropped_frames() const override { return dropped_; }

 private:
  ReplayChannel& ch_;
  VideoFormat format_;
  std::uint64_t dropped_ = 0;
};

}  // namespace strata::hal::io_log
