# The keyframe gate (thesis ch. 4): the entropy utility e_t of a frame against
# the last keyframe, from image preprocessing's candidates only, and the
# baselines it is measured against. A library that knows no board.
find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d)

slat_library(perception_keyframe
  SOURCES
    src/entropy.cpp
    src/assignment.cpp
    src/moving_objects.cpp
    src/icp.cpp
    src/stationary_objects.cpp
    src/gate.cpp
    src/params.cpp
    src/baselines.cpp
  DEPS slat::perception_representations slat::core opencv_core opencv_imgproc opencv_features2d)
target_include_directories(slat_perception_keyframe SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
