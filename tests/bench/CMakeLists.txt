# Benchmarks: `cmake --build build --target bench` runs every benchmark executable, prints
# Google Benchmark's table and writes one CSV per executable to build/bench/.
find_package(benchmark REQUIRED)

set(AFFORD_BENCH_OUT ${CMAKE_BINARY_DIR}/bench)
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
