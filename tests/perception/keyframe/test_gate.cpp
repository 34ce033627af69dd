// The gate as a whole (eq. 3.1), its weighting, thresholds, config and baselines.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <optional>

#include "slat/perception/keyframe/baselines.hpp"
#include "slat/perception/keyframe/gate.hpp"
#include "slat/testing/source_tree.hpp"

using namespace slat;
using namespace slat::perception;
using namespace slat::perception::keyframe;

namespace {

std::vector<RobotPoint> a_line(double x) {
  std::vector<RobotPoint> points;
  for (double y = -1000; y <= 1000; y += 20) points.emplace_back(x, y);
  for (double xx = x - 800; xx < x; xx += 20) points.emplace_back(xx, 200);
  return points;
}

GateFrame frame_of(const std::vector<RobotPoint>& moving, const std::vector<RobotPoint>& lines,
                   OdometryPose odometry = {}) {
  GateFrame f;
  f.moving = moving;
  f.lines = lines;
  f.odometry = odometry;
  return f;
}

}  // namespace

TEST(Gate, WeightingFollowsTheThesis) {
  const StillParams still;
  EXPECT_EQ(weighting({}, true, still), 0.0);
  EXPECT_EQ(weighting({}, false, still), 0.0);
  EXPECT_EQ(weighting({0.5, 0, 0.0005}, true, still), 0.0);  // below 1 mm and 1e-3 rad
  EXPECT_EQ(weighting({10, 0, 0}, false, still), 1.0);
  EXPECT_EQ(weighting({0, 0, 0.01}, true, still), 0.5);
}

TEST(Gate, AdaptiveThresholdIsEquationFiveOne) {
  ThresholdParams p;
  p.tau = 0.7;
  EXPECT_EQ(threshold_for(p, true), 0.7);
  p.adaptive = true;
  EXPECT_EQ(threshold_for(p, false), 0.6);
  EXPECT_EQ(threshold_for(p, true), 0.8);
}

TEST(Gate, EquationThreeOneCombinesTheTerms) {
  const auto lines = a_line(2000);
  const std::vector<RobotPoint> robot{{1500, 300}};
  const GateContent keyframe{{}, lines, OdometryPose{}};
  // The robot turned a little: lambda 0.5 with a moving candidate.
  const auto turned_lines = a_line(2100);
  const auto current = frame_of(robot, turned_lines, OdometryPose(0, 0, 0.01));
  EntropyGateParams thesis;
  thesis.stationary_term_alone = false;
  const auto s = entropy_score(keyframe, current, thesis);
  EXPECT_EQ(s.lambda, 0.5);
  EXPECT_NEAR(s.h_mo, 1.0, 1e-12);  // a new robot
  EXPECT_NEAR(s.utility, 0.5 * s.h_mo + 0.5 * s.h_so, 1e-12);
  EXPECT_EQ(s.threshold, 0.6);
  EXPECT_EQ(s.keyframe, s.utility > 0.6);
}

// Eq. 3.1's mean of the terms cannot exceed 0.5 + H_MO / 2 with a moving
// candidate in view: above tau 0.5, a robot standing in the view hides that
// every line in it changed. Our stationary_term_alone (off by default) makes
// such a frame a keyframe.
TEST(Gate, LinesThatAllChangedMakeAKeyframeWithARobotInView) {
  const std::vector<RobotPoint> robot{{1500, 300}};
  const GateContent keyframe{robot, a_line(2000), OdometryPose{}};
  std::vector<RobotPoint> other;  // the head turned: other lines, the same robot
  for (double x = 500; x <= 2500; x += 20) other.emplace_back(x, -600);
  const auto current = frame_of(robot, other, OdometryPose(0, 0, 0.01));
  EntropyGateParams thesis;
  thesis.stationary_term_alone = false;
  const auto mean = entropy_score(keyframe, current, thesis);
  EXPECT_EQ(mean.lambda, 0.5);
  EXPECT_LT(mean.h_mo, 0.1);  // the robot is where it was
  EXPECT_GT(mean.h_so, 0.9);  // the lines are not
  EXPECT_LT(mean.utility, 0.6);
  EXPECT_FALSE(mean.keyframe);
  EntropyGateParams ours;
  ours.stationary_term_alone = true;
  const auto alone = entropy_score(keyframe, current, ours);
  EXPECT_EQ(alone.utility, alone.h_so);
  EXPECT_TRUE(alone.keyframe);
  // The same lines: H_SO is low, and the frame is no keyframe.
  const auto same = entropy_score(keyframe, frame_of(robot, a_line(2000), OdometryPose(0, 0, 0.01)), ours);
  EXPECT_EQ(same.lambda, 0.5);
  EXPECT_LT(same.h_so, 0.6);
  EXPECT_EQ(same.utility, std::max(0.5 * same.h_mo + 0.5 * same.h_so, same.h_so));
  EXPECT_FALSE(same.keyframe);
}

