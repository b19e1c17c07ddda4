<?xml version="1.0"?>
<!-- A desktop SCARA for micro-assembly, written for premo's examples (same licence as premo,
     MIT). Lengths in m, angles in rad: a 40 mm column, arms of 60 mm and 45 mm, a
     prismatic quill of 20 mm stroke and a wrist; the tool point 12 mm below the wrist. -->
<robot name="micro_scara">
  <link name="base_link"/>
  <link name="column"/>
  <link name="arm1"/>
  <link name="arm2"/>
  <link name="quill"/>
  <link name="wrist"/>
  <link name="tool"/>
  <joint name="column_joint" type="fixed">
    <parent link="base_link"/>
    <child link="column"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="column"/>
    <child link="arm1"/>
    <origin xyz="0 0 0.01" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="2" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="arm1"/>
    <child link="arm2"/>
    <origin xyz="0.06 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="1" velocity="1"/>
  </joint>
  <joint name="quill_joint" type="prismatic">
    <parent link="arm2"/>
    <child link="quill"/>
    <origin xyz="0.045 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.02" effort="5" velocity="0.05"/>
  </joint>
  <joint name="wrist_joint" type="continuous">
    <parent link="quill"/>
    <child link="wrist"/>
    <origin xyz="0 0 0" rpy="3.141592653589793 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="wrist"/>
    <child link="tool"/>
    <origin xyz="0 0 0.012" rpy="0 0 0"/>
  </joint>
</robot>
