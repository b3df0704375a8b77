<?xml version="1.0"?>
<!-- Puma 560, the same kinematics as puma560.yaml beside it (the DH table simplified as in
     Ralph & Pai (1999), section 5, after McKerrow, Introduction to Robotics, pp. 218-219),
     written as a URDF chain. Standard DH link i is Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i):
     joint i rotates about z, and Tz(d_i) Tx(a_i) Rx(alpha_i) is the origin of joint i+1,
     xyz = (a_i, 0, d_i) m, rpy = (alpha_i, 0, 0); the last one is the fixed joint to the
     flange. Limits are the YAML's degrees in radians. position(q) is the same point as with
     the YAML (tests/lang/urdf_model_test.cc); frame(q, k) for k < 6 is the link frame just
     after joint k's rotation, not the DH frame k. -->
<robot name="puma560">
  <link name="base"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="link4"/>
  <link name="link5"/>
  <link name="link6"/>
  <link name="flange"/>

  <joint name="waist" type="revolute">                 <!-- -160..160 deg -->
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="0" velocity="0"/>
  </joint>
  <joint name="shoulder" type="revolute">              <!-- d1 = 660.4 mm, alpha1 = 90 deg; -225..45 deg -->
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.6604" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" effort="0" velocity="0"/>
  </joint>
  <joint name="elbow" type="revolute">                 <!-- d2 = 149.5 mm, a2 = 432 mm; -45..225 deg -->
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.432 0 0.1495" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981633974483" upper="3.9269908169872414" effort="0" velocity="0"/>
  </joint>
  <joint name="wrist1" type="revolute">                <!-- alpha3 = -90 deg; -110..170 deg -->
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9198621771937625" upper="2.9670597283903604" effort="0" velocity="0"/>
  </joint>
  <joint name="wrist2" type="revolute">                <!-- d4 = 432 mm, alpha4 = 90 deg; -100..100 deg -->
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.432" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7453292519943295" upper="1.7453292519943295" effort="0" velocity="0"/>
  </joint>
  <joint name="flange" type="revolute">                <!-- alpha5 = -90 deg; -266..266 deg -->
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642575810304916" upper="4.642575810304916" effort="0" velocity="0"/>
  </joint>
  <joint name="tool" type="fixed">                     <!-- d6 = 56.5 mm -->
    <parent link="link6"/>
    <child link="flange"/>
    <origin xyz="0 0 0.0565" rpy="0 0 0"/>
  </joint>
</robot>
