# slat-eval: trajectory metrics (TUM definitions), run evaluation and plots.
slat_library(eval
  SOURCES src/trajectory.cpp src/run_eval.cpp
  DEPS slat::core Eigen3::Eigen nlohmann_json::nlohmann_json)

slat_executable(slat-eval
  SOURCES src/slat_eval.cpp src/eval_plots.cpp src/report.cpp
  DEPS slat::eval slat_keyframe_runs slat::core CLI11::CLI11)
