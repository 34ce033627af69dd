# slat-inspect: look at the blackboards of a namespace from their stored schema.
slat_executable(slat-inspect
  SOURCES
    src/main.cpp
    src/common.cpp
    src/target.cpp
    src/value.cpp
    src/cmd_list.cpp
    src/cmd_get.cpp
    src/cmd_echo.cpp
    src/cmd_hz.cpp
    src/cmd_schema.cpp
    src/cmd_clean.cpp
  DEPS slat::shm CLI11::CLI11 nlohmann_json::nlohmann_json)
