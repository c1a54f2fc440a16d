#include "strata/apps/sd_notify.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace strata::apps {
namespace {

// A real datagram socket stands in for systemd: what it receives is what systemd would.
TEST(SystemdNotifier, SendsReadyWatchdogAndStatus) {
  const std::string path = ::testing::TempDir() + "strata_notify_" + std::to_string(::getpid());
  ::unlink(path.c_str());
  const int server = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(server, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  ASSERT_LT(path.size(), sizeof addr.sun_path);
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  ASSERT_EQ(::bind(server, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ::setenv("NOTIFY_SOCKET", path.c_str(), 1);
  ::setenv("WATCHDOG_USEC", "5000000", 1);
  {
    SystemdNotifier n;
    ASSERT_TRUE(n.active());
    EXPECT_EQ(n.watchdog_interval(), core::Duration::seconds(5));
    EXPECT_TRUE(n.ready());
    EXPECT_TRUE(n.watchdog());
    EXPECT_TRUE(n.status("lidar0 up"));
    char buf[256];
    for (const char* expected : {"READY=1", "WATCHDOG=1", "STATUS=lidar0 up"}) {
      const ssize_t got = ::recv(server, buf, sizeof buf, 0);
      ASSERT_GT(got, 0);
      EXPECT_EQ(std::string(buf, static_cast<std::size_t>(got)), expected);
    }
  }
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ::close(server);
  ::unlink(path.c_str());
}

TEST(SystemdNotifier, InactiveOutsideSystemd) {
  ::unsetenv("NOTIFY_SOCKET");
  SystemdNotifier n;
  EXPECT_FALSE(n.active());
  EXPECT_FALSE(n.ready());
  EXPECT_EQ(n.watchdog_interval().ns, 0);
}

}  // namespace
}  // namespace strata::apps
