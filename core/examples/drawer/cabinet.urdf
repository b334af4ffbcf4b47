<?xml version="1.0"?>
<!-- Afford's example cabinet: a 40 x 40 x 55 cm carcass (frame on the floor at the centre of
     its footprint, front face at x = -0.2) with one drawer at the top that slides out along -x
     on a prismatic joint (0 closed, 0.25 m open). Panels are 2 cm thick; the drawer (36 x 34 x
     10 cm outside, 1.5 cm panels, frame at the centre of its front face) has a 5 mm gap to the
     carcass all round, and a bar handle 3.5 cm in front of its front face. -->
<robot name="cabinet">
  <material name="wood"><color rgba="0.7 0.55 0.35 1"/></material>
  <material name="steel"><color rgba="0.75 0.75 0.8 1"/></material>

  <link name="carcass_link">
    <!-- top -->
    <visual><origin xyz="0 0 0.54"/><geometry><box size="0.4 0.4 0.02"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0 0 0.54"/><geometry><box size="0.4 0.4 0.02"/></geometry></collision>
    <!-- sides -->
    <visual><origin xyz="0 0.19 0.265"/><geometry><box size="0.4 0.02 0.53"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0 0.19 0.265"/><geometry><box size="0.4 0.02 0.53"/></geometry></collision>
    <visual><origin xyz="0 -0.19 0.265"/><geometry><box size="0.4 0.02 0.53"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0 -0.19 0.265"/><geometry><box size="0.4 0.02 0.53"/></geometry></collision>
    <!-- back -->
    <visual><origin xyz="0.19 0 0.265"/><geometry><box size="0.02 0.36 0.53"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0.19 0 0.265"/><geometry><box size="0.02 0.36 0.53"/></geometry></collision>
    <!-- shelf under the drawer -->
    <visual><origin xyz="-0.01 0 0.41"/><geometry><box size="0.38 0.36 0.02"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="-0.01 0 0.41"/><geometry><box size="0.38 0.36 0.02"/></geometry></collision>
    <!-- closed front below the drawer -->
    <visual><origin xyz="-0.19 0 0.2"/><geometry><box size="0.02 0.36 0.4"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="-0.19 0 0.2"/><geometry><box size="0.02 0.36 0.4"/></geometry></collision>
  </link>

  <link name="drawer_link">
    <!-- front, back, sides, bottom -->
    <visual><origin xyz="0.0075 0 0"/><geometry><box size="0.015 0.34 0.1"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0.0075 0 0"/><geometry><box size="0.015 0.34 0.1"/></geometry></collision>
    <visual><origin xyz="0.3525 0 0"/><geometry><box size="0.015 0.34 0.1"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0.3525 0 0"/><geometry><box size="0.015 0.34 0.1"/></geometry></collision>
    <visual><origin xyz="0.18 0.1625 0"/><geometry><box size="0.33 0.015 0.1"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0.18 0.1625 0"/><geometry><box size="0.33 0.015 0.1"/></geometry></collision>
    <visual><origin xyz="0.18 -0.1625 0"/><geometry><box size="0.33 0.015 0.1"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0.18 -0.1625 0"/><geometry><box size="0.33 0.015 0.1"/></geometry></collision>
    <visual><origin xyz="0.18 0 -0.0425"/><geometry><box size="0.33 0.31 0.015"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0.18 0 -0.0425"/><geometry><box size="0.33 0.31 0.015"/></geometry></collision>
    <!-- handle: a 12 cm bar, 1.5 cm square, on two posts -->
    <visual><origin xyz="-0.035 0 0"/><geometry><box size="0.015 0.12 0.015"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="-0.035 0 0"/><geometry><box size="0.015 0.12 0.015"/></geometry></collision>
    <visual><origin xyz="-0.01375 0.05 0"/><geometry><box size="0.0275 0.015 0.015"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="-0.01375 0.05 0"/><geometry><box size="0.0275 0.015 0.015"/></geometry></collision>
    <visual><origin xyz="-0.01375 -0.05 0"/><geometry><box size="0.0275 0.015 0.015"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="-0.01375 -0.05 0"/><geometry><box size="0.0275 0.015 0.015"/></geometry></collision>
  </link>

  <joint name="drawer_joint" type="prismatic">
    <parent link="carcass_link"/><child link="drawer_link"/>
    <origin xyz="-0.2 0 0.475"/><axis xyz="-1 0 0"/>
    <limit lower="0.0" upper="0.25" velocity="0.2" effort="50"/>
  </joint>
</robot>
