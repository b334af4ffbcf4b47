#The pieces of the graph - search planner(state sequences, the stacked waypoint solve, the leg
#planner, settings) : a static library linked into the plugin module and into its unit tests
#(tests / planning / graph_search_lib_test.cpp).
add_library(afford_graph_search_lib STATIC
                graph_search_settings.cpp state_sequences.cpp waypoint_solver.cpp leg_planner.cpp)
    add_library(afford::graph_search_lib ALIAS afford_graph_search_lib)
        set_target_properties(afford_graph_search_lib PROPERTIES POSITION_INDEPENDENT_CODE ON
                                  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
            target_include_directories(afford_graph_search_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
                target_link_libraries(afford_graph_search_lib PUBLIC
                                          afford::core afford::mrrt_lib PRIVATE afford::warnings)
