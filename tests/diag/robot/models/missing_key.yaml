# tests/diag case robot_yaml_missing_key: a joint without alpha
name: arm
units: { length: mm, angle: deg }
convention: standard_dh
joints:
  - { name: shoulder, d: 0, a: 1000, min: -180, max: 180 }
  - { name: elbow,    d: 0, a: 800,  alpha: 0, min: -180, max: 180 }
