# tests/diag case robot_yaml_empty_joints: a robot without joints
name: arm
units: { length: mm, angle: deg }
convention: standard_dh
joints: []