TEST(Gate, FirstFrameIsAKeyframeAndAStillViewIsNot) {
  auto gate = make_gate({});
  const auto lines = a_line(2000);
  const std::vector<RobotPoint> robot{{1500, 300}};
  EXPECT_TRUE(gate->decide(frame_of(robot, lines)).keyframe);
  for (int i = 0; i < 10; ++i) {
    const auto s = gate->decide(frame_of(robot, lines));
    EXPECT_FALSE(s.keyframe);
    EXPECT_EQ(s.utility, 0.0);
    EXPECT_EQ(s.frames_since_keyframe, i + 1);
  }
  // A second robot walks into the view of the still robot.
  const std::vector<RobotPoint> two{{1500, 300}, {2500, -900}};
  const auto s = gate->decide(frame_of(two, lines));
  EXPECT_TRUE(s.keyframe);
  EXPECT_NEAR(s.h_mo, 1.0, 1e-12);
  EXPECT_EQ(s.lambda, 0.0);  // the robot has not moved
  // ...and is now the reference.
  EXPECT_FALSE(gate->decide(frame_of(two, lines)).keyframe);
}

// A referee carried the robot: localization restarts, and the gate takes the
// next frame whatever it shows (the odometry says the robot stood still).
TEST(Gate, ARestartMakesTheNextFrameAKeyframe) {
  const auto lines = a_line(2000);
  auto entropy = make_gate({});
  GateParams every_third;
  every_third.method = GateMethod::fixed_rate;
  every_third.fixed_rate.every = 3;
  auto fixed = make_gate(every_third);
  for (auto* gate : {entropy.get(), fixed.get()}) {
    EXPECT_TRUE(gate->decide(frame_of({}, lines)).keyframe);
    EXPECT_FALSE(gate->decide(frame_of({}, lines)).keyframe);
    gate->restart();
    const auto s = gate->decide(frame_of({}, lines));
    EXPECT_TRUE(s.keyframe);
    EXPECT_EQ(s.frames_since_keyframe, 0);
    EXPECT_FALSE(gate->decide(frame_of({}, lines)).keyframe);  // and the reference again
  }
}

TEST(Gate, AtMostMaxFramesBetweenKeyframesWhenAsked) {
  GateParams params;
  params.entropy.max_frames_between = 5;
  auto gate = make_gate(params);
  const auto lines = a_line(2000);
  EXPECT_TRUE(gate->decide(frame_of({}, lines)).keyframe);
  // A still view: the thesis's gate alone passes nothing more (see above).
  for (int round = 0; round < 3; ++round) {
    for (int i = 1; i < 5; ++i) EXPECT_FALSE(gate->decide(frame_of({}, lines)).keyframe) << round << "/" << i;
    const auto s = gate->decide(frame_of({}, lines));
    EXPECT_TRUE(s.keyframe);
    EXPECT_EQ(s.utility, 0.0);  // the score is still the view's, only the decision is forced
    EXPECT_EQ(s.frames_since_keyframe, 5);
  }
}

