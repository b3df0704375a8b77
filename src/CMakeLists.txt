# The lcrun program: command line, pipeline driver, reports.
file(GLOB LCRUN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM LCRUN_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(lcrun_cli STATIC ${LCRUN_SOURCES})
target_include_directories(lcrun_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lcrun_cli PUBLIC lc_lang lc_runtime nlohmann_json::nlohmann_json
                      fmt::fmt
                      PRIVATE CLI11::CLI11 lc_warnings)
add_executable(lcrun main.cc)
target_link_libraries(lcrun PRIVATE lcrun_cli lc_warnings)
