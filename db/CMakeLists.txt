# The results database: SQLite schema, migrations and typed repositories. No HTTP here.
mpbench_area(mpbench_db DIRS src DEPS mpbench_engine SQLite::SQLite3
             INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include)
