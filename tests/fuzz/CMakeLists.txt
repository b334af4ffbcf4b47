# libFuzzer targets (AFFORD_FUZZ=ON, clang; docs/fuzzing.md). Each links the real libraries,
# built with ASan + UBSan and coverage instrumentation by the top-level AFFORD_FUZZ option.
set(AFFORD_FUZZ_TARGETS urdf srdf scene mesh project command_log)
set(AFFORD_FUZZ_WORK ${CMAKE_BINARY_DIR}/fuzz)
set(_fuzz_runs "")
foreach(t IN LISTS AFFORD_FUZZ_TARGETS)
  add_executable(afford_fuzz_${t} ${t}_fuzz.cpp)
  target_link_options(afford_fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(afford_fuzz_${t} PRIVATE afford::core afford::warnings)
  if(t STREQUAL "project" OR t STREQUAL "command_log")
    target_link_libraries(afford_fuzz_${t} PRIVATE afford::editor afford::storage
      nlohmann_json::nlohmann_json)
  endif()
  list(APPEND _fuzz_runs
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:afford_fuzz_${t}> ${t}
            ${AFFORD_FUZZ_SECONDS} ${AFFORD_FUZZ_WORK} ${CMAKE_CURRENT_SOURCE_DIR}/make_corpus.sh
            ${PROJECT_SOURCE_DIR})
endforeach()

# `cmake --build build-fuzz --target fuzz`: each target in turn for AFFORD_FUZZ_SECONDS, on a
# corpus seeded from ../shared/data and the test files; findings land in build-fuzz/fuzz/T/.
add_custom_target(fuzz ${_fuzz_runs}
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  USES_TERMINAL
  COMMENT "Running each fuzz target for ${AFFORD_FUZZ_SECONDS} s")
foreach(t IN LISTS AFFORD_FUZZ_TARGETS)
  add_dependencies(fuzz afford_fuzz_${t})
endforeach()
