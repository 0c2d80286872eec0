<?xml version="1.0"?>
<robot name="arm3">
  <link name="world"/>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.005"/>
    </inertial>
  </link>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="flange"/>
  <link name="tool0"/>
  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <joint name="shoulder_joint" type="revolute">
    <origin xyz="0 0 0.122" rpy="0 0 3.141592653589793"/>
    <parent link="base_link"/>
    <child link="link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="133" velocity="2.5964"/>
  </joint>
  <joint name="upper_arm_joint" type="revolute">
    <origin xyz="0 0.1215 0" rpy="-1.5707963 -1.5707963 0"/>
    <parent link="link1"/>
    <child link="link2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="133" velocity="2.5964"/>
  </joint>
  <joint name="wrist_joint" type="continuous">
    <origin xyz="0.408 0 0" rpy="3.1415926 0 0"/>
    <parent link="link2"/>
    <child link="link3"/>
    <axis xyz="0 0.6 0.8"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="flange_joint" type="fixed">
    <origin xyz="0 0 0.094" rpy="0 0 0"/>
    <parent link="link3"/>
    <child link="flange"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <origin xyz="0 0 0.05" rpy="0 1.5707963 0"/>
    <parent link="flange"/>
    <child link="tool0"/>
  </joint>
</robot>
