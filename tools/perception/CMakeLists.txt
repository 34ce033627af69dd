# Perception's development tools. They render with sim/render, so they sit
# here, above the processes that run on a NAO.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

slat_executable(slat-perception-debug
  SOURCES slat_perception_debug.cpp
  DEPS slat::perception_preprocessing slat::perception_detection slat::perception_localization slat::sim_render slat::runtime opencv_imgcodecs opencv_imgproc
       CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(slat-perception-debug SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

slat_executable(slat-colortable
  SOURCES slat_colortable.cpp
  DEPS slat::perception_preprocessing slat::sim_render opencv_imgcodecs opencv_imgproc
       CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(slat-colortable SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
