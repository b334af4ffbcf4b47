find_package(GTest REQUIRED)
include(GoogleTest)

# Tests find third-party models in ../shared/data beside the project root, or where
# AFFORD_SHARED_DATA points; they skip with a message when it is absent.
add_library(afford_test_support STATIC support/test_support.cpp support/ur5_model.cpp
  support/grasp_ik.cpp)
target_include_directories(afford_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(afford_test_support PUBLIC
  AFFORD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(afford_test_support PUBLIC afford::core GTest::gtest PRIVATE afford::warnings)

add_executable(afford_core_tests
  core/se3_test.cpp
  core/statistics_test.cpp
  core/configuration_test.cpp
  core/kinematics_test.cpp
  core/center_of_mass_test.cpp
)
target_link_libraries(afford_core_tests PRIVATE afford_test_support GTest::gtest_main afford::warnings)
gtest_discover_tests(afford_core_tests DISCOVERY_MODE PRE_TEST)

add_executable(afford_collision_tests
  collision/collision_test.cpp
  collision/margin_overrides_test.cpp
  collision/real_models_test.cpp
  collision/convex_hull_test.cpp
)
target_link_libraries(afford_collision_tests PRIVATE afford_test_support GTest::gtest_main afford::warnings)
# convex_hull_test reads the internal hull header (core/src/collision/convex_hull.hpp).
target_include_directories(afford_collision_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src/collision)
gtest_discover_tests(afford_collision_tests DISCOVERY_MODE PRE_TEST)
add_executable(afford_constraints_tests
  constraints/functions_test.cpp
  constraints/solver_test.cpp
  constraints/continuity_test.cpp
  constraints/balance_test.cpp
)
target_link_libraries(afford_constraints_tests PRIVATE afford_test_support GTest::gtest_main afford::warnings)
gtest_discover_tests(afford_constraints_tests DISCOVERY_MODE PRE_TEST)

if(AFFORD_BUILD_BENCHMARKS)
  add_subdirectory(bench)
  include(bench/bench_targets.cmake)
endif()

# io: URDF/SRDF/mesh importers (fast; conformance tests skip without ../shared/data)
add_executable(afford_io_tests
  io/mesh_loader_test.cpp
  io/conformance_test.cpp
  io/bad_input_test.cpp
  io/ur5_dh_test.cpp
  io/scene_test.cpp
  io/scene_limits_test.cpp
  io/srdf_writer_test.cpp
  io/input_limits_test.cpp
  io/hpp_examples_test.cpp
  io/value_check_test.cpp
  io/finger_joints_test.cpp
)
target_link_libraries(afford_io_tests PRIVATE afford_test_support GTest::gtest_main afford::warnings)
gtest_discover_tests(afford_io_tests DISCOVERY_MODE PRE_TEST)
# The io library alone: links afford::io and nothing above it, so a reader calling into the
# algorithms (a wrong-way dependency) fails to link here (core/CMakeLists.txt).
add_executable(afford_io_layer_tests io/io_layer_test.cpp)
target_link_libraries(afford_io_layer_tests PRIVATE afford::io GTest::gtest_main afford::warnings)
gtest_discover_tests(afford_io_layer_tests DISCOVERY_MODE PRE_TEST)

# The command line, run as a real process.
add_executable(afford_cli_tests app/cli_test.cpp app/project_cli_test.cpp app/edit_cli_test.cpp
  app/diagnostics_cli_test.cpp app/storage_safety_cli_test.cpp app/campaign_cli_test.cpp
  app/plugin_isolation_cli_test.cpp)
target_compile_definitions(afford_cli_tests PRIVATE AFFORD_CLI="$<TARGET_FILE:afford>"
  AFFORD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AFFORD_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/plugins"
  AFFORD_CRASHING_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/crashing-plugins")
# edit_cli_test and diagnostics_cli_test read and write project files through afford::storage;
# storage_safety_cli_test plants hostile content with raw SQL.
find_package(SQLite3 REQUIRED)
target_link_libraries(afford_cli_tests PRIVATE afford_test_support afford::storage
  nlohmann_json::nlohmann_json SQLite::SQLite3 afford::campaign
  GTest::gtest_main afford::warnings)
# storage_safety_cli_test and plugin_isolation_cli_test list the refused fixture modules
# through `afford plugins`.
add_dependencies(afford_cli_tests afford afford_plugin_fixtures)
gtest_discover_tests(afford_cli_tests DISCOVERY_MODE PRE_TEST)

# cell: the built-in example cells (build, resting contacts, reachable grasps)
add_executable(afford_cell_tests
  cell/examples_test.cpp
  cell/diagnostics_test.cpp
)
target_link_libraries(afford_cell_tests PRIVATE afford_test_support GTest::gtest_main afford::warnings)
gtest_discover_tests(afford_cell_tests DISCOVERY_MODE PRE_TEST)
# graph: the constraint graph (cgraph parses the DOT export back; linked to this test only)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CGRAPH REQUIRED IMPORTED_TARGET libcgraph)
add_executable(afford_graph_tests graph/graph_test.cpp graph/examples_graph_test.cpp
  graph/rule_pattern_test.cpp graph/state_rules_test.cpp)
target_link_libraries(afford_graph_tests PRIVATE afford_test_support PkgConfig::CGRAPH
  GTest::gtest_main afford::warnings)
gtest_discover_tests(afford_graph_tests DISCOVERY_MODE PRE_TEST)
# planning: paths and continuous validation
add_executable(afford_planning_tests
  planning/path_test.cpp
  planning/validation_test.cpp
  planning/parameters_test.cpp
  planning/nearest_neighbors_test.cpp
  planning/problem_test.cpp
  planning/collision_filter_test.cpp
  planning/solution_checker_test.cpp
  planning/task_model_test.cpp
  planning/task_collision_test.cpp
  planning/joint_limits_test.cpp
  planning/segment_labels_test.cpp
  planning/trajectory_sampling_test.cpp
)
target_link_libraries(afford_planning_tests PRIVATE afford_test_support GTest::gtest_main afford::warnings)
gtest_discover_tests(afford_planning_tests DISCOVERY_MODE PRE_TEST)

# Plugin fixtures (not installed, not in the product plugin folder): a straight-line planner
# and modules the registry must refuse.
set(AFFORD_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/tests/plugins)
function(afford_add_test_plugin name)
  add_library(${name} MODULE ${ARGN})
  set_target_properties(${name} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${AFFORD_TEST_PLUGIN_DIR}
    CXX_VISIBILITY_PRESET hidden)
  target_link_libraries(${name} PRIVATE afford::core afford::warnings)
endfunction()
afford_add_test_plugin(afford-test-straight plugins/straight_planner_plugin.cpp)
set(_bad_kinds wrong-abi wrong-version no-entry duplicate entry-is-data wrong-table
  count-overflow null-factory bad-name shadow short-table)
set(_bad_plugin_targets)
foreach(k RANGE 1 11)
  math(EXPR i "${k} - 1")
  list(GET _bad_kinds ${i} _name)
  afford_add_test_plugin(afford-test-${_name} plugins/bad_plugins.cpp)
  target_compile_definitions(afford-test-${_name} PRIVATE AFFORD_BAD_PLUGIN_KIND=${k})
  list(APPEND _bad_plugin_targets afford-test-${_name})
endforeach()

# Modules that crash or hang while loading, in a folder of their own: every process that
# loads tests/plugins would otherwise wait for the hanging one's probe timeout.
set(AFFORD_CRASHING_PLUGIN_DIR ${CMAKE_BINARY_DIR}/tests/crashing-plugins)
set(_crashing_kinds segfault-constructor abort-entry hang-factory)
foreach(k RANGE 1 3)
  math(EXPR i "${k} - 1")
  list(GET _crashing_kinds ${i} _name)
  afford_add_test_plugin(afford-test-${_name} plugins/crashing_plugins.cpp)
  set_target_properties(afford-test-${_name} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${AFFORD_CRASHING_PLUGIN_DIR})
  target_compile_definitions(afford-test-${_name} PRIVATE AFFORD_CRASHING_PLUGIN_KIND=${k})
  list(APPEND _bad_plugin_targets afford-test-${_name})
endforeach()

add_custom_target(afford_plugin_fixtures)
add_dependencies(afford_plugin_fixtures afford-test-straight ${_bad_plugin_targets})
add_executable(afford_plugin_tests planning/plugin_test.cpp planning/planner_contract_test.cpp
  planning/portfolio_test.cpp planning/outcome_explanation_test.cpp)
target_compile_definitions(afford_plugin_tests PRIVATE
  AFFORD_TEST_PLUGIN_DIR="${AFFORD_TEST_PLUGIN_DIR}"
  AFFORD_CRASHING_PLUGIN_DIR="${AFFORD_CRASHING_PLUGIN_DIR}"
  AFFORD_BUILD_PLUGIN_DIR="${AFFORD_PLUGIN_OUTPUT_DIRECTORY}")
target_link_libraries(afford_plugin_tests PRIVATE afford_test_support GTest::gtest_main afford::warnings)
add_dependencies(afford_plugin_tests afford-test-straight ${_bad_plugin_targets} ${AFFORD_PLUGINS})
gtest_discover_tests(afford_plugin_tests DISCOVERY_MODE PRE_TEST)
# post-processing: the shortcut optimizer plugin and time parametrization
add_executable(afford_post_tests
  planning/shortcut_test.cpp
  planning/time_parametrization_test.cpp
  planning/trajectory_export_test.cpp
)
# trajectory_export_test solves pick-place with the mrrt plugin and reads the JSON it writes.
target_compile_definitions(afford_post_tests PRIVATE
  AFFORD_SHORTCUT_DIR="$<TARGET_FILE_DIR:afford-shortcut>"
  AFFORD_MRRT_PLUGIN_DIR="$<TARGET_FILE_DIR:afford-mrrt>")
target_link_libraries(afford_post_tests PRIVATE afford_test_support nlohmann_json::nlohmann_json
  GTest::gtest_main afford::warnings)
add_dependencies(afford_post_tests afford-shortcut afford-mrrt)
gtest_discover_tests(afford_post_tests DISCOVERY_MODE PRE_TEST)
# mrrt: the Manipulation-RRT plugin, loaded from the build tree's plugin folder
add_executable(afford_mrrt_tests planning/mrrt_test.cpp)
target_compile_definitions(afford_mrrt_tests PRIVATE
  AFFORD_MRRT_PLUGIN_DIR="$<TARGET_FILE_DIR:afford-mrrt>")
target_link_libraries(afford_mrrt_tests PRIVATE afford_test_support GTest::gtest_main afford::warnings)
add_dependencies(afford_mrrt_tests afford-mrrt)
gtest_discover_tests(afford_mrrt_tests DISCOVERY_MODE PRE_TEST)
# render: the OSG scene and the OSMesa offscreen renderer (software GL, no display)
find_package(ZLIB REQUIRED)  # the test decodes the PNG bytes itself
# (afford::editor only for contactFromFace in the face-pick round trip; it does not depend on
# the render libraries)
add_executable(afford_render_tests
  render/render_test.cpp
  render/picking_test.cpp
  render/overlay_test.cpp
  render/gizmo_test.cpp
  render/mesh_colours_test.cpp
)
target_link_libraries(afford_render_tests PRIVATE afford::render afford::editor afford_test_support
  ZLIB::ZLIB GTest::gtest_main afford::warnings)
gtest_discover_tests(afford_render_tests DISCOVERY_MODE PRE_TEST)
# storage: the SQLite project database on real files in a temp folder (one test solves the
# drawer example with the mrrt plugin from the build tree)
find_package(SQLite3 REQUIRED)
add_executable(afford_storage_tests
  storage/storage_test_support.cpp
  storage/sha256_test.cpp
  storage/cell_test.cpp
  storage/cell_hash_test.cpp
  storage/table_columns_test.cpp
  storage/runs_test.cpp
  storage/files_test.cpp
  storage/safety_test.cpp
)
# files_test builds old-schema files from the storage library's own version-1 SQL.
target_include_directories(afford_storage_tests PRIVATE ${PROJECT_SOURCE_DIR}/storage/src)
target_compile_definitions(afford_storage_tests PRIVATE
  AFFORD_MRRT_PLUGIN_DIR="$<TARGET_FILE_DIR:afford-mrrt>")
target_link_libraries(afford_storage_tests PRIVATE afford::storage afford_test_support
  SQLite::SQLite3 GTest::gtest_main afford::warnings)
add_dependencies(afford_storage_tests afford-mrrt)
gtest_discover_tests(afford_storage_tests DISCOVERY_MODE PRE_TEST)
# editor: the project document and its commands (undo/redo, merges, command log replay),
# contact from face, handle suggestions, place and grasp; real project files in a temp folder.
add_executable(afford_editor_tests
  editor/editor_test_support.cpp
  editor/command_log_meshes_test.cpp
  editor/commands_test.cpp
  editor/geometry_test.cpp
  editor/task_test.cpp
  editor/fingers_test.cpp
  editor/annotation_pose_test.cpp
)
target_link_libraries(afford_editor_tests PRIVATE afford::editor afford_test_support
  SQLite::SQLite3 GTest::gtest_main afford::warnings)
gtest_discover_tests(afford_editor_tests DISCOVERY_MODE PRE_TEST)
# studio: the main window on Qt's offscreen platform with the software (OSMesa) viewport; the
# studio executables run as processes for the back-end choice at start and under an Xvfb the
# tests start themselves (skipped, saying why, where Xvfb is missing or cannot start): the
# OpenGL back-end's pictures are compared with the software back-end's (backends_test.cpp).
# AFFORD_WRITE_SCREENSHOTS=1 writes docs/images/studio/ (target studio-screenshots: the whole
# suite, so a test that keeps a screenshot cannot be left out of a list).
add_executable(afford_studio_tests studio/studio_test.cpp studio/backends_test.cpp
  studio/replay_test.cpp studio/graph_panel_test.cpp studio/command_line_test.cpp
  studio/panels_test.cpp studio/export_program_test.cpp studio/end_effector_test.cpp
  studio/viewport_edit_test.cpp
  studio/export_trajectory_test.cpp)
# backends_test keeps the two back-ends' pictures and their difference in the build tree.
target_compile_definitions(afford_studio_tests PRIVATE
  AFFORD_STUDIO="$<TARGET_FILE:afford-studio>"
  AFFORD_STUDIO_SOFTWARE="$<TARGET_FILE:afford-studio-software>"
  AFFORD_CLI="$<TARGET_FILE:afford>"
  AFFORD_BACKEND_IMAGES="${CMAKE_BINARY_DIR}/backend-comparison")
# The panels are the studio's own classes (gui/src/panels.hpp), read by the panel tests.
target_include_directories(afford_studio_tests PRIVATE ${PROJECT_SOURCE_DIR}/gui/src)
target_link_libraries(afford_studio_tests PRIVATE afford::gui_software afford_test_support
  GTest::gtest afford::warnings)
# export_trajectory_test compares the studio's files with `afford export`'s.
add_dependencies(afford_studio_tests afford-studio afford-studio-software afford ${AFFORD_PLUGINS})
gtest_discover_tests(afford_studio_tests DISCOVERY_MODE PRE_TEST)
add_custom_target(studio-screenshots
  COMMAND ${CMAKE_COMMAND} -E env AFFORD_WRITE_SCREENSHOTS=1
    AFFORD_SCREENSHOT_DIR=${PROJECT_SOURCE_DIR}/docs/images/studio
    $<TARGET_FILE:afford_studio_tests>
  DEPENDS afford_studio_tests
  COMMENT "Writing docs/images/studio/*.png"
  VERBATIM)

# Hostile inputs (issue 17): generated inputs and committed regression inputs run through the
# real `afford` executable under memory, CPU and wall-clock limits.
add_executable(afford_hostile_tests hostile/hostile_cli_test.cpp hostile/hostile_inputs.cpp
  hostile/child_process.cpp)
target_compile_definitions(afford_hostile_tests PRIVATE AFFORD_CLI="$<TARGET_FILE:afford>"
  AFFORD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(afford_hostile_tests PRIVATE GTest::gtest_main afford::warnings)
add_dependencies(afford_hostile_tests afford)
gtest_discover_tests(afford_hostile_tests DISCOVERY_MODE PRE_TEST)

if(AFFORD_FUZZ)
  add_subdirectory(fuzz)
endif()
# postprocess: the post-processor contract (every post-processor module and the guide's example
# plugin), programs read back and compared with solved runs (pick-place, handover), and
# `afford export --format <post-processor>` / `afford post-processors` as processes.
# The guide's example plugin, in a folder of its own (tests/plugins is the planner fixtures').
afford_add_test_plugin(afford-example-csv postprocess/example_post_processor_plugin.cpp)
set_target_properties(afford-example-csv PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/postprocess-plugins)
add_executable(afford_postprocess_tests
  postprocess/program_readers.cpp
  postprocess/post_processor_contract_test.cpp
  postprocess/round_trip_test.cpp
  postprocess/export_cli_test.cpp
)
target_compile_definitions(afford_postprocess_tests PRIVATE
  AFFORD_EXAMPLE_PLUGIN_DIR="$<TARGET_FILE_DIR:afford-example-csv>"
  AFFORD_BUILD_PLUGIN_DIR="${AFFORD_PLUGIN_OUTPUT_DIRECTORY}"
  AFFORD_CLI="$<TARGET_FILE:afford>")
target_link_libraries(afford_postprocess_tests PRIVATE afford::session afford_test_support yaml-cpp
  nlohmann_json::nlohmann_json GTest::gtest_main afford::warnings)
add_dependencies(afford_postprocess_tests afford afford-example-csv ${AFFORD_PLUGINS})
gtest_discover_tests(afford_postprocess_tests DISCOVERY_MODE PRE_TEST)
# campaign: campaign files, task hashes, result files, the OMPL benchmark database, the report
find_package(SQLite3 REQUIRED)
add_executable(afford_campaign_tests campaign/campaign_file_test.cpp campaign/task_test.cpp
  campaign/results_test.cpp)
target_link_libraries(afford_campaign_tests PRIVATE afford_test_support afford::campaign
  SQLite::SQLite3 GTest::gtest_main afford::warnings)
gtest_discover_tests(afford_campaign_tests DISCOVERY_MODE PRE_TEST)

# campaign on a real one-node Slurm cluster (root and slurm-wlm/munge, skipped otherwise)
add_executable(afford_slurm_tests app/campaign_slurm_test.cpp)
target_compile_definitions(afford_slurm_tests PRIVATE AFFORD_CLI="$<TARGET_FILE:afford>")
target_link_libraries(afford_slurm_tests PRIVATE afford_test_support afford::campaign
  SQLite::SQLite3 GTest::gtest_main afford::warnings)
add_dependencies(afford_slurm_tests afford)
gtest_discover_tests(afford_slurm_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 90)
# mrrt's pieces (plugins/mrrt/lib) on built-in examples, linked from its static library.
add_executable(afford_mrrt_lib_tests planning/mrrt_lib_test.cpp)
target_link_libraries(afford_mrrt_lib_tests PRIVATE afford::mrrt_lib afford_test_support
  GTest::gtest_main afford::warnings)
gtest_discover_tests(afford_mrrt_lib_tests DISCOVERY_MODE PRE_TEST)
# graph-search: its pieces (lib) and the plugin, loaded from the build tree's plugin folder
add_executable(afford_graph_search_lib_tests planning/graph_search_lib_test.cpp)
target_link_libraries(afford_graph_search_lib_tests PRIVATE afford::graph_search_lib
  afford_test_support GTest::gtest_main afford::warnings)
gtest_discover_tests(afford_graph_search_lib_tests DISCOVERY_MODE PRE_TEST)
add_executable(afford_graph_search_tests planning/graph_search_test.cpp)
target_compile_definitions(afford_graph_search_tests PRIVATE
  AFFORD_GRAPH_SEARCH_PLUGIN_DIR="$<TARGET_FILE_DIR:afford-graph-search>")
target_link_libraries(afford_graph_search_tests PRIVATE afford_test_support GTest::gtest_main
  afford::warnings)
add_dependencies(afford_graph_search_tests afford-graph-search)
gtest_discover_tests(afford_graph_search_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120)
