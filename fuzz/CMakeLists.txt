# Fuzz targets are always built: tests/fuzz replays fuzz/corpus/ through them. The libFuzzer
# harnesses (*_fuzzer.cpp) need clang and -DMPBENCH_FUZZ=ON; scripts/fuzz.sh configures that
# build (with ASan and UBSan) and runs them. The map targets need only the map area, so their
# harnesses build in minutes; the spec target needs the whole engine (planner registries).
add_library(mpbench_fuzz_maps STATIC fuzz_map_targets.cpp)
target_compile_options(mpbench_fuzz_maps PRIVATE ${MPBENCH_WARNINGS})
target_include_directories(mpbench_fuzz_maps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpbench_fuzz_maps PUBLIC mpbench_map)
add_library(mpbench_fuzz_spec STATIC fuzz_spec_target.cpp)
target_compile_options(mpbench_fuzz_spec PRIVATE ${MPBENCH_WARNINGS})
target_link_libraries(mpbench_fuzz_spec PUBLIC mpbench_fuzz_maps mpbench_experiment)

if(MPBENCH_FUZZ)
  foreach(name pcd ply xyz las octomap mpmap numbers spec)
    add_executable(${name}_fuzzer ${name}_fuzzer.cpp)
    target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
    if(name STREQUAL "spec")
      target_link_libraries(${name}_fuzzer PRIVATE mpbench_fuzz_spec)
    else()
      target_link_libraries(${name}_fuzzer PRIVATE mpbench_fuzz_maps)
    endif()
  endforeach()
endif()
