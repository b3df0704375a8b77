# tests/diag case robot_yaml_syntax_error: a flow mapping that is never closed
name: arm
units: { length: mm, angle: deg }
convention: standard_dh
joints:
  - { name: shoulder, d: 0, a: 1000
  - { name: elbow,    d: 0, a: 800,  alpha: 0, min: -180, max: 180 }
