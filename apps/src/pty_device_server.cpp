#include "strata/apps/pty_device_server.hpp"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <deque>
#include <vector>

#include "strata/core/clock.hpp"

namespace strata::apps {

namespace {

// Collects what the emulator sends, with send times, until the wall clock reaches them.
class TimedBytes final : public hal::soft::SerialTxSink {
 public:
  std::size_t send(std::span<const std::uint8_t> bytes, core::Timestamp send_time) override {
    for (const std::uint8_t b : bytes) pending_.push_back({send_time, b});
    return bytes.size();
  }
  // Writes everything due by `now` to fd; returns false on a write error other than EAGAIN.
  bool flush_due(int fd, core::Timestamp now) {
    std::vector<std::uint8_t> out;
    while (!pending_.empty() && pending_.front().time <= now) {
      out.push_back(pending_.front().value);
      pending_.pop_front();
    }
    std::size_t done = 0;
    while (done < out.size()) {
      const ssize_t n = ::write(fd, out.data() + done, out.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && errno == EAGAIN) break;  // nobody is reading: the bytes are lost, as on a real line
      if (n < 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }

 private:
  struct Byte {
    core::Timestamp time;
    std::uint8_t value;
  };
  std::deque<Byte> pending_;
};

}  // namespace

core::InitStatus serve_on_pty(hal::soft::SerialEmulator& device, const PtyServeOptions& options,
                              const std::atomic<bool>& stop) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
  if (master < 0) return core::os_error("pty", "posix_openpt", errno);
  if (::grantpt(master) != 0 || ::unlockpt(master) != 0) {
    const int e = errno;
    ::close(master);
    return core::os_error("pty", "grantpt/unlockpt", e);
  }
  const char* slave = ::ptsname(master);
  termios raw{};
  if (slave != nullptr) {
    // Raw mode on the slave side, so a client that does not configure the tty still sees binary bytes.
    const int s = ::open(slave, O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (s >= 0 && ::tcgetattr(s, &raw) == 0) {
      ::cfmakeraw(&raw);
      ::tcsetattr(s, TCSANOW, &raw);
    }
    if (s >= 0) ::close(s);
  }
  std::error_code ec;
  std::filesystem::remove(options.link_path, ec);
  std::filesystem::create_symlink(slave, options.link_path, ec);
  if (ec) {
    ::close(master);
    return core::InitError{core::ErrorCode::io_error,
                           "pty " + options.link_path.string() + ": cannot create the link: " + ec.message()};
  }

  const core::MonotonicClock clock;
  const core::Timestamp start = clock.now();
  if (options.motor_on) device.on_modem_lines(false, false, start);
  TimedBytes line;
  std::uint8_t buf[512];
  core::InitStatus result = core::Ok{};
  while (!stop.load(std::memory_order_relaxed)) {
    const core::Timestamp now = clock.now();
    if (options.duration_s > 0 && (now - start).to_seconds() >= options.duration_s) break;
    pollfd p{master, POLLIN, 0};
    ::poll(&p, 1, 2);  // 2 ms: fine enough for the emulator's timing, cheap on the CPU
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n > 0) device.on_host_bytes(std::span<const std::uint8_t>(buf, static_cast<std::size_t>(n)), clock.now());
    device.produce(clock.now(), line);
    if (!line.flush_due(master, clock.now())) {
      result = core::os_error("pty " + options.link_path.string(), "write", errno);
      break;
    }
  }
  std::filesystem::remove(options.link_path, ec);
  ::close(master);
  return result;
}

}  // namespace strata::apps
