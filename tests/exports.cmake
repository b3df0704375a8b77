# Exported files recomputed by brute force (tests/check_exports.py): one ctest per spec, label
# `exports`. Each runs `lcrun SPEC --export-cells` into a temporary folder and recomputes every
# number in cells.csv, results.json, recovery.lcrec and the path files from the files alone.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(LC_EXPORT_CASES
    "planar3r_faults|specs/planar3r_faults.lc"
    "planar2r_dmax|specs/planar2r_dmax.lc"
    "planar3r_reach|specs/planar3r_reach.lc"
    "planar3r_continuous|specs/planar3r_continuous.lc"
    # One n_d per joint (docs/semantics.md 3): the spec's list, one given with --set, and the
    # same spec time-extended.
    "planar3r_per_joint|specs/planar3r_per_joint.lc"
    "planar3r_per_joint_set|specs/planar3r_per_joint.lc|--set|n_d=[6,12,4]"
    "planar3r_per_joint_t4|specs/planar3r_per_joint.lc|--set|n_t=4"
    "puma560_n8|specs/puma560.lc|--set|n_d=8"
    "puma560_reachable_n8|specs/puma560_reachable.lc|--set|n_d=8"
    "puma560_faults_n8|specs/puma560_faults.lc|--set|n_d=8"
    "puma560_obstacle_n8_fast|specs/puma560_obstacle.lc|--set|n_d=8|--containment|fast"
    # Time-extended runs (docs/time.md): recovery.lcrec format version 6, cells over q x t.
    "planar2r_time_window|specs/planar2r_time_window.lc"
    "planar3r_deadline_n8|specs/planar3r_deadline.lc|--set|n_d=8"
    "puma560_moving_obstacle_n6_t4|specs/puma560_moving_obstacle.lc|--set|n_d=6|--set|n_t=4")
foreach(lc_case ${LC_EXPORT_CASES})
  string(REPLACE "|" ";" lc_parts "${lc_case}")
  list(POP_FRONT lc_parts lc_name lc_spec)
  add_test(NAME exports.${lc_name}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.py
                   --lcrun $<TARGET_FILE:lcrun> ${PROJECT_SOURCE_DIR}/${lc_spec} ${lc_parts}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(exports.${lc_name} PROPERTIES LABELS exports TIMEOUT 300)
endforeach()

# check_exports.py must be able to fail: one exported number changed at a time (time-extended
# and time-free folders), each copy refused with a message naming it.
add_test(NAME exports.mutations_refused
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_exports_mutations.py
                 --lcrun $<TARGET_FILE:lcrun>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(exports.mutations_refused PROPERTIES LABELS exports TIMEOUT 300)
