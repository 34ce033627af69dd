# Unit tests sit in a folder named after their module; process-level tests,
# which start the real programs, in process/.

# What tests share: unique board namespaces and starting real programs.
add_library(slat_test_support STATIC support/src/child_process.cpp)
target_include_directories(slat_test_support PUBLIC support/include)
target_link_libraries(slat_test_support PUBLIC slat::shm)
target_compile_definitions(slat_test_support PRIVATE
  SLAT_BINARY_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
slat_warnings(slat_test_support)
add_subdirectory(core)
add_subdirectory(shm)
add_subdirectory(process)
add_subdirectory(tools)
add_subdirectory(sim)
add_subdirectory(perception)
add_subdirectory(net)
add_subdirectory(motion)
add_subdirectory(behavior)
