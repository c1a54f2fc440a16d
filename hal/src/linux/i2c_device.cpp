#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <sys/ioctl.h>

#include <cerrno>
#include <cstdio>
#include <string>
#include <utility>

#include "strata/hal/linux/errno_status.hpp"
#include "strata/hal/linux/i2c.hpp"
#include "strata/hal/linux/ioctl_retry.hpp"
#include "strata/hal/linux/unique_fd.hpp"

namespace strata::hal::linux_backend {

namespace {

constexpr std::uint8_t kMaxSevenBitAddress = 0x77;  // 0x78..0x7f are reserved (10-bit prefix, ...)
constexpr std::size_t kMaxMessageBytes = 0xFFFF;    // i2c_msg.len is 16 bits

class LinuxI2cDevice final : public I2cDevice {
 public:
  LinuxI2cDevice(UniqueFd fd, std::string name, std::uint8_t address)
      : fd_(std::move(fd)), name_(std::move(name)), address_(address) {}

  std::string_view name() const override { return name_; }
  std::uint8_t address() const override { return address_; }

  core::Status transfer(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv) override {
    if (send.size() > kMaxMessageBytes || recv.size() > kMaxMessageBytes) {
      return core::Status(core::ErrorCode::invalid_argument, "i2c message longer than 65535 bytes");
    }
    i2c_msg messages[2]{};
    __u32 count = 0;
    if (!send.empty()) {
      // The kernel only reads a write message's buffer; i2c_msg just has no const member.
      messages[count] = i2c_msg{address_, 0, static_cast<__u16>(send.size()), const_cast<__u8*>(send.data())};
      ++count;
    }
    if (!recv.empty()) {
      messages[count] = i2c_msg{address_, I2C_M_RD, static_cast<__u16>(recv.size()), recv.data()};
      ++count;
    }
    if (count == 0) return core::Status::success();
    i2c_rdwr_ioctl_data request{messages, count};
    // EREMOTEIO / ENXIO from I2C_RDWR are a NACK, not an unplugged adapter: report io_error.
    if (ioctl_retry(fd_.get(), I2C_RDWR, &request) < 0) {
      return core::Status(errno == ENODEV ? core::ErrorCode::device_gone : core::ErrorCode::io_error,
                          "i2c transfer failed", errno);
    }
    return core::Status::success();
  }

 private:
  UniqueFd fd_;
  std::string name_;
  std::uint8_t address_;
};

std::string hex_address(std::uint8_t address) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%02x", address);
  return text;
}

}  // namespace

core::InitResult<std::unique_ptr<I2cDevice>> open_i2c(const I2cConfig& config) {
  const std::string subject = "i2c " + config.path + " address " + hex_address(config.address);
  if (config.address > kMaxSevenBitAddress) {
    return core::InitError{core::ErrorCode::config_error, subject + ": not a 7-bit device address"};
  }
  UniqueFd fd(::open(config.path.c_str(), O_RDWR | O_CLOEXEC));
  if (!fd.valid()) {
    return core::os_error(subject, "open", errno, errno == ENOENT ? core::ErrorCode::not_found : core::ErrorCode::io_error);
  }
  unsigned long functions = 0;
  if (ioctl_retry(fd.get(), I2C_FUNCS, &functions) < 0) return core::os_error(subject, "query adapter functions", errno);
  if ((functions & I2C_FUNC_I2C) == 0) {
    return core::InitError{core::ErrorCode::unsupported, subject + ": adapter cannot do combined (I2C_RDWR) transfers"};
  }
  // I2C_SLAVE takes the address as the argument value itself, not a pointer to it.
  if (::ioctl(fd.get(), I2C_SLAVE, static_cast<unsigned long>(config.address)) < 0) {
    return core::os_error(subject, "bind address", errno);
  }
  return std::unique_ptr<I2cDevice>(std::make_unique<LinuxI2cDevice>(std::move(fd), config.path + "@" + hex_address(config.address),
                                                                    config.address));
}

}  // namespace strata::hal::linux_backend
