slat_library(runtime
  SOURCES src/process.cpp src/boards.cpp
  DEPS slat::core slat::shm CLI11::CLI11 spdlog::spdlog)
