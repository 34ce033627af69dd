# Localization and tracking (MR-SLAT with multiple hypotheses) and the ball
# tracker: plain libraries, no board (slat-perception wires them).
slat_library(perception_localization
  SOURCES
    src/params.cpp
    src/augmented_ekf.cpp
    src/ball_tracker.cpp
    src/object_models.cpp
    src/initial_poses.cpp
    src/localizer.cpp
    src/pose_from_one_frame.cpp
  DEPS slat::perception_representations slat::net_types slat::core)