TEST(Gate, NoKeyframeSoonerThanMinFramesBetweenWhenAsked) {
  // Lines in view every other frame (a walking robot, so lambda = 1): the
  // thesis's gate passes every frame, each unlike the one before.
  const std::vector<std::vector<RobotPoint>> views{a_line(2000), {}};
  for (const int min_gap : {0, 3}) {
    GateParams params;
    params.entropy.min_frames_between = min_gap;
    auto gate = make_gate(params);
    std::vector<int> keyframes;
    for (int i = 0; i < 10; ++i) {
      const auto s = gate->decide(frame_of({}, views[static_cast<std::size_t>(i % 2)], OdometryPose{i * 10.0, 0, 0}));
      if (s.keyframe) keyframes.push_back(i);
      if (i == 1) {  // changed; with the gap held back
        EXPECT_GT(s.utility, s.threshold);
        EXPECT_EQ(s.keyframe, min_gap == 0);
      }
    }
    if (min_gap == 0) {
      EXPECT_EQ(keyframes.size(), 10u);
    } else {
      EXPECT_EQ(keyframes, (std::vector<int>{0, 3, 6, 9}));
    }
  }
  // The walk rule waits for it too (e_t never passes tau 0.99 here).
  for (const int min_gap : {0, 3}) {
    GateParams params;
    params.entropy.threshold.tau = 0.99;
    params.entropy.min_frames_between = min_gap;
    params.entropy.max_walk_between_mm = 5;
    auto gate = make_gate(params);
    const auto lines = a_line(2000);
    std::vector<int> keyframes;
    for (int i = 0; i < 7; ++i) {
      if (gate->decide(frame_of({}, lines, OdometryPose{i * 10.0, 0, 0})).keyframe) keyframes.push_back(i);
    }
    const std::vector<int> expected = min_gap == 0 ? std::vector<int>{0, 1, 2, 3, 4, 5, 6} : std::vector<int>{0, 3, 6};
    EXPECT_EQ(keyframes, expected);
  }
}

TEST(Gate, MinAndMaxFramesBetweenTogetherAndARestartWithinTheGap) {
  GateParams params;
  params.entropy.min_frames_between = 3;
  params.entropy.max_frames_between = 5;
  auto gate = make_gate(params);
  const auto lines = a_line(2000);
  std::vector<int> keyframes;
  for (int i = 0; i < 11; ++i) {
    if (gate->decide(frame_of({}, lines)).keyframe) keyframes.push_back(i);  // a still view: the cap alone
  }
  EXPECT_EQ(keyframes, (std::vector<int>{0, 5, 10}));
  // A referee's placement: the next frame is a keyframe, however soon.
  EXPECT_FALSE(gate->decide(frame_of({}, lines)).keyframe);
  gate->restart();
  EXPECT_TRUE(gate->decide(frame_of({}, lines)).keyframe);
}

TEST(Gate, AKeyframeOnceTheRobotWalkedMaxWalkBetweenWhenAsked) {
  // Walking towards a line, each frame registered against the keyframe:
  // the thesis's gate passes nothing, while odometry drifts with the way.
  for (const double cap : {0.0, 100.0}) {
    GateParams params;
    params.entropy.max_walk_between_mm = cap;
    auto gate = make_gate(params);
    EXPECT_TRUE(gate->decide(frame_of({}, a_line(2000))).keyframe);
    for (int i = 1; i <= 3; ++i) {
      EXPECT_FALSE(gate->decide(frame_of({}, a_line(2000 - 25 * i), OdometryPose(25 * i, 0, 0))).keyframe) << i;
    }
    EXPECT_EQ(gate->decide(frame_of({}, a_line(1900), OdometryPose(100, 0, 0))).keyframe, cap > 0) << "cap " << cap;
  }
  // Turning on the spot counts by its own cap.
  GateParams turning;
  turning.entropy.max_turn_between_rad = 0.3;
  auto gate = make_gate(turning);
  EXPECT_TRUE(gate->decide(frame_of({}, {})).keyframe);
  EXPECT_FALSE(gate->decide(frame_of({}, {}, OdometryPose(0, 0, 0.2))).keyframe);
  EXPECT_TRUE(gate->decide(frame_of({}, {}, OdometryPose(0, 0, -0.3))).keyframe);
}

