<?xml version="1.0"?>
<!-- Afford's own example arm: six revolute joints (z y y z y z: shoulder, elbow, spherical
     wrist), primitive collision geometry, a parallel-jaw gripper on the flange. Inertials: masses of a
     5 kg-payload arm, each at its link's geometry centre with the inertia of that solid shape
     (for the centre of mass and balance). Dimensions are round numbers chosen for the example cell, not a copy of any commercial robot. -->
<robot name="afford_arm">
  <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
  <material name="orange"><color rgba="0.95 0.5 0.1 1"/></material>

  <link name="base_link">
    <inertial><origin xyz="0 0 0.075"/><mass value="4.0"/><inertia ixx="0.0139" ixy="0" ixz="0" iyy="0.0139" iyz="0" izz="0.0128"/></inertial>
    <visual><origin xyz="0 0 0.075"/><geometry><cylinder radius="0.08" length="0.15"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.075"/><geometry><cylinder radius="0.08" length="0.15"/></geometry></collision>
  </link>
  <link name="shoulder_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="3.7"/><inertia ixx="0.00699" ixy="0" ixz="0" iyy="0.00699" iyz="0" izz="0.00782"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.065" length="0.1"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.065" length="0.1"/></geometry></collision>
  </link>
  <link name="upper_arm_link">
    <inertial><origin xyz="0 0 0.2"/><mass value="8.4"/><inertia ixx="0.116" ixy="0" ixz="0" iyy="0.116" iyz="0" izz="0.00896"/></inertial>
    <visual><origin xyz="0 0 0.2"/><geometry><box size="0.08 0.08 0.4"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.2"/><geometry><box size="0.08 0.08 0.4"/></geometry></collision>
  </link>
  <link name="forearm_link">
    <inertial><origin xyz="0 0 0.175"/><mass value="2.3"/><inertia ixx="0.0242" ixy="0" ixz="0" iyy="0.0242" iyz="0" izz="0.00138"/></inertial>
    <visual><origin xyz="0 0 0.175"/><geometry><box size="0.06 0.06 0.35"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0 0.175"/><geometry><box size="0.06 0.06 0.35"/></geometry></collision>
  </link>
  <link name="wrist_1_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.2"/><inertia ixx="0.00137" ixy="0" ixz="0" iyy="0.00137" iyz="0" izz="0.000735"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.035" length="0.1"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.035" length="0.1"/></geometry></collision>
  </link>
  <link name="wrist_2_link">
    <inertial><origin xyz="0 0 0.04"/><mass value="1.2"/><inertia ixx="0.000768" ixy="0" ixz="0" iyy="0.000768" iyz="0" izz="0.000768"/></inertial>
    <visual><origin xyz="0 0 0.04"/><geometry><sphere radius="0.04"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0 0.04"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <link name="flange_link">
    <inertial><origin xyz="0 0 0.01"/><mass value="0.2"/><inertia ixx="6.79e-05" ixy="0" ixz="0" iyy="6.79e-05" iyz="0" izz="0.000123"/></inertial>
    <visual><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.035" length="0.02"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.035" length="0.02"/></geometry></collision>
  </link>
  <link name="hand_link">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.4"/><inertia ixx="0.000493" ixy="0" ixz="0" iyy="6.67e-05" iyz="0" izz="0.000533"/></inertial>
    <visual><origin xyz="0 0 0.02"/><geometry><box size="0.04 0.12 0.02"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.02"/><geometry><box size="0.04 0.12 0.02"/></geometry></collision>
  </link>
  <link name="left_finger_link">
    <inertial><origin xyz="0 0 0.03"/><mass value="0.05"/><inertia ixx="1.54e-05" ixy="0" ixz="0" iyy="1.67e-05" iyz="0" izz="2.08e-06"/></inertial>
    <visual><origin xyz="0 0 0.03"/><geometry><box size="0.02 0.01 0.06"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0 0.03"/><geometry><box size="0.02 0.01 0.06"/></geometry></collision>
  </link>
  <link name="right_finger_link">
    <inertial><origin xyz="0 0 0.03"/><mass value="0.05"/><inertia ixx="1.54e-05" ixy="0" ixz="0" iyy="1.67e-05" iyz="0" izz="2.08e-06"/></inertial>
    <visual><origin xyz="0 0 0.03"/><geometry><box size="0.02 0.01 0.06"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0 0.03"/><geometry><box size="0.02 0.01 0.06"/></geometry></collision>
  </link>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.15"/><axis xyz="0 0 1"/>
    <limit lower="-3.1416" upper="3.1416" velocity="2.0" effort="150"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="2.0" effort="150"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" velocity="2.5" effort="100"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="0 0 0.35"/><axis xyz="0 0 1"/>
    <limit lower="-3.1416" upper="3.1416" velocity="3.0" effort="30"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-2.2" upper="2.2" velocity="3.0" effort="30"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="flange_link"/>
    <origin xyz="0 0 0.08"/><axis xyz="0 0 1"/>
    <limit lower="-3.1416" upper="3.1416" velocity="3.0" effort="30"/>
  </joint>
  <joint name="hand_joint" type="fixed">
    <parent link="flange_link"/><child link="hand_link"/>
    <origin xyz="0 0 0.02"/>
  </joint>
  <joint name="left_finger_joint" type="prismatic">
    <parent link="hand_link"/><child link="left_finger_link"/>
    <origin xyz="0 0.005 0.03"/><axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.05" velocity="0.1" effort="40"/>
  </joint>
  <joint name="right_finger_joint" type="prismatic">
    <parent link="hand_link"/><child link="right_finger_link"/>
    <origin xyz="0 -0.005 0.03"/><axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.05" velocity="0.1" effort="40"/>
    <mimic joint="left_finger_joint" multiplier="1" offset="0"/>
  </joint>
</robot>
