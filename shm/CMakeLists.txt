slat_library(shm
  SOURCES
    src/schema.cpp
    src/naming.cpp
    src/entry.cpp
    src/board.cpp
    src/camera_image.cpp
  DEPS slat::core Boost::headers nlohmann_json::nlohmann_json Threads::Threads rt)
