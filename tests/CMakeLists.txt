# Unit tests mirror the source tree, one gtest binary per folder, each linking only what it
# tests: tests/ir, tests/lang, tests/runtime/<stage> (exec, eval, optim, cells, recovery, paths, time;
# shared fixtures in tests/runtime/*.h), tests/src.
find_package(GTest REQUIRED)
include(GoogleTest)
set(lc_test_libs_ir lc_ir)
# orocos KDL: an independent forward kinematics for the URDF robots (tests/lang only).
find_package(orocos_kdl REQUIRED)
set(lc_test_libs_lang lc_lang lc_eval ${orocos_kdl_LIBRARIES} PkgConfig::URDFDOM)
set(lc_test_libs_runtime_exec lc_exec)
set(lc_test_libs_runtime_eval lc_eval)
set(lc_test_libs_runtime_optim lc_optim)
# The cells tests compile the robot specs too (angle literals, utility bounds by sampling).
set(lc_test_libs_runtime_cells lc_cells lc_lang)
set(lc_test_libs_runtime_recovery lc_recovery)
set(lc_test_libs_runtime_paths lc_paths)
# The time stage's tests compile small specs (consistency with the time-free run).
set(lc_test_libs_runtime_time lc_time lc_lang)
set(lc_test_libs_src_svg lcrun_cli)
set(lc_test_libs_src_report lcrun_cli)
set(lc_test_libs_src_pipeline lcrun_cli)
# The gtest binaries, one per folder (fuzz_replay in fuzz/ too), have the ctest label `unit`,
# except the end-to-end tests of tests/src (the ones that run the lcrun program: *_e2e_test.cc
# and check_eval_cli_test.cc): one more binary, src_e2e_tests, label `e2e`. `unit_tests` builds
# them all; `in_process_tests` all but src_e2e_tests. scripts/test.sh builds only
# `in_process_tests` and lcrun in the sanitizer tree and runs the Release tree's src_e2e_tests
# against that sanitized lcrun (LC_TEST_LCRUN, tests/src/e2e/lcrun_process.h): the drivers need no
# sanitizer of their own, and compiling them again cost ~6 CPU-minutes.
add_custom_target(in_process_tests)
add_custom_target(unit_tests)
add_dependencies(unit_tests in_process_tests)
set(lc_test_libs_src_e2e lcrun_cli)
foreach(dir ir lang runtime/exec runtime/eval runtime/optim runtime/cells runtime/recovery
        runtime/paths runtime/time src/svg src/report src/pipeline src/e2e)
  string(REPLACE "/" "_" name ${dir})
  file(GLOB tests_${name} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc)
  if(tests_${name})
    add_executable(${name}_tests ${tests_${name}})
    target_link_libraries(${name}_tests PRIVATE ${lc_test_libs_${name}} GTest::gtest_main
                          lc_warnings)
    if(dir STREQUAL "lang")
      target_include_directories(${name}_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
    endif()
    # The test code of these folders does no heavy computing of its own (it compiles specs or
    # runs the lcrun program; the libraries it tests keep the build's flags), and its gtest
    # bodies are the slowest files to optimise: -O1 compiles them much faster. The runtime
    # folders' tests keep the build's level: their brute-force oracles are hot loops.
    # One precompiled header per group of test binaries compiled with the same flags (a PCH is
    # used only with the flags it was made with): each group uses its first binary's.
    if(dir MATCHES "^(ir|lang|src/.*)$")
      target_compile_options(${name}_tests PRIVATE -O1)
      set(pch_group o1)
    else()
      set(pch_group build)
    endif()
    if(NOT DEFINED lc_test_pch_${pch_group})
      set(lc_test_pch_${pch_group} ${name}_tests)
      lc_precompile(${name}_tests <gtest/gtest.h> <nlohmann/json.hpp> <filesystem> <string>
                    <vector>)
    else()
      lc_precompile_reuse(${name}_tests ${lc_test_pch_${pch_group}})
    endif()
    target_compile_definitions(${name}_tests PRIVATE
        LC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LC_BINARY_DIR="${PROJECT_BINARY_DIR}"
        LCRUN_PATH="$<TARGET_FILE:lcrun>")
    if(dir MATCHES "^src")
      add_dependencies(${name}_tests lcrun)
    endif()
    if(dir STREQUAL "src/e2e")
      add_dependencies(unit_tests ${name}_tests)
      set(labels e2e)
    else()
      add_dependencies(in_process_tests ${name}_tests)
      set(labels unit)
    endif()
    # The front end's tests compile generated specs whose slow versions would take minutes
    # (tests/lang/suggestion_test.cc): a bound turns such a regression into a failure.
    set(timeout)
    if(dir STREQUAL "lang")
      set(timeout TIMEOUT 60)
    endif()
    gtest_discover_tests(${name}_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}" ${timeout})
  endif()
endforeach()

# The layering rule again, after any edit since configuring (CMakeLists.txt, lc_check_includes).
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DLC_LAYERING_RULES=${LC_LAYERING_RULES}
         -P ${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake)
set_tests_properties(layering PROPERTIES LABELS unit)

# Script-driven tests (golden diagnostics, end-to-end lcrun runs): tests/*.cmake.
file(GLOB LC_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${LC_TEST_CMAKE})
  include(${f})
endforeach()

# lcrun as an MPI program (tests/src/e2e/mpi_e2e_test.cc): only when it is built with MPI.
if(TARGET lcrun_mpi AND TARGET src_e2e_tests)
  target_compile_definitions(src_e2e_tests PRIVATE LC_TEST_MPI=1
                             LC_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
