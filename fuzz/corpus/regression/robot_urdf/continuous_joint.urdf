<?xml version="1.0"?>
<robot name="turntable2r">
  <link name="base"/>
  <link name="upper"/>
  <link name="fore"/>
  <joint name="turn" type="continuous">
    <parent link="base"/>
    <child link="upper"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="1 0 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 1"/>
    <limit lower="-2.5" upper="2.5" effort="1" velocity="1"/>
  </joint>
</robot>
