#pragma once
// What a camera covered at a keyframe, in the observer's robot frame: a track
// whose prediction falls inside and that no measurement hit should have been
// seen and was not, and loses log-odds. Teammates send theirs with their
// measurements.

namespace slat::perception::localization {

struct ViewCone {
  double centre_bearing_rad = 0.0;
  double half_angle_rad = 0.5;
  double max_range_mm = 4500.0;
};

}  // namespace slat::perception::localization
