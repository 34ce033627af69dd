# Localization and tracking (MR-SLAT with multiple hypotheses) and the ball
# tracker: plain libraries, no board (slat-perception wires them).
slat_library(perception_localization
  SOURCES
    src/params.cpp
    src/augmented_ekf.cpp
    src/ball_tracker.cpp
    src/object_models.cpp
    src/initial_poses.cpp
    src/observations.cpp
    src/landmark_map.cpp
    src/goal_clutter.cpp
    src/association.cpp
    src/tracks.cpp
    src/hypotheses.cpp
    src/prediction.cpp
    src/odometry_calibration.cpp
    src/relocalization.cpp
    src/teammates.cpp
    src/ball_kicks.cpp
    src/measurement_history.cpp
    src/world_model_output.cpp
    src/localizer.cpp
    src/pose_from_one_frame.cpp
  DEPS slat::perception_representations slat::net_types slat::core)
