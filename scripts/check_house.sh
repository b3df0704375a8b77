#!/usr/bin/env bash
# The house rules that a tool can check (docs/architecture.md, "House rules"), over the files git
# tracks; prints every breach and exits 1 if there is one:
#  - every C++ file is formatted as .clang-format says (clang-format --dry-run -Werror);
#  - product code (ir/ lang/ runtime/ src/ python/): no file over 600 lines, no function over 80
#    (universal-ctags gives each function's extent; PYBIND11_MODULE, a binding table, is exempt);
#  - no comment in product code or the build cites an issue number (the why goes in the
#    comment, the issue in the commit and the test name).
#   scripts/check_house.sh [--fix]     --fix formats the files in place first
set -uo pipefail
cd "$(dirname "$0")/.."
status=0
mapfile -t cxx < <(git ls-files '*.cc' '*.h' | grep -vE '^(tests/diag|fuzz/corpus)/')
mapfile -t product < <(printf '%s\n' "${cxx[@]}" | grep -E '^(ir|lang|runtime|src|python)/')

if [ "${1:-}" = "--fix" ]; then clang-format -i "${cxx[@]}"; fi
if ! clang-format --dry-run -Werror "${cxx[@]}" 2>/tmp/lc_clang_format.$$; then
  grep -E '^[^ ]+:[0-9]+:[0-9]+: error' /tmp/lc_clang_format.$$ | cut -d: -f1 | sort -u |
    sed 's/^/house: not formatted (clang-format -i): /'
  status=1
fi
rm -f /tmp/lc_clang_format.$$

long_files=$(wc -l "${product[@]}" | awk '$2 != "total" && $1 > 600 {print "house: " $2 " has " $1 " lines (at most 600)"}')
[ -z "$long_files" ] || { echo "$long_files"; status=1; }

long_functions=$(ctags-universal --fields=+ne --c++-kinds=f -o - "${product[@]}" 2>/dev/null |
  awk -F'\t' '{l = 0; e = 0
    for (i = 4; i <= NF; i++) { if ($i ~ /^line:/) l = substr($i, 6); if ($i ~ /^end:/) e = substr($i, 5) }
    if (e - l + 1 > 80 && $1 != "PYBIND11_MODULE") print "house: " $2 ":" l ": " $1 " has " e - l + 1 " lines (at most 80)"}' |
  sort -u)
[ -z "$long_functions" ] || { echo "$long_functions"; status=1; }

issue_comments=$(git grep -nE '(//|/\*|^ *#).*\b[Ii]ssues? [0-9]+' -- ir lang runtime src python \
  '*CMakeLists.txt' 'cmake/*.cmake' 'tests/*.cmake')
[ -z "$issue_comments" ] || { echo "$issue_comments" | sed 's/^/house: a comment cites an issue: /'; status=1; }

[ "$status" -eq 0 ] && echo "house: every rule holds"
exit "$status"
