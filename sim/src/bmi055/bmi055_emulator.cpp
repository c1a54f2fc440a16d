#include "strata/sim/bmi055_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "strata/sim/sensor_mount.hpp"

namespace strata::sim {

namespace {

// The register map is transcribed here from sensor-protocols.md §4 independently of the driver's
// registers.hpp, so that a slip in one is caught by the other.
constexpr std::uint8_t kChipId = 0x00;
constexpr std::uint8_t kDataFirst = 0x02;
constexpr std::uint8_t kDataLast = 0x07;
constexpr std::uint8_t kTemp = 0x08;
constexpr std::uint8_t kIntStatus1 = 0x0A;
constexpr std::uint8_t kFifoStatus = 0x0E;
constexpr std::uint8_t kRange = 0x0F;
constexpr std::uint8_t kBw = 0x10;
constexpr std::uint8_t kPowerMode = 0x11;  // accel PMU_LPW, gyro LPM1
constexpr std::uint8_t kHbw = 0x13;
constexpr std::uint8_t kSoftReset = 0x14;
constexpr std::uint8_t kFifoData = 0x3F;
constexpr std::uint8_t kFifoConfig1 = 0x3E;
// Accelerometer only.
constexpr std::uint8_t kAccIntEn1 = 0x17;
constexpr std::uint8_t kAccIntMap1 = 0x1A;
constexpr std::uint8_t kAccIntOutCtrl = 0x20;
constexpr std::uint8_t kAccFifoConfig0 = 0x30;
// Gyroscope only.
constexpr std::uint8_t kGyrIntEn0 = 0x15;
constexpr std::uint8_t kGyrIntEn1 = 0x16;
constexpr std::uint8_t kGyrIntMap1 = 0x18;
constexpr std::uint8_t kGyrFifoWmEnable = 0x1E;
constexpr std::uint8_t kGyrFifoConfig0 = 0x3D;

constexpr double kG = 9.80665;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

struct RegisterDefault {
  std::uint8_t reg;
  std::uint8_t reset_value;
  std::uint8_t write_mask;
};

constexpr RegisterDefault kAccelDefaults[] = {
    {kChipId, 0xFA, 0x00},  {kRange, 0x03, 0x0F},   {kBw, 0x0F, 0x1F},        {kPowerMode, 0x00, 0xFE},
    {0x12, 0x00, 0xC0},     {kHbw, 0x00, 0xC0},     {0x16, 0x00, 0xF7},       {kAccIntEn1, 0x00, 0x7F},
    {0x18, 0x00, 0x0F},     {0x19, 0x00, 0xFF},     {kAccIntMap1, 0x00, 0xFF}, {0x1B, 0x00, 0xFF},
    {kAccIntOutCtrl, 0x05, 0x0F}, {0x21, 0x00, 0x8F}, {kAccFifoConfig0, 0x00, 0x3F}, {kFifoConfig1, 0x00, 0xC3},
};
constexpr RegisterDefault kGyroDefaults[] = {
    {kChipId, 0x0F, 0x00},  {kRange, 0x00, 0x07},   {kBw, 0x80, 0x0F},  {kPowerMode, 0x00, 0xAE},
    {kHbw, 0x00, 0xC0},     {kGyrIntEn0, 0x00, 0xC4}, {kGyrIntEn1, 0x0F, 0x0F}, {0x17, 0x00, 0x0A},
    {kGyrIntMap1, 0x00, 0xFF}, {0x19, 0x00, 0x0A}, {kGyrFifoWmEnable, 0x00, 0x80}, {0x21, 0x00, 0xBF},
    {kGyrFifoConfig0, 0x00, 0xFF}, {kFifoConfig1, 0x00, 0xC3},
};

double accel_lsb_per_g(std::uint8_t range) {
  switch (range & 0x0F) {
    case 0x05: return 512.0;
    case 0x08: return 256.0;
    case 0x0C: return 128.0;
    default: return 1024.0;  // 0x03 and the undefined codes behave as ±2 g
  }
}

// Filter bandwidth in Hz of PMU_BW (codes 0x08..0x0F double from 7.81 Hz; ODR is twice the bandwidth).
double accel_bandwidth_hz(std::uint8_t bw) {
  const int code = std::clamp(bw & 0x1F, 0x08, 0x0F);
  return 7.8125 * std::ldexp(1.0, code - 0x08);
}

struct GyroBw {
  double odr_hz;
  double filter_hz;
};
constexpr GyroBw kGyroBw[8] = {{2000, 523}, {2000, 230}, {1000, 116}, {400, 47},
                               {200, 23},   {100, 12},   {200, 64},   {100, 32}};

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Gravity as the sensor sees it after turning at a constant rate for t seconds: the world-fixed vector
// rotates by -|w| t about w in the sensor frame (Rodrigues).
Vec3 rotated_gravity(const Bmi055Motion& m, double t_s) {
  const Vec3& w = m.angular_rate_radps;
  const double rate = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const Vec3& g = m.gravity_sensor_mps2;
  if (rate == 0.0) return g;
  const Vec3 k{w[0] / rate, w[1] / rate, w[2] / rate};
  const double angle = -rate * t_s;
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const Vec3 kxg = cross(k, g);
  const double kdg = k[0] * g[0] + k[1] * g[1] + k[2] * g[2];
  Vec3 out{};
  for (int i = 0; i < 3; ++i) out[i] = g[i] * c + kxg[i] * s + k[i] * kdg * (1.0 - c);
  return out;
}

// What the chip measures on a trajectory, through its mounting (the shared lever-arm model).
void trajectory_truth(const Bmi055Motion& m, double t_s, Vec3& gyro_radps, Vec3& accel_mps2) {
  const SensorMount mount{m.q_body_sensor, m.p_body_sensor_m, m.time_offset_s};
  const ImuTruth truth = imu_truth_at_mount(*m.trajectory, mount, t_s, m.gravity_world_m_s2);
  for (int i = 0; i < 3; ++i) {
    gyro_radps[static_cast<std::size_t>(i)] = truth.gyro_body_rad_s[i];
    accel_mps2[static_cast<std::size_t>(i)] = truth.accel_body_m_s2[i];
  }
}

std::int32_t quantize(double value, double si_per_lsb, std::int32_t lo, std::int32_t hi) {
  const double counts = std::nearbyint(value / si_per_lsb);
  if (counts <= lo) return lo;  // saturation at the configured range
  if (counts >= hi) return hi;
  return static_cast<std::int32_t>(counts);
}

}  // namespace

Bmi055DieEmulator::Bmi055DieEmulator(Bmi055DieKind kind, const Bmi055EmulatorConfig& config)
    : kind_(kind), config_(config), rng_(config.seed * 2 + (kind == Bmi055DieKind::accel ? 0 : 1)) {
  for (const RegisterDefault& d : kind == Bmi055DieKind::accel ? std::span<const RegisterDefault>(kAccelDefaults)
                                                               : std::span<const RegisterDefault>(kGyroDefaults)) {
    reset_values_[d.reg] = d.reset_value;
    write_masks_[d.reg] = d.write_mask;
  }
  regs_ = reset_values_;
  // Powered on at power_on: the start-up time is the reset delay.
  reset_until_ = config.power_on + (kind == Bmi055DieKind::accel ? config.accel_reset_delay : config.gyro_reset_delay);
  update_timing();
  next_sample_ = reset_until_ + sample_period_;
}

std::size_t Bmi055DieEmulator::fifo_capacity() const { return kind_ == Bmi055DieKind::accel ? 32 : 100; }

std::size_t Bmi055DieEmulator::watermark() const {
  return kind_ == Bmi055DieKind::accel ? (regs_[kAccFifoConfig0] & 0x3F) : (regs_[kGyrFifoConfig0] & 0x7F);
}

void Bmi055DieEmulator::update_timing() {
  double odr_hz = 0.0;
  double noise_bw_hz = 0.0;
  if (kind_ == Bmi055DieKind::accel) {
    const bool unfiltered = (regs_[kHbw] & 0x80) != 0;
    noise_bw_hz = unfiltered ? 1000.0 : accel_bandwidth_hz(regs_[kBw]);
    odr_hz = unfiltered ? 2000.0 : 2.0 * noise_bw_hz;
    si_per_lsb_ = kG / accel_lsb_per_g(regs_[kRange]);
    noise_sigma_ = config_.errors.accel_noise_density_ug_per_rthz * 1e-6 * kG * std::sqrt(noise_bw_hz);
    odr_hz *= 1.0 + config_.accel_clock_error_ppm * 1e-6;
  } else {
    const GyroBw bw = kGyroBw[regs_[kBw] & 0x07];
    const bool unfiltered = (regs_[kHbw] & 0x80) != 0;
    noise_bw_hz = unfiltered ? 523.0 : bw.filter_hz;
    odr_hz = unfiltered ? 2000.0 : bw.odr_hz;
    static constexpr double kLsbPerDps[8] = {16.4, 32.8, 65.6, 131.2, 262.4, 262.4, 262.4, 262.4};
    si_per_lsb_ = kDegToRad / kLsbPerDps[regs_[kRange] & 0x07];
    noise_sigma_ = config_.errors.gyro_noise_density_dps_per_rthz * kDegToRad * std::sqrt(noise_bw_hz);
    odr_hz *= 1.0 + config_.gyro_clock_error_ppm * 1e-6;
  }
  sample_period_ = core::Duration::from_seconds(1.0 / odr_hz);
}

void Bmi055DieEmulator::clear_fifo() {
  fifo_head_ = 0;
  fifo_count_ = 0;
  fifo_byte_ = 0;
  overrun_ = false;
}

void Bmi055DieEmulator::soft_reset(core::Timestamp now) {
  regs_ = reset_values_;
  clear_fifo();
  latest_ = Frame{};
  ++counters_.soft_resets;
  reset_until_ = now + (kind_ == Bmi055DieKind::accel ? config_.accel_reset_delay : config_.gyro_reset_delay);
  update_timing();
  next_sample_ = reset_until_ + sample_period_;
  update_pin(now);
}

void Bmi055DieEmulator::walk_bias(double duration_s) {
  const bool accel = kind_ == Bmi055DieKind::accel;
  const double walk = accel ? config_.errors.accel_bias_walk_mps2_per_rts : config_.errors.gyro_bias_walk_radps_per_rts;
  if (walk <= 0.0) return;  // no draws, so runs without a walk keep their noise sequence
  const double step = walk * std::sqrt(duration_s);
  for (double& b : bias_walk_) b += step * rng_.normal();
}

void Bmi055DieEmulator::advance(core::Timestamp now) {
  // A long silence (nobody polled for over a second) is skipped rather than sampled frame by frame:
  // the FIFO would long be full anyway.
  const core::Duration gap = now - next_sample_;
  if (gap > core::Duration::seconds(1)) {
    const std::int64_t skipped = (gap - core::Duration::milliseconds(100)).ns / sample_period_.ns;
    next_sample_ += sample_period_ * skipped;
    walk_bias(static_cast<double>(skipped) * sample_period_.to_seconds());  // the bias wanders on regardless
    counters_.frames_lost += static_cast<std::uint64_t>(skipped);
    if ((regs_[kFifoConfig1] & 0xC0) != 0) overrun_ = true;
  }
  // Suspend and deep suspend (PMU_LPW / LPM1 bits 7 and 5) stop the sampling.
  const bool suspended = (regs_[kPowerMode] & 0xA0) != 0;
  while (next_sample_ <= now) {
    if (!suspended) sample(next_sample_);
    next_sample_ += sample_period_;
  }
}

void Bmi055DieEmulator::sample(core::Timestamp t) {
  const double t_s = (t - config_.power_on).to_seconds();
  const bool accel = kind_ == Bmi055DieKind::accel;
  Vec3 truth{};
  if (config_.motion.trajectory != nullptr) {
    Vec3 gyro{};
    Vec3 specific_force{};
    trajectory_truth(config_.motion, t_s, gyro, specific_force);
    truth = accel ? specific_force : gyro;
  } else if (accel) {
    const Vec3 g = rotated_gravity(config_.motion, t_s);
    for (int i = 0; i < 3; ++i) truth[i] = g[i] + config_.motion.linear_accel_sensor_mps2[i];
  } else {
    truth = config_.motion.angular_rate_radps;
  }
  const Vec3& bias = accel ? config_.errors.accel_bias_mps2 : config_.errors.gyro_bias_radps;
  walk_bias(sample_period_.to_seconds());
  Frame f{};
  for (int i = 0; i < 3; ++i) {
    const double measured = truth[i] + bias[i] + bias_walk_[i] + noise_sigma_ * rng_.normal();
    std::uint16_t word = 0;
    if (accel) {
      // 12 bits, left-justified in the 16-bit word.
      word = static_cast<std::uint16_t>(static_cast<std::uint32_t>(quantize(measured, si_per_lsb_, -2048, 2047)) << 4);
    } else {
      word = static_cast<std::uint16_t>(quantize(measured, si_per_lsb_, std::numeric_limits<std::int16_t>::min(),
                                                 std::numeric_limits<std::int16_t>::max()));
    }
    f[2 * i] = static_cast<std::uint8_t>(word & 0xFF);
    f[2 * i + 1] = static_cast<std::uint8_t>(word >> 8);
  }
  latest_ = f;
  ++counters_.frames_sampled;
  const std::uint8_t mode = regs_[kFifoConfig1] >> 6;
  const std::size_t cap = mode == 0 ? 1 : fifo_capacity();  // bypass keeps only the newest frame
  if (fifo_count_ == cap) {
    if (mode == 1) {  // FIFO mode: stops when full
      overrun_ = true;
      ++counters_.frames_lost;
      update_pin(t);
      return;
    }
    fifo_head_ = (fifo_head_ + 1) % kMaxFifoFrames;  // bypass and stream: the oldest goes
    --fifo_count_;
    fifo_byte_ = 0;
    if (mode == 2) {
      overrun_ = true;
      ++counters_.frames_lost;
    }
  }
  fifo_[(fifo_head_ + fifo_count_) % kMaxFifoFrames] = f;
  ++fifo_count_;
  update_pin(t);
}

bool Bmi055DieEmulator::interrupt_asserted() const {
  const std::size_t wm = watermark();
  const bool wm_reached = wm > 0 && fifo_count_ >= wm;
  if (kind_ == Bmi055DieKind::accel) {
    const bool wm_int = (regs_[kAccIntEn1] & 0x40) != 0 && (regs_[kAccIntMap1] & 0x02) != 0 && wm_reached;
    const bool full_int = (regs_[kAccIntEn1] & 0x20) != 0 && (regs_[kAccIntMap1] & 0x04) != 0 &&
                          fifo_count_ >= fifo_capacity();
    return wm_int || full_int;
  }
  return (regs_[kGyrIntEn0] & 0x40) != 0 && (regs_[kGyrIntMap1] & 0x04) != 0 &&
         (regs_[kGyrFifoWmEnable] & 0x80) != 0 && wm_reached;
}

void Bmi055DieEmulator::update_pin(core::Timestamp t) {
  if (pin_dead_) return;  // the line keeps its level
  const bool active_high =
      kind_ == Bmi055DieKind::accel ? (regs_[kAccIntOutCtrl] & 0x01) != 0 : (regs_[kGyrIntEn1] & 0x01) != 0;
  const bool level = interrupt_asserted() == active_high;
  if (level == pin_level_) return;
  pin_level_ = level;
  ++counters_.edges;
  if (level && interrupts_to_miss_ > 0) {
    --interrupts_to_miss_;
    hide_falling_ = true;
    return;
  }
  if (!level && hide_falling_) {
    hide_falling_ = false;
    return;
  }
  edges_.push(PinEdge{level, t});
}

void Bmi055DieEmulator::produce_edges(core::Timestamp now, hal::soft::GpioEdgeSink& sink) {
  advance(now);
  PinEdge e;
  while (edges_.pop_oldest(e)) sink.edge(e.rising, e.time);
}

bool Bmi055DieEmulator::level(core::Timestamp /*now*/) const { return pin_level_; }

void Bmi055DieEmulator::corrupt_register(std::uint8_t reg, std::uint8_t value) {
  regs_[reg & 0x3F] = value;
  update_timing();
}

void Bmi055DieEmulator::write(std::uint8_t reg, std::uint8_t value, core::Timestamp now) {
  reg &= 0x3F;
  if (reg == kSoftReset) {
    if (value == 0xB6) soft_reset(now);
    return;
  }
  regs_[reg] = static_cast<std::uint8_t>((regs_[reg] & ~write_masks_[reg]) | (value & write_masks_[reg]));
  const bool fifo_config = reg == kFifoConfig1 || (kind_ == Bmi055DieKind::accel ? reg == kAccFifoConfig0
                                                                                  : reg == kGyrFifoConfig0);
  if (fifo_config) clear_fifo();  // writing either FIFO configuration register clears FIFO and overrun
  if (reg == kRange || reg == kBw || reg == kHbw) update_timing();
  update_pin(now);
}

std::uint8_t Bmi055DieEmulator::read(std::uint8_t reg, core::Timestamp now) {
  if (reg == kFifoData) {
    if (fifo_count_ == 0) {
      ++counters_.empty_reads;
      // An empty FIFO reads as 0x8000 on every gyro axis and as zero on the accelerometer.
      const bool msb = (fifo_byte_++ % 2) == 1;
      if (fifo_byte_ == 6) fifo_byte_ = 0;
      return kind_ == Bmi055DieKind::gyro && msb ? 0x80 : 0x00;
    }
    const std::uint8_t b = fifo_[fifo_head_][fifo_byte_];
    if (++fifo_byte_ == 6) {
      fifo_byte_ = 0;
      fifo_head_ = (fifo_head_ + 1) % kMaxFifoFrames;
      --fifo_count_;
      ++counters_.frames_read;
      update_pin(now);
    }
    return b;
  }
  if (reg >= kDataFirst && reg <= kDataLast) {
    std::uint8_t b = latest_[reg - kDataFirst];
    if (kind_ == Bmi055DieKind::accel && (reg - kDataFirst) % 2 == 0) b |= 0x01;  // new_data flag
    return b;
  }
  switch (reg) {
    case kChipId: return forced_chip_id_.value_or(regs_[kChipId]);
    case kTemp: {
      if (kind_ == Bmi055DieKind::gyro) return 0;  // no temperature sensor on the gyro die
      const double counts = std::nearbyint((config_.temperature_c - 23.0) / 0.5);
      return static_cast<std::uint8_t>(static_cast<std::int8_t>(std::clamp(counts, -128.0, 127.0)));
    }
    case kIntStatus1: {
      const std::size_t wm = watermark();
      const bool wm_reached = wm > 0 && fifo_count_ >= wm;
      if (kind_ == Bmi055DieKind::accel)
        return static_cast<std::uint8_t>((wm_reached ? 0x40 : 0) | (fifo_count_ >= fifo_capacity() ? 0x20 : 0));
      return wm_reached ? 0x10 : 0x00;
    }
    case kFifoStatus: return static_cast<std::uint8_t>((overrun_ ? 0x80 : 0) | (fifo_count_ & 0x7F));
    default: return regs_[reg];
  }
}

core::Status Bmi055DieEmulator::transaction(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv,
                                            core::Timestamp now) {
  if (send.empty()) return core::Status{core::ErrorCode::invalid_argument, "BMI055: transaction without an address"};
  advance(now);
  const bool in_reset = now < reset_until_;
  if (!recv.empty()) {
    // A read: the address (bit 7 is SPI's read flag), then auto-increment up to FIFO_DATA, which repeats.
    const std::uint8_t first = send[0] & 0x7F;
    fifo_byte_ = 0;
    for (std::size_t i = 0; i < recv.size(); ++i) {
      const auto reg = static_cast<std::uint8_t>(std::min<std::size_t>(first + i, kFifoData));
      recv[i] = in_reset ? 0 : read(reg, now);
    }
    return core::Status::success();
  }
  // Writes: (address, value) pairs; the chip ignores them while it restarts.
  for (std::size_t i = 0; i + 1 < send.size(); i += 2)
    if (!in_reset) write(send[i] & 0x7F, send[i + 1], now);
  return core::Status::success();
}

core::Status Bmi055DieEmulator::full_duplex(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx,
                                            core::Timestamp now) {
  if (tx.empty() || rx.size() != tx.size())
    return core::Status{core::ErrorCode::invalid_argument, "BMI055: full-duplex spans differ"};
  rx[0] = 0xFF;  // clocked out while the address goes in
  if ((tx[0] & 0x80) != 0) return transaction(tx.first(1), rx.subspan(1), now);
  std::fill(rx.begin() + 1, rx.end(), std::uint8_t{0});
  return transaction(tx, {}, now);
}

Bmi055Emulator::Bmi055Emulator(const Bmi055EmulatorConfig& config)
    : config_(config), accel_(Bmi055DieKind::accel, config_), gyro_(Bmi055DieKind::gyro, config_) {}

}  // namespace strata::sim
