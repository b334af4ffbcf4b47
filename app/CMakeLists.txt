# afford — the headless command line (no Qt).
add_executable(afford
  cli/main.cpp
  cli/inspect.cpp
  cli/graph.cpp
)
target_link_libraries(afford PRIVATE afford::core CLI11::CLI11 nlohmann_json::nlohmann_json afford::warnings)
