#include <hidapi/hidapi.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>

#include "strata/hal/linux/hid.hpp"

namespace strata::hal::linux_backend {

namespace {

constexpr std::int64_t kNsPerMillisecond = 1000000;
constexpr std::size_t kNodePathBytes = 32;  // "/dev/bus/usb/255/255" fits with room to spare

// hidapi-libusb reads a 0 ms timeout as "do not wait", a negative one as "forever": never pass < 0.
int timeout_ms(core::Duration timeout) {
  if (timeout.ns <= 0) return 0;
  const std::int64_t ms = (timeout.ns + kNsPerMillisecond - 1) / kNsPerMillisecond;
  return ms > INT_MAX ? INT_MAX : static_cast<int>(ms);
}

std::string hid_id(const HidConfig& config) {
  char text[16];
  std::snprintf(text, sizeof text, "%04x:%04x", config.vendor_id, config.product_id);
  std::string id = text;
  if (config.interface_number >= 0) id += " interface " + std::to_string(config.interface_number);
  return id;
}

struct EnumerationFreer {
  void operator()(hid_device_info* list) const { hid_free_enumeration(list); }
};

class HidapiDevice final : public HidDevice {
 public:
  HidapiDevice(hid_device* device, std::string name, const std::string& hid_path)
      : device_(device), name_(std::move(name)) {
    // hidapi-libusb paths are "%04x:%04x:%02x" = bus:address:interface (hex).
    unsigned bus = 0, address = 0, interface = 0;
    if (std::sscanf(hid_path.c_str(), "%x:%x:%x", &bus, &address, &interface) == 3) {
      std::snprintf(node_path_, sizeof node_path_, "/dev/bus/usb/%03u/%03u", bus, address);
    }
  }
  ~HidapiDevice() override { hid_close(device_); }
  HidapiDevice(const HidapiDevice&) = delete;
  HidapiDevice& operator=(const HidapiDevice&) = delete;

  std::string_view name() const override { return name_; }

  core::Result<std::size_t> read_input_report(std::span<std::uint8_t> buf, core::Duration timeout) override {
    if (!connected()) return gone();
    if (buf.empty()) return core::Status(core::ErrorCode::invalid_argument, "hid read into an empty buffer");
    const int n = hid_read_timeout(device_, buf.data(), buf.size(), timeout_ms(timeout));
    if (n >= 0) return static_cast<std::size_t>(n);
    return failure("hid input report read failed", /*unknown_means_gone=*/true);
  }

  core::Status set_feature_report(std::span<const std::uint8_t> report) override {
    if (!connected()) return gone();
    if (report.empty()) return core::Status(core::ErrorCode::invalid_argument, "hid feature report without a report id");
    if (hid_send_feature_report(device_, report.data(), report.size()) < 0) {
      return failure("hid feature report write failed", /*unknown_means_gone=*/false);
    }
    return core::Status::success();
  }

  core::Result<std::size_t> get_feature_report(std::span<std::uint8_t> buf) override {
    if (!connected()) return gone();
    if (buf.empty()) return core::Status(core::ErrorCode::invalid_argument, "hid feature report without a report id");
    const int n = hid_get_feature_report(device_, buf.data(), buf.size());
    if (n >= 0) return static_cast<std::size_t>(n);
    return failure("hid feature report read failed", /*unknown_means_gone=*/false);
  }

  bool connected() const override { return connected_.load(std::memory_order_acquire); }

 private:
  static core::Status gone() { return core::Status(core::ErrorCode::device_gone, "hid device disconnected"); }

  // Classifies a hidapi failure: the usbfs node vanishing means unplugged. access() neither
  // allocates nor blocks.
  core::Status failure(const char* what, bool unknown_means_gone) {
    bool vanished = unknown_means_gone;
    if (node_path_[0] != '\0') vanished = ::access(node_path_, F_OK) != 0 && errno == ENOENT;
    if (!vanished) return core::Status(core::ErrorCode::io_error, what);
    connected_.store(false, std::memory_order_release);
    return gone();
  }

  hid_device* device_;
  std::string name_;
  char node_path_[kNodePathBytes] = {};  // empty when hidapi's path has another shape
  std::atomic<bool> connected_{true};
};

}  // namespace

core::InitResult<std::unique_ptr<HidDevice>> open_hid(const HidConfig& config) {
  const std::string name = hid_id(config);
  const std::string subject = "hid " + name;
  // hid_init/hid_enumerate/hid_open_path share hidapi's global state.
  static std::mutex open_mutex;
  const std::lock_guard<std::mutex> lock(open_mutex);

  if (hid_init() != 0) {
    // hidapi-libusb gives no reason; the usual one on containers and minimal images is a missing usbfs.
    const char* reason = ::access("/dev/bus/usb", F_OK) != 0 ? "no USB bus (/dev/bus/usb is missing)"
                                                              : "libusb could not start";
    return core::InitError{core::ErrorCode::io_error, subject + ": hidapi init failed: " + reason};
  }
  const std::unique_ptr<hid_device_info, EnumerationFreer> list(hid_enumerate(config.vendor_id, config.product_id));
  const hid_device_info* match = nullptr;
  for (const hid_device_info* d = list.get(); d != nullptr; d = d->next) {
    if (config.interface_number < 0 || d->interface_number == config.interface_number) {
      match = d;
      break;
    }
  }
  if (match == nullptr) {
    const std::string detail = list ? " (device present, but not that interface)" : "";
    return core::InitError{core::ErrorCode::not_found, subject + ": no such device connected" + detail};
  }
  const std::string path = match->path;
  errno = 0;  // hidapi does not report why; the errno libusb left behind usually does (EACCES)
  hid_device* device = hid_open_path(path.c_str());
  if (device == nullptr) {
    const std::string action = "open " + path;
    if (errno != 0) return core::os_error(subject, action.c_str(), errno);
    return core::InitError{core::ErrorCode::io_error, subject + ": " + action + " failed"};
  }
  return std::unique_ptr<HidDevice>(std::make_unique<HidapiDevice>(device, name, path));
}

}  // namespace strata::hal::linux_backend
