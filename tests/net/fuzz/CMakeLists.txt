# libFuzzer targets for slat-net's three decoders, a project of its own so
# that the main build may use any compiler: it needs clang (-fsanitize=fuzzer).
# tests/net/CMakeLists.txt builds it from a ctest fixture (net_fuzz_build)
# and runs each target briefly.
cmake_minimum_required(VERSION 3.25)
project(slat_net_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}")
endif()
# The TeamMessage code fastddsgen generated in the main build.
set(SLAT_NET_GENERATED "" CACHE PATH "the main build's net/generated")
if(NOT EXISTS ${SLAT_NET_GENERATED}/TeamMessage.cxx)
  message(FATAL_ERROR "SLAT_NET_GENERATED (${SLAT_NET_GENERATED}) has no TeamMessage.cxx")
endif()
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

set(root ${CMAKE_CURRENT_SOURCE_DIR}/../../..)
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined)
add_library(decoders STATIC
  ${root}/net/src/compact.cpp ${root}/net/src/validate.cpp ${root}/net/src/gamecontroller.cpp
  ${root}/net/src/convert.cpp
  ${SLAT_NET_GENERATED}/TeamMessage.cxx ${SLAT_NET_GENERATED}/TeamMessagePubSubTypes.cxx)
target_include_directories(decoders PUBLIC ${root}/net/include ${root}/core/include ${root}/shm/include
                                           ${root}/runtime/include)
target_include_directories(decoders SYSTEM PUBLIC ${SLAT_NET_GENERATED})
target_compile_options(decoders PUBLIC -g -O1 ${sanitizers} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(decoders PUBLIC ${sanitizers})
target_link_libraries(decoders PUBLIC fastrtps fastcdr)

foreach(target fuzz_compact fuzz_gamecontroller fuzz_team_message)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE decoders)
endforeach()

# Seeds: one valid input per decoder, written at build time.
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE decoders)
target_compile_options(make_seeds PRIVATE -fsanitize=fuzzer-no-link)
add_custom_target(seeds ALL COMMAND make_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds DEPENDS make_seeds)
