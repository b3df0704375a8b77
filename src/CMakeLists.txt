# The lcrun program: command line, pipeline driver, reports.
file(GLOB LCRUN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/svg/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cc)
add_library(lcrun_cli STATIC ${LCRUN_SOURCES})
target_include_directories(lcrun_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lcrun_cli PUBLIC lc_lang lc_runtime nlohmann_json::nlohmann_json
                      fmt::fmt
                      PRIVATE CLI11::CLI11 lc_warnings)
# The command line, the reports and the output folder: none of it is where a run spends its
# time (that is runtime/), and GCC's -O3 is a third of these files' compile time (e.g.
# src/cli/command_line.cc 11.6 s at -O3, 7.3 s at -O1; src/io/output_folder.cc 8.1 s, 5.5 s).
target_compile_options(lcrun_cli PRIVATE $<$<CONFIG:Release>:-O1>)
lc_precompile(lcrun_cli <nlohmann/json.hpp> <filesystem> <string> <vector> <fmt/core.h>)
# generated/lc_version.h: the version and the commit the tree is at when lcrun is built.
set(LC_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/lc_version.h)
add_custom_target(lc_version
                  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${LC_VERSION_HEADER}
                          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/write_version.cmake
                  BYPRODUCTS ${LC_VERSION_HEADER}
                  COMMENT "lcrun version header")
add_dependencies(lcrun_cli lc_version)
target_include_directories(lcrun_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_executable(lcrun main.cc)
target_link_libraries(lcrun PRIVATE lcrun_cli lc_warnings)
# src/mpi/: lcrun as an MPI program (docs/scaling.md); only the program links MPI.
if(LC_MPI AND MPI_CXX_FOUND)
  add_library(lcrun_mpi STATIC mpi/mpi_job.cc)
  target_link_libraries(lcrun_mpi PUBLIC lcrun_cli MPI::MPI_CXX PRIVATE lc_warnings)
  target_link_libraries(lcrun PRIVATE lcrun_mpi)
  target_compile_definitions(lcrun PRIVATE LC_HAVE_MPI=1)
endif()
