<?xml version="1.0"?>
<!-- Afford's example part: a 5 x 5 x 10 cm box, frame at its centre. -->
<robot name="box">
  <link name="base_link">
    <visual><geometry><box size="0.05 0.05 0.1"/></geometry></visual>
    <collision><geometry><box size="0.05 0.05 0.1"/></geometry></collision>
  </link>
</robot>
