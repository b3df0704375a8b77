# The Python module `lcrun` (docs/python.md): bindings over the program's libraries (through
# lcrun_cli), so it computes with the program's own pipeline, reports and query code. Built
# as build/<tree>/python/lcrun.cpython-*.so: PYTHONPATH=build/release/python.
pybind11_add_module(lcrun_python MODULE NO_EXTRAS module.cc convert.cc columns.cc spec_api.cc
                    run_api.cc)
set_target_properties(lcrun_python PROPERTIES OUTPUT_NAME lcrun
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(lcrun_python PRIVATE lcrun_cli lc_warnings)
# The module sees the program (src/) and the two stored-recovery readers it decodes, never a
# stage's internals: it reuses the pipeline, it does not run stages of its own.
lc_check_includes(lcrun_python ${CMAKE_CURRENT_SOURCE_DIR}
                  ALLOW python/ src/ lang/compiler.h lang/diagnostics.h
                        runtime/recovery/recovery_store.h runtime/time/time_store.h)
# Bindings and conversions only (the computing is in the libraries): -O1, as src/.
target_compile_options(lcrun_python PRIVATE $<$<CONFIG:Release>:-O1>)
