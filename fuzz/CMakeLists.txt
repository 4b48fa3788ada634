# Fuzz targets (fuzz_targets.cpp) are always built: tests/fuzz replays fuzz/corpus/ through them.
# The libFuzzer harnesses (*_fuzzer.cpp) need clang and -DMPBENCH_FUZZ=ON; scripts/fuzz.sh
# configures that build (with ASan and UBSan) and runs them.
add_library(mpbench_fuzz_targets STATIC fuzz_targets.cpp)
target_compile_options(mpbench_fuzz_targets PRIVATE ${MPBENCH_WARNINGS})
target_include_directories(mpbench_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpbench_fuzz_targets PUBLIC mpbench_experiment)

if(MPBENCH_FUZZ)
  file(GLOB harnesses CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzzer.cpp)
  foreach(source IN LISTS harnesses)
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE mpbench_fuzz_targets)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
