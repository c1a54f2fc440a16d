#include "strata/apps/sd_notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace strata::apps {

SystemdNotifier::SystemdNotifier() {
  const char* path = std::getenv("NOTIFY_SOCKET");
  if (path != nullptr && (path[0] == '/' || path[0] == '@') && std::strlen(path) < sizeof address_) {
    std::strncpy(address_, path, sizeof address_ - 1);
    address_length_ = static_cast<unsigned>(std::strlen(path));
    if (address_[0] == '@') address_[0] = '\0';  // abstract socket
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  }
  const char* usec = std::getenv("WATCHDOG_USEC");
  if (usec != nullptr) {
    const long long v = std::strtoll(usec, nullptr, 10);
    if (v > 0) watchdog_ = core::Duration::microseconds(v);
  }
}

SystemdNotifier::~SystemdNotifier() {
  if (fd_ >= 0) ::close(fd_);
}

bool SystemdNotifier::send(const char* message) {
  if (fd_ < 0) return false;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, address_, address_length_);
  const auto length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address_length_);
  const ssize_t sent =
      ::sendto(fd_, message, std::strlen(message), MSG_DONTWAIT | MSG_NOSIGNAL, reinterpret_cast<sockaddr*>(&addr), length);
  if (sent < 0) {
    ++failures_;
    return false;
  }
  return true;
}

bool SystemdNotifier::status(const char* text) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, "STATUS=%s", text);
  return send(buffer);
}

}  // namespace strata::apps
