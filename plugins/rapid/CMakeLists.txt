# ABB RAPID module: MoveAbsJ jointtargets, speeddata and zonedata chosen from the trajectory,
# SetDO at gripper events (docs/post-processors.md).
afford_add_plugin(afford-rapid rapid.cpp)
