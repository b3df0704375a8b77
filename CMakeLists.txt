cmake_minimum_required(VERSION 3.25)
project(lcrun VERSION 0.1.0 LANGUAGES CXX)

# lcrun: interpreter for least-constraint (LC) task specs (Ralph & Pai, ICRA 1999).
# Pipeline: lang/ (parse -> compile to tape) -> ir/ (the compiled spec: tape + metadata) ->
# runtime/ (cells: decompose -> recovery: faults -> paths: perf/FT/JI) -> src/ (the lcrun
# program: pipeline, report). lang and runtime meet only at ir/.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(LC_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(LC_BUILD_TESTS "Build the unit tests" ON)
option(LC_BUILD_FUZZERS "Build the libFuzzer targets too (clang only; implies LC_SANITIZE)" OFF)
# The fuzzers live in the sanitizer tree (scripts/setup.sh asan): they need the same ASan + UBSan
# build of the front end that the sanitized tests use, and a tree of its own compiled it twice.
if(LC_BUILD_FUZZERS)
  set(LC_SANITIZE ON)
endif()
option(LC_MPI "Build lcrun as an MPI program (OpenMPI; docs/scaling.md) when MPI is found" ON)
option(LC_BUILD_PYTHON "Build the Python module (python/, docs/python.md) when pybind11 is found" ON)

