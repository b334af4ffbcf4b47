# afford::campaign — benchmark campaigns (docs/campaign-file.md): the campaign file, its tasks
# and their hashes, result files, the OMPL benchmark database merge, Slurm job-array scripts and
# the SVG report. Qt-free; the CLI's `afford campaign` commands are its only user besides the
# benchmarks.
find_package(yaml-cpp REQUIRED)
add_library(afford_campaign STATIC
  src/campaign_file.cpp
  src/task.cpp
  src/result_file.cpp
  src/measure.cpp
  src/collect.cpp
  src/slurm.cpp
  src/svg.cpp
  src/report.cpp
)
add_library(afford::campaign ALIAS afford_campaign)
target_include_directories(afford_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(afford_campaign PRIVATE AFFORD_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(afford_campaign
  PUBLIC afford::core afford::storage
  PRIVATE afford::warnings yaml-cpp nlohmann_json::nlohmann_json)
