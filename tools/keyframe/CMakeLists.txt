# slat-keyframe: the keyframe gate from outside the process (score one
# comparison given as JSON; replay a recorded run with other parameters).
# What the keyframe experiments read from run folders, and the PNG charts;
# slat-eval uses them too.
add_library(slat_keyframe_runs STATIC run_log.cpp plot.cpp)
target_include_directories(slat_keyframe_runs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slat_keyframe_runs PUBLIC slat::perception_keyframe opencv_imgcodecs opencv_imgproc
                      nlohmann_json::nlohmann_json)
slat_warnings(slat_keyframe_runs)

slat_executable(slat-keyframe
  SOURCES slat_keyframe.cpp score_input.cpp experiments.cpp
  DEPS slat_keyframe_runs CLI11::CLI11 nlohmann_json::nlohmann_json)
