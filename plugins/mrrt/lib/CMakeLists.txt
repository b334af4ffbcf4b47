# The pieces of the mrrt planner (roadmap, transition extension, leaf tracking, goal agreement,
# goal generation, settings): a static library linked into the plugin module and into its
# unit tests (tests/planning/mrrt_*_test.cpp).
add_library(afford_mrrt_lib STATIC
  mrrt_settings.cpp
  roadmap.cpp
  transition_extension.cpp
  goal_agreement.cpp
  leaf_tracking.cpp
  goal_generation.cpp)
add_library(afford::mrrt_lib ALIAS afford_mrrt_lib)
set_target_properties(afford_mrrt_lib PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(afford_mrrt_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(afford_mrrt_lib PUBLIC afford::core PRIVATE afford::warnings)
