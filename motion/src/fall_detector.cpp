#include "slat/motion/fall_detector.hpp"

#include <algorithm>
#include <cmath>

namespace slat::motion {

FallState FallDetector::update(double roll, double pitch, double gyro_x, double gyro_y, double dt_s) {
  const double tilt = std::max(std::abs(roll), std::abs(pitch));
  const double rate = std::hypot(gyro_x, gyro_y);
  if (state_ == FallState::upright) {
    if (tilt > params_.tilt_limit_rad || (tilt > params_.tilting_rad && rate > params_.fast_rate_rad_s)) {
      state_ = FallState::falling;
      still_s_ = 0;
    }
    return state_;
  }
  if (state_ == FallState::falling) {
    still_s_ = (tilt > params_.lying_rad && rate < params_.still_rate_rad_s) ? still_s_ + dt_s : 0.0;
    if (still_s_ >= params_.still_for_s) {
      state_ = pitch > 0 ? FallState::lying_front : FallState::lying_back;
    }
  }
  return state_;
}

}  // namespace slat::motion
