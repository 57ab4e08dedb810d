find_package(benchmark REQUIRED)
# One Google Benchmark program per *_bench.cc. Not run by ctest: by hand (README), and once each
# in CI (tools/bench_smoke.sh).
file(GLOB TACSIM_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc")
foreach(src ${TACSIM_BENCH_SOURCES})
  get_filename_component(name "${src}" NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE tacsim_controllers benchmark::benchmark benchmark::benchmark_main)
endforeach()
