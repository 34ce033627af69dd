# Image preprocessing: colour table, segmentation, field boundary, line and
# moving-object candidates (the keyframe gate's inputs). No boards here.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

slat_library(perception_preprocessing
  SOURCES
    src/color_table.cpp
    src/segmentation.cpp
    src/boundary.cpp
    src/lines.cpp
    src/objects.cpp
    src/real_data.cpp
    src/calibration.cpp
  DEPS slat::perception_representations slat::core)

# Tools for development (they render with sim/render, so they never run on a NAO).
slat_executable(slat-perception-debug
    SOURCES tools/slat_perception_debug.cpp
    DEPS slat::perception_preprocessing slat::sim_render opencv_imgcodecs opencv_imgproc
         CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(slat-perception-debug SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

slat_executable(slat-colortable
  SOURCES tools/slat_colortable.cpp
  DEPS slat::perception_preprocessing slat::sim_render opencv_imgcodecs opencv_imgproc
       CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(slat-colortable SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
