#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) in the sanitizer tree build/asan/ and fuzzes
# each for SECONDS, one after the other.
#   scripts/fuzz.sh SECONDS [TARGET]    TARGET: parser | frontend | robot_yaml | robot_urdf
#                                       (default: all)
#   LC_FUZZ_NO_BUILD=1                  run the fuzzers already built, without touching the tree
#                                       (scripts/test.sh, which builds in it meanwhile)
# Each target starts from its seeds (specs/, tests/diag/, specs/robots/, fuzz/corpus/<target>/)
# and its regression inputs (fuzz/corpus/regression/<target>/), and keeps the grown corpus in
# build/asan/fuzz/corpus/<target>/. A crash, leak, timeout (> 10 s per input) or > 2 GB RSS
# fails the script; the input is left in build/asan/fuzz/artifacts/<target>/ -- fix the bug,
# then copy the input into fuzz/corpus/regression/<target>/ (the fuzz_regression_<target> ctest
# replays it).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:?usage: scripts/fuzz.sh SECONDS [parser|frontend|robot_yaml|robot_urdf]}
targets=(${2:-parser frontend robot_yaml robot_urdf})
case "$seconds" in ''|*[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number" >&2; exit 2 ;; esac

seeds() {
  case "$1" in
    parser|frontend) echo specs tests/diag fuzz/corpus/regression/$1 ;;
    robot_yaml) echo specs/robots tests/diag/robot/models fuzz/corpus/robot_yaml \
                     fuzz/corpus/regression/robot_yaml ;;
    robot_urdf) echo specs/robots tests/diag/robot/models fuzz/corpus/regression/robot_urdf ;;
    *) echo "fuzz.sh: unknown target '$1'" >&2; exit 2 ;;
  esac
}
for t in "${targets[@]}"; do seeds "$t" >/dev/null; done  # an unknown target stops here

tree=build/asan
if [ "${LC_FUZZ_NO_BUILD:-0}" = 1 ]; then
  for t in "${targets[@]}"; do
    [ -x "$tree/fuzz/${t}_fuzzer" ] || { echo "fuzz.sh: $tree/fuzz/${t}_fuzzer is not built" >&2; exit 2; }
  done
else
  scripts/setup.sh asan "${targets[@]/%/_fuzzer}"
fi

status=0
for t in "${targets[@]}"; do
  corpus=$tree/fuzz/corpus/$t
  artifacts=$tree/fuzz/artifacts/$t
  log=$tree/fuzz/$t.log
  mkdir -p "$corpus" "$artifacts"
  existing=()
  for d in $(seeds "$t"); do [ -d "$d" ] && existing+=("$d"); done
  echo "fuzz.sh: $t for ${seconds}s (seeds: ${existing[*]})"
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp" \
      "$tree/fuzz/${t}_fuzzer" -max_total_time="$seconds" -max_len=4096 -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" \
      "$corpus" "${existing[@]}" 2>"$log"; then
    tail -60 "$log" >&2
    echo "fuzz.sh: $t FAILED; the input is in $artifacts/" >&2
    status=1
  else
    grep -E "^stat::number_of_executed_units|^Done" "$log" | tr '\n' ' '
    echo
  fi
done
exit $status
