# tests/diag case robot_yaml_wrong_type: a length that is not a number
name: arm
units: { length: mm, angle: deg }
convention: standard_dh
joints:
  - { name: shoulder, d: abc, a: 1000, alpha: 0, min: -180, max: 180 }
  - { name: elbow,    d: 0, a: 800,  alpha: 0, min: -180, max: 180 }
