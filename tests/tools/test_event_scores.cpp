// Event recall of the keyframe experiments (tools/keyframe/run_log): the
// windows, and a fixed rate averaged over its phases, against counts done by
// hand.
#include <gtest/gtest.h>

#include "run_log.hpp"

namespace slat::tools::keyframe {
namespace {

std::vector<RecordedFrame> frames(int n) {
  std::vector<RecordedFrame> f(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    f[static_cast<std::size_t>(i)].frame = static_cast<std::uint64_t>(i);
    f[static_cast<std::size_t>(i)].t_s = i / 30.0;
  }
  return f;
}

TEST(EventScores, AFixedRateIsAveragedOverItsPhases) {
  const auto f = frames(100);
  const std::vector<Event> events{{50 / 30.0, 50, "robot_enters"}};
  // One frame in 10 and a window of frames 50-54: phases 0-4 have a keyframe
  // in it (at 50 + phase, so 0-4 frames late), phases 5-9 do not.
  const auto prompt = fixed_rate_over_phases(f, events, 10, 5, 0);
  EXPECT_EQ(prompt.every, 10);
  EXPECT_DOUBLE_EQ(prompt.keyframe_ratio, 0.1);
  EXPECT_DOUBLE_EQ(prompt.recall, 0.5);
  EXPECT_DOUBLE_EQ(prompt.mean_delay_frames, 2.0);  // over the phases that detected it
  EXPECT_DOUBLE_EQ(prompt.precision, 0.05);         // 1 of 10 keyframes in half the phases
  // The thesis's 2 s window (and 10 frames before): every phase hits it.
  const auto thesis = fixed_rate_over_phases(f, events, 10, kEventWindowFrames, kEventLeadFrames);
  EXPECT_DOUBLE_EQ(thesis.recall, 1.0);
  EXPECT_THROW(fixed_rate_over_phases(f, events, 0, 5, 0), std::invalid_argument);
}

TEST(EventScores, TheShortWindowMissesAKeyframeThatTheThesisWindowTakes) {
  const auto f = frames(200);
  const std::vector<Event> events{{50 / 30.0, 50, "robot_enters"}};
  std::vector<bool> keyframe(f.size(), false);
  keyframe[0] = true;
  keyframe[80] = true;  // 1 s after the event
  EXPECT_DOUBLE_EQ(score_events(f, keyframe, events, kEventWindowFrames, kEventLeadFrames).recall, 1.0);
  const auto prompt = score_events(f, keyframe, events, kPromptWindowFrames, kEventLeadFrames);
  EXPECT_DOUBLE_EQ(prompt.recall, 0.0);
  EXPECT_DOUBLE_EQ(prompt.precision, 0.0);
  keyframe[55] = true;
  const auto caught = score_events(f, keyframe, events, kPromptWindowFrames, kEventLeadFrames);
  EXPECT_DOUBLE_EQ(caught.recall, 1.0);
  EXPECT_DOUBLE_EQ(caught.mean_delay_frames, 5.0);
}

TEST(EventScores, AnEventCutShortByTheNextCanBeMissedEvenByOneFrameInThirty) {
  // Events at frames 50 and 55: the first one's window is frames 40-54
  // (10 before it, until the next), which one frame in 30 starting at 0
  // (keyframes 0, 30, 60, ...) misses; the second one's, 51-114, it hits.
  const auto f = frames(200);
  const std::vector<Event> events{{50 / 30.0, 50, "robot_enters"}, {55 / 30.0, 55, "robot_leaves"}};
  std::vector<bool> keyframe(f.size(), false);
  for (std::size_t i = 0; i < f.size(); i += 30) keyframe[i] = true;
  const auto s = score_events(f, keyframe, events, kEventWindowFrames, kEventLeadFrames);
  EXPECT_EQ(s.detected, 1);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  EXPECT_DOUBLE_EQ(s.mean_delay_frames, 5.0);  // frame 60, 5 after the second event
  // Over all 30 phases, the first event's 15 frames are hit in 15 phases.
  EXPECT_NEAR(fixed_rate_over_phases(f, events, 30, kEventWindowFrames, kEventLeadFrames).recall, (15.0 / 30 + 1) / 2,
              1e-12);
  EXPECT_THROW(fixed_rate_over_phases({}, events, 3, 5, 0), std::invalid_argument);
}

}  // namespace
}  // namespace slat::tools::keyframe
