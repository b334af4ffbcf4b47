cmake_minimum_required(VERSION 3.25)
project(Afford VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Manipulation planning workbench for documented objects")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # Benchmarks and planner runs are meaningless without optimization.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(AFFORD_PLUGIN_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/afford/plugins)

option(AFFORD_BUILD_TESTS "Build the GoogleTest suites" ON)
option(AFFORD_BUILD_BENCHMARKS "Build the benchmarks in tests/bench" ON)

# Sanitizers for every target (docs/sanitizers.md): "address,undefined" or "thread".
set(AFFORD_SANITIZE "" CACHE STRING
    "Build with sanitizers: empty, address,undefined (or either alone), or thread")
# libFuzzer targets in tests/fuzz (clang only; docs/fuzzing.md). Instruments every target
# with ASan + UBSan and coverage; the targets run from the `fuzz` build target.
option(AFFORD_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
set(AFFORD_FUZZ_SECONDS 600 CACHE STRING "Seconds each fuzz target runs in the fuzz target")
if(AFFORD_SANITIZE)
  string(REPLACE "," ";" _afford_sanitizers "${AFFORD_SANITIZE}")
  foreach(s IN LISTS _afford_sanitizers)
    if(NOT s MATCHES "^(address|undefined|thread)$")
      message(FATAL_ERROR "AFFORD_SANITIZE: unknown sanitizer '${s}' "
                          "(use address,undefined or thread)")
    endif()
  endforeach()
  if("thread" IN_LIST _afford_sanitizers AND "address" IN_LIST _afford_sanitizers)
    message(FATAL_ERROR "AFFORD_SANITIZE: thread and address cannot be combined; "
                        "build them in two build folders")
  endif()
  # Every finding stops the test that met it, so a sanitized suite passes only when clean.
  add_compile_options(-fsanitize=${AFFORD_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${AFFORD_SANITIZE})
endif()
if(AFFORD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AFFORD_FUZZ needs clang: configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(AFFORD_SANITIZE)
    message(FATAL_ERROR "AFFORD_FUZZ already builds with address,undefined; leave AFFORD_SANITIZE empty")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Our libraries are shared (afford::model, afford::io, afford::core, the plugins): without this
# flag every call between two functions of one library goes through the PLT and cannot be
# inlined, because ELF lets another library interpose any exported symbol. Nobody interposes
# ours; the flag gave the flip benchmark back the 15-20 % the library split had cost it.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-fno-semantic-interposition AFFORD_HAS_NO_SEMANTIC_INTERPOSITION)
if(AFFORD_HAS_NO_SEMANTIC_INTERPOSITION)
  add_compile_options(-fno-semantic-interposition)
endif()

# Warnings for every target of ours.
add_library(afford_warnings INTERFACE)
target_compile_options(afford_warnings INTERFACE -Wall -Wextra)
add_library(afford::warnings ALIAS afford_warnings)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
# RE2: the rule patterns' regular expressions (core/src/graph/rule_pattern.cpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(RE2 REQUIRED re2)

add_subdirectory(core)
add_subdirectory(storage)
add_subdirectory(editor)
add_subdirectory(plugins)
add_subdirectory(gui)
add_subdirectory(app)

if(AFFORD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
