# One GoogleTest executable per area (tests/<area>/*_test.cpp), so an area's tests build alone:
#   cmake --build build --target mpbench_map_tests && ctest --test-dir build -R '^map\.'
find_package(GTest REQUIRED)
include(GoogleTest)

set(MPBENCH_FIXTURES ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)

function(mpbench_test_area area)
  cmake_parse_arguments(ARG "RUNS_CLI" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(mpbench_${area}_tests ${sources})
  target_compile_options(mpbench_${area}_tests PRIVATE ${MPBENCH_WARNINGS})
  target_include_directories(mpbench_${area}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(mpbench_${area}_tests PRIVATE
    MPBENCH_FIXTURES="${MPBENCH_FIXTURES}" MPBENCH_BINARY="$<TARGET_FILE:mpbench>"
    MPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(mpbench_${area}_tests PRIVATE ${ARG_DEPS} GTest::gtest_main)
  if(ARG_RUNS_CLI)  # these suites run the built executable (MPBENCH_BINARY)
    add_dependencies(mpbench_${area}_tests mpbench)
  endif()
  gtest_discover_tests(mpbench_${area}_tests TEST_PREFIX "${area}." DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endfunction()

mpbench_test_area(core DEPS mpbench_core)
# octomap: tests write trees; PCL: the reference PCD writer
mpbench_test_area(map RUNS_CLI DEPS mpbench_map mpbench_octomap mpbench_pcl)
mpbench_test_area(frontend RUNS_CLI DEPS mpbench_frontend)
# The external-planner examples run end to end in the front-end and back-end suites
# (docs/planners.md).
target_compile_definitions(mpbench_frontend_tests PRIVATE
  MPBENCH_EXAMPLE_CPP="$<TARGET_FILE:grid_astar_planner>")
add_dependencies(mpbench_frontend_tests grid_astar_planner)
mpbench_test_area(backend RUNS_CLI DEPS mpbench_backend mpbench_frontend mpbench_sim)
target_compile_definitions(mpbench_backend_tests PRIVATE
  MPBENCH_EXAMPLE_CPP_BACKEND="$<TARGET_FILE:min_jerk_backend>")
add_dependencies(mpbench_backend_tests min_jerk_backend)
mpbench_test_area(sim DEPS mpbench_sim)
mpbench_test_area(experiment RUNS_CLI DEPS mpbench_experiment mpbench_fuzz_spec)
mpbench_test_area(db RUNS_CLI DEPS mpbench_db)
mpbench_test_area(server RUNS_CLI DEPS mpbench_server)
# Replays fuzz/corpus/ of the map and number targets with the map area alone, so its sanitizer
# build (scripts/sanitize.sh) needs no planner; the spec corpus is replayed by the experiment suite.
mpbench_test_area(fuzz DEPS mpbench_fuzz_maps)

# Browser end-to-end tests: real headless Chromium driven by playwright-core against a real
# `mpbench serve`. They need the npm packages installed by scripts/setup.sh.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/web/run.mjs)
  add_test(NAME web.e2e COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/web/run.mjs
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(web.e2e PROPERTIES
    ENVIRONMENT "MPBENCH_BINARY=$<TARGET_FILE:mpbench>;MPBENCH_ARTIFACTS=${CMAKE_BINARY_DIR}/test-artifacts"
    TIMEOUT 900)
endif()

# Pure web modules (figure builders, URL state) under node's built-in test runner.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/web/unit)
  add_test(NAME web.unit COMMAND node --test ${CMAKE_CURRENT_SOURCE_DIR}/web/unit/
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# The tuning script's core (scripts/tune.py; Debian's python3-optuna, from scripts/setup.sh).
add_test(NAME scripts.tune COMMAND /usr/bin/python3 -m unittest tune_test
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/scripts)
