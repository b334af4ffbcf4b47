# Benchmarks: `cmake --build build --target bench` runs every benchmark executable, prints
# Google Benchmark's table and writes one CSV per executable to build/bench/.
find_package(benchmark REQUIRED)

# Cached so that bench_targets.cmake, included from the parent directory, sees it.
set(AFFORD_BENCH_OUT ${CMAKE_BINARY_DIR}/bench CACHE INTERNAL "")
set(AFFORD_BENCHMARKS "" CACHE INTERNAL "")

# afford_add_benchmark(NAME src...) — an executable tests/bench/NAME.
function(afford_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE afford_test_support benchmark::benchmark afford::warnings)
  set(AFFORD_BENCHMARKS ${AFFORD_BENCHMARKS} ${name} CACHE INTERNAL "")
endfunction()

# Each benchmark source is added below by the module it measures.

# collision
afford_add_benchmark(collision_bench collision_bench.cpp)
target_link_libraries(collision_bench PRIVATE fcl)
afford_add_benchmark(kinematics_bench kinematics_bench.cpp)
# planning: continuous path validation with and without the convex-hull bound
afford_add_benchmark(validation_bench validation_bench.cpp)
# constraints: projection and continuity benchmarks; OMPL (benchmark-only dependency) gives the
# comparison with ompl::base::Constraint::project.
afford_add_benchmark(constraints_bench constraints_bench.cpp)
# Only libompl itself: OMPL_LIBRARIES also names Boost development libraries that the headers
# used here do not need (and that are not installed).
find_package(ompl QUIET)
find_library(AFFORD_OMPL_LIBRARY NAMES ompl)
if(OMPL_FOUND AND AFFORD_OMPL_LIBRARY)
  target_include_directories(constraints_bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(constraints_bench PRIVATE ${AFFORD_OMPL_LIBRARY})
  target_compile_definitions(constraints_bench PRIVATE AFFORD_HAVE_OMPL=1)
else()
  message(STATUS "OMPL not found: constraints_bench runs without the OMPL comparison")
endif()
# planning: the mrrt plugin on the built-in examples and on docs/examples/ur5-box.yaml (third-
# party models, skipped without ../shared/data): seeds 1..20, at most 30 minutes in all, the
# plugin loaded from the build tree's plugin folder.
afford_add_benchmark(planner_bench planner_bench.cpp)
target_compile_definitions(planner_bench PRIVATE
  AFFORD_BENCH_PLUGIN_DIR="$<TARGET_FILE_DIR:afford-mrrt>"
  AFFORD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(planner_bench afford-mrrt)
# planning: the transition-probability sweep of seed 001 §7.3 (P(NH→H) × P(H→NH) grid on drawer
# and pick-place, about 3 minutes); writes build/bench/sweep_<example>.csv and
# docs/images/sweep-<example>.svg.
afford_add_benchmark(sweep_bench sweep_bench.cpp)
target_link_libraries(sweep_bench PRIVATE afford::campaign)
target_compile_definitions(sweep_bench PRIVATE
  AFFORD_BENCH_PLUGIN_DIR="$<TARGET_FILE_DIR:afford-mrrt>"
  AFFORD_BENCH_OUT_DIR="${AFFORD_BENCH_OUT}"
  AFFORD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(sweep_bench afford-mrrt)
# planning: transit on pick-place, mrrt beside OMPL's RRTConnect on the same collision checker
# (20 seeds each, 10 s per seed). OMPL as for constraints_bench: libompl only, this target only.
afford_add_benchmark(transit_bench transit_bench.cpp)
target_compile_definitions(transit_bench PRIVATE
  AFFORD_BENCH_PLUGIN_DIR="$<TARGET_FILE_DIR:afford-mrrt>")
add_dependencies(transit_bench afford-mrrt)
if(OMPL_FOUND AND AFFORD_OMPL_LIBRARY)
  target_include_directories(transit_bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(transit_bench PRIVATE ${AFFORD_OMPL_LIBRARY})
  target_compile_definitions(transit_bench PRIVATE AFFORD_HAVE_OMPL=1)
else()
  message(STATUS "OMPL not found: transit_bench runs without the OMPL comparison")
endif()
# planning: the nearest-neighbour index (GNAT) against the linear scan at 10^3, 10^4 and 10^5
# configurations of the stack cell.
afford_add_benchmark(nearest_neighbors_bench nearest_neighbors_bench.cpp)
# campaign: plan of a 100,000-task campaign (target < 2 s) and collect of 10,000 generated
# results into the OMPL benchmark database (target < 10 s).
afford_add_benchmark(campaign_bench campaign_bench.cpp)
target_link_libraries(campaign_bench PRIVATE afford::campaign)
