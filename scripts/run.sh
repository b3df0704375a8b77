#!/usr/bin/env bash
# Set up (apt, configure, build the lcrun program only) and run lcrun:
#   scripts/run.sh [lcrun arguments]        (default: the repository's specs/puma560.lc)
# lcrun runs in the folder you call this from: relative paths in the arguments, and the default
# output folder out/<spec name>/, are relative to it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
(cd "$root" && scripts/setup.sh run) >&2
[ $# -gt 0 ] || set -- "$root/specs/puma560.lc"
exec "$root/build/release/src/lcrun" "$@"
