#pragma once
// Where camera frames come from: the robot's camera board (written by the
// sim, or by a V4L2 bridge), a V4L2 device on a NAO, or a folder of image
// files (the real dataset, replays). Every source hands out frames as
// shm::CameraImage in YUYV, so the stages after it never know which it was.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "slat/core/nao_kinematics.hpp"
#include "slat/core/time.hpp"
#include "slat/shm/board.hpp"
#include "slat/shm/camera_image.hpp"

namespace slat::perception {

/// A frame to process. `still_valid` says whether the data are still the
/// frame's (a zero-copy view into a ring can be overtaken by the writer):
/// whatever was computed from an invalid frame must be dropped.
struct Frame {
  const shm::CameraImage* image = nullptr;
  std::function<bool()> still_valid = [] { return true; };
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Waits up to timeout for a frame newer than the last one; nullopt if none came.
  virtual std::optional<Frame> next(core::Nanoseconds timeout) = 0;
  /// Frames that were there but could not be used (overtaken, malformed).
  virtual std::uint64_t dropped() const = 0;
  /// False once a finite source (a folder) has handed out all it has.
  virtual bool more() const { return true; }
};

/// The camera board's ring of one camera, read in place.
std::unique_ptr<FrameSource> camera_board_source(const shm::BoardName& board, core::CameraId camera,
                                                 core::Nanoseconds wait_for_board);

struct V4l2Settings {
  std::string device = "/dev/video0";
  int width = 640;
  int height = 480;
  int fps = 30;
  int buffers = 4;
  /// V4L2 controls by name (as `v4l2-ctl --list-ctrls` names them), e.g.
  /// exposure_absolute, gain, white_balance_temperature.
  std::vector<std::pair<std::string, int>> controls;
};

/// A V4L2 capture device with mmap buffers, delivering YUYV. Throws a clear
/// std::runtime_error naming the device when it cannot be opened or set up.
std::unique_ptr<FrameSource> v4l2_source(const V4l2Settings& settings, core::CameraId camera);

/// The JPEG and PNG files of a folder, in name order, once each; each file
/// is a frame stamped at `period` intervals. Throws if the folder has none.
std::unique_ptr<FrameSource> image_folder_source(const std::filesystem::path& folder,
                                                 core::CameraId camera,
                                                 core::Nanoseconds period = 33 * core::kNanosPerMilli,
                                                 const std::string& name_filter = "");

}  // namespace slat::perception
