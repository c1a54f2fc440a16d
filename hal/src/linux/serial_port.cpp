#include <fcntl.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <utility>

#include "strata/hal/linux/errno_status.hpp"
#include "strata/hal/linux/serial.hpp"
#include "strata/hal/linux/termios2_baud.hpp"
#include "strata/hal/linux/unique_fd.hpp"
#include "strata/hal/linux/wait_readable.hpp"

namespace strata::hal::linux_backend {

namespace {

// On a tty, EIO after open means the line was hung up (USB adapter gone, pty master closed).
core::Status serial_errno_status(int sys_errno, const char* what) {
  if (sys_errno == EIO) return core::Status(core::ErrorCode::device_gone, what, sys_errno);
  return errno_status(sys_errno, what);
}

class LinuxSerialPort final : public SerialPort {
 public:
  LinuxSerialPort(UniqueFd fd, std::string path) : fd_(std::move(fd)), path_(std::move(path)) {}

  std::string_view name() const override { return path_; }

  core::Result<std::size_t> read(std::span<std::uint8_t> buf, core::Duration timeout) override {
    if (buf.empty()) return std::size_t{0};
    // Even a zero timeout polls once: a raw tty with VMIN = VTIME = 0 returns 0 both when it is empty
    // and after a hangup, and only poll() tells the two apart.
    const core::Result<Readiness> ready = wait_readable(fd_.get(), timeout);
    if (!ready.ok()) return ready.error();
    if (ready.value() == Readiness::timed_out) return std::size_t{0};
    const ssize_t n = ::read(fd_.get(), buf.data(), buf.size());
    if (n > 0) return static_cast<std::size_t>(n);
    // poll() said readable, so end of file here is a hung-up line.
    if (n == 0) return core::Status(core::ErrorCode::device_gone, "serial port hung up");
    if (errno == EAGAIN || errno == EINTR) return std::size_t{0};
    return serial_errno_status(errno, "serial read failed");
  }

  core::Result<std::size_t> write(std::span<const std::uint8_t> bytes) override {
    if (bytes.empty()) return std::size_t{0};
    const ssize_t n = ::write(fd_.get(), bytes.data(), bytes.size());
    if (n >= 0) return static_cast<std::size_t>(n);
    if (errno == EAGAIN || errno == EINTR) return std::size_t{0};  // queue full: nothing accepted
    return serial_errno_status(errno, "serial write failed");
  }

  core::Status set_baud(std::uint32_t baud) override {
    if (baud == 0) return core::Status(core::ErrorCode::invalid_argument, "serial baud rate must be positive");
    const int err = set_tty_baud(fd_.get(), baud);
    if (err != 0) return serial_errno_status(err, "serial baud rate change failed");
    return core::Status::success();
  }

  core::Status set_dtr(bool asserted) override { return set_modem_line(TIOCM_DTR, asserted); }
  core::Status set_rts(bool asserted) override { return set_modem_line(TIOCM_RTS, asserted); }

  core::Status flush_input() override {
    if (::tcflush(fd_.get(), TCIFLUSH) < 0) return serial_errno_status(errno, "serial input flush failed");
    return core::Status::success();
  }

  bool modem_lines() const { return modem_lines_; }

 private:
  core::Status set_modem_line(int line_bit, bool asserted) {
    if (!modem_lines_) return core::Status::success();
    int bits = line_bit;
    if (::ioctl(fd_.get(), asserted ? TIOCMBIS : TIOCMBIC, &bits) == 0) return core::Status::success();
    if (errno == ENOTTY || errno == EINVAL) {
      modem_lines_ = false;  // a pty or a bridge without DTR/RTS: nothing to drive
      return core::Status::success();
    }
    return serial_errno_status(errno, "serial modem line change failed");
  }

  UniqueFd fd_;
  std::string path_;
  bool modem_lines_ = true;
};

}  // namespace

core::InitResult<std::unique_ptr<SerialPort>> open_serial(const SerialConfig& config) {
  const std::string subject = "serial " + config.path;
  if (config.baud == 0) {
    return core::InitError{core::ErrorCode::config_error, subject + ": baud rate must be positive"};
  }
  // O_NONBLOCK also keeps open() from waiting for carrier detect on real UARTs.
  UniqueFd fd(::open(config.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (!fd.valid()) {
    return core::os_error(subject, "open", errno, errno == ENOENT ? core::ErrorCode::not_found : core::ErrorCode::io_error);
  }
  termios tio{};
  if (::tcgetattr(fd.get(), &tio) < 0) return core::os_error(subject, "read terminal settings", errno);
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;  // reads never block in the line discipline; ppoll does the waiting
  tio.c_cc[VTIME] = 0;
  if (::tcsetattr(fd.get(), TCSANOW, &tio) < 0) return core::os_error(subject, "set raw 8N1 mode", errno);

  const int baud_err = set_tty_baud(fd.get(), config.baud);
  if (baud_err != 0) {
    const std::string action = "set baud rate " + std::to_string(config.baud);
    return core::os_error(subject, action.c_str(), baud_err);
  }
  // Best effort: refuse a second opener (another process fighting over the same sensor).
  (void)::ioctl(fd.get(), TIOCEXCL);
  // Bytes that arrived before we configured the port were sampled at the wrong rate.
  (void)::tcflush(fd.get(), TCIOFLUSH);

  return std::unique_ptr<SerialPort>(std::make_unique<LinuxSerialPort>(std::move(fd), config.path));
}

bool has_modem_lines(const SerialPort& port) {
  const auto* linux_port = dynamic_cast<const LinuxSerialPort*>(&port);
  return linux_port == nullptr || linux_port->modem_lines();
}

}  // namespace strata::hal::linux_backend