find_package(NLopt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)  # formatting in src/ (no fixed snprintf buffers)
find_package(Threads REQUIRED)
if(LC_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  if(NOT MPI_CXX_FOUND)
    message(WARNING "LC_MPI: no MPI found (Debian: libopenmpi-dev); lcrun is built without MPI")
  endif()
endif()
# lcrun's version and the commit it was built from (a checkpoint names it, docs/scaling.md):
# written at every build by cmake/write_version.cmake (src/CMakeLists.txt).

# The Python module (python/): built by default when pybind11 and Python's headers are found.
# A Python extension is a shared object, so every library it links is compiled as
# position-independent code then (-fno-semantic-interposition keeps -fPIC's code as fast as
# the executable's: no call is routed through the PLT for interposition).
# Not in a sanitizer or fuzzer tree: a module built with ASan cannot be imported by a Python
# that was not started with the ASan runtime preloaded.
# One Python for everything here (the module, and the test scripts of tests/*.cmake):
# -DPython_EXECUTABLE=..., else Debian's /usr/bin/python3 when it exists (python3-numpy and
# python3-pytest install into it), else the first python3 found. A version manager's python3
# first on PATH is often a shell shim that is slow to start, and every golden-diagnostic test
# starts one (docs/benchmarks.md has the figures).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
if(DEFINED Python_EXECUTABLE AND NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE ${Python_EXECUTABLE})
endif()
set(LC_PYTHON_MODULE OFF)
if(LC_BUILD_PYTHON AND LC_SANITIZE)  # LC_BUILD_FUZZERS sets LC_SANITIZE
  message(STATUS "lcrun Python module: not built in a sanitizer or fuzzer tree")
elseif(LC_BUILD_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND AND TARGET Python::Module)
    set(LC_PYTHON_MODULE ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    add_compile_options(-fno-semantic-interposition)
    message(STATUS "lcrun Python module: built (pybind11 ${pybind11_VERSION}, Python ${Python_VERSION})")
  else()
    message(WARNING "lcrun Python module: NOT built: pybind11 and Python's headers were not found "
                    "(Debian: apt-get install pybind11-dev python3-dev python3-numpy "
                    "python3-pytest; scripts/setup.sh release installs them). "
                    "-DLC_BUILD_PYTHON=OFF turns this check off.")
  endif()
endif()

# Warnings and sanitizers are attached to our targets only (no global flags).
add_library(lc_warnings INTERFACE)
target_compile_options(lc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(LC_SANITIZE)
  target_compile_options(lc_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                               -fno-sanitize-recover=undefined)
  target_link_options(lc_warnings INTERFACE -fsanitize=address,undefined)
endif()
# Coverage instrumentation for the fuzzers (fuzz/CMakeLists.txt), on the code they explore:
# lc_fuzz_coverage (libFuzzer's full set: edges, and the operands of comparisons, which is what
# gets a fuzzer through a parser's keywords) on ir/, lang/ and the fuzz entries; edge counters
# only on runtime/eval (lc_fuzz_edge_coverage: the front-end target runs the evaluators). The
# rest of the tree, which the sanitized tests run, is not instrumented: comparison tracing on
# the evaluators would slow every sanitized end-to-end run down.
add_library(lc_fuzz_coverage INTERFACE)
add_library(lc_fuzz_edge_coverage INTERFACE)
if(LC_BUILD_FUZZERS)
  target_compile_options(lc_fuzz_coverage INTERFACE -fsanitize=fuzzer-no-link)
  target_compile_options(lc_fuzz_edge_coverage INTERFACE
                         -fsanitize-coverage=inline-8bit-counters,pc-table)
endif()

# The layering rule (docs/architecture.md): lc_check_includes(<lib> <dir> ALLOW <prefixes>)
# refuses, at configure time, an include outside what a library may see, and records the rule
# for the ctest `layering`, which checks again after later edits.
include(cmake/check_includes.cmake)
include(cmake/precompile.cmake)
set(LC_LAYERING_RULES ${PROJECT_BINARY_DIR}/layering_rules.txt)
file(WRITE ${LC_LAYERING_RULES} "")
function(lc_check_includes name dir)
  cmake_parse_arguments(C "" "" "ALLOW" ${ARGN})
  lc_layering_violations(${dir} "${C_ALLOW}" bad)
  if(bad)
    list(JOIN bad "\n  " msg)
    message(FATAL_ERROR "layering: ${name} may include only ${C_ALLOW}:\n  ${msg}")
  endif()
  list(JOIN C_ALLOW "," allow)
  file(APPEND ${LC_LAYERING_RULES} "${name}|${dir}|${allow}\n")
endfunction()

add_subdirectory(ir)
add_subdirectory(runtime)
add_subdirectory(lang)
add_subdirectory(src)
if(LC_PYTHON_MODULE)
  add_subdirectory(python)
endif()
if(LC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)  # fuzz entry points and their regression replay; fuzzers if LC_BUILD_FUZZERS
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# A known GCC 12 false positive, silenced where it fires: `"text" + std::string(...)` inlines
# basic_string::insert into _M_replace, and -Wrestrict then reports a memcpy "accessing
# 9223372036854775810 or more bytes" that "may overlap" (GCC bug 105329 and its duplicates; no
# such copy exists). These are the files where a GCC 12.2 build (Debian 12) shows it; the warning
# stays on everywhere else and for every other compiler. If a new file shows this same message,
# add it here; any other -Wrestrict warning is real. The same inlined copy is reported as
# -Warray-bounds ("forming offset [32, 43] is out of the bounds [0, 32]") or -Wstringop-overflow
# ("specified bound between 9223372036854775810 and ...") in some files when the precompiled
# header changes GCC's inlining (cmake/precompile.cmake): those two are silenced in these files
# too.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set(lc_wrestrict_false_positive  # target|file
      lc_ir|ir/tape.cc lc_lang|lang/ast_dump.cc lc_lang|lang/lower_faults.cc
      lc_lang|lang/lowerer.cc lc_lang|lang/parser.cc lc_lang|lang/parser_items.cc
      lcrun_report|src/report/trajectory_report.cc lcrun_report|src/report/query_answer.cc
      lcrun_pipeline|src/pipeline/output_files.cc)
  if(LC_BUILD_TESTS)
    list(APPEND lc_wrestrict_false_positive lang_tests|tests/lang/kinematics_test.cc
         lang_tests|tests/lang/docs_test.cc
         runtime_optim_tests|tests/runtime/optim/extremum_test.cc
         src_e2e_tests|tests/src/e2e/recovery_e2e_test.cc src_svg_tests|tests/src/svg/slice_svg_test.cc)
  endif()
  foreach(entry ${lc_wrestrict_false_positive})
    string(REPLACE "|" ";" parts "${entry}")
    list(GET parts 0 target)
    list(GET parts 1 file)
    set_source_files_properties(${file} TARGET_DIRECTORY ${target}
                                PROPERTIES COMPILE_OPTIONS
                                "-Wno-restrict;-Wno-array-bounds;-Wno-stringop-overflow")
  endforeach()
endif()
