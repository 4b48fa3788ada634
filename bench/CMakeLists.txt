# Google Benchmark programs, one per area (bench/<area>_bench.cpp). Not run by ctest: they
# print medians for docs/benchmarks.md. Run e.g. ./build/bench/mpbench_map_bench.
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source IN LISTS BENCH_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(mpbench_${name} ${source})
  target_compile_options(mpbench_${name} PRIVATE ${MPBENCH_WARNINGS})
  target_link_libraries(mpbench_${name} PRIVATE mpbench_engine benchmark::benchmark)
endforeach()
