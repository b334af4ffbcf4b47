# afford::storage — the SQLite project database (docs/project-file.md) and what reads it back
# for the CLI and the studio: replay and export forms of runs, writing a new project. Links
# core and SQLite, never Qt; runs no planner or post-processor plugin (app/session does).
find_package(SQLite3 REQUIRED)

add_library(afford_storage STATIC
  src/sha256.cpp
  src/sqlite.cpp
  src/schema.cpp
  src/run.cpp
  src/project_database.cpp
  src/project_cell.cpp
  src/project_runs.cpp
  src/project_check.cpp
  src/column_codecs.cpp
  src/table_codecs.cpp
  src/writer_identity.cpp
  src/replay.cpp
  src/project_writer.cpp
  src/cell_hash.cpp
  src/cell_validation.cpp
  src/benchmark_database.cpp
)
add_library(afford::storage ALIAS afford_storage)
target_include_directories(afford_storage PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(afford_storage
  PUBLIC afford::core
  PRIVATE afford::warnings SQLite::SQLite3 nlohmann_json::nlohmann_json)
