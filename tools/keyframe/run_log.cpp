#include "run_log.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <fstream>
#include <set>
#include <stdexcept>

namespace slat::tools::keyframe {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::vector<perception::RobotPoint> points_of(const json& list) {
  std::vector<perception::RobotPoint> points;
  for (const auto& p : list) points.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
  return points;
}

perception::keyframe::OdometryPose pose_of(const json& j) {
  return {j.at("x").get<double>(), j.at("y").get<double>(), j.at("theta").get<double>()};
}

}  // namespace

std::vector<RecordedFrame> read_gate_log(const fs::path& run, const std::string& robot) {
  const auto file = run / "keyframes" / ("robot_" + robot + ".jsonl");
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::vector<RecordedFrame> frames;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    try {
      const auto j = json::parse(line);
      if (!j.contains("gate") || !j.contains("lines") || !j.contains("moving")) continue;
      RecordedFrame f;
      f.t_s = j.at("t").get<double>();
      f.frame = j.at("frame").get<std::uint64_t>();
      f.keyframe = j.at("keyframe").get<int>() != 0;
      f.content.moving = points_of(j.at("moving"));
      f.content.lines = points_of(j.at("lines"));
      const auto& gate = j.at("gate");
      f.content.odometry = pose_of(gate.at("odometry"));
      f.self_velocity = {gate.at("self_vx_mm_s").get<double>(), gate.at("self_vy_mm_s").get<double>()};
      frames.push_back(std::move(f));
    } catch (const json::exception& e) {
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": " + e.what());
    }
  }
  return frames;
}

std::vector<Event> read_events(const fs::path& run, const std::string& robot, const std::vector<std::string>& types) {
  const auto file = run / "events.json";
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  const auto all = json::parse(in);
  const auto dot = robot.find('_');
  const int team = std::stoi(robot.substr(0, dot)), player = std::stoi(robot.substr(dot + 1));
  std::vector<Event> events;
  std::set<std::uint64_t> seen;
  for (const auto& e : all) {
    if (e.at("team") != team || e.at("player") != player || e.at("camera") != "upper") continue;
    const auto type = e.at("type").get<std::string>();
    if (std::find(types.begin(), types.end(), type) == types.end()) continue;
    const auto frame = e.at("frame").get<std::uint64_t>();
    if (!seen.insert(frame).second) continue;  // several changes in one frame are one event
    events.push_back({e.at("t").get<double>(), frame, type});
  }
  std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.frame < b.frame; });
  return events;
}

std::map<std::uint64_t, cv::Mat> read_frames(const fs::path& run, const std::string& robot,
                                             const std::vector<RecordedFrame>& frames) {
  std::map<std::uint64_t, cv::Mat> images;
  const auto folder = run / "frames" / ("robot_" + robot);
  if (!fs::exists(folder)) return images;
  for (const auto& f : frames) {
    auto grey = cv::imread((folder / (std::to_string(f.frame) + ".png")).string(), cv::IMREAD_GRAYSCALE);
    if (!grey.empty()) images.emplace(f.frame, std::move(grey));
  }
  return images;
}

std::vector<perception::keyframe::GateScore> replay(const std::vector<RecordedFrame>& frames,
                                                    const perception::keyframe::GateParams& params,
                                                    const std::map<std::uint64_t, cv::Mat>& images) {
  auto gate = perception::keyframe::make_gate(params);
  std::vector<perception::keyframe::GateScore> scores;
  scores.reserve(frames.size());
  for (const auto& f : frames) {
    perception::keyframe::GateFrame g{f.content.moving, f.content.lines, f.content.odometry, f.self_velocity, {}};
    if (gate->needs_image()) {
      const auto image = images.find(f.frame);
      if (image == images.end()) {
        throw std::runtime_error("frame " + std::to_string(f.frame) +
                                 ": no recorded image (run slat-team with --record-frames)");
      }
      g.grey = image->second;
    }
    scores.push_back(gate->decide(g));
  }
  return scores;
}

