# Planner, optimizer and post-processor plugins: one shared module each, built into build/lib/afford/plugins/
# and loaded at run time by afford::PluginRegistry (core/include/afford/planning/plugin.hpp).

# afford_add_plugin(NAME src...) — a module NAME.so exporting afford_plugin_entry.
function(afford_add_plugin name)
  add_library(${name} MODULE ${ARGN})
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${AFFORD_PLUGIN_OUTPUT_DIRECTORY}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(${name} PRIVATE afford::core afford::warnings)
  install(TARGETS ${name} LIBRARY DESTINATION lib/afford/plugins)
  set(AFFORD_PLUGINS ${AFFORD_PLUGINS} ${name} CACHE INTERNAL "")
endfunction()

set(AFFORD_PLUGINS "" CACHE INTERNAL "")
# Each plugin folder is added below.
add_subdirectory(shortcut)
add_subdirectory(mrrt)
add_subdirectory(graph-search)
# Controller post-processors (docs/post-processors.md).
add_subdirectory(joint-trajectory)
add_subdirectory(urscript)
add_subdirectory(rapid)
add_subdirectory(krl)
