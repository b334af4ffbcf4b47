# Universal Robots URScript: servoj at the controller period or movej waypoints with blend radii
# (docs/post-processors.md).
afford_add_plugin(afford-urscript urscript.cpp)
