#pragma once
// The systemd notification protocol (sd_notify(3)): datagrams such as "READY=1" or "WATCHDOG=1" sent
// to the socket named by $NOTIFY_SOCKET. Written here rather than linking libsystemd because the
// watchdog is fed from the real-time health task: this sender opens its socket at start-up and then
// only calls sendto(MSG_DONTWAIT) on a preformatted buffer — no allocation, no blocking.
#include <cstdint>

#include "strata/core/time.hpp"

namespace strata::apps {

class SystemdNotifier {
 public:
  SystemdNotifier();  // reads $NOTIFY_SOCKET and $WATCHDOG_USEC; inactive when not run by systemd
  ~SystemdNotifier();
  SystemdNotifier(const SystemdNotifier&) = delete;
  SystemdNotifier& operator=(const SystemdNotifier&) = delete;

  bool active() const { return fd_ >= 0; }
  // The watchdog interval systemd expects (zero when no watchdog is configured).
  core::Duration watchdog_interval() const { return watchdog_; }

  bool ready() { return send("READY=1"); }
  bool stopping() { return send("STOPPING=1"); }
  bool watchdog() { return send("WATCHDOG=1"); }
  // "STATUS=<text>" (truncated to fit a fixed buffer).
  bool status(const char* text);
  std::uint64_t send_failures() const { return failures_; }

 private:
  bool send(const char* message);

  int fd_ = -1;
  core::Duration watchdog_{};
  char address_[108] = {};  // sockaddr_un path; '\0' first for the abstract namespace
  unsigned address_length_ = 0;
  std::uint64_t failures_ = 0;
};

}  // namespace strata::apps
