# afford::editor — the project document and its undoable commands (docs/editing.md). Links
# storage and core, never Qt.
add_library(afford_editor STATIC
  src/command.cpp
  src/commands.cpp
  src/task_commands.cpp
  src/collision_commands.cpp
  src/limit_commands.cpp
  src/annotation_pose_command.cpp
  src/cell_access.cpp
  src/compare.cpp
  src/geometry.cpp
  src/import.cpp
  src/project.cpp
  src/serialization.cpp
  src/task_solvers.cpp
)
add_library(afford::editor ALIAS afford_editor)
target_include_directories(afford_editor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# nlohmann-json is public: commands give their parameters as JSON.
target_link_libraries(afford_editor
  PUBLIC afford::storage afford::core nlohmann_json::nlohmann_json
  PRIVATE afford::warnings)
