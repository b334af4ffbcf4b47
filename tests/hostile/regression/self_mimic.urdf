<robot name="r"><link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/><joint name="a" type="revolute"><parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="a"/></joint>
</robot>