TEST(Gate, WalkingPastNewLinesMakesAKeyframe) {
  auto gate = make_gate({});
  const auto lines = a_line(2000), lines_closer = a_line(1900);
  EXPECT_TRUE(gate->decide(frame_of({}, lines)).keyframe);
  // The same lines seen after 100 mm forward: registered, no keyframe.
  EXPECT_FALSE(gate->decide(frame_of({}, lines_closer, OdometryPose(100, 0, 0))).keyframe);
  // Another composition of lines: ICP cannot explain it.
  std::vector<RobotPoint> other;
  for (double x = 500; x <= 2500; x += 20) other.emplace_back(x, -600);
  const auto s = gate->decide(frame_of({}, other, OdometryPose(200, 0, 0)));
  EXPECT_EQ(s.lambda, 1.0);
  EXPECT_TRUE(s.keyframe) << "H_SO " << s.h_so;
}

TEST(GateParams, LoadsTheShippedConfig) {
  const auto p = load_gate_params(slat::test::config_dir());
  EXPECT_EQ(p.method, GateMethod::entropy);
  EXPECT_EQ(p.entropy.moving.max_speed_mm_s, 300);
  EXPECT_EQ(p.entropy.moving.predicted_range_mm, 900);
  EXPECT_FALSE(p.entropy.threshold.adaptive);
  EXPECT_FALSE(p.entropy.stationary_term_alone);
  EXPECT_TRUE(parse_gate_params(core::ConfigNode::parse("entropy:\n  stationary_term_alone: true\n", "k.yaml"))
                  .entropy.stationary_term_alone);
}

