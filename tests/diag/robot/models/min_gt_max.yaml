# tests/diag case robot_yaml_min_gt_max: joint limits the wrong way round
name: arm
units: { length: mm, angle: deg }
convention: standard_dh
joints:
  - { name: shoulder, d: 0, a: 1000, alpha: 0, min: 170, max: 160 }
  - { name: elbow,    d: 0, a: 800,  alpha: 0, min: -180, max: 180 }
