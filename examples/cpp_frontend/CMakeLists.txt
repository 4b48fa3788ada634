# A small external front-end in C++ (README.md). Built with mpbench, or on its own:
#   cmake -S examples/cpp_frontend -B build-example && cmake --build build-example
cmake_minimum_required(VERSION 3.16)
project(mpbench_example_cpp_frontend CXX)
if(NOT TARGET nlohmann_json::nlohmann_json)
  find_package(nlohmann_json 3 REQUIRED)
endif()
add_executable(grid_astar_planner grid_astar_planner.cpp)
target_compile_features(grid_astar_planner PRIVATE cxx_std_17)
target_link_libraries(grid_astar_planner PRIVATE nlohmann_json::nlohmann_json)
