# tests/diag case robot_yaml_top_level_list: the file is a list, not a mapping
- shoulder
- elbow
