cmake_minimum_required(VERSION 3.25)
# Writes OUT (lc_version.h) with lcrun's version and the commit the tree is at now; run at every
# build (src/CMakeLists.txt), so a binary names the commit it was built from, not the one its
# build folder was configured at. configure_file rewrites OUT only when the text changes, so an
# unchanged commit rebuilds nothing.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE LC_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT LC_GIT_COMMIT)
  set(LC_GIT_COMMIT "unknown")
endif()
set(LC_VERSION_STRING "${VERSION} (commit ${LC_GIT_COMMIT})")
file(WRITE ${OUT}.in "#pragma once\n#define LC_VERSION_STRING \"@LC_VERSION_STRING@\"\n")
configure_file(${OUT}.in ${OUT} @ONLY)
