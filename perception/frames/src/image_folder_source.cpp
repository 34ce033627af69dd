#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "slat/core/yuyv.hpp"
#include "slat/perception/frames/frame_source.hpp"

namespace slat::perception {

namespace {

bool is_image(const std::filesystem::path& p) {
  auto ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png";
}

class ImageFolderSource final : public FrameSource {
 public:
  ImageFolderSource(std::vector<std::filesystem::path> files, core::CameraId camera, core::Nanoseconds period)
      : files_(std::move(files)), camera_(camera), period_(period), image_(std::make_unique<shm::CameraImage>()) {}

  std::optional<Frame> next(core::Nanoseconds) override {
    while (index_ < files_.size()) {
      const auto& file = files_[index_++];
      const cv::Mat bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
      if (bgr.empty() || bgr.cols % 2 != 0 || static_cast<std::uint32_t>(bgr.cols) > shm::CameraImage::kMaxWidth ||
          static_cast<std::uint32_t>(bgr.rows) > shm::CameraImage::kMaxHeight) {
        ++dropped_;  // unreadable or of a size no NAO camera has
        continue;
      }
      image_->width = static_cast<std::uint16_t>(bgr.cols);
      image_->height = static_cast<std::uint16_t>(bgr.rows);
      image_->camera = static_cast<std::uint8_t>(camera_);
      image_->frame_number = index_ - 1;
      image_->stamp_ns = static_cast<core::Nanoseconds>(index_) * period_;
      core::bgr_to_yuyv(bgr, image_->pixels());
      return Frame{image_.get()};
    }
    return std::nullopt;
  }

  std::uint64_t dropped() const override { return dropped_; }
  bool more() const override { return index_ < files_.size(); }

 private:
  std::vector<std::filesystem::path> files_;
  core::CameraId camera_;
  core::Nanoseconds period_;
  std::unique_ptr<shm::CameraImage> image_;  // 2.4 MB: not on the stack
  std::size_t index_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> image_folder_source(const std::filesystem::path& folder, core::CameraId camera,
                                                 core::Nanoseconds period, const std::string& name_filter) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder, ec)) {
    if (!entry.is_regular_file() || !is_image(entry.path())) continue;
    if (!name_filter.empty() && entry.path().filename().string().find(name_filter) == std::string::npos) continue;
    files.push_back(entry.path());
  }
  if (ec) throw std::runtime_error("cannot read image folder " + folder.string() + ": " + ec.message());
  if (files.empty()) throw std::runtime_error("image folder " + folder.string() + " has no JPEG or PNG files");
  std::sort(files.begin(), files.end());
  return std::make_unique<ImageFolderSource>(std::move(files), camera, period);
}

}  // namespace slat::perception
