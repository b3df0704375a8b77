# Golden diagnostics: one ctest per tests/diag/<kind>/<name>.lc (kind: syntax, sema, robot),
# named diag.<kind>.<name>, label `diag`. Each runs `lcrun check tests/diag/<kind>/<name>.lc`
# from the repository root and compares stderr exactly with <name>.stderr beside it and the exit
# status with the case's `# expect-exit: N` line (default 1). tests/run_diag.py documents the
# format; scripts/update_diag_goldens.sh rewrites goldens.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
file(GLOB LC_DIAG_CASES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/diag/*/*.lc)
foreach(lc_case ${LC_DIAG_CASES})
  get_filename_component(lc_case_name ${lc_case} NAME_WE)
  get_filename_component(lc_case_dir ${lc_case} DIRECTORY)
  get_filename_component(lc_case_kind ${lc_case_dir} NAME)
  set(lc_case_name ${lc_case_kind}.${lc_case_name})
  add_test(NAME diag.${lc_case_name}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_diag.py
                   --lcrun $<TARGET_FILE:lcrun> ${lc_case}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(diag.${lc_case_name} PROPERTIES LABELS diag TIMEOUT 60)
endforeach()
