#pragma once
// Recording taps: each wraps a device interface, forwards every call to it unchanged and logs the call
// and its answer to an IoSink. The driver sees the same interface, so recording changes nothing it
// does. The wrapped device and the sink must outlive the tap. Run path: nothing here allocates.
#include <string>

#include "strata/core/clock.hpp"
#include "strata/hal/bus_device.hpp"
#include "strata/hal/can_bus.hpp"
#include "strata/hal/gpio_line.hpp"
#include "strata/hal/hid_device.hpp"
#include "strata/hal/io_log/io_event.hpp"
#include "strata/hal/serial_port.hpp"
#include "strata/hal/usb_device.hpp"
#include "strata/hal/video_source.hpp"

namespace strata::hal::io_log {

// The common part: the clock that stamps each call's return and the sink.
class Tap {
 protected:
  Tap(const core::Clock& clock, IoSink& sink) : clock_(clock), sink_(sink) {}
  void log(IoCall call, std::uint32_t tag, std::int32_t result, std::span<const std::uint8_t> request = {},
           std::span<const std::uint8_t> response = {}, core::Timestamp time = core::Timestamp{-1});
  template <typename T>
  static std::int32_t result_of(const core::Result<T>& r, std::int32_t value) {
    return r.ok() ? value : encode_error(r.error().code());
  }
  const core::Clock& clock_;
  IoSink& sink_;
};

class TapSerialPort : public SerialPort, private Tap {
 public:
  TapSerialPort(SerialPort& inner, const core::Clock& clock, IoSink& sink) : Tap(clock, sink), inner_(inner) {}
  std::string_view name() const override { return inner_.name(); }
  core::Result<std::size_t> read(std::span<std::uint8_t> buf, core::Duration timeout) override;
  core::Result<std::size_t> write(std::span<const std::uint8_t> bytes) override;
  core::Status set_baud(std::uint32_t baud) override;
  core::Status set_dtr(bool asserted) override;
  core::Status set_rts(bool asserted) override;
  core::Status flush_input() override;

 private:
  SerialPort& inner_;
};

// SPI or I2C: read_flag is the inner device's (0x80 SPI, 0 I2C), which the tap cannot ask it for.
class TapBusDevice : public BusDevice, private Tap {
 public:
  TapBusDevice(BusDevice& inner, std::uint8_t read_flag, const core::Clock& clock, IoSink& sink)
      : Tap(clock, sink), inner_(inner), read_flag_(read_flag) {}
  std::string_view name() const override { return inner_.name(); }
  core::Status transfer(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv) override;

 protected:
  std::uint8_t read_flag() const override { return read_flag_; }

 private:
  BusDevice& inner_;
  std::uint8_t read_flag_;
};

class TapGpioLine : public GpioLine, private Tap {
 public:
  TapGpioLine(GpioLine& inner, const core::Clock& clock, IoSink& sink) : Tap(clock, sink), inner_(inner) {}
  std::string_view name() const override { return inner_.name(); }
  core::Result<bool> wait_edge(GpioEdge& out, core::Duration timeout) override;
  core::Result<bool> read_level() override;

 private:
  GpioLine& inner_;
};

class TapHidDevice : public HidDevice, private Tap {
 public:
  TapHidDevice(HidDevice& inner, const core::Clock& clock, IoSink& sink) : Tap(clock, sink), inner_(inner) {}
  std::string_view name() const override { return inner_.name(); }
  core::Result<std::size_t> read_input_report(std::span<std::uint8_t> buf, core::Duration timeout) override;
  core::Status set_feature_report(std::span<const std::uint8_t> report) override;
  core::Result<std::size_t> get_feature_report(std::span<std::uint8_t> buf) override;
  bool connected() const override { return inner_.connected(); }

 private:
  HidDevice& inner_;
};

class TapUsbDevice : public UsbDevice, private Tap {
 public:
  TapUsbDevice(UsbDevice& inner, const core::Clock& clock, IoSink& sink) : Tap(clock, sink), inner_(inner) {}
  std::string_view name() const override { return inner_.name(); }
  core::Result<std::size_t> control_transfer(const UsbSetup& setup, std::span<std::uint8_t> data,
                                             core::Duration timeout) override;
  core::Result<std::size_t> bulk_transfer(std::uint8_t endpoint, std::span<std::uint8_t> data,
                                          core::Duration timeout) override;
  core::Result<std::size_t> interrupt_transfer(std::uint8_t endpoint, std::span<std::uint8_t> data,
                                               core::Duration timeout) override;
  core::Status clear_halt(std::uint8_t endpoint) override;
  core::Status claim_interface(int interface_number) override;
  core::Status release_interface(int interface_number) override;
  bool connected() const override { return inner_.connected(); }
  core::InitStatus reconnect() override;

 private:
  core::Result<std::size_t> endpoint_transfer(IoCall call, std::uint8_t endpoint, std::span<std::uint8_t> data,
                                              core::Result<std::size_t> r);
  UsbDevice& inner_;
};

class TapCanBus : public CanBus, private Tap {
 public:
  TapCanBus(CanBus& inner, const core::Clock& clock, IoSink& sink) : Tap(clock, sink), inner_(inner) {}
  std::string_view name() const override { return inner_.name(); }
  core::Status send(const CanFrame& frame) override;
  core::Result<bool> receive(CanFrame& out, core::Duration timeout) override;
  core::Status set_filters(std::span<const CanFilter> filters) override;

 private:
  CanBus& inner_;
};

class TapVideoSource : public VideoSource, private Tap {
 public:
  TapVideoSource(VideoSource& inner, const core::Clock& clock, IoSink& sink) : Tap(clock, sink), inner_(inner) {}
  std::string_view name() const override { return inner_.name(); }
  const VideoFormat& format() const override { return inner_.format(); }
  core::Result<bool> grab(VideoFrame& out, core::BufferPool& pool, core::Duration timeout) override;
  std::uint64_t dropped_frames() const override { return inner_.dropped_frames(); }

 private:
  VideoSource& inner_;
};

}  // namespace strata::hal::io_log
