# Manipulation-RRT with crossed-foliation handling (see README.md).
afford_add_plugin(afford-mrrt mrrt.cpp)
