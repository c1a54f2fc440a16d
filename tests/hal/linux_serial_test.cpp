// The termios backend over a real pseudo-terminal: the test holds the master side and plays the
// device; the port under test opens the slave path like any /dev/ttyUSBn.
#include "strata/hal/linux/serial.hpp"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <string>

#include "strata/core/alloc_guard.hpp"
#include "strata/hal/linux/termios2_baud.hpp"
#include "strata/hal/linux/unique_fd.hpp"

namespace strata::hal::linux_backend {
namespace {

using namespace core::literals;

// Bounds every wait on the master side; the pty answers in microseconds, so it is never reached.
constexpr int kMasterWaitMs = 2000;

class PtyPair {
 public:
  PtyPair() {
    master_.reset(::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC));
    if (!master_.valid() || ::grantpt(master_.get()) != 0 || ::unlockpt(master_.get()) != 0) return;
    char name[128] = {};
    if (::ptsname_r(master_.get(), name, sizeof name) != 0) return;
    slave_path_ = name;
  }
  bool ok() const { return master_.valid() && !slave_path_.empty(); }
  int master() const { return master_.get(); }
  const std::string& slave_path() const { return slave_path_; }

  void write_master(std::span<const std::uint8_t> bytes) const {
    ASSERT_EQ(::write(master_.get(), bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  }

  // Reads exactly out.size() bytes from the master, or fails the test.
  void read_master(std::span<std::uint8_t> out) const {
    std::size_t got = 0;
    while (got < out.size()) {
      pollfd p{master_.get(), POLLIN, 0};
      ASSERT_EQ(::poll(&p, 1, kMasterWaitMs), 1) << "no data at the master";
      const ssize_t n = ::read(master_.get(), out.data() + got, out.size() - got);
      ASSERT_GT(n, 0);
      got += static_cast<std::size_t>(n);
    }
  }

  void close_master() { master_.reset(); }

 private:
  UniqueFd master_;
  std::string slave_path_;
};

// Bytes the master wrote reach the slave's queue through a kernel work item; wait until all are there.
bool wait_for_pending(int fd, int bytes) {
  for (int i = 0; i < kMasterWaitMs; ++i) {
    int pending = 0;
    if (::ioctl(fd, FIONREAD, &pending) == 0 && pending >= bytes) return true;
    ::usleep(1000);
  }
  return false;
}

std::unique_ptr<SerialPort> open_port(const std::string& path, std::uint32_t baud) {
  auto result = open_serial(SerialConfig{path, baud});
  EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
  if (!result.ok()) return nullptr;
  return std::move(result).value();
}

// Reads until `want` bytes came in or a read returns nothing within the timeout.
std::size_t read_all(SerialPort& port, std::span<std::uint8_t> out, std::size_t want) {
  std::size_t got = 0;
  while (got < want) {
    const auto n = port.read(out.subspan(got, want - got), 1_s);
    if (!n.ok() || n.value() == 0) break;
    got += n.value();
  }
  return got;
}

class LinuxSerialTest : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(LinuxSerialTest, MasterToPortAndBack) {
  PtyPair pty;
  ASSERT_TRUE(pty.ok()) << "pty setup failed, errno " << errno;
  auto port = open_port(pty.slave_path(), GetParam());
  ASSERT_NE(port, nullptr);
  EXPECT_EQ(port->name(), pty.slave_path());

  // The rate really is set on the tty, non-standard 256000 included. Termios ioctls on a pty master
  // act on its slave, so the master reads the port's settings back.
  std::uint32_t baud = 0;
  ASSERT_EQ(get_tty_baud(pty.master(), baud), 0);
  EXPECT_EQ(baud, GetParam());

  const std::array<std::uint8_t, 6> from_device = {0xA5, 0x5A, 0x00, 0xFF, 0x0D, 0x0A};
  pty.write_master(from_device);
  std::array<std::uint8_t, 16> received{};
  ASSERT_EQ(read_all(*port, received, from_device.size()), from_device.size());
  EXPECT_TRUE(std::equal(from_device.begin(), from_device.end(), received.begin()))
      << "raw mode must pass 0x00, 0xFF, CR and LF through untouched";

  const std::array<std::uint8_t, 4> to_device = {0xA5, 0x20, 0x0A, 0x0D};
  const auto written = port->write(to_device);
  ASSERT_TRUE(written.ok());
  EXPECT_EQ(written.value(), to_device.size());
  std::array<std::uint8_t, 4> at_master{};
  pty.read_master(at_master);
  EXPECT_EQ(at_master, to_device) << "no output processing (no CR/LF translation)";
}

INSTANTIATE_TEST_SUITE_P(Bauds, LinuxSerialTest, ::testing::Values(115200u, 256000u));

TEST(LinuxSerial, ReadTimesOutWithZeroBytes) {
  PtyPair pty;
  ASSERT_TRUE(pty.ok());
  auto port = open_port(pty.slave_path(), 115200);
  ASSERT_NE(port, nullptr);
  std::array<std::uint8_t, 8> buf{};
  const auto n = port->read(buf, 50_ms);  // a real OS device: a short real timeout is the point
  ASSERT_TRUE(n.ok()) << n.error().what();
  EXPECT_EQ(n.value(), 0u);
  const auto immediate = port->read(buf, 0_ms);
  ASSERT_TRUE(immediate.ok());
  EXPECT_EQ(immediate.value(), 0u);
}

TEST(LinuxSerial, SetBaudChangesTheTty) {
  PtyPair pty;
  ASSERT_TRUE(pty.ok());
  auto port = open_port(pty.slave_path(), 115200);
  ASSERT_NE(port, nullptr);
  ASSERT_TRUE(port->set_baud(256000).ok());
  std::uint32_t baud = 0;
  ASSERT_EQ(get_tty_baud(pty.master(), baud), 0);
  EXPECT_EQ(baud, 256000u);
  EXPECT_EQ(port->set_baud(0).code(), core::ErrorCode::invalid_argument);
}

TEST(LinuxSerial, FlushInputDiscardsPendingBytes) {
  PtyPair pty;
  ASSERT_TRUE(pty.ok());
  // A second descriptor on the slave to watch its input queue, opened first because the port sets
  // TIOCEXCL (exclusive use) on open.
  UniqueFd probe(::open(pty.slave_path().c_str(), O_RDONLY | O_NOCTTY | O_CLOEXEC | O_NONBLOCK));
  ASSERT_TRUE(probe.valid());
  auto port = open_port(pty.slave_path(), 115200);
  ASSERT_NE(port, nullptr);

  const std::array<std::uint8_t, 5> stale = {1, 2, 3, 4, 5};
  pty.write_master(stale);
  ASSERT_TRUE(wait_for_pending(probe.get(), static_cast<int>(stale.size())));
  ASSERT_TRUE(port->flush_input().ok());

  std::array<std::uint8_t, 8> buf{};
  const auto n = port->read(buf, 0_ms);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(n.value(), 0u) << "flushed bytes must not be read";

  // Bytes that arrive after the flush still come through.
  const std::array<std::uint8_t, 1> fresh = {9};
  pty.write_master(fresh);
  ASSERT_EQ(read_all(*port, buf, 1), 1u);
  EXPECT_EQ(buf[0], 9);
}

TEST(LinuxSerial, ModemLinesOnAPtyAreANoOp) {
  PtyPair pty;
  ASSERT_TRUE(pty.ok());
  auto port = open_port(pty.slave_path(), 256000);
  ASSERT_NE(port, nullptr);
  EXPECT_TRUE(port->set_dtr(true).ok());
  EXPECT_TRUE(port->set_dtr(false).ok());
  EXPECT_TRUE(port->set_rts(true).ok());
  EXPECT_TRUE(port->set_rts(false).ok());
  EXPECT_FALSE(has_modem_lines(*port)) << "a pty has no DTR/RTS; the port should have noticed";
}

TEST(LinuxSerial, RuntimeCallsDoNotAllocate) {
  PtyPair pty;
  ASSERT_TRUE(pty.ok());
  auto port = open_port(pty.slave_path(), 115200);
  ASSERT_NE(port, nullptr);
  const std::array<std::uint8_t, 3> bytes = {7, 8, 9};
  std::array<std::uint8_t, 8> buf{};
  std::array<std::uint8_t, 3> at_master{};
  bool all_ok = true;
  std::uint64_t allocations = 0;
  {
    core::ScopedAllocationFreeze freeze;
    pty.write_master(bytes);
    all_ok &= port->read(buf, 1_s).ok();
    all_ok &= port->read(buf, 0_ms).ok();
    all_ok &= port->write(bytes).ok();
    all_ok &= port->flush_input().ok();
    all_ok &= port->set_dtr(false).ok();
    all_ok &= port->set_baud(256000).ok();
    allocations = freeze.allocations();
  }
  pty.read_master(at_master);
  EXPECT_TRUE(all_ok);
  EXPECT_EQ(allocations, 0u);
}

TEST(LinuxSerial, HangupIsReportedAsDeviceGone) {
  PtyPair pty;
  ASSERT_TRUE(pty.ok());
  auto port = open_port(pty.slave_path(), 115200);
  ASSERT_NE(port, nullptr);
  pty.close_master();  // like unplugging a USB adapter
  std::array<std::uint8_t, 8> buf{};
  const auto n = port->read(buf, 1_s);
  ASSERT_FALSE(n.ok());
  EXPECT_EQ(n.error().code(), core::ErrorCode::device_gone);
}

TEST(LinuxSerial, OpenFailureNamesThePathAndErrno) {
  const auto result = open_serial(SerialConfig{"/dev/ttyUSB_strata_missing9", 115200});
  ASSERT_FALSE(result.ok());
  const std::string& message = result.error().message;
  EXPECT_NE(message.find("serial /dev/ttyUSB_strata_missing9"), std::string::npos) << message;
  EXPECT_NE(message.find("open failed"), std::string::npos) << message;
  EXPECT_NE(message.find("errno 2"), std::string::npos) << message;
  EXPECT_EQ(result.error().code, core::ErrorCode::not_found);
}

TEST(LinuxSerial, OpenOfANonTerminalNamesTheStep) {
  const auto result = open_serial(SerialConfig{"/dev/null", 115200});
  ASSERT_FALSE(result.ok());
  const std::string& message = result.error().message;
  EXPECT_NE(message.find("serial /dev/null: read terminal settings failed"), std::string::npos) << message;
  EXPECT_NE(message.find("errno"), std::string::npos) << message;
}

TEST(LinuxSerial, ZeroBaudIsAConfigError) {
  const auto result = open_serial(SerialConfig{"/dev/null", 0});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, core::ErrorCode::config_error);
  EXPECT_NE(result.error().message.find("serial /dev/null"), std::string::npos);
}

}  // namespace
}  // namespace strata::hal::linux_backend
