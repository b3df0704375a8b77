# tests/diag case robot_yaml_unknown_key: a misspelt key gets a suggestion
name: arm
units: { length: mm, angle: deg }
convention: standard_dh
joints:
  - { name: shoulder, d: 0, a: 1000, alpah: 0, min: -180, max: 180 }
  - { name: elbow,    d: 0, a: 800,  alpha: 0, min: -180, max: 180 }
