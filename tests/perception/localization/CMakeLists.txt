# Localization and tracking (MR-SLAT) and the ball tracker on synthetic runs.
slat_test(test_perception_localization
  SOURCES
    test_localization.cpp
    test_ball_tracker.cpp
  DEPS slat::perception_localization slat::perception_team
  LABELS unit
  TIMEOUT 120)
