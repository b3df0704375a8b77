<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="upper"/>
  <joint name="shoulder" type="hinge">
    <parent link="base"/>
    <child link="upper"/>
  </joint>
</robot>
