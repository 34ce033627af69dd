# Synthetic NAO camera images (YUYV) with their ground truth.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

slat_library(sim_render
  SOURCES
    src/renderer.cpp
    src/ground_tables.cpp
    src/background.cpp
    src/solids.cpp
    src/projection.cpp
    src/robots.cpp
    src/ball.cpp
    src/goals.cpp
    src/room.cpp
    src/sensor.cpp
    src/truth.cpp
  DEPS slat::core slat::core_image opencv_core opencv_imgproc)
target_include_directories(slat_sim_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# slat-render: one view to PNG (docs/renders/ is made with it).
slat_executable(slat-render
  SOURCES tools/slat_render.cpp
  DEPS slat::sim_render slat::runtime opencv_imgcodecs CLI11::CLI11)
