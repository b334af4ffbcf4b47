<?xml version="1.0"?>
<!-- Afford's example work table: a top on four legs. The link frame is on the floor. -->
<robot name="table">
  <link name="table_link">
    <visual><origin xyz="0 0 0.39"/><geometry><box size="0.6 0.8 0.02"/></geometry></visual>
    <collision><origin xyz="0 0 0.39"/><geometry><box size="0.6 0.8 0.02"/></geometry></collision>
    <collision><origin xyz="0.27 0.37 0.19"/><geometry><box size="0.04 0.04 0.38"/></geometry></collision>
    <collision><origin xyz="-0.27 0.37 0.19"/><geometry><box size="0.04 0.04 0.38"/></geometry></collision>
    <collision><origin xyz="0.27 -0.37 0.19"/><geometry><box size="0.04 0.04 0.38"/></geometry></collision>
    <collision><origin xyz="-0.27 -0.37 0.19"/><geometry><box size="0.04 0.04 0.38"/></geometry></collision>
  </link>
</robot>
