# The lcrun program: five libraries in layers, each folder one library that may include only
# the folders below it (checked by lc_check_includes at configure time and by the ctest
# `layering`):
#
#   cli        the command line: options, subcommands, the typed request (no CLI text below)
#   pipeline   the stages in order, the output file set, job, checkpoint, exit codes, terminal
#   report     results.json sections, CSV writers, trajectories, query answers (reads results)
#   svg        the pictures (reads results)
#   io         atomic files, the output folder
#
# cli -> pipeline -> {report, svg} -> io; report and svg see ir/ and runtime/, never pipeline
# or cli. src/mpi/ (lcrun as an MPI program) sits beside cli on top of pipeline.
function(lcrun_library name)
  cmake_parse_arguments(L "" "" "LINK;ALLOW" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cc)
  add_library(lcrun_${name} STATIC ${srcs})
  target_include_directories(lcrun_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(lcrun_${name} PUBLIC ${L_LINK} PRIVATE lc_warnings)
  # Not where a run spends its time (that is runtime/): -O1 compiles these files faster.
  target_compile_options(lcrun_${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  lc_check_includes(lcrun_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}
                    ALLOW src/${name}/ ${L_ALLOW})
endfunction()

lcrun_library(io LINK lc_runtime fmt::fmt ALLOW ir/ runtime/)
lcrun_library(report LINK lcrun_io lc_lang nlohmann_json::nlohmann_json
              ALLOW ir/ runtime/ src/io/ lang/diagnostics.h lang/value_ops.h)
lcrun_library(svg LINK lcrun_io ALLOW ir/ runtime/ src/io/)
lcrun_library(pipeline LINK lcrun_report lcrun_svg lc_lang
              ALLOW ir/ lang/ runtime/ src/io/ src/report/ src/svg/ lc_version.h)
lcrun_library(cli LINK lcrun_pipeline PRIVATE CLI11::CLI11
              ALLOW ir/ lang/ runtime/ src/io/ src/report/ src/svg/ src/pipeline/)
lc_precompile(lcrun_report <nlohmann/json.hpp> <filesystem> <string> <vector> <fmt/core.h>)
foreach(lib io svg pipeline cli)
  lc_precompile_reuse(lcrun_${lib} lcrun_report)
endforeach()

# generated/lc_version.h: the version and the commit the tree is at when lcrun is built.
set(LC_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/lc_version.h)
add_custom_target(lc_version
                  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${LC_VERSION_HEADER}
                          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/write_version.cmake
                  BYPRODUCTS ${LC_VERSION_HEADER}
                  COMMENT "lcrun version header")
add_dependencies(lcrun_pipeline lc_version)
target_include_directories(lcrun_pipeline PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_executable(lcrun main.cc)
target_link_libraries(lcrun PRIVATE lcrun_cli lc_warnings)
lc_check_includes(lcrun ${CMAKE_CURRENT_SOURCE_DIR} ALLOW src/cli/ src/pipeline/ src/mpi/)
# src/mpi/: lcrun as an MPI program (docs/scaling.md); only the program links MPI.
if(LC_MPI AND MPI_CXX_FOUND)
  add_library(lcrun_mpi STATIC mpi/mpi_job.cc)
  target_link_libraries(lcrun_mpi PUBLIC lcrun_pipeline MPI::MPI_CXX PRIVATE lc_warnings)
  lc_check_includes(lcrun_mpi ${CMAKE_CURRENT_SOURCE_DIR}/mpi
                    ALLOW src/mpi/ src/pipeline/ ir/ runtime/exec/)
  target_link_libraries(lcrun PRIVATE lcrun_mpi)
  target_compile_definitions(lcrun PRIVATE LC_HAVE_MPI=1)
endif()
