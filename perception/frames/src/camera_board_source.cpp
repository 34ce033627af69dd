#include <stdexcept>

#include "slat/perception/frames/frame_source.hpp"

namespace slat::perception {

namespace {

class CameraBoardSource final : public FrameSource {
 public:
  CameraBoardSource(shm::Reader<shm::CameraBoard> board, core::CameraId camera)
      : board_(std::move(board)),
        ring_(camera == core::CameraId::upper ? board_.entry<"upper">() : board_.entry<"lower">()) {}

  std::optional<Frame> next(core::Nanoseconds timeout) override {
    if (!ring_.wait_newer(last_, timeout)) return std::nullopt;
    auto view = ring_.latest();
    if (!view) return std::nullopt;
    const auto version = view->info().version;
    if (last_ != 0 && version > last_ + 1) dropped_ += version - last_ - 1;
    last_ = version;
    if (view->raw.data == nullptr || (*view)->byte_count() > (*view)->yuyv.size() ||
        (*view)->width == 0 || (*view)->width % 2 != 0) {
      ++dropped_;  // a malformed frame: count it, never read past the slot
      return std::nullopt;
    }
    current_ = *view;
    return Frame{&**current_, [this] { return current_ && current_->valid(); }};
  }

  std::uint64_t dropped() const override { return dropped_; }

 private:
  shm::Reader<shm::CameraBoard> board_;
  shm::RingReader<shm::CameraImage> ring_;
  std::optional<shm::RingReader<shm::CameraImage>::View> current_;
  std::uint64_t last_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> camera_board_source(const shm::BoardName& board, core::CameraId camera,
                                                 core::Nanoseconds wait_for_board) {
  shm::Reader<shm::CameraBoard> reader(board);
  if (!reader.wait_open(wait_for_board)) throw std::runtime_error("no camera board " + board.segment() + " appeared");
  return std::make_unique<CameraBoardSource>(std::move(reader), camera);
}

}  // namespace slat::perception
