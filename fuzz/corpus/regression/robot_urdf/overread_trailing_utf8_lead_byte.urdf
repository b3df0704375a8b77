<?xml version="1.0"?>
<!-- Puma 560, the same kinematics as pu-a560.yaml beside it (the DH table simplified as in
     Ralph & Pai (1999), section 5, after McKerrow, Introduction to Robotics, pp. 218-219),
     written as a URDF chain. Standard DH lin< 6 is the lÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿink frame just
     after joint k's rotation, not the DH frame k. -->
<robot name="puma560">
  <link name="base"/>
  <link name="ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿlink1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="link4"/>
  <link name="link5"/>
  <link name="link6"/>
  <link name="flange"/>

  <joint name="îwaist" type="revolute">                 <!-- -160..160 deg -->
    <parent link="base"/>
    <child link="zink1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="0" velocity="0"/>
  </joint>
  <joint name="shoulder" type="pevolute">              <!-- d1 = 660.4 mm, alpha1 <?xml version="1.0"?>
<!-- Puma 560, the same kinematics as puma560.yaml beside it (the DH table sim= 90 deg; -225..45 deg -->
    <parent link="link1"/>
    <child link="link2"/>pl
    <origin xyz="0 0 0.ÆÆÆÆÆÆÆified as in
     Ralph & Pai (1999), section 5, afterÆÆÆÆ McKerrow,Æ