EventScore score_events(const std::vector<RecordedFrame>& frames, const std::vector<bool>& keyframe,
                        const std::vector<Event>& events, int window_frames, int lead_frames) {
  EventScore s;
  s.frames = static_cast<int>(frames.size());
  s.keyframes = static_cast<int>(std::count(keyframe.begin(), keyframe.end(), true));
  s.keyframe_ratio = s.frames > 0 ? static_cast<double>(s.keyframes) / s.frames : 0.0;
  // Per event the index range [first, last) of this robot's frames in its window.
  std::vector<char> explained(frames.size(), 0);
  double delay_sum = 0;
  const auto index_of = [&](std::uint64_t frame) {
    return static_cast<std::size_t>(std::lower_bound(frames.begin(), frames.end(), frame,
                                                     [](const RecordedFrame& f, std::uint64_t n) { return f.frame < n; }) -
                                    frames.begin());
  };
  for (std::size_t e = 0; e < events.size(); ++e) {
    const std::size_t at = index_of(events[e].frame);
    if (at >= frames.size()) continue;  // after the last scored frame
    std::size_t last = std::min(frames.size(), at + static_cast<std::size_t>(window_frames));
    if (e + 1 < events.size()) last = std::min(last, std::max(at + 1, index_of(events[e + 1].frame)));
    std::size_t first = at >= static_cast<std::size_t>(lead_frames) ? at - static_cast<std::size_t>(lead_frames) : 0;
    if (e > 0) first = std::max(first, index_of(events[e - 1].frame) + 1);
    ++s.events;
    std::optional<std::size_t> first_keyframe;
    for (std::size_t i = first; i < last; ++i) {
      if (!keyframe[i]) continue;
      if (!first_keyframe) first_keyframe = i;
      explained[i] = 1;
    }
    if (first_keyframe) {
      ++s.detected;
      delay_sum += static_cast<double>(*first_keyframe) - static_cast<double>(at);
    }
  }
  s.mean_delay_frames = s.detected > 0 ? delay_sum / s.detected : 0.0;
  s.recall = s.events > 0 ? static_cast<double>(s.detected) / s.events : 1.0;
  int explained_keyframes = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) explained_keyframes += keyframe[i] && explained[i];
  s.precision = s.keyframes > 0 ? static_cast<double>(explained_keyframes) / s.keyframes : 0.0;
  return s;
}

PhaseMeanScore fixed_rate_over_phases(const std::vector<RecordedFrame>& frames, const std::vector<Event>& events,
                                      int every, int window_frames, int lead_frames) {
  if (every < 1) throw std::invalid_argument("fixed rate: every must be at least 1, not " + std::to_string(every));
  if (frames.empty()) throw std::invalid_argument("fixed rate: no frames to score");
  perception::keyframe::GateParams params;
  params.method = perception::keyframe::GateMethod::fixed_rate;
  params.fixed_rate.every = every;
  PhaseMeanScore m;
  m.every = every;
  int phases_with_delay = 0;
  double ratio_sum = 0, recall_sum = 0, precision_sum = 0;
  for (int phase = 0; phase < every; ++phase) {
    // The gate ignores the frame's content: frames before the phase are not
    // shown to it, so its first keyframe is frame `phase`.
    auto gate = perception::keyframe::make_gate(params);
    std::vector<bool> keyframe(frames.size(), false);
    for (std::size_t i = static_cast<std::size_t>(phase); i < frames.size(); ++i) {
      keyframe[i] = gate->decide(perception::keyframe::GateFrame{}).keyframe;
    }
    const auto s = score_events(frames, keyframe, events, window_frames, lead_frames);
    ratio_sum += s.keyframe_ratio;
    recall_sum += s.recall;
    precision_sum += s.precision;
    if (s.detected > 0) {
      m.mean_delay_frames += s.mean_delay_frames;
      ++phases_with_delay;
    }
  }
  m.keyframe_ratio = ratio_sum / every;
  m.recall = recall_sum / every;
  m.precision = precision_sum / every;
  m.detected_in_a_phase = phases_with_delay > 0;
  if (phases_with_delay > 0) m.mean_delay_frames /= phases_with_delay;
  return m;
}

}  // namespace slat::tools::keyframe
