# Benchmarks: Google Benchmark programs, run together by bench/run-all.
find_package(fastrtps REQUIRED)
find_package(fastcdr REQUIRED)

slat_executable(bench_transport
  SOURCES bench_transport.cpp
  DEPS slat::shm benchmark::benchmark fastrtps fastcdr)

# iceoryx (Debian's libiceoryx-posh-dev) is optional: its row appears when it is installed.
find_package(iceoryx_posh QUIET)
if(iceoryx_posh_FOUND)
  target_sources(bench_transport PRIVATE iceoryx_endpoint.cpp)
  target_link_libraries(bench_transport PRIVATE iceoryx_posh::iceoryx_posh)
  target_compile_definitions(bench_transport PRIVATE SLAT_BENCH_ICEORYX)
  message(STATUS "bench_transport: with iceoryx ${iceoryx_posh_VERSION}")
else()
  message(STATUS "bench_transport: without iceoryx (libiceoryx-posh-dev not found)")
endif()

# bench_render: one synthetic camera frame (sim/render).
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE slat::sim_render benchmark::benchmark)
slat_warnings(bench_render)
