<?xml version="1.0"?>
<!-- Afford's example bar for the hand-over: 24 x 4 x 4 cm, frame at its centre, long axis x. -->
<robot name="bar">
  <link name="base_link">
    <visual><geometry><box size="0.24 0.04 0.04"/></geometry></visual>
    <collision><geometry><box size="0.24 0.04 0.04"/></geometry></collision>
  </link>
</robot>
