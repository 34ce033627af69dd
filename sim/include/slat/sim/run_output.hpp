#pragma once
// What slat-sim writes to the run folder:
//   truth/robot_T_P.tum, truth/ball.tum  true trajectories (TUM: t x y z qx qy qz qw,
//                                        field frame, metres, t in s from the start)
//   odometry/robot_T_P.tum              each stack robot's odometry placed at its start pose
//   truth/visibility.jsonl              per camera frame: what the camera sees
//   events.json                         view events derived from it (keyframe experiments)
//   behavior/robot_T_P.jsonl            what each stack robot's behavior does (game state, role,
//                                        state, target), at each change and twice a second
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slat/core/pose2d.hpp"
#include "slat/sim/render/renderer.hpp"

namespace slat::sim {

/// Appends poses to a TUM trajectory file.
class TumWriter {
 public:
  explicit TumWriter(const std::filesystem::path& file);
  template <class From>
  void write(double t_s, const core::Pose2D<core::FieldFrame, From>& pose) {
    write_raw(t_s, pose.x(), pose.y(), pose.theta());
  }
  void write_raw(double t_s, double x_mm, double y_mm, double theta_rad);

 private:
  std::ofstream out_;
};

/// One observation of a camera, as the events are derived from it.
struct CameraObservation {
  double t_s = 0;
  int team = 0, player = 0;
  std::string camera;
  std::uint64_t frame = 0;
  std::set<std::pair<int, int>> robots;  // robots seen (enough of them to detect)
  std::set<std::string> landmark_types;  // kinds of landmarks seen
};

/// Turns the visibility of each camera into events: a robot enters or leaves
/// the view, the number of visible robots rises, the landmark composition
/// changes. A change must hold for `hold` frames to count (no flicker).
class EventDetector {
 public:
  explicit EventDetector(int hold_frames = 3) : hold_(hold_frames) {}
  void observe(const CameraObservation& o);
  const nlohmann::json& events() const { return events_; }

 private:
  struct Track {
    CameraObservation stable;
    CameraObservation candidate;
    int candidate_frames = 0;
    bool started = false;
  };
  void emit(const CameraObservation& before, const CameraObservation& now);
  int hold_;
  std::map<std::string, Track> tracks_;
  nlohmann::json events_ = nlohmann::json::array();
};

/// The visibility of one camera frame, as JSON, in the observer's frame too.
nlohmann::json visibility_json(const CameraObservation& o, const render::Visibility& v,
                               const core::RobotPose& observer);
/// What the event detector takes from a camera frame's visibility.
CameraObservation observation_of(const render::Visibility& v, double t_s, int team, int player,
                                 const std::string& camera, std::uint64_t frame);

}  // namespace slat::sim
