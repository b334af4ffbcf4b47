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
