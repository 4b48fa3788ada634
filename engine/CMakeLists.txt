# The planning engine: no HTTP, no SQL. docs/architecture.md says what each area holds.
set(ENGINE_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)

mpbench_area(mpbench_core DIRS src/core DEPS Eigen3::Eigen nlohmann_json::nlohmann_json
             INCLUDES ${ENGINE_INCLUDE})

# Maps, generators, point-cloud import (our own readers; PCL only checks them in tests), LAS,
# OctoMap (liboctomap stays private to this area), ECS, problems.
mpbench_area(mpbench_map DIRS src/map DEPS mpbench_core ZLIB::ZLIB PRIVATE_DEPS mpbench_octomap)

# Front-ends: grid search, motion primitives, and OMPL's sampling planners.
mpbench_area(mpbench_frontend DIRS src/frontend DEPS mpbench_map Threads::Threads
             PRIVATE_DEPS mpbench_ompl)

# Corridors, the common trajectory type, quadrotor dynamics and the back-ends.
# External back-ends share the external front-ends' planners file and transport (mpbench_frontend).
mpbench_area(mpbench_backend DIRS src/corridor src/trajectory src/dynamics src/backend
             DEPS mpbench_map mpbench_frontend PRIVATE_DEPS mpbench_lbfgspp)

# Simulator, tracking controller and metrics.
mpbench_area(mpbench_sim DIRS src/sim DEPS mpbench_backend)

# Experiment specs, the trial pipeline, the runner and summaries.
mpbench_area(mpbench_experiment DIRS src/experiment
             DEPS mpbench_frontend mpbench_backend mpbench_sim Threads::Threads
             PRIVATE_DEPS simdjson::simdjson)

add_library(mpbench_engine INTERFACE)
target_link_libraries(mpbench_engine INTERFACE mpbench_experiment)
