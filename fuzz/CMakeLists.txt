# Fuzzing (docs: fuzz/fuzz_entries.h, scripts/fuzz.sh).
# - lc_fuzz_entries: the entry points (entry_<target>.cc); always built.
# - fuzz_replay: runs the entry points over the seed corpora and fuzz/corpus/regression/<target>
#   (every crashing input found so far) as ctests labelled unit, so gcc and the sanitizer build
#   replay them too.
# - <target>_fuzzer: libFuzzer binaries (clang only; -DLC_BUILD_FUZZERS=ON, which builds the
#   whole tree with ASan + UBSan: scripts/setup.sh asan).
set(lc_fuzz_targets parser frontend robot_yaml robot_urdf)
list(TRANSFORM lc_fuzz_targets PREPEND entry_ OUTPUT_VARIABLE lc_fuzz_entry_files)
list(TRANSFORM lc_fuzz_entry_files APPEND .cc)
add_library(lc_fuzz_entries STATIC ${lc_fuzz_entry_files})
target_include_directories(lc_fuzz_entries PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lc_fuzz_entries PUBLIC lc_lang lc_eval PRIVATE lc_warnings lc_fuzz_coverage)
target_compile_definitions(lc_fuzz_entries PRIVATE LC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(fuzz_replay fuzz_replay.cc)
target_link_libraries(fuzz_replay PRIVATE lc_fuzz_entries lc_warnings)

set(lc_fuzz_seeds_parser ${PROJECT_SOURCE_DIR}/specs ${PROJECT_SOURCE_DIR}/tests/diag)
set(lc_fuzz_seeds_frontend ${lc_fuzz_seeds_parser})
set(lc_fuzz_seeds_robot_yaml ${PROJECT_SOURCE_DIR}/specs/robots
    ${PROJECT_SOURCE_DIR}/tests/diag/robot/models
    ${CMAKE_CURRENT_SOURCE_DIR}/corpus/robot_yaml)
set(lc_fuzz_seeds_robot_urdf ${PROJECT_SOURCE_DIR}/specs/robots ${PROJECT_SOURCE_DIR}/tests/diag/robot/models)

if(LC_BUILD_TESTS)
  add_dependencies(in_process_tests fuzz_replay)
  foreach(t ${lc_fuzz_targets})
    set(paths ${CMAKE_CURRENT_SOURCE_DIR}/corpus/regression/${t})
    foreach(seed ${lc_fuzz_seeds_${t}})
      if(EXISTS ${seed})
        list(APPEND paths ${seed})
      endif()
    endforeach()
    add_test(NAME fuzz_regression_${t} COMMAND fuzz_replay ${t} ${paths})
    set_tests_properties(fuzz_regression_${t} PROPERTIES LABELS unit TIMEOUT 300)
  endforeach()
endif()

if(LC_BUILD_FUZZERS)
  add_custom_target(fuzzers)  # all of them (scripts/test.sh)
  foreach(t ${lc_fuzz_targets})
    add_executable(${t}_fuzzer ${t}_fuzzer.cc)
    target_link_libraries(${t}_fuzzer PRIVATE lc_fuzz_entries lc_warnings)
    target_compile_options(${t}_fuzzer PRIVATE -fsanitize=fuzzer)
    target_link_options(${t}_fuzzer PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers ${t}_fuzzer)
  endforeach()
endif()
