<robot name="r"><link name="l0"/><link name="l1"/><link name="l2"/>
<joint name="a" type="fixed"><parent link="l0"/><child link="l1"/></joint>
</robot>
