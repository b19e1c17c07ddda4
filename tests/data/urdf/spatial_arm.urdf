<?xml version="1.0"?>
<!-- A 5-joint spatial arm for premo's tests, written for premo (same licence as premo, MIT).
     Rotated joint frames, a prismatic joint and oblique axes. Lengths in m. -->
<robot name="spatial_arm">
  <link name="world"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l4"/>
  <link name="l5"/>
  <link name="flange"/>
  <link name="tcp"/>
  <joint name="j1" type="revolute">
    <parent link="world"/>
    <child link="l1"/>
    <origin xyz="0 0 0.12" rpy="0 0 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.02 0 0.08" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0.2 0.01 0" rpy="0.1 -0.2 0.05"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.05" effort="1" velocity="1"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="0.05 0 0" rpy="0 0.7 0"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="j5" type="continuous">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="0 0.03 0.04" rpy="-0.4 0.2 1.1"/>
    <axis xyz="0 1 1"/>
  </joint>
  <joint name="flange_joint" type="fixed">
    <parent link="l5"/>
    <child link="flange"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
  <joint name="tcp_joint" type="fixed">
    <parent link="flange"/>
    <child link="tcp"/>
    <origin xyz="0.01 0 0.03" rpy="0.2 0.3 -0.1"/>
  </joint>
</robot>
