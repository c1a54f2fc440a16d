#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <string>
#include <utility>
#include <vector>

#include "strata/hal/linux/errno_status.hpp"
#include "strata/hal/linux/ioctl_retry.hpp"
#include "strata/hal/linux/kernel_time.hpp"
#include "strata/hal/linux/unique_fd.hpp"
#include "strata/hal/linux/v4l2_frame_copy.hpp"
#include "strata/hal/linux/video.hpp"
#include "strata/hal/linux/wait_readable.hpp"

namespace strata::hal::linux_backend {

namespace {

constexpr std::uint32_t kRequestedBuffers = 4;
constexpr std::uint32_t kMinBuffers = 2;  // fewer and the driver has nothing to fill while we copy

std::string fourcc_text(std::uint32_t code) {
  std::string text(4, ' ');
  for (int i = 0; i < 4; ++i) text[static_cast<std::size_t>(i)] = static_cast<char>((code >> (8 * i)) & 0xFF);
  return text;
}

struct Mapping {
  void* address = MAP_FAILED;
  std::size_t length = 0;
};

class V4l2VideoSource final : public VideoSource {
 public:
  V4l2VideoSource(UniqueFd fd, std::string path) : fd_(std::move(fd)), path_(std::move(path)) {}
  ~V4l2VideoSource() override {
    if (streaming_) {
      int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      (void)ioctl_retry(fd_.get(), VIDIOC_STREAMOFF, &type);
    }
    for (const Mapping& m : mappings_) ::munmap(m.address, m.length);
    if (!mappings_.empty()) {
      v4l2_requestbuffers request{};  // count 0 frees the driver's buffers
      request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      request.memory = V4L2_MEMORY_MMAP;
      (void)ioctl_retry(fd_.get(), VIDIOC_REQBUFS, &request);
    }
  }
  V4l2VideoSource(const V4l2VideoSource&) = delete;
  V4l2VideoSource& operator=(const V4l2VideoSource&) = delete;

  std::string_view name() const override { return path_; }
  const VideoFormat& format() const override { return format_; }
  std::uint64_t dropped_frames() const override { return dropped_; }

