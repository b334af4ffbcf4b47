# afford — the headless command line (no Qt).
add_executable(afford
  cli/main.cpp
  cli/inspect.cpp
  cli/solve.cpp
  cli/graph.cpp
  cli/common.cpp
  cli/project.cpp
  cli/export.cpp
  cli/bench.cpp
  cli/render.cpp
  cli/edit.cpp
)
# The plugins are found beside the executable (../lib/afford/plugins).
add_dependencies(afford ${AFFORD_PLUGINS})
target_link_libraries(afford PRIVATE afford::core afford::storage afford::editor afford::render CLI11::CLI11 nlohmann_json::nlohmann_json afford::warnings)
