#pragma once
// The baselines the entropy gate is measured against (issue 5): the same
// FrameGate interface, so perception and the experiments can swap them.
#include <opencv2/features2d.hpp>

#include <optional>

#include "slat/perception/keyframe/gate.hpp"

namespace slat::perception::keyframe {

/// Entropy in bits of an 8-bit grey image's 256-bin histogram (the
/// thesis's Figure 4.1 measure: about 6.6 bits for a field view).
double grey_histogram_entropy(const cv::Mat& grey);

/// A keyframe when |H(frame) - H(keyframe)| exceeds threshold_bits.
class HistogramGate final : public FrameGate {
 public:
  explicit HistogramGate(const HistogramGateParams& params) : params_(params) {}
  GateScore decide(const GateFrame& frame) override;
  void restart() override { keyframe_entropy_.reset(); }
  bool needs_image() const override { return true; }

 private:
  HistogramGateParams params_;
  std::optional<double> keyframe_entropy_;
  int frames_since_ = 0;
};

/// A keyframe when fewer than min_tracked_share of the keyframe's ORB
/// features are matched in the frame, or after max_frames (ORB-SLAM's rule).
/// Its utility is the share lost, 1 - tracked.
class OrbGate final : public FrameGate {
 public:
  explicit OrbGate(const OrbGateParams& params);
  GateScore decide(const GateFrame& frame) override;
  void restart() override { keyframe_descriptors_.reset(); }
  bool needs_image() const override { return true; }
  /// Share of the keyframe's descriptors matched by the frame's.
  double tracked_share(const cv::Mat& frame_descriptors) const;

 private:
  OrbGateParams params_;
  cv::Ptr<cv::ORB> orb_;
  cv::BFMatcher matcher_;
  std::optional<cv::Mat> keyframe_descriptors_;
  int frames_since_ = 0;
};

/// Every n-th frame, starting with the first.
class FixedRateGate final : public FrameGate {
 public:
  explicit FixedRateGate(const FixedRateGateParams& params) : params_(params) {}
  GateScore decide(const GateFrame& frame) override;
  void restart() override { frames_since_ = -1; }

 private:
  FixedRateGateParams params_;
  int frames_since_ = -1;  // the first frame is a keyframe
};

}  // namespace slat::perception::keyframe
