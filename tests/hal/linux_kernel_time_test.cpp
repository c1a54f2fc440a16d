// Kernel time conversion and the ppoll() wait shared by the fd-based backends (on a pipe).
#include "strata/hal/linux/kernel_time.hpp"
#include "strata/hal/linux/wait_readable.hpp"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <unistd.h>

#include "strata/hal/linux/unique_fd.hpp"

namespace strata::hal::linux_backend {
namespace {

using namespace core::literals;

TEST(LinuxKernelTime, TimespecAndTimevalBecomeNanoseconds) {
  EXPECT_EQ(timestamp_from(timespec{12, 345678901}).ns, 12345678901);
  EXPECT_EQ(timestamp_from(timeval{12, 345678}).ns, 12345678000);
  const timespec ts = to_timespec(core::Duration::nanoseconds(3000000007));
  EXPECT_EQ(ts.tv_sec, 3);
  EXPECT_EQ(ts.tv_nsec, 7);
  const timespec negative = to_timespec(-5_ms);
  EXPECT_EQ(negative.tv_sec, 0);
  EXPECT_EQ(negative.tv_nsec, 0);
}

TEST(LinuxKernelTime, RealtimeStampMapsOntoTheMonotonicClock) {
  timespec realtime{};
  ASSERT_EQ(clock_gettime(CLOCK_REALTIME, &realtime), 0);
  const core::Timestamp before = monotonic_now();
  const core::Timestamp converted = monotonic_from_realtime(realtime);
  const core::Timestamp after = monotonic_now();
  // The stamp was taken just before `before`; allow for scheduling between the calls.
  EXPECT_LE(converted, after);
  EXPECT_GT(converted, before - 100_ms);
}

TEST(LinuxKernelTime, FutureRealtimeStampIsClampedToNow) {
  timespec realtime{};
  ASSERT_EQ(clock_gettime(CLOCK_REALTIME, &realtime), 0);
  realtime.tv_sec += 3600;  // as if the wall clock had been stepped back an hour since
  const core::Timestamp converted = monotonic_from_realtime(realtime);
  EXPECT_LE(converted, monotonic_now());
}

class Pipe {
 public:
  Pipe() {
    int fds[2] = {-1, -1};
    if (::pipe2(fds, O_CLOEXEC | O_NONBLOCK) == 0) {
      read_end.reset(fds[0]);
      write_end.reset(fds[1]);
    }
  }
  UniqueFd read_end;
  UniqueFd write_end;
};

TEST(LinuxWaitReadable, ReportsReadyTimeoutAndHangup) {
  Pipe pipe;
  ASSERT_TRUE(pipe.read_end.valid());
  auto empty = wait_readable(pipe.read_end.get(), 0_ms);
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(empty.value(), Readiness::timed_out);

  const char byte = 'x';
  ASSERT_EQ(::write(pipe.write_end.get(), &byte, 1), 1);
  auto ready = wait_readable(pipe.read_end.get(), 1_s);
  ASSERT_TRUE(ready.ok());
  EXPECT_EQ(ready.value(), Readiness::ready);

  pipe.write_end.reset();
  auto still_data = wait_readable(pipe.read_end.get(), 0_ms);
  ASSERT_TRUE(still_data.ok());
  EXPECT_EQ(still_data.value(), Readiness::ready) << "buffered bytes come before the hangup";
  char sink = 0;
  ASSERT_EQ(::read(pipe.read_end.get(), &sink, 1), 1);
  auto hangup = wait_readable(pipe.read_end.get(), 1_s);
  ASSERT_TRUE(hangup.ok());
  EXPECT_EQ(hangup.value(), Readiness::hangup);
}

TEST(LinuxWaitReadable, ClosedDescriptorIsNotOpen) {
  int fd = -1;
  {
    Pipe pipe;
    fd = pipe.read_end.get();
  }
  const auto result = wait_readable(fd, 0_ms);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code(), core::ErrorCode::not_open);
}

}  // namespace
}  // namespace strata::hal::linux_backend
