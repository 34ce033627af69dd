# Image preprocessing: colour table, segmentation, field boundary, line and
# moving-object candidates (the keyframe gate's inputs). No boards here.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

slat_library(perception_preprocessing
  SOURCES
    src/color_table.cpp
    src/segmentation.cpp
    src/camera_matrix.cpp
    src/field_boundary.cpp
    src/line_candidates.cpp
    src/object_candidates.cpp
    src/preprocessor.cpp
    src/real_data.cpp
    src/calibration.cpp
    src/params.cpp
  DEPS slat::perception_representations slat::core slat::core_image)
