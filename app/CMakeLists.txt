add_subdirectory(session)
add_subdirectory(campaign)

# afford — the headless command line (no Qt).
add_executable(afford
  cli/main.cpp
  cli/inspect.cpp
  cli/solve.cpp
  cli/graph.cpp
  cli/common.cpp
  cli/project.cpp
  cli/info_collision.cpp
  cli/export.cpp
  cli/post_processors.cpp
  cli/bench.cpp
  cli/render.cpp
  cli/edit.cpp
  cli/edit_collision.cpp
  cli/edit_limits.cpp
  cli/suggest.cpp
  cli/campaign.cpp
  cli/campaign_run.cpp
  cli/campaign_task.cpp
  cli/campaign_submit.cpp
  cli/campaign_collect.cpp
)
# The plugins are found beside the executable (../lib/afford/plugins).
add_dependencies(afford ${AFFORD_PLUGINS})
target_link_libraries(afford PRIVATE afford::core afford::storage afford::session afford::campaign afford::editor afford::render CLI11::CLI11 nlohmann_json::nlohmann_json afford::warnings)

# afford-studio — the graphical workbench (Qt). One source, two executables that differ only in
# the viewport back-end they link (gui/CMakeLists.txt): afford-studio draws with OpenGL and,
# when the platform offers none (QT_QPA_PLATFORM=offscreen, no display), hands over at start to
# afford-studio-software beside it, which draws with OSMesa.
foreach(_backend opengl software)
  if(_backend STREQUAL "opengl")
    set(_studio afford-studio)
  else()
    set(_studio afford-studio-software)
  endif()
  add_executable(${_studio} studio/main.cpp)
  add_dependencies(${_studio} ${AFFORD_PLUGINS})
  target_link_libraries(${_studio} PRIVATE afford::gui_${_backend} afford::warnings)
endforeach()
add_dependencies(afford-studio afford-studio-software)
