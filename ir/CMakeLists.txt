# lc_ir: what the front end and the runtime share and nothing else: the op set, scalar ops, the
# tape and the compiled spec. No external dependencies: lang links lc_ir + yaml-cpp only, so
# "the front end never solves" is a link-time fact.
file(GLOB LC_IR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(lc_ir STATIC ${LC_IR_SOURCES})
target_include_directories(lc_ir PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lc_ir PRIVATE lc_warnings lc_fuzz_coverage)
lc_check_includes(lc_ir ${CMAKE_CURRENT_SOURCE_DIR} ALLOW ir/)
# LC_CHECK names files from the project root ("ir/tape.cc", not the build's absolute path).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/check.cc PROPERTIES
                            COMPILE_DEFINITIONS "LC_SOURCE_ROOT=\"${PROJECT_SOURCE_DIR}/\"")
