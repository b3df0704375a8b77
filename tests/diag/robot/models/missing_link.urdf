<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="upper"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="uper"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
