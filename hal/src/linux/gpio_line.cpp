#include <gpiod.h>

#include <cerrno>
#include <string>
#include <utility>

#include "strata/hal/linux/errno_status.hpp"
#include "strata/hal/linux/gpio.hpp"
#include "strata/hal/linux/kernel_time.hpp"

namespace strata::hal::linux_backend {

namespace {

struct ChipCloser {
  void operator()(gpiod_chip* chip) const { gpiod_chip_close(chip); }
};
using ChipPtr = std::unique_ptr<gpiod_chip, ChipCloser>;

class LinuxGpioLine final : public GpioLine {
 public:
  // The line belongs to the chip; closing the chip releases the request too.
  LinuxGpioLine(ChipPtr chip, gpiod_line* line, std::string name)
      : chip_(std::move(chip)), line_(line), name_(std::move(name)) {}
  ~LinuxGpioLine() override { gpiod_line_release(line_); }
  LinuxGpioLine(const LinuxGpioLine&) = delete;
  LinuxGpioLine& operator=(const LinuxGpioLine&) = delete;

  std::string_view name() const override { return name_; }

  core::Result<bool> wait_edge(GpioEdge& out, core::Duration timeout) override {
    const core::Timestamp deadline = monotonic_now() + timeout;
    core::Duration remaining = timeout;
    for (;;) {
      const timespec wait = to_timespec(remaining);
      const int rc = gpiod_line_event_wait(line_, &wait);
      if (rc == 0) return false;
      if (rc > 0) break;
      if (errno != EINTR) return errno_status(errno, "gpio event wait failed");
      remaining = deadline - monotonic_now();
    }
    gpiod_line_event event{};
    if (gpiod_line_event_read(line_, &event) < 0) {
      if (errno == EAGAIN) return false;
      return errno_status(errno, "gpio event read failed");
    }
    out.rising = event.event_type == GPIOD_LINE_EVENT_RISING_EDGE;
    out.time = timestamp_from(event.ts);
    return true;
  }

  core::Result<bool> read_level() override {
    const int value = gpiod_line_get_value(line_);
    if (value < 0) return errno_status(errno, "gpio level read failed");
    return value != 0;
  }

 private:
  ChipPtr chip_;
  gpiod_line* line_;
  std::string name_;
};

int request_edges(gpiod_line* line, GpioEdgeKind edges, const char* consumer) {
  switch (edges) {
    case GpioEdgeKind::rising: return gpiod_line_request_rising_edge_events(line, consumer);
    case GpioEdgeKind::falling: return gpiod_line_request_falling_edge_events(line, consumer);
    case GpioEdgeKind::both: return gpiod_line_request_both_edges_events(line, consumer);
  }
  errno = EINVAL;
  return -1;
}

}  // namespace

core::InitResult<std::unique_ptr<GpioLine>> open_gpio_line(const GpioConfig& config) {
  const std::string name = config.chip_path + " line " + std::to_string(config.line_offset);
  const std::string subject = "gpio " + name;
  ChipPtr chip(gpiod_chip_open(config.chip_path.c_str()));
  if (!chip) {
    return core::os_error(subject, "open chip", errno, errno == ENOENT ? core::ErrorCode::not_found : core::ErrorCode::io_error);
  }
  gpiod_line* line = gpiod_chip_get_line(chip.get(), config.line_offset);
  if (line == nullptr) {
    const std::string action = "get line (chip has " + std::to_string(gpiod_chip_num_lines(chip.get())) + " lines)";
    return core::os_error(subject, action.c_str(), errno, core::ErrorCode::config_error);
  }
  if (request_edges(line, config.edges, config.consumer.c_str()) < 0) {
    // EBUSY: another consumer (a kernel driver or another process) holds the line.
    return core::os_error(subject, "request edge events", errno);
  }
  return std::unique_ptr<GpioLine>(std::make_unique<LinuxGpioLine>(std::move(chip), line, name));
}

}  // namespace strata::hal::linux_backend
