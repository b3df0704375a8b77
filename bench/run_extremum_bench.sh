#!/usr/bin/env bash
# Computed params (max_over_q): time and certificate of d_max = max_over_q(norm(position(q) -
# goal)) for the Puma 560 with the paper's goal (specs/puma560.lc with d_max computed instead of
# the paper's 1826), and for the planar 2R arm (specs/planar2r_dmax.lc, exact answer 2300 mm).
# Prints lcrun check's "computed" line and the wall time of the whole check.
#   bench/run_extremum_bench.sh     env: LCRUN (default build/release/src/lcrun)
set -euo pipefail
cd "$(dirname "$0")/.."
lcrun=${LCRUN:-build/release/src/lcrun}
[ -x "$lcrun" ] || { echo "bench: $lcrun not found (scripts/setup.sh release, or set LCRUN)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed -e 's|^param d_max = .*|param d_max = max_over_q(norm(position(q) - goal))|' \
    -e "s|\"robots/puma560.yaml\"|\"$PWD/specs/robots/puma560.yaml\"|" specs/puma560.lc > "$work/puma560_dmax.lc"
for spec in "$work/puma560_dmax.lc" specs/planar2r_dmax.lc; do
  start=$(date +%s%N)
  line=$("$lcrun" check "$spec" | grep "computed")
  end=$(date +%s%N)
  printf '%-22s %6d ms  %s\n' "$(basename "$spec")" $(( (end - start) / 1000000 )) "${line#"  computed "}"
done
