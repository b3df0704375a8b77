# The runtime: one library per stage, in pipeline order. Never parses text: its input is the
# compiled spec (ir/). Service libraries first (exec, eval, optim: usable by every stage above
# them), then the pipeline stages (cells -> recovery -> paths). A stage may include only the
# entry/result headers of the stages below it (the ALLOW lists, checked at configure time by
# lc_check_includes), and links only the libraries below it.
#
#   exec      run control (stop, deadlines, memory), the work pool, the chunk loop
#   eval      tape evaluators: value, gradient, interval, affine, formulas (no NLopt)
#   optim     NLopt wrapper (box optimiser), sample patterns, extremum, the JI target solve
#   cells     lattice, cell table, containment, utility bounds, the decomposition
#   recovery  faults, recovery motions, longevity, the stored recovery file
#   paths     perf (eq. 15), sorted-minimum Dijkstra, snapping, FT and JI paths
#   time      the time-extended pipeline (docs/semantics.md 9): space-time cells, the backward
#             recursion over slices (U, faults, L_w, next hops), perf, the FT path by dynamic
#             programming, the JI baseline; beside cells -> recovery -> paths, reusing the
#             cells stage's engines, the paths stage's snapping and the recovery file's
#             framing (recovery/store_format.h: its version 6 carries the time axis)
function(lc_runtime_stage name)
  cmake_parse_arguments(S "" "" "LINK;ALLOW" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cc)
  if(srcs)
    add_library(lc_${name} STATIC ${srcs})
    target_link_libraries(lc_${name} PUBLIC ${S_LINK} PRIVATE lc_warnings)
    target_include_directories(lc_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  else()  # header-only stage
    add_library(lc_${name} INTERFACE)
    target_link_libraries(lc_${name} INTERFACE ${S_LINK})
    target_include_directories(lc_${name} INTERFACE ${PROJECT_SOURCE_DIR})
  endif()
  lc_check_includes(lc_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}
                    ALLOW runtime/${name}/ ${S_ALLOW})
endfunction()

set(lc_below_exec ir/ runtime/exec/)
set(lc_below_eval ${lc_below_exec} runtime/eval/)
set(lc_below_optim ${lc_below_eval} runtime/optim/)

lc_runtime_stage(exec LINK lc_ir Threads::Threads ALLOW ir/)
lc_runtime_stage(eval LINK lc_ir lc_exec ALLOW ${lc_below_exec})
target_link_libraries(lc_eval PRIVATE lc_fuzz_edge_coverage)  # when LC_BUILD_FUZZERS
lc_runtime_stage(optim LINK lc_eval NLopt::nlopt ALLOW ${lc_below_eval})
lc_runtime_stage(cells LINK lc_optim ALLOW ${lc_below_optim})
lc_runtime_stage(recovery LINK lc_cells
                 ALLOW ${lc_below_optim} runtime/cells/cell_table.h runtime/cells/lattice.h
                       runtime/cells/containment.h)
lc_runtime_stage(paths LINK lc_recovery
                 ALLOW ${lc_below_optim} runtime/cells/cell_table.h runtime/cells/lattice.h
                       runtime/recovery/recovery_result.h)
lc_runtime_stage(time LINK lc_paths
                 ALLOW ${lc_below_optim} runtime/cells/cell_table.h runtime/cells/lattice.h
                       runtime/cells/containment.h runtime/cells/util_bounds.h
                       runtime/cells/decompose.h runtime/paths/snap.h
                       runtime/paths/trajectory.h runtime/recovery/store_format.h)

# lc_runtime: every stage, for the program and the tests that run the whole pipeline.
add_library(lc_runtime INTERFACE)
target_link_libraries(lc_runtime INTERFACE lc_paths lc_time)
