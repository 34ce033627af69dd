# Localization and tracking (MR-SLAT) and the ball tracker on synthetic runs;
# the augmented EKF against the textbook one.
slat_test(test_perception_localization
  SOURCES
    test_localization.cpp
    test_ball_tracker.cpp
    test_augmented_ekf.cpp
  DEPS slat::perception_localization slat::perception_team
  LABELS unit
  TIMEOUT 120)
