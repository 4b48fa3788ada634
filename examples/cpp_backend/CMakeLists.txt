# A small external back-end in C++ (README.md). Built with mpbench, or on its own:
#   cmake -S examples/cpp_backend -B build-example && cmake --build build-example
cmake_minimum_required(VERSION 3.16)
project(mpbench_example_cpp_backend CXX)
if(NOT TARGET nlohmann_json::nlohmann_json)
  find_package(nlohmann_json 3 REQUIRED)
endif()
add_executable(min_jerk_backend min_jerk_backend.cpp)
target_compile_features(min_jerk_backend PRIVATE cxx_std_17)
target_link_libraries(min_jerk_backend PRIVATE nlohmann_json::nlohmann_json)