TEST(GateParams, ReadsAdaptiveAndRefusesBadValues) {
  auto p = parse_gate_params(core::ConfigNode::parse("entropy:\n  threshold: adaptive\n", "k.yaml"));
  EXPECT_TRUE(p.entropy.threshold.adaptive);
  p = parse_gate_params(core::ConfigNode::parse("method: orb\norb:\n  max_frames: 12\n", "k.yaml"));
  EXPECT_EQ(p.method, GateMethod::orb);
  EXPECT_EQ(p.orb.max_frames, 12);
  const auto error_of = [](const std::string& yaml) {
    try {
      parse_gate_params(core::ConfigNode::parse(yaml, "k.yaml"));
    } catch (const core::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("entropy:\n  threshold: 1.5\n").find("k.yaml:2: entropy.threshold"), std::string::npos)
      << error_of("entropy:\n  threshold: 1.5\n");
  EXPECT_NE(error_of("entropy:\n  pr: 900\n").find("unknown key"), std::string::npos);
  EXPECT_NE(error_of("method: sift\n").find("method"), std::string::npos);
  EXPECT_NE(error_of("entropy:\n  epsilon: -1\n").find("epsilon"), std::string::npos);
  EXPECT_NE(error_of("entropy:\n  max_frames_between: -3\n").find("k.yaml:2: entropy.max_frames_between"),
            std::string::npos);
  EXPECT_EQ(parse_gate_params(core::ConfigNode::parse("entropy:\n  max_frames_between: 15\n", "k.yaml"))
                .entropy.max_frames_between,
            15);
  EXPECT_NE(error_of("entropy:\n  min_frames_between: -1\n").find("k.yaml:2: entropy.min_frames_between"),
            std::string::npos);
  EXPECT_NE(error_of("entropy:\n  max_frames_between: 5\n  min_frames_between: 6\n")
                .find("k.yaml:3: entropy.min_frames_between: is 6, above max_frames_between (5)"),
            std::string::npos)
      << error_of("entropy:\n  max_frames_between: 5\n  min_frames_between: 6\n");
  EXPECT_NE(error_of("entropy:\n  max_walk_between_mm: -1\n").find("k.yaml:2: entropy.max_walk_between_mm"),
            std::string::npos);
  EXPECT_EQ(parse_gate_params(core::ConfigNode::parse("entropy:\n  max_turn_between_rad: 0.2\n", "k.yaml"))
                .entropy.max_turn_between_rad,
            0.2);
}

TEST(Baselines, FixedRatePassesEveryNthFrame) {
  GateParams p;
  p.method = GateMethod::fixed_rate;
  p.fixed_rate.every = 3;
  auto gate = make_gate(p);
  std::string pattern;
  for (int i = 0; i < 10; ++i) pattern += gate->decide({}).keyframe ? 'K' : '.';
  EXPECT_EQ(pattern, "K..K..K..K");
}

TEST(Baselines, HistogramSeesBrightnessNotPlace) {
  cv::Mat grey(240, 320, CV_8UC1, cv::Scalar(90));
  cv::rectangle(grey, {100, 100, 60, 60}, cv::Scalar(220), cv::FILLED);
  cv::Mat moved(240, 320, CV_8UC1, cv::Scalar(90));
  cv::rectangle(moved, {200, 40, 60, 60}, cv::Scalar(220), cv::FILLED);
  cv::Mat bigger(240, 320, CV_8UC1, cv::Scalar(90));
  cv::rectangle(bigger, {50, 50, 200, 150}, cv::Scalar(220), cv::FILLED);
  GateParams p;
  p.method = GateMethod::histogram;
  auto gate = make_gate(p);
  ASSERT_TRUE(gate->needs_image());
  GateFrame f;
  f.grey = grey;
  EXPECT_TRUE(gate->decide(f).keyframe);
  f.grey = moved;  // the same histogram: the thesis's Figure 4.2 failure
  EXPECT_FALSE(gate->decide(f).keyframe);
  f.grey = bigger;
  EXPECT_TRUE(gate->decide(f).keyframe);
}

TEST(Baselines, OrbTracksTheSameImageAndLosesAnother) {
  cv::Mat textured(480, 640, CV_8UC1);
  cv::randu(textured, 0, 255);
  cv::GaussianBlur(textured, textured, {5, 5}, 1.5);
  cv::Mat other(480, 640, CV_8UC1);
  cv::randu(other, 0, 255);
  cv::GaussianBlur(other, other, {5, 5}, 1.5);
  GateParams p;
  p.method = GateMethod::orb;
  p.orb.max_frames = 5;
  auto gate = make_gate(p);
  GateFrame f;
  f.grey = textured;
  EXPECT_TRUE(gate->decide(f).keyframe);
  const auto same = gate->decide(f);
  EXPECT_FALSE(same.keyframe);
  EXPECT_LT(same.utility, 0.05);
  f.grey = other;
  const auto lost = gate->decide(f);
  EXPECT_TRUE(lost.keyframe);
  EXPECT_GT(lost.utility, 0.5);
  for (int i = 1; i < 5; ++i) EXPECT_FALSE(gate->decide(f).keyframe);
  EXPECT_TRUE(gate->decide(f).keyframe) << "after max_frames";
  GateFrame no_image;
  EXPECT_THROW(gate->decide(no_image), std::invalid_argument);
}

TEST(Gate, TheGateScoresEachFrameLikeEntropyScoreAgainstItsKeyframe) {
  // The gate keeps its keyframe's k-d tree and line normals; every decision
  // must be what a one-off entropy_score against the keyframe's candidates gives.
  GateParams p;
  p.entropy.threshold.tau = 0.3;
  auto gate = make_gate(p);
  std::optional<GateContent> keyframe;
  int keyframes = 0;
  for (int i = 0; i < 12; ++i) {
    const auto lines = a_line(2000 - 25.0 * i + (i % 4 == 3 ? 300 : 0));
    const std::vector<RobotPoint> robots{{1500.0 + 10 * i, 300}, {2500, -900.0 + 90 * i}};
    const OdometryPose odometry(25.0 * i, 0, 0.002 * i);
    const auto frame = frame_of(robots, lines, odometry);
    const auto s = gate->decide(frame);
    if (keyframe) {
      const auto expected = entropy_score(*keyframe, frame, p.entropy);
      EXPECT_EQ(s.keyframe, expected.keyframe) << "frame " << i;
      EXPECT_EQ(s.utility, expected.utility) << "frame " << i;
      EXPECT_EQ(s.h_mo, expected.h_mo) << "frame " << i;
      EXPECT_EQ(s.h_so, expected.h_so) << "frame " << i;
      EXPECT_EQ(s.stationary.icp_error_mm, expected.stationary.icp_error_mm) << "frame " << i;
    }
    if (s.keyframe) {
      keyframe = GateContent{robots, lines, odometry};
      ++keyframes;
    }
  }
  EXPECT_GT(keyframes, 1);  // the reference changed on the way
  EXPECT_LT(keyframes, 12);
}
