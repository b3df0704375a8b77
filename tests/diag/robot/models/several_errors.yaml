# tests/diag case robot_yaml_several_errors: every problem in the file is reported, not just the first
name: arm
units: { length: mm, angle: dgr }
convention: standard_dh
joints:
  - { name: shoulder, d: x, a: 1000, alpha: 0, min: 10, max: 0 }
  - { name: elbow, d: 0, a: 800, alpha: 0, min: -180, max: 180, colour: red }
