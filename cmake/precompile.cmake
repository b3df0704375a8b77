# lc_precompile(<target> <header>...): precompile the heavy library headers every source file of
# <target> includes (CMake's target_precompile_headers, one PCH per target), when LC_PCH is ON.
# Why: most of the project's compile time is parsing the same few headers again and again, not
# compiling its own code. GCC 12 at -O1 parses <nlohmann/json.hpp> in 2.1 s, <gtest/gtest.h> in
# 1.4 s, <CLI/CLI.hpp> in 4.1 s, and a report writer of src/ spends 60 % of its 7 s there; src/
# has 32 files, the tests 81. The PCH is force-included, so every file must still include
# what it uses (LC_PCH=OFF builds without, which is how to check that).
# ccache caches these compiles only with sloppiness pch_defines,time_macros (scripts/setup.sh
# sets it); without it, ccache compiles them uncached, with the same result.
option(LC_PCH "Precompile the heavy library headers (cmake/precompile.cmake)" ON)
function(lc_precompile target)
  if(LC_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()
# lc_precompile_reuse(<target> <from>): <target> uses <from>'s PCH; both must be compiled with
# the same flags and definitions.
function(lc_precompile_reuse target from)
  if(LC_PCH)
    target_precompile_headers(${target} REUSE_FROM ${from})
  endif()
endfunction()
