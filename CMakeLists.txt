cmake_minimum_required(VERSION 3.22)
# C is enabled because Debian's PCL 1.13 pulls in VTK, whose config asks for MPI::MPI_C.
project(mpbench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache, when present, shares object files between build trees (several people, one machine).
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(MPBENCH_BUILD_TESTS "Build the GoogleTest suites and register them with CTest" ON)
option(MPBENCH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MPBENCH_WERROR "Treat warnings as errors" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ompl REQUIRED)  # OMPL's CMake config (not its pkg-config file)
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters)
find_package(octomap REQUIRED)  # liboctomap-dev: .bt / .ot occupancy octrees
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(simdjson REQUIRED)  # result lines: a million-line import is not parse-bound
find_package(PkgConfig REQUIRED)
# Debian ships cpp-httplib 0.11.4 as a compiled library with a pkg-config file (no CMake config).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_path(LBFGSPP_INCLUDE_DIR LBFGS.h PATH_SUFFIXES LBFGSpp include REQUIRED)

# Sanitizers for every target (scripts/test.sh builds build-asan/ and build-tsan/ with them):
# "address,undefined" or "thread". Any report fails the run (no recovery).
set(MPBENCH_SANITIZE "" CACHE STRING "Sanitizers for every target: address,undefined | thread")
if(MPBENCH_SANITIZE)
  add_compile_options(-fsanitize=${MPBENCH_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${MPBENCH_SANITIZE})
endif()
# libFuzzer harnesses in fuzz/ (clang only; scripts/fuzz.sh configures and runs them).
option(MPBENCH_FUZZ "Build the libFuzzer harnesses (clang)" OFF)
if(MPBENCH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

set(MPBENCH_WARNINGS -Wall -Wextra)
if(MPBENCH_WERROR)
  list(APPEND MPBENCH_WARNINGS -Werror)
endif()

# Every engine area is its own static library, built from the sources of one folder, so an
# area builds and tests on its own. `mpbench_engine` is all of them together.
function(mpbench_area name)
  cmake_parse_arguments(ARG "" "" "DIRS;DEPS;PRIVATE_DEPS;INCLUDES" ${ARGN})
  set(sources)
  foreach(dir IN LISTS ARG_DIRS)
    file(GLOB dir_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
    list(APPEND sources ${dir_sources})
  endforeach()
  if(NOT sources)  # an area not written yet: a header-only placeholder keeps the graph intact
    add_library(${name} INTERFACE)
    target_link_libraries(${name} INTERFACE ${ARG_DEPS})
    target_include_directories(${name} INTERFACE ${ARG_INCLUDES})
    return()
  endif()
  add_library(${name} STATIC ${sources})
  target_compile_options(${name} PRIVATE ${MPBENCH_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_include_directories(${name} PUBLIC ${ARG_INCLUDES})
endfunction()

# Heavy third-party headers stay private to the one area that needs them.
add_library(mpbench_pcl INTERFACE)
target_include_directories(mpbench_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_compile_definitions(mpbench_pcl INTERFACE ${PCL_DEFINITIONS})
target_link_libraries(mpbench_pcl INTERFACE ${PCL_LIBRARIES})
add_library(mpbench_octomap INTERFACE)
target_include_directories(mpbench_octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(mpbench_octomap INTERFACE ${OCTOMAP_LIBRARIES})
add_library(mpbench_ompl INTERFACE)
target_include_directories(mpbench_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(mpbench_ompl INTERFACE ${OMPL_LIBRARIES})
add_library(mpbench_lbfgspp INTERFACE)
target_include_directories(mpbench_lbfgspp SYSTEM INTERFACE ${LBFGSPP_INCLUDE_DIR})

add_subdirectory(engine)
add_subdirectory(db)
add_subdirectory(server)
add_subdirectory(examples/cpp_frontend)  # external planners (docs/planners.md); CI runs them
add_subdirectory(examples/cpp_backend)
add_subdirectory(fuzz)

if(MPBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(MPBENCH_BUILD_BENCH)
  find_package(benchmark)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
