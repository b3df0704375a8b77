<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="left"/>
  <link name="right"/>
  <joint name="j_left" type="revolute">
    <parent link="base"/>
    <child link="left"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="j_right" type="revolute">
    <parent link="base"/>
    <child link="right"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
