# tests/diag case robot_yaml_duplicate_joint: two joints with one name
name: arm
units: { length: mm, angle: deg }
convention: standard_dh
joints:
  - { name: shoulder, d: 0, a: 1000, alpha: 0, min: -180, max: 180 }
  - { name: shoulder, d: 0, a: 800, alpha: 0, min: -180, max: 180 }