  core::InitStatus start(const VideoFormat& wanted) {
    const std::string subject = "video " + path_;
    const int fd = fd_.get();

    v4l2_capability caps{};
    if (ioctl_retry(fd, VIDIOC_QUERYCAP, &caps) < 0) return core::os_error(subject, "query capabilities", errno);
    const std::uint32_t device_caps = (caps.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? caps.device_caps : caps.capabilities;
    if ((device_caps & V4L2_CAP_VIDEO_CAPTURE) == 0) {
      return core::InitError{core::ErrorCode::unsupported, subject + ": not a single-planar video capture device"};
    }
    if ((device_caps & V4L2_CAP_STREAMING) == 0) {
      return core::InitError{core::ErrorCode::unsupported, subject + ": driver has no streaming (mmap) I/O"};
    }

    if (auto s = set_format(subject, wanted); !s.ok()) return s;
    set_frame_rate(wanted.fps);
    return map_and_stream(subject);
  }

  core::Result<bool> grab(VideoFrame& out, core::BufferPool& pool, core::Duration timeout) override {
    const core::Result<Readiness> ready = wait_readable(fd_.get(), timeout);
    if (!ready.ok()) return ready.error();
    if (ready.value() == Readiness::timed_out) return false;
    if (ready.value() == Readiness::hangup) return core::Status(core::ErrorCode::device_gone, "video device gone");

    v4l2_buffer buffer{};
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_MMAP;
    if (ioctl_retry(fd_.get(), VIDIOC_DQBUF, &buffer) < 0) {
      if (errno == EAGAIN) return false;
      return errno_status(errno, "video dequeue failed");
    }
    if (buffer.index >= mappings_.size()) return core::Status(core::ErrorCode::corrupt_data, "video buffer index out of range");
    const std::uint64_t sequence = sequence_.extend(buffer.sequence);

    core::BufferHandle handle;
    std::size_t bytes = 0;
    if ((buffer.flags & V4L2_BUF_FLAG_ERROR) != 0) {
      ++dropped_;
    } else if (handle = pool.acquire(); !handle.valid()) {
      ++dropped_;
    } else {
      const std::span<std::byte> destination = pool.data(handle);
      if (destination.size() < format_.frame_bytes()) {
        pool.release(handle);
        (void)requeue(buffer);
        return core::Status(core::ErrorCode::capacity_exceeded, "video pool buffer smaller than a frame");
      }
      const Mapping& filled = mappings_[buffer.index];
      const std::size_t used = std::min<std::size_t>(buffer.bytesused, filled.length);
      bytes = copy_packed_frame(std::span<const std::byte>(static_cast<const std::byte*>(filled.address), used),
                                bytes_per_line_, format_, destination);
    }

    if (const core::Status s = requeue(buffer); !s.ok()) {
      if (handle.valid()) pool.release(handle);
      return s;
    }
    if (!handle.valid()) return false;
    out.buffer = handle;
    out.bytes = bytes;
    out.sequence = sequence;
    out.format = format_;
    const bool monotonic = (buffer.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
    out.capture_time = monotonic ? timestamp_from(buffer.timestamp) : monotonic_now();
    return true;
  }

 private:
  core::InitStatus set_format(const std::string& subject, const VideoFormat& wanted) {
    v4l2_format fmt{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    fmt.fmt.pix.width = wanted.width;
    fmt.fmt.pix.height = wanted.height;
    fmt.fmt.pix.pixelformat = wanted.pixel_format;
    fmt.fmt.pix.field = V4L2_FIELD_NONE;
    if (ioctl_retry(fd_.get(), VIDIOC_S_FMT, &fmt) < 0) {
      const std::string action = "set format " + std::to_string(wanted.width) + "x" + std::to_string(wanted.height) +
                                 " " + fourcc_text(wanted.pixel_format);
      return core::os_error(subject, action.c_str(), errno);
    }
    if (fmt.fmt.pix.pixelformat != wanted.pixel_format) {
      return core::InitError{core::ErrorCode::config_error, subject + ": pixel format " + fourcc_text(wanted.pixel_format) +
                                                                " not supported (driver offers " +
                                                                fourcc_text(fmt.fmt.pix.pixelformat) + ")"};
    }
    format_ = wanted;
    format_.width = fmt.fmt.pix.width;
    format_.height = fmt.fmt.pix.height;
    bytes_per_line_ = fmt.fmt.pix.bytesperline;
    return core::Ok{};
  }

  // Not every driver can set a rate (EINVAL/ENOTTY): then the requested rate is kept as reported.
  void set_frame_rate(std::uint32_t fps) {
    if (fps == 0) return;
    v4l2_streamparm parm{};
    parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    parm.parm.capture.timeperframe.numerator = 1;
    parm.parm.capture.timeperframe.denominator = fps;
    if (ioctl_retry(fd_.get(), VIDIOC_S_PARM, &parm) < 0) return;
    const v4l2_fract period = parm.parm.capture.timeperframe;
    if ((parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) != 0 && period.numerator != 0) {
      format_.fps = (period.denominator + period.numerator / 2) / period.numerator;
    }
  }

  core::InitStatus map_and_stream(const std::string& subject) {
    const int fd = fd_.get();
    v4l2_requestbuffers request{};
    request.count = kRequestedBuffers;
    request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    request.memory = V4L2_MEMORY_MMAP;
    if (ioctl_retry(fd, VIDIOC_REQBUFS, &request) < 0) return core::os_error(subject, "request 4 mmap buffers", errno);
    if (request.count < kMinBuffers) {
      return core::InitError{core::ErrorCode::unsupported,
                             subject + ": driver granted only " + std::to_string(request.count) + " buffer(s)"};
    }
    mappings_.reserve(request.count);
    for (std::uint32_t i = 0; i < request.count; ++i) {
      v4l2_buffer buffer{};
      buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      buffer.memory = V4L2_MEMORY_MMAP;
      buffer.index = i;
      const std::string which = " buffer " + std::to_string(i);
      if (ioctl_retry(fd, VIDIOC_QUERYBUF, &buffer) < 0) return core::os_error(subject, ("query" + which).c_str(), errno);
      Mapping m;
      m.length = buffer.length;
      m.address = ::mmap(nullptr, buffer.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd, buffer.m.offset);
      if (m.address == MAP_FAILED) return core::os_error(subject, ("map" + which).c_str(), errno);
      mappings_.push_back(m);
      if (ioctl_retry(fd, VIDIOC_QBUF, &buffer) < 0) return core::os_error(subject, ("queue" + which).c_str(), errno);
    }
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (ioctl_retry(fd, VIDIOC_STREAMON, &type) < 0) return core::os_error(subject, "start streaming", errno);
    streaming_ = true;
    return core::Ok{};
  }

  core::Status requeue(v4l2_buffer& buffer) {
    if (ioctl_retry(fd_.get(), VIDIOC_QBUF, &buffer) < 0) return errno_status(errno, "video requeue failed");
    return core::Status::success();
  }

  UniqueFd fd_;
  std::string path_;
  VideoFormat format_;
  std::size_t bytes_per_line_ = 0;
  std::vector<Mapping> mappings_;
  bool streaming_ = false;
  std::uint64_t dropped_ = 0;
  FrameSequence sequence_;
};

}  // namespace

core::InitResult<std::unique_ptr<VideoSource>> open_video(const VideoConfig& config) {
  const std::string subject = "video " + config.device_path;
  if (config.format.width == 0 || config.format.height == 0) {
    return core::InitError{core::ErrorCode::config_error, subject + ": frame width and height must be positive"};
  }
  // Non-blocking so DQBUF never sleeps; ppoll does the waiting with the caller's timeout.
  UniqueFd fd(::open(config.device_path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC));
  if (!fd.valid()) {
    return core::os_error(subject, "open", errno, errno == ENOENT ? core::ErrorCode::not_found : core::ErrorCode::io_error);
  }
  auto source = std::make_unique<V4l2VideoSource>(std::move(fd), config.device_path);
  if (core::InitStatus s = source->start(config.format); !s.ok()) return s.error();
  return std::unique_ptr<VideoSource>(std::move(source));
}

}  // namespace strata::hal::linux_backend
