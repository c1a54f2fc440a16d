#include <fcntl.h>
#include <linux/spi/spidev.h>
#include <sys/ioctl.h>

#include <cerrno>
#include <cstdint>
#include <string>
#include <utility>

#include "strata/hal/linux/errno_status.hpp"
#include "strata/hal/linux/ioctl_retry.hpp"
#include "strata/hal/linux/spi.hpp"
#include "strata/hal/linux/unique_fd.hpp"

namespace strata::hal::linux_backend {

namespace {

constexpr std::uint8_t kBitsPerWord = 8;
constexpr unsigned long kMessageOne = SPI_IOC_MESSAGE(1);
constexpr unsigned long kMessageTwo = SPI_IOC_MESSAGE(2);

__u64 user_pointer(const void* p) { return static_cast<__u64>(reinterpret_cast<std::uintptr_t>(p)); }

class LinuxSpiDevice final : public SpiDevice {
 public:
  LinuxSpiDevice(UniqueFd fd, std::string path, std::uint32_t speed_hz)
      : fd_(std::move(fd)), path_(std::move(path)), speed_hz_(speed_hz) {}

  std::string_view name() const override { return path_; }

  core::Status transfer(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv) override {
    spi_ioc_transfer parts[2]{};
    unsigned count = 0;
    if (!send.empty()) {
      parts[count] = make_part(send.data(), nullptr, send.size());
      ++count;
    }
    if (!recv.empty()) {
      parts[count] = make_part(nullptr, recv.data(), recv.size());
      ++count;
    }
    if (count == 0) return core::Status::success();
    // cs_change stays 0: chip select is held between the parts and released after the last one.
    return submit(count == 2 ? kMessageTwo : kMessageOne, parts);
  }

  core::Status transfer_fullduplex(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) override {
    if (tx.size() != rx.size()) {
      return core::Status(core::ErrorCode::invalid_argument, "spi full-duplex tx and rx lengths differ");
    }
    if (tx.empty()) return core::Status::success();
    spi_ioc_transfer part = make_part(tx.data(), rx.data(), tx.size());
    return submit(kMessageOne, &part);
  }

 private:
  spi_ioc_transfer make_part(const std::uint8_t* tx, std::uint8_t* rx, std::size_t bytes) const {
    spi_ioc_transfer part{};
    part.tx_buf = user_pointer(tx);
    part.rx_buf = user_pointer(rx);
    part.len = static_cast<__u32>(bytes);
    part.speed_hz = speed_hz_;
    part.bits_per_word = kBitsPerWord;
    return part;
  }

  core::Status submit(unsigned long request, spi_ioc_transfer* parts) {
    if (ioctl_retry(fd_.get(), request, parts) < 0) return errno_status(errno, "spi transfer failed");
    return core::Status::success();
  }

  UniqueFd fd_;
  std::string path_;
  std::uint32_t speed_hz_;
};

}  // namespace

core::InitResult<std::unique_ptr<SpiDevice>> open_spi(const SpiConfig& config) {
  const std::string subject = "spi " + config.path;
  if (config.mode > 3) return core::InitError{core::ErrorCode::config_error, subject + ": SPI mode must be 0..3"};
  if (config.speed_hz == 0) return core::InitError{core::ErrorCode::config_error, subject + ": speed must be positive"};

  UniqueFd fd(::open(config.path.c_str(), O_RDWR | O_CLOEXEC));
  if (!fd.valid()) {
    return core::os_error(subject, "open", errno, errno == ENOENT ? core::ErrorCode::not_found : core::ErrorCode::io_error);
  }
  std::uint8_t mode = config.mode;
  if (ioctl_retry(fd.get(), SPI_IOC_WR_MODE, &mode) < 0) {
    const std::string action = "set SPI mode " + std::to_string(config.mode);
    return core::os_error(subject, action.c_str(), errno);
  }
  std::uint8_t bits = kBitsPerWord;
  if (ioctl_retry(fd.get(), SPI_IOC_WR_BITS_PER_WORD, &bits) < 0) {
    return core::os_error(subject, "set 8 bits per word", errno);
  }
  std::uint32_t speed_hz = config.speed_hz;
  if (ioctl_retry(fd.get(), SPI_IOC_WR_MAX_SPEED_HZ, &speed_hz) < 0) {
    const std::string action = "set speed " + std::to_string(config.speed_hz) + " Hz";
    return core::os_error(subject, action.c_str(), errno);
  }
  return std::unique_ptr<SpiDevice>(std::make_unique<LinuxSpiDevice>(std::move(fd), config.path, config.speed_hz));
}

}  // namespace strata::hal::linux_backend
