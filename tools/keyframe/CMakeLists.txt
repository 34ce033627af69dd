# slat-keyframe: the keyframe gate from outside the process (score one
# comparison given as JSON; replay a recorded run with other parameters).
slat_executable(slat-keyframe
  SOURCES slat_keyframe.cpp score_input.cpp run_log.cpp plot.cpp experiments.cpp
  DEPS slat::perception_keyframe opencv_imgcodecs opencv_imgproc CLI11::CLI11 nlohmann_json::nlohmann_json)
