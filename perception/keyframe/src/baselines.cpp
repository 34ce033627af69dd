#include "slat/perception/keyframe/baselines.hpp"

#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>
#include <stdexcept>

namespace slat::perception::keyframe {
namespace {

void require_grey(const cv::Mat& grey, const char* gate) {
  if (grey.empty() || grey.type() != CV_8UC1) {
    throw std::invalid_argument(std::string(gate) + " gate: needs the frame's 8-bit grey image");
  }
}

GateScore baseline_score(GateMethod method, double utility, double threshold, bool keyframe, int frames_since) {
  GateScore score;
  score.method = method;
  score.utility = utility;
  score.threshold = threshold;
  score.keyframe = keyframe;
  score.frames_since_keyframe = frames_since;
  return score;
}

}  // namespace

double grey_histogram_entropy(const cv::Mat& grey) {
  require_grey(grey, "histogram");
  std::array<std::size_t, 256> bins{};
  for (int r = 0; r < grey.rows; ++r) {
    const auto* row = grey.ptr<std::uint8_t>(r);
    for (int c = 0; c < grey.cols; ++c) ++bins[row[c]];
  }
  const double total = static_cast<double>(grey.total());
  double h = 0;
  for (const auto n : bins) {
    if (n == 0) continue;
    const double p = static_cast<double>(n) / total;
    h -= p * std::log2(p);
  }
  return h;
}

GateScore HistogramGate::decide(const GateFrame& frame) {
  const double h = grey_histogram_entropy(frame.grey);
  if (!keyframe_entropy_) {
    keyframe_entropy_ = h;
    frames_since_ = 0;
    return baseline_score(GateMethod::histogram, 0, params_.threshold_bits, true, 0);
  }
  const double change = std::abs(h - *keyframe_entropy_);
  auto score = baseline_score(GateMethod::histogram, change, params_.threshold_bits, change > params_.threshold_bits,
                              ++frames_since_);
  if (score.keyframe) {
    keyframe_entropy_ = h;
    frames_since_ = 0;
  }
  return score;
}

OrbGate::OrbGate(const OrbGateParams& params)
    : params_(params), orb_(cv::ORB::create(params.features)), matcher_(cv::NORM_HAMMING) {}

double OrbGate::tracked_share(const cv::Mat& frame_descriptors) const {
  if (!keyframe_descriptors_ || keyframe_descriptors_->rows == 0) return frame_descriptors.rows == 0 ? 1.0 : 0.0;
  if (frame_descriptors.rows == 0) return 0.0;
  // For each keyframe feature its best and second-best match in the frame.
  std::vector<std::vector<cv::DMatch>> candidates;
  matcher_.knnMatch(*keyframe_descriptors_, frame_descriptors, candidates, 2);
  int tracked = 0;
  for (const auto& m : candidates) {
    if (m.empty() || m[0].distance > static_cast<float>(params_.max_hamming_distance)) continue;
    if (m.size() > 1 && m[0].distance > static_cast<float>(params_.ratio) * m[1].distance) continue;
    ++tracked;
  }
  return static_cast<double>(tracked) / keyframe_descriptors_->rows;
}

GateScore OrbGate::decide(const GateFrame& frame) {
  require_grey(frame.grey, "orb");
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  orb_->detectAndCompute(frame.grey, cv::noArray(), keypoints, descriptors);
  const double lost_threshold = 1.0 - params_.min_tracked_share;
  if (!keyframe_descriptors_) {
    keyframe_descriptors_ = descriptors;
    frames_since_ = 0;
    return baseline_score(GateMethod::orb, 0, lost_threshold, true, 0);
  }
  const double lost = 1.0 - tracked_share(descriptors);
  ++frames_since_;
  const bool keyframe = lost > lost_threshold || frames_since_ >= params_.max_frames;
  auto score = baseline_score(GateMethod::orb, lost, lost_threshold, keyframe, frames_since_);
  if (keyframe) {
    keyframe_descriptors_ = descriptors;
    frames_since_ = 0;
  }
  return score;
}

GateScore FixedRateGate::decide(const GateFrame&) {
  const int since = ++frames_since_;
  const bool keyframe = since == 0 || since >= params_.every;
  // Utility since/n against a threshold halfway between the last frame that
  // waits (n-1)/n and the one that passes, 1.
  const double n = params_.every;
  auto score = baseline_score(GateMethod::fixed_rate, since / n, (n - 0.5) / n, keyframe, since);
  if (keyframe) frames_since_ = 0;
  return score;
}

}  // namespace slat::perception::keyframe
