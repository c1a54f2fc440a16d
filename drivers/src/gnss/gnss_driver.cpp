#include "strata/drivers/gnss/gnss_driver.hpp"

#include <array>

namespace strata::drivers::gnss {

namespace {
// Bounded work per step: at 115200 baud 11.5 kB/s arrive, so 8 reads of 512 bytes cover any step
// period up to 300 ms; the rest waits for the next step.
constexpr int kMaxReadsPerStep = 8;
constexpr std::size_t kReadChunkBytes = 512;
}  // namespace

GnssDriver::GnssDriver(std::string name, hal::SerialPort& port, core::Duration stale_after)
    : name_(std::move(name)), port_(port), stale_after_(stale_after) {}

void GnssDriver::step(core::Timestamp now) {
  now_ = now;
  std::array<std::uint8_t, kReadChunkBytes> buf;
  for (int i = 0; i < kMaxReadsPerStep; ++i) {
    const core::Result<std::size_t> n = port_.read(buf, core::Duration{});
    if (!n.ok()) {
      ++read_errors_;
      break;
    }
    if (n.value() == 0) break;
    decoder_.feed(std::span<const std::uint8_t>(buf.data(), n.value()), *this);
  }
  const bool stale = !ever_fixed_ || now - last_fix_ > stale_after_;
  if (stale && !silent_ && ever_fixed_) ++outages_;
  silent_ = stale;
  store_counters();
}

void GnssDriver::on_frame(const UbxFrame& frame) {
  if (frame.message_class != kClassNav || frame.id != kIdNavPvt) return;  // other messages are not used
  const core::Result<NavPvt> pvt = parse_nav_pvt(frame.payload);
  if (!pvt.ok()) {
    ++parse_errors_;
    return;
  }
  last_fix_ = now_;
  ever_fixed_ = true;
  const auto errors = static_cast<std::uint32_t>(decoder_.counters().checksum_errors + parse_errors_ + read_errors_);
  if (queue_.try_push(GnssFix{now_, pvt.value(), errors})) ++fixes_;
}

void GnssDriver::store_counters() {
  const UbxDecoderCounters& d = decoder_.counters();
  a_fixes_.store(fixes_, std::memory_order_relaxed);
  a_checksum_.store(d.checksum_errors, std::memory_order_relaxed);
  a_discarded_.store(d.discarded_bytes, std::memory_order_relaxed);
  a_oversize_.store(d.oversize_frames, std::memory_order_relaxed);
  a_parse_.store(parse_errors_, std::memory_order_relaxed);
  a_read_.store(read_errors_, std::memory_order_relaxed);
  a_outages_.store(outages_, std::memory_order_relaxed);
  a_connected_.store(!silent_, std::memory_order_release);
}

GnssStats GnssDriver::stats() const {
  GnssStats s;
  s.connected = a_connected_.load(std::memory_order_acquire);
  s.fixes = a_fixes_.load(std::memory_order_relaxed);
  s.queue_drops = queue_.dropped();
  s.checksum_errors = a_checksum_.load(std::memory_order_relaxed);
  s.discarded_bytes = a_discarded_.load(std::memory_order_relaxed);
  s.oversize_frames = a_oversize_.load(std::memory_order_relaxed);
  s.parse_errors = a_parse_.load(std::memory_order_relaxed);
  s.read_errors = a_read_.load(std::memory_order_relaxed);
  s.outages = a_outages_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace strata::drivers::gnss
