#!/usr/bin/env bash
# Set up and run every test, in this order:
#  0. the house rules (scripts/check_house.sh: formatting, file and function sizes, comments);
#  1. build/asan (clang, ASan + UBSan) builds the libFuzzer targets, and scripts/fuzz.sh runs
#     each for LC_FUZZ_SECONDS (default 60; 0 skips), one after the other, in the background
#     while the next steps build and test;
#  2. build/release (GCC, every target) and its whole ctest: labels unit (in-process gtests),
#     e2e (gtests that run the lcrun program), diag, exports and python;
#  3. build/asan builds the in-process test programs (`in_process_tests`) and lcrun, runs the
#     `unit` label there, then runs the Release tree's `e2e` drivers again against the
#     sanitized lcrun (LC_TEST_LCRUN): the test drivers need no sanitizer of their own, the
#     program they run does. Both except the cases listed in $release_only: end-to-end runs
#     that exist for signals, timing, determinism or memory (the sanitizers inflate what a run
#     holds) and repeat whole runs (they passed in step 2), and the two randomised kill-and-
#     resume tests that repeat a run dozens of times (the sanitized lcrun is still killed and
#     resumed by the shorter Checkpoint.* and Mpi.* cases).
# The fuzzers start first because their time is wall-clock time: beside the builds they cost
# the run no time of their own (on 2 cores a lone fuzzer would leave one idle), and they execute
# fewer inputs than alone (the counts are printed at the end); scripts/fuzz.sh SECONDS is the
# long run. ccache, when installed (scripts/setup.sh installs it), makes a rerun or another
# clone cheap.
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds=${LC_FUZZ_SECONDS:-60}
case "$fuzz_seconds" in ''|*[!0-9]*) echo "test.sh: LC_FUZZ_SECONDS must be a whole number" >&2; exit 2 ;; esac
# Each phase's end time, so a slow run says where its minutes went (docs/benchmarks.md).
start_s=$SECONDS
phase() { echo "test.sh: $1 done at $((SECONDS - start_s)) s"; }
release_only='^(Interrupt\.|Determinism\.|DecomposeE2e\.ByteIdenticalForOneAndTwoThreads$|MemoryGuard\.TimeExtendedEstimateCoversThePeak$|Mpi\.AJobKilledAtRandomMomentsResumesWithAnyRanks$|Checkpoint\.TimeExtendedRunKilledAndResumed$)'

scripts/setup.sh tools
scripts/check_house.sh
phase "set-up and house rules"

fuzz_pid=
if [ "$fuzz_seconds" -gt 0 ]; then
  scripts/setup.sh asan fuzzers
  set -m  # its own process group, so that a failure below can stop all of it
  LC_FUZZ_NO_BUILD=1 scripts/fuzz.sh "$fuzz_seconds" >build/asan/fuzz/test_sh.log 2>&1 &
  fuzz_pid=$!
  set +m
  trap 'if [ -n "$fuzz_pid" ]; then kill -- -"$fuzz_pid" 2>/dev/null || true; fi' EXIT
  phase "fuzzer build"
fi

scripts/setup.sh release
phase "release build"
ctest --test-dir build/release --output-on-failure -j "$(nproc)" --timeout 600
phase "release ctest"

scripts/setup.sh asan in_process_tests lcrun
phase "sanitizer build"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
       LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp"
ctest --test-dir build/asan --output-on-failure -j "$(nproc)" -L unit -E "$release_only" --timeout 900
phase "sanitized unit tests"
LC_TEST_LCRUN=$PWD/build/asan/src/lcrun \
  ctest --test-dir build/release --output-on-failure -j "$(nproc)" -L e2e -E "$release_only" --timeout 900
phase "sanitized e2e tests"

if [ -n "$fuzz_pid" ]; then
  status=0
  wait "$fuzz_pid" || status=$?
  fuzz_pid=
  phase "waiting for the fuzzers"
  cat build/asan/fuzz/test_sh.log
  [ "$status" -eq 0 ] || { echo "test.sh: fuzzing failed" >&2; exit 1; }
fi
echo "all tests passed"
