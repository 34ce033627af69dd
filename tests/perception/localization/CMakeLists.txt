# Localization and tracking (MR-SLAT) and the ball tracker on synthetic runs;
# the augmented EKF against the textbook one.
slat_test(test_perception_localization
  SOURCES
    test_localization_setup.cpp
    test_localization_filter.cpp
    test_localization_goal_clutter.cpp
    test_localization_hypotheses.cpp
    test_localization_tracks.cpp
    test_localization_ball.cpp
    test_localization_teammates.cpp
    test_ball_tracker.cpp
    test_augmented_ekf.cpp
  DEPS slat::perception_localization slat::perception_team
  LABELS unit
  TIMEOUT 120)
