# lc_lang: the .lc front end (source, diagnostics, lexer, parser, resolver, compiler to tape,
# robot YAML). Never solves: its output is the compiled spec of ir/ (lc_ir), the only
# project library it links.
file(GLOB LC_LANG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(lc_lang STATIC ${LC_LANG_SOURCES})
target_include_directories(lc_lang PUBLIC ${PROJECT_SOURCE_DIR})
find_package(PkgConfig REQUIRED)
# URDF robots (lang/urdf_model.cc): liburdfdom, its TinyXML (line numbers) and console_bridge
# (its error messages, captured). Only lc_lang links them.
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET GLOBAL urdfdom tinyxml console_bridge)
target_link_libraries(lc_lang PUBLIC lc_ir yaml-cpp PRIVATE lc_warnings lc_fuzz_coverage
                      PkgConfig::URDFDOM)
lc_check_includes(lc_lang ${CMAKE_CURRENT_SOURCE_DIR} ALLOW lang/ ir/)
