<?xml version="1.0"?>
<!-- Afford's example block to turn over: 12 (x) x 5 (y) x 8 (z) cm, frame at its centre. The
     12 cm length puts the top and bottom faces' centres 6 cm above the table when the block
     lies on an end face (x), high enough for a horizontal approach of the wrist. -->
<robot name="block">
  <link name="base_link">
    <visual><geometry><box size="0.12 0.05 0.08"/></geometry></visual>
    <collision><geometry><box size="0.12 0.05 0.08"/></geometry></collision>
  </link>
</robot>
