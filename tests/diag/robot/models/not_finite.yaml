# tests/diag case robot_yaml_not_finite: an infinite length
name: arm
units: { length: mm, angle: deg }
convention: standard_dh
joints:
  - { name: shoulder, d: 0, a: .inf, alpha: 0, min: -180, max: 180 }
  - { name: elbow,    d: 0, a: 800,  alpha: 0, min: -180, max: 180 }
