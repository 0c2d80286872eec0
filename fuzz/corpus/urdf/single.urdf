<robot name="single">
  <link name="base_link"/>
  <link name="tool0"/>
  <joint name="j" type="revolute">
    <parent link="base_link"/><child link="tool0"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
