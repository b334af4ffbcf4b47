# ROS trajectory_msgs/JointTrajectory as YAML, with a second YAML of gripper commands and sync
# points (docs/post-processors.md).
afford_add_plugin(afford-joint-trajectory joint_trajectory.cpp)
