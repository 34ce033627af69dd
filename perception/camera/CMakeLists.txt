slat_library(perception_camera
  SOURCES src/camera_at_frame.cpp
  DEPS slat::perception_representations slat::motion_types slat::core)
