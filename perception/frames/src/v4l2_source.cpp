// V4L2 capture as the NAO v6 runs it: YUYV at 640x480, 30 fps, mmap buffers
// (the driver fills them, we copy the newest out and hand the buffer back).
#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "slat/perception/frames/frame_source.hpp"

namespace slat::perception {

namespace {

int xioctl(int fd, unsigned long request, void* arg) {
  int r = 0;
  do {
    r = ioctl(fd, request, arg);
  } while (r == -1 && errno == EINTR);
  return r;
}

class V4l2Source final : public FrameSource {
 public:
  V4l2Source(const V4l2Settings& s, core::CameraId camera) : settings_(s), image_(std::make_unique<shm::CameraImage>()) {
    image_->camera = static_cast<std::uint8_t>(camera);
    fd_ = ::open(s.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) fail("cannot open");
    check_capabilities();
    set_format();
    set_rate();
    for (const auto& [name, value] : s.controls) set_control(name, value);
    map_buffers();
    start();
  }

  ~V4l2Source() override {
    if (fd_ < 0) return;
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    xioctl(fd_, VIDIOC_STREAMOFF, &type);
    for (auto& b : buffers_) munmap(b.first, b.second);
    ::close(fd_);
  }

  std::optional<Frame> next(core::Nanoseconds timeout) override {
    pollfd p{fd_, POLLIN, 0};
    const int r = poll(&p, 1, static_cast<int>(timeout / core::kNanosPerMilli));
    if (r <= 0) return std::nullopt;
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_DQBUF, &buf) != 0) {
      if (errno == EAGAIN) return std::nullopt;
      fail("cannot dequeue a buffer");
    }
    const bool good = buf.index < buffers_.size() && buf.bytesused >= image_->byte_count() &&
                      (buf.flags & V4L2_BUF_FLAG_ERROR) == 0;
    if (good) {
      std::memcpy(image_->yuyv.data(), buffers_[buf.index].first, image_->byte_count());
      // Drivers stamp with CLOCK_MONOTONIC (V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC),
      // the clock the motion board uses too.
      image_->stamp_ns = static_cast<core::Nanoseconds>(buf.timestamp.tv_sec) * core::kNanosPerSecond +
                         static_cast<core::Nanoseconds>(buf.timestamp.tv_usec) * 1000;
      image_->frame_number = buf.sequence;
    } else {
      ++dropped_;
    }
    xioctl(fd_, VIDIOC_QBUF, &buf);
    if (!good) return std::nullopt;
    return Frame{image_.get()};
  }

  std::uint64_t dropped() const override { return dropped_; }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("camera " + settings_.device + ": " + what + ": " + std::strerror(errno));
  }

  void check_capabilities() {
    v4l2_capability cap{};
    if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) != 0) fail("not a V4L2 device");
    if (!(cap.capabilities & V4L2_CAP_VIDEO_CAPTURE) || !(cap.capabilities & V4L2_CAP_STREAMING)) {
      errno = ENOTSUP;
      fail("no video capture with streaming");
    }
  }

  void set_format() {
    v4l2_format fmt{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    fmt.fmt.pix.width = static_cast<std::uint32_t>(settings_.width);
    fmt.fmt.pix.height = static_cast<std::uint32_t>(settings_.height);
    fmt.fmt.pix.pixelformat = V4L2_PIX_FMT_YUYV;
    fmt.fmt.pix.field = V4L2_FIELD_NONE;
    if (xioctl(fd_, VIDIOC_S_FMT, &fmt) != 0) fail("cannot set YUYV format");
    if (fmt.fmt.pix.pixelformat != V4L2_PIX_FMT_YUYV || fmt.fmt.pix.width > shm::CameraImage::kMaxWidth ||
        fmt.fmt.pix.height > shm::CameraImage::kMaxHeight) {
      errno = EINVAL;
      fail("the driver offers " + std::to_string(fmt.fmt.pix.width) + "x" + std::to_string(fmt.fmt.pix.height) +
           " in another format, not YUYV up to 1280x960");
    }
    image_->width = static_cast<std::uint16_t>(fmt.fmt.pix.width);
    image_->height = static_cast<std::uint16_t>(fmt.fmt.pix.height);
  }

  void set_rate() {
    v4l2_streamparm parm{};
    parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    parm.parm.capture.timeperframe.numerator = 1;
    parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(settings_.fps);
    if (xioctl(fd_, VIDIOC_S_PARM, &parm) != 0) fail("cannot set " + std::to_string(settings_.fps) + " fps");
  }

  void set_control(const std::string& name, int value) {
    v4l2_queryctrl q{};
    q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
    while (xioctl(fd_, VIDIOC_QUERYCTRL, &q) == 0) {
      std::string control(reinterpret_cast<const char*>(q.name));
      for (auto& c : control) c = c == ' ' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (control == name) {
        v4l2_control c{q.id, value};
        if (xioctl(fd_, VIDIOC_S_CTRL, &c) != 0) fail("cannot set control " + name);
        return;
      }
      q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
    }
    errno = EINVAL;
    fail("has no control named " + name);
  }

  void map_buffers() {
    v4l2_requestbuffers req{};
    req.count = static_cast<std::uint32_t>(settings_.buffers);
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_REQBUFS, &req) != 0 || req.count < 2) fail("cannot get mmap buffers");
    for (std::uint32_t i = 0; i < req.count; ++i) {
      v4l2_buffer buf{};
      buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      buf.memory = V4L2_MEMORY_MMAP;
      buf.index = i;
      if (xioctl(fd_, VIDIOC_QUERYBUF, &buf) != 0) fail("cannot query a buffer");
      void* p = mmap(nullptr, buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, buf.m.offset);
      if (p == MAP_FAILED) fail("cannot map a buffer");
      buffers_.emplace_back(p, buf.length);
      if (xioctl(fd_, VIDIOC_QBUF, &buf) != 0) fail("cannot queue a buffer");
    }
  }

  void start() {
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd_, VIDIOC_STREAMON, &type) != 0) fail("cannot start streaming");
  }

  V4l2Settings settings_;
  std::unique_ptr<shm::CameraImage> image_;
  int fd_ = -1;
  std::vector<std::pair<void*, std::size_t>> buffers_;
  std::uint64_t dropped_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> v4l2_source(const V4l2Settings& settings, core::CameraId camera) {
  return std::make_unique<V4l2Source>(settings, camera);
}

}  // namespace slat::perception
