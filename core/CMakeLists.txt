slat_library(core
  SOURCES
    src/time.cpp
    src/logging.cpp
    src/config.cpp
    src/field.cpp
    src/camera.cpp
    src/nao_kinematics.cpp
  DEPS Eigen3::Eigen spdlog::spdlog yaml-cpp nlohmann_json::nlohmann_json)
