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
# report.html's parts, built into the program (cmake/embed_files.cmake): three.js from Debian's
# libjs-three (scripts/setup.sh installs it) and the viewer's own files in report/html/.
find_file(LC_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH)
if(NOT LC_THREE_JS)
  message(FATAL_ERROR "three.min.js not found in /usr/share/javascript/three: install Debian's "
                      "libjs-three (scripts/setup.sh does), or set LC_THREE_JS to its path")
endif()
set(html ${CMAKE_CURRENT_SOURCE_DIR}/report/html)
set(LC_REPORT_ASSETS kThreeJs=${LC_THREE_JS} kThreeLicence=${html}/three_LICENSE.txt
    kPage=${html}/page.html kPlotsJs=${html}/plots.js kViewerJs=${html}/viewer.js kViewerCss=${html}/viewer.css)
set(LC_REPORT_ASSETS_CC ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.cc)
set(asset_files ${LC_REPORT_ASSETS})
list(TRANSFORM asset_files REPLACE "^[A-Za-z0-9]+=" "")
add_custom_command(OUTPUT ${LC_REPORT_ASSETS_CC}
                   COMMAND ${CMAKE_COMMAND} -DOUT=${LC_REPORT_ASSETS_CC} "-DASSETS=${LC_REPORT_ASSETS}"
                           -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
                   DEPENDS ${asset_files} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
                   COMMENT "report.html assets" VERBATIM)
target_sources(lcrun_report PRIVATE ${LC_REPORT_ASSETS_CC})
# -O0: a table of bytes; the optimiser only slows its compile.
set_source_files_properties(${LC_REPORT_ASSETS_CC} PROPERTIES COMPILE_OPTIONS "-O0;-g0"
                            SKIP_PRECOMPILE_HEADERS ON)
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
