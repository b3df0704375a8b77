#!/usr/bin/env bash
# Installs what lcrun needs on Debian 12 (as root, or with sudo), configures a build tree and
# builds it.
#   scripts/setup.sh run                 build/release/, the lcrun program only (scripts/run.sh)
#   scripts/setup.sh release [TARGET...] build/release/ with the tests and the Python module
#                                        (build/release/python/); every target by default
#   scripts/setup.sh asan [TARGET...]    build/asan/: clang, ASan + UBSan, with the tests and the
#                                        libFuzzer targets (<target>_fuzzer, scripts/fuzz.sh)
#   scripts/setup.sh fuzz [TARGET...]    the same as asan (the fuzzers' tree is build/asan/)
#   scripts/setup.sh tools               only the packages of the tests and scripts/check_house.sh
# `run` installs only what building and running lcrun needs (no clang, GoogleTest or Python) and
# configures build/release without the tests and the Python module when it is new; `release`
# turns them on. ccache is used when installed (it is in the list): a second tree with the same
# flags, or a rerun in a fresh clone, then compiles almost nothing (CCACHE_DIR, default
# ~/.cache/ccache).
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-release}
[ $# -gt 0 ] && shift
targets=("$@")

# libjs-three: three.js, built into lcrun for report.html (src/report/html/, docs/outputs.md).
run_packages=(g++ cmake ninja-build pkg-config ccache libnlopt-dev libnlopt-cxx-dev
              libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev
              liburdfdom-dev libopenmpi-dev openmpi-bin libjs-three)
# python3-dev, pybind11-dev: the Python module (python/, docs/python.md); numpy and pytest: it
# and its tests (tests/python/).
# clang-format, universal-ctags: scripts/check_house.sh (formatting, function sizes).
# chromium, chromium-driver, python3-selenium: report.html in a browser (tests/browser.cmake).
test_packages=(clang libclang-rt-14-dev libgtest-dev libgmock-dev liborocos-kdl-dev python3
               python3-dev pybind11-dev python3-numpy python3-pytest clang-format universal-ctags
               chromium chromium-driver python3-selenium)
case "$kind" in
  run) packages=("${run_packages[@]}") ;;
  release|asan|fuzz|tools) packages=("${run_packages[@]}" "${test_packages[@]}") ;;
  *) echo "setup: unknown build kind '$kind' (run|release|asan|fuzz|tools)" >&2; exit 2 ;;
esac
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
[ "$kind" = tools ] && exit 0

dir=build/$kind
[ "$kind" = fuzz ] && kind=asan dir=build/asan
flags=()
case "$kind" in
  run)
    dir=build/release
    flags=(-DCMAKE_BUILD_TYPE=Release)
    # A new tree needs no test tools and no Python module (whose packages `run` does not
    # install: CMake would warn that it is not built); an existing one keeps its settings.
    [ -f "$dir/CMakeCache.txt" ] || flags+=(-DLC_BUILD_TESTS=OFF -DLC_BUILD_PYTHON=OFF)
    [ ${#targets[@]} -gt 0 ] || targets=(lcrun) ;;
  release) flags=(-DCMAKE_BUILD_TYPE=Release -DLC_BUILD_TESTS=ON -DLC_BUILD_PYTHON=ON) ;;
  # -O1 -g1 (line tables: enough for the sanitizers' stack traces) compiles this tree faster
  # than RelWithDebInfo's -O2 -g, and -O1 is what the sanitizers' docs advise. clang: with
  # ASan + UBSan it compiles this code faster than GCC 12, and libFuzzer needs it.
  asan)    flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
                  -DLC_SANITIZE=ON -DLC_BUILD_FUZZERS=ON -DLC_BUILD_TESTS=ON -DLC_MPI=OFF)
           [ -f "$dir/CMakeCache.txt" ] || export CXX=clang++ ;;
esac
if command -v ccache >/dev/null; then
  flags+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # Paths under the checkout are hashed relative to it, so another clone hits the same cache.
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
  # The precompiled headers (cmake/precompile.cmake): ccache caches a file compiled with one
  # only with sloppiness pch_defines,time_macros (its manual, "Precompiled headers"); the .gch
  # is always newer than the compiles that use it, hence the include_file_* items.
  export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}
fi
cmake -S . -B "$dir" -G Ninja "${flags[@]}" >/dev/null
cmake --build "$dir" -j "$(nproc)" ${targets[@]:+--target "${targets[@]}"}
