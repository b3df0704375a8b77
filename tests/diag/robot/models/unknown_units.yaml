# tests/diag case robot_yaml_unknown_units: a length unit lcrun does not know
name: arm
units: { length: inch, angle: deg }
convention: standard_dh
joints:
  - { name: shoulder, d: 0, a: 1000, alpha: 0, min: -180, max: 180 }
  - { name: elbow,    d: 0, a: 800,  alpha: 0, min: -180, max: 180 }
