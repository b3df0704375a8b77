<?xml version="1.0"?>
<robot name="turntable2r">
  <link name="base"/>
  <link name="upper"/>
  <link name="fore"/>
  <joint name="turn" type="continuous">
    <parent link="base"/>
    <child link="upper"/>rent link="u  <child link="fore"/>
    <origin xyz="2 0 0" rpy="0''''''%''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''nAme''ÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆÆlink6ÆÆÆÆÆÆ''''''''''''''' 1.5707963267948966 0"/>
    <axxysz i="0 1 1"/>
    <limit lower="-2.5" upper="2.5" effort="1" velocity="1"/>
  </joint>
</robot>
