# A UR5 picks the hpp_tutorial box from one spot of the hpp_tutorial table and puts it down on
# another. Every model comes from the third-party folder ../shared/data (beside the project
# root); nothing is copied. It is read by loadSceneFile (afford/scene/scene_file.hpp); when the models
# are elsewhere, pass their folder in SceneOptions::packageRoots (the command line's
# --package-path), which is searched before the package_paths below. Every key is described
# in docs/scene-file.md.

name: ur5-box
summary: a UR5 at table height moves the hpp_tutorial box 0.5 m along the table

# Folders holding ROS packages, relative to this file: package://NAME/... is NAME/... in one
# of them. From docs/examples/, ../../../shared/data is the shared folder beside the project.
package_paths: [../../../shared/data]

robots:
  - name: ur5                      # the prefix: its joints are ur5/shoulder_pan_joint, ...
    urdf: package://example-robot-data/robots/ur_description/urdf/ur5_gripper.urdf
    srdf: package://example-robot-data/robots/ur_description/srdf/ur5_gripper.srdf
    # Mounted at the height of the table top (the SRDF's gripper "gripper" is on tool0).
    pose: {xyz: [0, 0, 0.73]}

environment:
  - name: table
    urdf: package://hpp_tutorial/urdf/table.urdf
    srdf: package://hpp_tutorial/srdf/table.srdf   # the top is a contact surface
    # The file puts the top's centre at x = 0.8; moved to x = 0.6 so that the top spans
    # x in [0.3, 0.9], y in [-0.8, 0.8] at z = 0.73, in front of the arm.
    pose: {xyz: [-0.2, 0, 0]}

objects:
  - name: box
    urdf: package://hpp_tutorial/urdf/box.urdf
    srdf: package://hpp_tutorial/srdf/box.srdf     # handles "handle", "handle2"; contact box_surface
    # Objects have a floating root by default; its translation is sampled in these bounds
    # (world frame): the space above the table top.
    bounds: {lower: [0.3, -0.8, 0.73], upper: [0.9, 0.8, 1.2]}
    annotations:
      handles:
        # Edits the SRDF's handle2: free rotation about the handle's z axis (the last mask
        # entry), so the box can be grasped by it at any angle about that axis.
        - name: handle2
          mask: "111110"

# Where everything starts. Joint values by prefixed name; objects by name with a pose.
initial:
  ur5/shoulder_lift_joint: -1.5708
  ur5/elbow_joint: 1.5708
  ur5/wrist_1_joint: -1.5708
  ur5/wrist_2_joint: -1.5708
  # The box lies on one of its 0.05 x 0.05 faces (its contact polygons are the two faces
  # normal to its x axis): x axis up, centre 0.015 m above the top.
  box: {xyz: [0.5, 0.25, 0.745], rpy: [0, -1.5707963267948966, 0]}

# What must be reached: the box 0.5 m further along the table, same orientation. The arm is
# free.
goal:
  box: {xyz: [0.5, -0.25, 0.745], rpy: [0, -1.5707963267948966, 0]}

# Which grasps the constraint graph may use (first match decides; full-match regular
# expressions on prefixed names). Both handles are allowed here; the rule only shows the form.
rules:
  - {grippers: "ur5/gripper", handles: "box/handle.*", allow: true}

planner:
  name: mrrt
  parameters: {range: 0.2}
  optimizer: shortcut
  seed: 1
  time_limit: 60
  threads: 1
