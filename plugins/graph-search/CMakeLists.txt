# The graph-search planner (see README.md): the planner class in graph_search.cpp, its pieces in
# lib/. It reuses mrrt's transition extender (projection, certified continuity, validation).
add_subdirectory(lib)
afford_add_plugin(afford-graph-search graph_search.cpp)
target_link_libraries(afford-graph-search PRIVATE afford::graph_search_lib)
