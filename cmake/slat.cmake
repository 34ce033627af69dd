# Shared build helpers: one place for warnings and for how a module is declared.

# Warnings for our own code only; third-party headers come in as SYSTEM through
# their imported targets, so they do not drown ours.
function(slat_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align
    -Wunused -Woverloaded-virtual -Wconversion -Wsign-conversion
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
endfunction()

# slat_library(NAME SOURCES ... DEPS ...): a module library with its public
# headers in include/ (include paths read slat/<module>/...).
function(slat_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(slat_${name} ${ARG_SOURCES})
  add_library(slat::${name} ALIAS slat_${name})
  target_include_directories(slat_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(slat_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  slat_warnings(slat_${name})
endfunction()

# slat_executable(NAME SOURCES ... DEPS ...): a program installed as bin/NAME.
function(slat_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  slat_warnings(${name})
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

# slat_test(NAME SOURCES ... DEPS ... [LABELS ...] [TIMEOUT s]): a GoogleTest
# program whose tests ctest discovers one by one.
function(slat_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_link_libraries(${name} PRIVATE slat_test_support)
  target_compile_definitions(${name} PRIVATE
    SLAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SLAT_BINARY_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  slat_warnings(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  include(GoogleTest)
  gtest_discover_tests(${name}
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()
