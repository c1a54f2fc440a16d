#pragma once
// Serves a serial-device emulator on a pseudo-terminal, so that any program — Strata's own probe, a
// vendor SDK tool, a terminal — can open PATH as if the device were plugged in. The emulator runs on
// the wall clock (CLOCK_MONOTONIC) and its output is released to the pty no faster than the line rate
// the emulator asks for (bytes are stamped with their send times).
#include <atomic>
#include <filesystem>
#include <string>

#include "strata/core/status.hpp"
#include "strata/hal/soft/soft_serial_port.hpp"

namespace strata::apps {

struct PtyServeOptions {
  std::filesystem::path link_path;  // a symlink to the pty's slave end is created here
  double duration_s = 0.0;          // 0: until stop is set
  bool motor_on = true;             // a pty has no DTR line: start as if the host released it
};

// Blocks until stop becomes true or the duration passes; removes the symlink on return.
core::InitStatus serve_on_pty(hal::soft::SerialEmulator& device, const PtyServeOptions& options,
                              const std::atomic<bool>& stop);

}  // namespace strata::apps
