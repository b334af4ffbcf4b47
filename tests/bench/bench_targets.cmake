# Included last by tests/CMakeLists.txt: one `bench` target running every benchmark.
# AFFORD_BENCH_OUT is set in tests/bench (a subdirectory scope): set it again here.
set(AFFORD_BENCH_OUT ${CMAKE_BINARY_DIR}/bench)
set(_commands "")
foreach(b IN LISTS AFFORD_BENCHMARKS)
  list(APPEND _commands COMMAND $<TARGET_FILE:${b}>
       --benchmark_out=${AFFORD_BENCH_OUT}/${b}.csv --benchmark_out_format=csv
       --benchmark_counters_tabular=true)
endforeach()
add_custom_target(bench
  COMMAND ${CMAKE_COMMAND} -E make_directory ${AFFORD_BENCH_OUT}
  ${_commands}
  DEPENDS ${AFFORD_BENCHMARKS}
  USES_TERMINAL
  COMMENT "Running benchmarks; CSV in ${AFFORD_BENCH_OUT}")
