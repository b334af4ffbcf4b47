<?xml version="1.0"?>
<!-- Afford's example cube for stacking: 5 cm, frame at its centre. -->
<robot name="cube">
  <link name="base_link">
    <visual><geometry><box size="0.05 0.05 0.05"/></geometry></visual>
    <collision><geometry><box size="0.05 0.05 0.05"/></geometry></collision>
  </link>
</robot>
