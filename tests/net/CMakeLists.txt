slat_test(test_net SOURCES test_net_unit.cpp test_gamecontroller.cpp test_compact.cpp DEPS slat::net)

# Real slat-net processes over real DDS.
slat_test(test_net_processes
  SOURCES test_net_processes.cpp
  DEPS slat::net
  LABELS process
  TIMEOUT 300)
add_dependencies(test_net_processes slat-net)

# DDS-Security: the team's certificates (scripts/make-team-certs) keep outsiders out.
slat_test(test_net_security
  SOURCES test_net_security.cpp
  DEPS slat::net
  LABELS process
  TIMEOUT 120)
add_dependencies(test_net_security slat-net)

# Robots in network namespaces with 30 % loss (needs root; skips otherwise).
slat_test(test_net_netns
  SOURCES test_net_netns.cpp
  DEPS slat::net
  LABELS process
  TIMEOUT 120)
add_dependencies(test_net_netns slat-net)

# libFuzzer targets for the three decoders (tests/net/fuzz, a project of its
# own built with clang from the fixture net_fuzz_build), each run briefly.
find_program(SLAT_CLANGXX NAMES clang++-14 clang++)
if(SLAT_CLANGXX)
  set(fuzz_bin ${CMAKE_BINARY_DIR}/net-fuzz)
  set(fuzz_launcher "")
  if(CMAKE_CXX_COMPILER_LAUNCHER)
    set(fuzz_launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
  endif()
  add_test(NAME net_fuzz_build
    COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/fuzz ${fuzz_bin}
            --build-generator ${CMAKE_GENERATOR} --build-noclean
            --build-options -DCMAKE_CXX_COMPILER=${SLAT_CLANGXX} -DCMAKE_BUILD_TYPE=Debug
                            -DSLAT_NET_GENERATED=${CMAKE_BINARY_DIR}/net/generated ${fuzz_launcher})
  set_tests_properties(net_fuzz_build PROPERTIES FIXTURES_SETUP net_fuzz LABELS fuzz TIMEOUT 600)
  # -runs bounds each run to a few seconds (the CDR decoder is the slow one);
  # -seed makes it repeatable.
  foreach(target_runs fuzz_compact:100000 fuzz_gamecontroller:100000 fuzz_team_message:20000)
    string(REPLACE ":" ";" target_runs ${target_runs})
    list(GET target_runs 0 target)
    list(GET target_runs 1 runs)
    add_test(NAME net_${target}
      COMMAND ${fuzz_bin}/${target} -runs=${runs} -seed=1 -max_total_time=20 -max_len=1500
              ${fuzz_bin}/seeds/${target}
      WORKING_DIRECTORY ${fuzz_bin})  # where a crash-* input lands
    set_tests_properties(net_${target} PROPERTIES FIXTURES_REQUIRED net_fuzz LABELS fuzz TIMEOUT 120
      ENVIRONMENT "ASAN_OPTIONS=new_delete_type_mismatch=0;UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
  endforeach()
else()
  message(STATUS "tests/net: no clang++, the libFuzzer targets are not built")
endif()

# Interop: a Cyclone DDS subscriber (Debian's cyclonedds-dev; the type through
# its idlc from the same IDL) reads what slat-net publishes.
find_package(CycloneDDS QUIET)
if(CycloneDDS_FOUND)
  enable_language(C)
  idlc_generate(TARGET slat_cyclone_idl FILES ${PROJECT_SOURCE_DIR}/net/idl/TeamMessage.idl)
  add_executable(slat_cyclone_sub cyclone/slat_cyclone_sub.c)
  target_link_libraries(slat_cyclone_sub PRIVATE slat_cyclone_idl CycloneDDS::ddsc)
  slat_test(test_net_cyclone
    SOURCES test_net_cyclone.cpp
    DEPS slat::net
    LABELS process
    TIMEOUT 120)
  target_compile_definitions(test_net_cyclone PRIVATE SLAT_CYCLONE_SUB="$<TARGET_FILE:slat_cyclone_sub>")
  add_dependencies(test_net_cyclone slat-net slat_cyclone_sub)
else()
  message(STATUS "tests/net: no CycloneDDS (cyclonedds-dev), no interop test")
endif()
