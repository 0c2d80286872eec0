<?xml version="1.0" encoding="utf-8"?>
<!-- prismatic + mimic joints, materials and a mesh: pickopt refuses the chain -->
<robot name="gripper">
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
  <link name="base_link">
    <visual><geometry><mesh filename="package://x/base.stl" scale="0.001 0.001 0.001"/></geometry><material name="grey"/></visual>
    <collision><geometry><cylinder radius="0.05" length="0.1"/></geometry></collision>
  </link>
  <link name="slider"><visual><geometry><box size="0.1 0.02 0.02"/></geometry></visual></link>
  <link name="tool0"><collision><geometry><sphere radius="0.01"/></geometry></collision></link>
  <joint name="slide" type="prismatic">
    <parent link="base_link"/><child link="slider"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.1"/>
    <safety_controller soft_lower_limit="0.001" soft_upper_limit="0.039" k_position="100" k_velocity="10"/>
  </joint>
  <joint name="finger" type="revolute">
    <parent link="slider"/><child link="tool0"/><axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
    <mimic joint="slide" multiplier="2" offset="0"/>
    <calibration rising="0.0"/>
  </joint>
</robot>
