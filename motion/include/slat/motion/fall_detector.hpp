#pragma once
// Fall detection from the IMU's body angles (LoLA "Angles": roll, pitch, rad)
// and gyroscope: a fall starts when the body tilts past a limit or rotates
// fast while tilted; the robot lies once the tilt is near horizontal and the
// body has been still for a while, on its front (pitch > 0) or back.
#include "slat/motion/action.hpp"

namespace slat::motion {

struct FallParams {
  double tilt_limit_rad = 0.75;       // about 43 deg from upright
  double tilting_rad = 0.4;           // with a fast rotation: falling
  double fast_rate_rad_s = 1.5;
  double lying_rad = 1.2;             // tilt of a lying body
  double still_rate_rad_s = 0.3;
  double still_for_s = 0.6;
};


class FallDetector {
 public:
  explicit FallDetector(FallParams params = {}) : params_(params) {}
  FallState update(double roll, double pitch, double gyro_x, double gyro_y, double dt_s);
  FallState state() const { return state_; }
  /// After a get-up: upright again.
  void reset() { state_ = FallState::upright; still_s_ = 0; }

 private:
  FallParams params_;
  FallState state_ = FallState::upright;
  double still_s_ = 0;
};

}  // namespace slat::motion
