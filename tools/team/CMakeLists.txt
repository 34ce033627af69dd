slat_executable(slat-team
  SOURCES src/main.cpp src/supervisor.cpp
  DEPS slat::sim slat::shm slat::net_gamecontroller CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json)
