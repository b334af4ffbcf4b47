# Manipulation-RRT with crossed-foliation handling (see README.md): the planner class in
# mrrt.cpp, its pieces in lib/.
add_subdirectory(lib)
afford_add_plugin(afford-mrrt mrrt.cpp)
target_link_libraries(afford-mrrt PRIVATE afford::mrrt_lib)
