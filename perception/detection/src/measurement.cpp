#include "slat/perception/detection/detection.hpp"

#include <cmath>

namespace slat::perception::detection {

RangeBearing measure(const RobotPoint& p, const MeasurementNoise& noise, double fx) {
  const double range = p.norm();
  const double sigma_range = noise.range_base_mm + noise.range_per_mm2 * range * range;
  // A pixel error turns into a bearing error of about pixel / fx, on top of
  // the camera's own angular uncertainty (head joints, torso sway).
  const double sigma_bearing = noise.bearing_base_rad + (fx > 0.0 ? noise.pixel_sigma_px / fx : 0.0);
  RangeBearing m;
  m.range_mm = static_cast<float>(range);
  m.bearing_rad = static_cast<float>(p.angle());
  m.var_range = static_cast<float>(sigma_range * sigma_range);
  m.var_bearing = static_cast<float>(sigma_bearing * sigma_bearing);
  m.cov_range_bearing = 0.0f;  // independent error sources
  return m;
}

}  // namespace slat::perception::detection
