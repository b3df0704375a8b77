# Universal Robots UR5 (CB3 / e-Series UR5 kinematics), standard DH, from the maker's published
# table "DH parameters for calculations of kinematics and dynamics" (Universal Robots support
# article): d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465,
# d6 = 0.0823 m; alpha1 = pi/2, alpha4 = pi/2, alpha5 = -pi/2. Joint ranges: the UR5 technical
# specifications, +-360 deg on every joint. At q = 0 the flange is at (-817.25, -191.45,
# -5.491) mm (x = a2 + a3, y = -(d4 + d6), z = d1 - d5).
name: ur5
units: { length: m, angle: deg }
convention: standard_dh          # Rz(theta) Tz(d) Tx(a) Rx(alpha)
joints:
  - { name: shoulder_pan,  d: 0.089159, a: 0,        alpha:  90, min: -360, max: 360 }
  - { name: shoulder_lift, d: 0,        a: -0.425,   alpha:   0, min: -360, max: 360 }
  - { name: elbow,         d: 0,        a: -0.39225, alpha:   0, min: -360, max: 360 }
  - { name: wrist_1,       d: 0.10915,  a: 0,        alpha:  90, min: -360, max: 360 }
  - { name: wrist_2,       d: 0.09465,  a: 0,        alpha: -90, min: -360, max: 360 }
  - { name: wrist_3,       d: 0.0823,   a: 0,        alpha:   0, min: -360, max: 360 }
