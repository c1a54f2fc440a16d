#pragma once
// D435i control-plane helpers over USB control transfers (start-up only, not real-time):
//  * UVC video-streaming probe/commit (VS_PROBE_CONTROL 0x01 / VS_COMMIT_CONTROL 0x02, class requests
//    SET_CUR 0x21/0x01, GET_CUR 0xA1/0x81 on the streaming interface). The control block is the UVC 1.1
//    layout (34 bytes): bmHint u16, bFormatIndex u8, bFrameIndex u8, dwFrameInterval u32 (100 ns),
//    wKeyFrameRate, wPFrameRate, wCompQuality, wCompWindowSize, wDelay u16, dwMaxVideoFrameSize u32,
//    dwMaxPayloadTransferSize u32, dwClockFrequency u32, bmFramingInfo, bPreferedVersion, bMinVersion,
//    bMaxVersion u8. Format/frame indices come from the VS descriptors, which are not parsed here: the
//    caller supplies them.
//  * HW-monitor commands over the depth XU (unit 3, selector 1, §3.3): 1024-byte SET_CUR with
//    {u16 length = total − 4, u16 0xCDAB, u32 opcode, 4×u32 params, data}, then 1024-byte GET_CUR whose
//    first u32 echoes the opcode (a negative value is an error code). librealsense waits 20 ms between
//    the two; execute_hwm() takes that wait as a callback so that it stays clock-agnostic.
#include <cstddef>
#include <cstdint>
#include <span>

#include "strata/core/status.hpp"
#include "strata/hal/usb_device.hpp"

namespace strata::drivers::d435i {

inline constexpr std::uint8_t kUvcSetCur = 0x01;
inline constexpr std::uint8_t kUvcGetCur = 0x81;
inline constexpr std::uint8_t kClassOut = 0x21;  // host→device, class, interface
inline constexpr std::uint8_t kClassIn = 0xA1;   // device→host, class, interface
inline constexpr std::uint8_t kVsProbe = 0x01;
inline constexpr std::uint8_t kVsCommit = 0x02;
inline constexpr std::size_t kStreamControlBytes = 34;

struct StreamControl {
  std::uint16_t hint = 1;  // dwFrameInterval fixed
  std::uint8_t format_index = 1;
  std::uint8_t frame_index = 1;
  std::uint32_t frame_interval_100ns = 333333;
  std::uint16_t key_frame_rate = 0, p_frame_rate = 0, comp_quality = 0, comp_window_size = 0, delay = 0;
  std::uint32_t max_video_frame_size = 0;
  std::uint32_t max_payload_transfer_size = 0;
  std::uint32_t clock_frequency = 0;
  std::uint8_t framing_info = 0, preferred_version = 0, min_version = 0, max_version = 0;
};
void encode_stream_control(const StreamControl& c, std::span<std::uint8_t, kStreamControlBytes> out);
// Accepts the 26-byte UVC 1.0 block too (the 1.1 fields stay zero).
core::Result<StreamControl> parse_stream_control(std::span<const std::uint8_t> bytes);

// Probe (SET_CUR, GET_CUR), then commit what the device returned. Returns the committed block;
// config_error when the device changed the frame interval or reports a frame size other than
// expected_frame_bytes.
core::Result<StreamControl> probe_and_commit(hal::UsbDevice& dev, int streaming_interface, const StreamControl& want,
                                             std::size_t expected_frame_bytes);

// ---- HW monitor ----
inline constexpr std::uint16_t kHwmMagic = 0xCDAB;
inline constexpr std::size_t kHwmBufferBytes = 1024;
inline constexpr std::size_t kHwmHeaderBytes = 24;  // length, magic, opcode, 4 params
inline constexpr std::size_t kHwmMaxData = 1000;
inline constexpr std::uint8_t kDepthXuUnit = 3;
inline constexpr std::uint8_t kXuHwMonitor = 1;

enum class HwmOpcode : std::uint32_t {
  mrd = 0x01, gvd = 0x10, getintcal = 0x15, hwrst = 0x20, get_adv = 0x2C, mmer = 0x4F,
};

struct HwmCommand {
  std::uint32_t opcode = 0;
  std::uint32_t param[4]{};
  std::span<const std::uint8_t> data;
};
// Returns the command size in bytes (≤ 1024); invalid_argument for more than 1000 data bytes.
core::Result<std::size_t> build_hwm_command(const HwmCommand& cmd, std::span<std::uint8_t, kHwmBufferBytes> out);
// The answer's payload after the 4-byte opcode echo. corrupt_data when shorter than 4 bytes or the echo
// is another opcode; io_error (with the device's negative code in sys_errno) for an error answer.
core::Result<std::span<const std::uint8_t>> parse_hwm_response(std::uint32_t opcode, std::span<const std::uint8_t> answer);

using WaitFn = void (*)(void* ctx, std::uint32_t milliseconds);
// SET_CUR + wait(20 ms) + GET_CUR on the depth XU; the answer lands in `answer` (1024 bytes). Returns the
// answer's payload span (into `answer`).
core::Result<std::span<const std::uint8_t>> execute_hwm(hal::UsbDevice& dev, int control_interface, const HwmCommand& cmd,
                                                         std::span<std::uint8_t, kHwmBufferBytes> answer,
                                                         WaitFn wait = nullptr, void* wait_ctx = nullptr);

// GET_ADV etDepthTableControl (9), param2 = 0 (current value): depth units in µm.
inline constexpr std::uint32_t kAdvDepthTableControl = 9;
core::Result<std::uint32_t> read_depth_units_um(hal::UsbDevice& dev, int control_interface, WaitFn wait = nullptr,
                                                void* wait_ctx = nullptr);

struct GvdInfo {
  std::uint8_t fw_version[4]{};  // camera_fw_version @12 (as stored)
  std::uint8_t imu_acc_chip_id = 0;  // @124: 0xFA BMI055, 0x1F BMI085
  bool imu_present = false;          // @178
};
core::Result<GvdInfo> parse_gvd(std::span<const std::uint8_t> gvd);

}  // namespace strata::drivers::d435i
