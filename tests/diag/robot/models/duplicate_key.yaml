# tests/diag case robot_yaml_duplicate_key: a key given twice in a block mapping
name: arm
units: { length: mm, angle: deg }
convention: standard_dh
joints:
  - name: shoulder
    d: 0
    a: 1000
    a: 900
    alpha: 0
    min: -180
    max: 180
  - { name: elbow,    d: 0, a: 800,  alpha: 0, min: -180, max: 180 }
