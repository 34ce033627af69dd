#pragma once
// What a keyframe's detections or a teammate's message are turned into
// before association: polar measurements of landmarks, lines and robots,
// each with its observer's robot slot, their noise widened for the camera's
// error correlated in time.
#include "slat/net/team_measurement.hpp"
#include "slat/perception/localization/augmented_ekf.hpp"
#include "slat/perception/localization/ball_tracker.hpp"
#include "slat/perception/localization/params.hpp"
#include "slat/perception/representations.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace slat::perception::localization {

/// The jersey of an opponent whose jersey is not known.
constexpr std::uint8_t kNotOwnTeam = 255;

struct Observation {
  enum class Kind { landmark, line, robot };
  Kind kind = Kind::landmark;
  int observer = 0;  // robot slot
  bool own = true;   // the own keyframe (statistics, lost detection, view)
  LandmarkKind landmark = LandmarkKind::l_corner;
  bool has_direction = false;
  double direction = 0.0;  // robot frame
  std::array<PolarMeasurement, 2> points{};
  int point_count = 1;
  std::uint8_t team = 0;  // robots: jersey, 0 unknown, kNotOwnTeam
  std::size_t index = 0;  // position in the update (shared new-track ids)
};

bool is_corner(LandmarkKind k);

/// One own field, robot or ball measurement as the filter takes it.
PolarMeasurement polar(const RangeBearing& m);
/// One measurement of a teammate's message as the filter takes it.
PolarMeasurement wire_polar(const net::RangeBearing& m);

/// The field point a polar measurement names, seen from `observer`, and its
/// covariance with the observer's pose uncertainty.
BallMeasurement on_field(const AugmentedEkf& ekf, int observer, const PolarMeasurement& m);

/// since_previous_s: since the observer's previous keyframe (none: the
/// first), for its camera's error correlated in time.
std::vector<Observation> own_observations(const Detections& d, std::optional<double> since_previous_s,
                                          const AssociationParams& params);
/// own_jersey: the jersey detection reports for our team (a teammate's
/// "teammate" measurements are robots of that jersey).
std::vector<Observation> team_observations(const net::TeamMeasurement& m, int observer,
                                           std::optional<double> since_previous_s, const AssociationParams& params,
                                           std::uint8_t own_jersey);

}  // namespace slat::perception::localization
