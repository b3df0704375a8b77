# lc_precompile(<target> <header>...): precompile the heavy library headers every source file of
# <target> includes (CMake's target_precompile_headers, one PCH per target), when LC_PCH is ON.
# Why: most of the project's compile time is parsing the same few headers again and again, not
# compiling its own code (<nlohmann/json.hpp>, <gtest/gtest.h> and <CLI/CLI.hpp> above all).
# The PCH is force-included, so every file must still include what it uses (LC_PCH=OFF builds without, which is how to check that).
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
