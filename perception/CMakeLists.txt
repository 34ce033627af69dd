# Perception: the stages are libraries that know no board (tests and
# benchmarks call them directly); slat-perception wires them to the boards.
add_library(slat_perception_representations STATIC src/board.cpp)
add_library(slat::perception_representations ALIAS slat_perception_representations)
target_include_directories(slat_perception_representations PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slat_perception_representations PUBLIC slat::core slat::shm slat::runtime slat::net_types)
slat_warnings(slat_perception_representations)

add_subdirectory(camera)
add_subdirectory(frames)
add_subdirectory(preprocessing)
add_subdirectory(detection)
add_subdirectory(team)
add_subdirectory(localization)
add_subdirectory(keyframe)

slat_executable(slat-perception
  SOURCES src/main.cpp src/inputs.cpp src/pipeline.cpp src/keyframe_status.cpp src/localization_stage.cpp
          src/outputs.cpp
  DEPS slat::perception_camera slat::perception_frames slat::perception_preprocessing
       slat::perception_detection slat::perception_team slat::perception_keyframe
       slat::perception_localization slat::runtime slat::motion_types slat::net_types)
