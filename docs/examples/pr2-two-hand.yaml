# HPP benchmark "pr2-manipulation-two-hand" (humanoid-path-planner/hpp_benchmark, 2024/11-28,
# ../shared/data/hpp_benchmark/pr2-manipulation-two-hand/script.py): the PR2, its base, torso,
# head, laser and fingers locked, turns the hpp_tutorial box over on the kitchen's pancake
# table with both hands. HPP's graph factory makes 7 grasp states + 16 waypoint states and 71
# edges for these grippers, handles and rules (tests/io/hpp_examples_test.cpp says how).
#
# Remaining differences from HPP's script, and why:
# - Path projection and validation: HPP uses its "Progressive" path projector (step 0.2) and
#   "Dichotomy" path validation; Afford's planner uses its own continuity-certified projection
#   and continuous collision validation (planner parameters, docs/planner.md).
# - Joint bounds: the script's two setJointBounds calls are stated as written (joint_limits,
#   below). HPP then clears the configuration validations except collisions, so it does not
#   check joint bounds; Afford keeps every configuration within them and the URDF limits.
# - Finger joints: HPP locks all four finger joints at 0.5; the URDF makes r_finger mimic
#   l_finger on each gripper, so Afford locks the two masters and the mimics follow (same
#   values).
# - Base: HPP locks the planar base with lockPlanarJoint at (-3.2, -4, cos 1, sin 0); the same
#   lock here (x y theta = -3.2 -4 0).
# - Supports and handles: HPP's factory is given the pancake table top only
#   (environmentContacts) and the box's handles only (setObjects); the kitchen's SRDF
#   documents four more contact surfaces (removed here) and handles of its own (kept out of
#   the graph by two pair rules), so that the same graph results.
# - The box's height: the script writes z = 0.76 and projects it onto the table top with
#   applyConstraints; here it is written at the projected z = 0.745 (below).
# - HPP's addPassiveDofs (a velocity-space detail of its path optimizer) has no equivalent.
# - HPP's goal is a complete configuration projected onto 'free' (applyConstraints); the same
#   here (goal_configuration, projected onto the grasp-free state).
# - Level-set transitions: Afford's factory adds them for free grasp or placement parameters;
#   HPP's Python factory does not (the conformance test counts the rest).

name: pr2-two-hand
summary: the PR2 turns the hpp_tutorial box over on the kitchen's pancake table with both hands

package_paths: [../../../shared/data]

robots:
  - name: pr2
    urdf: package://example-robot-data/robots/pr2_description/urdf/pr2.urdf
    srdf: package://example-robot-data/robots/pr2_description/srdf/pr2_manipulation.srdf
    root_joint: planar

environment:
  - name: kitchen_area
    urdf: package://hpp_tutorial/urdf/kitchen_area.urdf
    srdf: package://hpp_tutorial/srdf/kitchen_area.srdf
    annotations:
      remove: [white_counter_top_sink, counter_bottom_fridge, counter_middle_fridge,
               drawer_fridge_bottom_bottom_link]

objects:
  - name: box
    urdf: package://hpp_tutorial/urdf/box.urdf
    srdf: package://hpp_tutorial/srdf/box.srdf

# q_init of the script: base at (-3.2, -4), fingers 0.5, torso 0.2, the box lying on its side
# (quaternion (0, c, 0, c): a quarter turn about y) on the pancake table. The script writes
# z = 0.76, 1.5 cm above the top, and projects it down with applyConstraints; written here
# where that projection puts it (z = 0.745), since Afford projects only an initial
# configuration in a grasp state.
initial:
  pr2: {xyz: [-3.2, -4, 0]}
  pr2/r_gripper_l_finger_joint: 0.5
  pr2/l_gripper_l_finger_joint: 0.5
  pr2/torso_lift_joint: 0.2
  box: {xyz: [-2.5, -3.6, 0.745], quaternion: [0, 0.7071067811865476, 0, 0.7071067811865476]}

# q_goal of the script: q_init with the box turned over (quaternion (0, -c, 0, c)) and moved
# 0.8 m along the table.
goal_configuration:
  box: {xyz: [-2.5, -4.4, 0.745], quaternion: [0, -0.7071067811865476, 0, 0.7071067811865476]}

# lockAll = lockhands + lockHeadAndTorso + lockPlanar, added to every state and transition
# (cg.addConstraints(graph = True, ...)); head, torso and laser at their q_init values.
# robot.setJointBounds(...) as the script writes it: (lower, upper) per coordinate.
joint_limits:
  - {joint: pr2/root_joint, bounds: [-5, -2, -5.2, -2.7]}
  - {joint: box/root_joint, bounds: [-5.1, -2, -5.2, -2.7, 0, 1.5]}

locked_joints:
  - {joint: pr2/l_gripper_l_finger_joint, value: 0.5}
  - {joint: pr2/r_gripper_l_finger_joint, value: 0.5}
  - {joint: pr2/head_pan_joint, value: 0}
  - {joint: pr2/head_tilt_joint, value: 0}
  - {joint: pr2/torso_lift_joint, value: 0.2}
  - {joint: pr2/laser_tilt_mount_joint, value: 0}
  - {joint: pr2/root_joint, value: [-3.2, -4, 0]}

# HPP's factory is given the box's handles only (setObjects); the kitchen's SRDF documents
# handles of its own, which these pair rules keep out of the graph.
rules:
  - {grippers: ".*", handles: "box/.*", allow: true}
  - {grippers: ".*", handles: ".*", allow: false}

# rules = [Rule([""], [""], True)]: an empty gripper pattern selects no gripper, so the rule
# applies to every state and allows it.
state_rules:
  - {grippers: [""], handles: [""], allow: true}

# setErrorThreshold(1e-3), setMaxIterProjection(40).
projection: {error_threshold: 1.0e-3, max_iterations: 40, tolerance: 1.0e-3}

planner:
  name: mrrt
  max_iterations: 5000     # setMaxIterPathPlanning(5000)
  time_limit: 300
