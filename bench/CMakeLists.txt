# Benchmarks: programs that print figures (not timed tests). Run via bench/run_*.sh.
add_executable(tape_bench ${CMAKE_CURRENT_SOURCE_DIR}/tape_bench.cc)
target_link_libraries(tape_bench PRIVATE lc_lang lc_eval lc_warnings)
target_compile_definitions(tape_bench PRIVATE LC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(robot_tape_bench ${CMAKE_CURRENT_SOURCE_DIR}/robot_tape_bench.cc)
target_link_libraries(robot_tape_bench PRIVATE lc_lang lc_eval lc_warnings)
target_compile_definitions(robot_tape_bench PRIVATE LC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
