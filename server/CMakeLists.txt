# The REST API, the job queue and static files (library), and the `mpbench` executable whose
# subcommands live one per file in src/cli/ and register themselves (see cli/command.hpp).
mpbench_area(mpbench_server DIRS src/api DEPS mpbench_db PkgConfig::HTTPLIB Threads::Threads
             INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include)

file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(mpbench ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp ${CLI_SOURCES})
target_compile_options(mpbench PRIVATE ${MPBENCH_WARNINGS})
target_include_directories(mpbench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mpbench PRIVATE mpbench_server)
set_target_properties(mpbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Compiled on its own in unity builds (CMAKE_UNITY_BUILD, scripts/sanitize.sh): HttpServer::Impl
# holds the file's anonymous-namespace connection types, which GCC rightly warns about
# (-Wsubobject-linkage) when the file is not the translation unit's main file.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/api/http_server.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
