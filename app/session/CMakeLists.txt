# afford::session — what the command line and the studio both do with a project beyond
# reading and writing it: a solve stored as a run (the planner plugins run here, not in
# storage), a run's trajectory written as files, a run exported as a controller program
# through a post-processor plugin. Links storage and core, never Qt.
add_library(afford_session STATIC
  src/solve_and_store.cpp
  src/trajectory_files.cpp
  src/program_export.cpp
)
add_library(afford::session ALIAS afford_session)
target_include_directories(afford_session PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(afford_session
  PUBLIC afford::storage afford::core
  PRIVATE afford::warnings)
