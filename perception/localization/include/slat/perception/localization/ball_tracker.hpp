#pragma once
// The ball: an independent tracker (§3.2.4; the ball moves much faster than
// the robots) in the field frame with two models, as the ball filters of
// SPL teams have them: rolling, (x, y, vx, vy) at constant velocity with
// rolling friction (a constant deceleration until it stops), and resting,
// (x, y) with a small random walk. Each measurement updates both. While
// the rolling model's velocity is significant the ball rolls and the
// resting model goes along with it; otherwise the ball rests and the
// resting model, which has integrated every sighting since it stopped, is
// the estimate. A ball that lies still so keeps the exactness of a close
// sighting for as long as it lies there (the robot's upper camera loses it
// before its feet reach it), where the rolling model alone forgets it
// within a second and follows a far teammate's rougher measurements. Fed by
// the own ball measurements and the teammates', each placed on the field
// with its observer's pose and covariance.
//
// The ball stays on the carpet: where the prediction takes it over the
// carpet's edge, it bounces back (edge_restitution). Unseen, it would
// otherwise roll on through the boards (a ball that went into the goal and
// came back off the boards was estimated 400 mm behind them).
//
// The own robot's kick is a control input: at its contact time the rolling
// model restarts where the ball lay, with the kick's velocity and its
// uncertainty, so that the next sighting, maybe half a second later (the
// ball leaves below the camera), only has to correct the kick's speed.
//
// Late measurements (teammates') are applied at their stamp: the tracker
// keeps the state after each event (measurement or kick) of the last
// history_s seconds and the events themselves; a late one restores the
// last state before its stamp and re-applies it and every later event in
// stamp order.
#include "slat/core/field.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/core/time.hpp"
#include "slat/perception/localization/augmented_ekf.hpp"
#include "slat/perception/localization/params.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <deque>
#include <optional>
#include <utility>
#include <variant>

namespace slat::perception::localization {

/// A ball position in the field frame with its covariance.
struct BallMeasurement {
  core::Nanoseconds stamp = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
};

/// Places a polar measurement of robot `observer` (pose and its covariance)
/// on the field, with the observer's uncertainty propagated into it.
BallMeasurement ball_in_field(core::Nanoseconds stamp, const core::RobotPose& observer,
                              const Eigen::Matrix3d& observer_covariance, const PolarMeasurement& m);

/// The own robot kicked the ball at `stamp`: it leaves where it lay with
/// this velocity (field frame) and covariance.
struct BallKick {
  core::Nanoseconds stamp = 0;
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  Eigen::Matrix2d velocity_covariance = Eigen::Matrix2d::Identity();
};

/// Where a ball's centre can be: on the carpet, a radius from its edge.
core::FieldRect ball_area(const core::FieldModel& field);

class BallTracker {
 public:
  BallTracker(const BallParams& params, const core::FieldRect& area) : params_(params), area_(area) {}

  /// Moves the estimate to `now` (every frame); stamps only go forward.
  void predict(core::Nanoseconds now);
  /// Applies a measurement at its stamp (re-applying later ones if it is
  /// late). False if it was dropped: older than the history.
  bool update(const BallMeasurement& m);
  /// The own kick at its stamp (late ones as late measurements). False if
  /// it was dropped: no ball, or older than the history.
  bool kick(const BallKick& k);
  /// Forgets the ball.
  void reset();

  bool valid() const { return current_.valid; }
  core::Nanoseconds stamp() const { return now_; }
  core::Nanoseconds last_seen() const { return current_.last_seen; }
  /// (x, y, vx, vy) of the more probable model (resting: no velocity).
  Eigen::Vector4d state() const;
  Eigen::Matrix4d covariance() const;
  /// The ball's position and its covariance at a past `stamp` (as the
  /// history estimated it then, with what was known by then), or nullopt
  /// before the history or without a ball then.
  std::optional<std::pair<Eigen::Vector2d, Eigen::Matrix2d>> position_at(core::Nanoseconds stamp) const;
  /// Whether the ball lies still (the estimate is the resting model's).
  bool resting() const { return !current_.rolling; }
  /// Squared Mahalanobis distance of the last accepted measurement (of the
  /// more probable model).
  double last_nis() const { return current_.last_nis; }

 private:
  struct Estimate {
    core::Nanoseconds stamp = 0;
    bool valid = false;
    Eigen::Vector4d x = Eigen::Vector4d::Zero();  // rolling
    Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
    Eigen::Vector2d rest = Eigen::Vector2d::Zero();  // resting
    Eigen::Matrix2d rest_P = Eigen::Matrix2d::Identity();
    bool rolling = false;  // which model is the estimate
    std::size_t misses = 0;
    core::Nanoseconds last_seen = 0;
    double last_nis = 0.0;
  };

  /// A measurement or a kick, kept for re-application.
  using Event = std::variant<BallMeasurement, BallKick>;
  static core::Nanoseconds stamp_of(const Event& event);

  void predict_estimate(Estimate& e, core::Nanoseconds to) const;
  void apply(Estimate& e, const Event& event) const;
  void apply(Estimate& e, const BallMeasurement& m) const;
  void apply(Estimate& e, const BallKick& k) const;
  bool insert(const Event& event);
  void start(Estimate& e, const BallMeasurement& m) const;
  void forget_before(core::Nanoseconds stamp);
  bool rolls(const Estimate& e) const;
  /// The rolling model's step over dt (friction, white acceleration).
  void roll(Estimate& e, double dt) const;
  void bounce_off_the_edge(Estimate& e) const;

  BallParams params_;
  core::FieldRect area_;
  Estimate current_;
  core::Nanoseconds now_ = 0;
  std::deque<Event> events_;    // stamp order
  std::deque<Estimate> after_;  // after_[i]: the estimate after events_[i]
};

}  // namespace slat::perception::localization
