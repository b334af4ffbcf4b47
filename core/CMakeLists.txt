# Core: everything a solve needs, without storage or Qt, as three shared libraries, each above
# the one before:
#   afford::model (model/)  math and the kinematic model                              Eigen
#   afford::io    (io/)     URDF, SRDF, meshes, package://, value checks, limits, YAML  + urdfdom,
#                                                                    tinyxml2, assimp, yaml-cpp
#   afford::core  (here)    collision, cell, constraints, graph, scene files, planning  + FCL,
#                                                                      RE2, nlohmann-json, dl
# Each library sees the headers of those below it only (an include the wrong way does not
# compile) and resolves every symbol when it links (a call the wrong way does not link).
# Shared: planner plugins loaded at run time and the executables must use one copy of each
# (one set of type_info, one urdfdom log handler). afford::core links the two below publicly,
# so its users link afford::core alone.

# Every symbol resolved at link time. Not under sanitizers: clang links no sanitizer runtime
# into shared libraries, whose instrumentation calls then stay undefined until the executable.
set(AFFORD_LAYER_LINK_OPTIONS "")
if(NOT AFFORD_SANITIZE AND NOT AFFORD_FUZZ)
  set(AFFORD_LAYER_LINK_OPTIONS LINKER:--no-undefined)
endif()
add_subdirectory(model)
add_subdirectory(io)

# The built-in examples' model files, embedded as C++ strings (see examples/embed.cmake).
# Shared models live in common/, models specific to one example in that example's folder.
set(AFFORD_EXAMPLE_FILES
  common/arm.urdf common/arm.srdf
  common/table.urdf common/table.srdf
  common/box.urdf common/box.srdf
  swap/table.srdf
  flip/block.urdf flip/block.srdf
  drawer/cabinet.urdf drawer/cabinet.srdf
  handover/table.srdf
  handover/bar.urdf handover/bar.srdf
  stack/cube.urdf stack/cube.srdf
)
set(_example_deps "")
foreach(f IN LISTS AFFORD_EXAMPLE_FILES)
  list(APPEND _example_deps ${CMAKE_CURRENT_SOURCE_DIR}/examples/${f})
endforeach()
string(REPLACE ";" "," _example_list "${AFFORD_EXAMPLE_FILES}")
set(AFFORD_EXAMPLE_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/example_sources.hpp)
add_custom_command(
  OUTPUT ${AFFORD_EXAMPLE_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUT=${AFFORD_EXAMPLE_HEADER}
          -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/examples -DFILES=${_example_list}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/examples/embed.cmake
  DEPENDS ${_example_deps} ${CMAKE_CURRENT_SOURCE_DIR}/examples/embed.cmake
  COMMENT "Embedding the built-in example models"
  VERBATIM)

add_library(afford_core SHARED
  # collision
  src/collision/collision.cpp
  src/collision/convex_hull.cpp
  src/collision/allowed_collision_matrix.cpp
  src/collision/allowed_collision_sampling.cpp
  src/collision/pair_distance.cpp
  # cell
  src/cell/cell.cpp
  src/cell/examples.cpp
  src/cell/joint_limits.cpp
  ${AFFORD_EXAMPLE_HEADER}
  # constraints
  src/constraints/function.cpp
  src/constraints/functions.cpp
  src/constraints/constraint.cpp
  src/constraints/solver.cpp
  src/constraints/continuity.cpp
  src/constraints/balance.cpp
  # graph
  src/graph/graph.cpp
  src/graph/factory.cpp
  src/graph/preplacement_distances.cpp
  src/graph/rule_pattern.cpp
  src/graph/grasp_state.cpp
  src/graph/state_rules.cpp
  src/graph/export.cpp
  # scene files (above the cell, graph and solve settings they describe)
  src/scene/scene_file.cpp
  src/scene/scene_checks.cpp
  src/scene/scene_collision.cpp
  src/scene/scene_limits.cpp
  # planning
  src/planning/path.cpp
  src/planning/velocity_bound.cpp
  src/planning/validation.cpp
  src/planning/parameters.cpp
  src/planning/nearest_neighbors.cpp
  src/planning/planner.cpp
  src/planning/plugin.cpp
  src/planning/plugin_probe.cpp
  src/planning/plugin_validation.cpp
  src/planning/problem_builder.cpp
  src/planning/collision_filter.cpp
  src/planning/portfolio.cpp
  src/planning/race.cpp
  src/planning/solve_settings.cpp
  src/planning/solve_pipeline.cpp
  src/planning/diagnostics.cpp
  src/planning/diagnose_configurations.cpp
  src/planning/diagnose_graph.cpp
  src/planning/diagnose_reachability.cpp
  src/planning/time_parametrization.cpp
  src/planning/finger_motion.cpp
  src/planning/solution_checker.cpp
  src/planning/trajectory_export.cpp
  src/planning/post_processor.cpp
  src/planning/robot_trajectory.cpp
  src/planning/program_steps.cpp
  src/planning/segment_labels.cpp
  src/planning/trajectory_sampling.cpp
  src/planning/outcome_explanation.cpp
)
add_library(afford::core ALIAS afford_core)
target_include_directories(afford_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(afford_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(afford_core
  PUBLIC afford::io afford::model Eigen3::Eigen
  PRIVATE afford::warnings fcl)
# trajectory JSON (planning/trajectory_export.cpp); scene files read YAML through afford::io
target_link_libraries(afford_core PRIVATE nlohmann_json::nlohmann_json)
# graph rule patterns (graph/rule_pattern.cpp)
target_include_directories(afford_core SYSTEM PRIVATE ${RE2_INCLUDE_DIRS})
target_link_libraries(afford_core PRIVATE ${RE2_LINK_LIBRARIES})

# Plugins check the Afford version they were built against (plugin.hpp).
target_compile_definitions(afford_core PUBLIC AFFORD_VERSION_STRING="${PROJECT_VERSION}")
target_compile_definitions(afford_core PRIVATE
  AFFORD_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/lib/afford/plugins")
target_link_libraries(afford_core PRIVATE ${CMAKE_DL_LIBS})
target_link_options(afford_core PRIVATE ${AFFORD_LAYER_LINK_OPTIONS})
