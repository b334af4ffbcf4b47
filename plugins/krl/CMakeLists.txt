# KUKA KRL: a .src with SPLINE/SPTP (or PTP) motions and $OUT at gripper events, and its .dat of
# E6AXIS points (docs/post-processors.md).
afford_add_plugin(afford-krl krl.cpp)
