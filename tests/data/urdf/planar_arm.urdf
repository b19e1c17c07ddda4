<?xml version="1.0"?>
<!-- A planar two-link arm for premo's tests, written for premo (same licence as premo, MIT).
     Lengths in m, angles in rad. A fixed mount joint and a fixed tool joint are folded into
     the screws; the camera link is a side branch off the chain. -->
<robot name="planar_arm">
  <link name="base_link"/>
  <link name="mount"/>
  <link name="upper_arm"/>
  <link name="forearm"/>
  <link name="tool0"/>
  <link name="camera"/>
  <joint name="mount_joint" type="fixed">
    <parent link="base_link"/>
    <child link="mount"/>
    <origin xyz="0.1 0.05 0.02" rpy="0 0 0"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="mount"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="1"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="forearm"/>
    <child link="tool0"/>
    <origin xyz="0.25 0 0" rpy="0 0 0.5"/>
  </joint>
  <joint name="camera_joint" type="fixed">
    <parent link="base_link"/>
    <child link="camera"/>
    <origin xyz="0 0 1" rpy="3.14159 0 0"/>
  </joint>
</robot>
