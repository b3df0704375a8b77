<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="left"/>
  <link name="tip"/>
  <joint name="j1" type="fixed">
    <parent link="base"/>
    <child link="left"/>
  </joint>
  <joint name="j2" type="fixed">
    <parent link="left"/>
    <child link="tip"/>
  </joint>
  <joint name="j3" type="fixed">
    <parent link="base"/>
    <child link="tip"/>
  </joint>
</robot>
