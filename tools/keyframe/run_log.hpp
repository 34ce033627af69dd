#pragma once
// What the keyframe experiments read from a sim run folder:
//   keyframes/robot_T_P.jsonl  per frame: the gate's status and its inputs (written by slat-sim)
//   events.json                view events from the ground truth
//   frames/robot_T_P/N.png     grey frames (slat-team --record-frames), for the image baselines
#include <opencv2/core/mat.hpp>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "slat/perception/keyframe/gate.hpp"

namespace slat::tools::keyframe {

struct RecordedFrame {
  double t_s = 0;
  std::uint64_t frame = 0;
  bool keyframe = false;  // as the running gate decided
  perception::keyframe::GateContent content;
  Eigen::Vector2d self_velocity{0, 0};
};

struct Event {
  double t_s = 0;
  std::uint64_t frame = 0;
  std::string type;
};

/// The frames the robot's perception scored, in order. Throws with file:line
/// on a bad record; frames without gate inputs (none written yet) are skipped.
std::vector<RecordedFrame> read_gate_log(const std::filesystem::path& run, const std::string& robot);

/// The robot's upper-camera events of the given types, one per frame.
std::vector<Event> read_events(const std::filesystem::path& run, const std::string& robot,
                               const std::vector<std::string>& types);

/// Grey frames of the robot by frame number (empty when not recorded).
std::map<std::uint64_t, cv::Mat> read_frames(const std::filesystem::path& run, const std::string& robot,
                                             const std::vector<RecordedFrame>& frames);

/// Replays a gate over the recorded frames; images are needed only by the
/// image baselines.
std::vector<perception::keyframe::GateScore> replay(const std::vector<RecordedFrame>& frames,
                                                    const perception::keyframe::GateParams& params,
                                                    const std::map<std::uint64_t, cv::Mat>& images);

/// Event recall and keyframe precision. An event counts as detected when a
/// keyframe falls in its window: from `lead_frames` frames before it (the
/// truth calls a robot visible only once enough of it is in the image, and
/// holds a change for 3 frames; perception sees the first part earlier)
/// until the next event or `window_frames` frames after it, whichever comes
/// first (thesis §5.2: a keyframe in the region after the event). A
/// keyframe is explained when it lies in some event's window.
/// The thesis's windows (§5.2) at 30 fps: 2 s after an event, 10 frames before.
inline constexpr int kEventWindowFrames = 60;
inline constexpr int kEventLeadFrames = 10;
/// Our stricter window: an event counts only when a keyframe comes within
/// 0.5 s after it (or in the lead frames before it). With the thesis's 2 s,
/// a fixed rate of one frame in 60 or more often cannot miss an event that
/// is 2 s from the next (issue 9 compares the gate against one).
inline constexpr int kPromptWindowFrames = 15;
/// The events of the moving-object (Figure 5.1) and the stationary-object
/// experiments, as slat-sim names them in events.json.
inline const std::vector<std::string> kMovingObjectEvents{"robot_enters", "robot_leaves", "robot_count_rises"};
inline const std::vector<std::string> kStationaryObjectEvents{"landmarks_change"};

struct EventScore {
  int frames = 0;
  int keyframes = 0;
  double keyframe_ratio = 0;
  int events = 0;
  int detected = 0;
  double recall = 0;
  double precision = 0;
  double mean_delay_frames = 0;  // from the event to its first keyframe, over detected events
};
EventScore score_events(const std::vector<RecordedFrame>& frames, const std::vector<bool>& keyframe,
                        const std::vector<Event>& events, int window_frames, int lead_frames);

/// A fixed rate's event scores averaged over its phases: FixedRateGate (one
/// frame in `every`) started at each of the first `every` frames in turn
/// (every >= 1 and frames not empty, else std::invalid_argument; callers
/// keep every within the frames, where each phase has a keyframe).
/// Where one phase's frames fall against the events is luck; the mean is
/// what the fixed rate does.
struct PhaseMeanScore {
  int every = 1;
  double keyframe_ratio = 0;
  double recall = 0;
  double precision = 0;
  double mean_delay_frames = 0;  // the mean of the phases' means, over those that detected an event
  bool detected_in_a_phase = false;
};
PhaseMeanScore fixed_rate_over_phases(const std::vector<RecordedFrame>& frames, const std::vector<Event>& events,
                                      int every, int window_frames, int lead_frames);

}  // namespace slat::tools::keyframe
