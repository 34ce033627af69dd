# Object detection (keyframes only): lines, centre circle, corners, penalty
# marks, goal posts, robots and the ball from the preprocessing's candidates.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

slat_library(perception_detection
  SOURCES
    src/params.cpp
    src/measurement.cpp
    src/lines.cpp
    src/circle.cpp
    src/corners.cpp
    src/penalty_marks.cpp
    src/field_features.cpp
    src/ball.cpp
    src/posts.cpp
    src/robot_feet.cpp
    src/robots.cpp
    src/detect.cpp
  DEPS slat::perception_representations slat::perception_preprocessing slat::core slat::core_image)
