<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="upper"/>
  <link name="lower"/>
  <joint name="elbow" type="fixed">
    <parent link="upper"/>
    <child link="lower"/>
  </joint>
  <joint name="back" type="fixed">
    <parent link="lower"/>
    <child link="upper"/>
  </joint>
</robot>
