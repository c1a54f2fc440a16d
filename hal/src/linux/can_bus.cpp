#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "strata/hal/linux/can.hpp"
#include "strata/hal/linux/can_frame_codec.hpp"
#include "strata/hal/linux/errno_status.hpp"
#include "strata/hal/linux/kernel_time.hpp"
#include "strata/hal/linux/unique_fd.hpp"
#include "strata/hal/linux/wait_readable.hpp"

namespace strata::hal::linux_backend {

namespace {

core::Status can_errno_status(int sys_errno, const char* what) {
  if (sys_errno == ENOBUFS) return core::Status(core::ErrorCode::would_block, "can transmit queue full", sys_errno);
  if (sys_errno == ENETDOWN) return core::Status(core::ErrorCode::io_error, "can interface is down", sys_errno);
  return errno_status(sys_errno, what);
}

// Walks the control messages of a received frame for its SO_TIMESTAMPNS stamp.
bool find_receive_stamp(msghdr& message, timespec& stamp) {
  for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
      return true;
    }
  }
  return false;
}

class LinuxCanBus final : public CanBus {
 public:
  LinuxCanBus(UniqueFd fd, std::string interface) : fd_(std::move(fd)), interface_(std::move(interface)) {}

  std::string_view name() const override { return interface_; }

  core::Status send(const CanFrame& frame) override {
    can_frame out{};
    if (!encode_can_frame(frame, out)) {
      return core::Status(core::ErrorCode::invalid_argument, "can id too wide for its format or dlc above 8");
    }
    const ssize_t n = ::write(fd_.get(), &out, sizeof out);
    if (n < 0) return can_errno_status(errno, "can send failed");
    if (static_cast<std::size_t>(n) != sizeof out) return core::Status(core::ErrorCode::io_error, "can short write");
    return core::Status::success();
  }

  core::Result<bool> receive(CanFrame& out, core::Duration timeout) override {
    const core::Result<Readiness> ready = wait_readable(fd_.get(), timeout);
    if (!ready.ok()) return ready.error();
    if (ready.value() == Readiness::timed_out) return false;
    if (ready.value() == Readiness::hangup) return core::Status(core::ErrorCode::device_gone, "can interface gone");

    can_frame frame{};
    iovec payload{&frame, sizeof frame};
    alignas(cmsghdr) unsigned char control[CMSG_SPACE(sizeof(timespec))];
    msghdr message{};
    message.msg_iov = &payload;
    message.msg_iovlen = 1;
    message.msg_control = control;
    message.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_.get(), &message, MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) return false;
      return can_errno_status(errno, "can receive failed");
    }
    if (static_cast<std::size_t>(n) != sizeof frame) return core::Status(core::ErrorCode::corrupt_data, "can frame of unexpected size");

    timespec stamp{};
    out.time = find_receive_stamp(message, stamp) ? monotonic_from_realtime(stamp) : monotonic_now();
    decode_can_frame(frame, out);
    return true;
  }

  core::Status set_filters(std::span<const CanFilter> filters) override {
    if (filters.size() > CAN_RAW_FILTER_MAX) {
      return core::Status(core::ErrorCode::capacity_exceeded, "can filter count above CAN_RAW_FILTER_MAX");
    }
    // On the stack (4 KiB at most), so a filter change allocates nothing either.
    can_filter kernel_filters[CAN_RAW_FILTER_MAX];
    std::size_t count = 0;
    for (const CanFilter& f : filters) kernel_filters[count++] = encode_can_filter(f);
    // An empty kernel filter list would receive nothing; the interface says empty passes everything.
    if (count == 0) kernel_filters[count++] = can_filter{0, 0};
    const auto bytes = static_cast<socklen_t>(count * sizeof(can_filter));
    if (::setsockopt(fd_.get(), SOL_CAN_RAW, CAN_RAW_FILTER, kernel_filters, bytes) < 0) {
      return can_errno_status(errno, "can filter setup failed");
    }
    return core::Status::success();
  }

 private:
  UniqueFd fd_;
  std::string interface_;
};

}  // namespace

core::InitResult<std::unique_ptr<CanBus>> open_can(const CanConfig& config) {
  const std::string subject = "can " + config.interface;
  if (config.interface.empty() || config.interface.size() >= IFNAMSIZ) {
    return core::InitError{core::ErrorCode::config_error,
                           subject + ": interface name must be 1.." + std::to_string(IFNAMSIZ - 1) + " characters"};
  }
  // Looked up first so that a typo is reported as such even where the kernel has no CAN support.
  const unsigned index = ::if_nametoindex(config.interface.c_str());
  if (index == 0) return core::os_error(subject, "find network interface", errno, core::ErrorCode::not_found);

  UniqueFd fd(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
  if (!fd.valid()) return core::os_error(subject, "open CAN_RAW socket", errno);

  const int enable = 1;
  if (::setsockopt(fd.get(), SOL_SOCKET, SO_TIMESTAMPNS, &enable, sizeof enable) < 0) {
    return core::os_error(subject, "enable receive timestamps", errno);
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(index);
  // A non-CAN interface (eth0, lo) fails here with ENODEV.
  if (::bind(fd.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) < 0) {
    return core::os_error(subject, "bind", errno);
  }
  return std::unique_ptr<CanBus>(std::make_unique<LinuxCanBus>(std::move(fd), config.interface));
}

}  // namespace strata::hal::linux_backend
