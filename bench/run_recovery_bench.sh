#!/usr/bin/env bash
# Recovery benchmark (issue 4): the Puma 560 spec at n_d = 10, 14, 20 with its faults
# frozen(1..5). The decomposition runs first (--containment fast by default: only the recovery
# stage is timed); figures come from results.json's "recovery_stage" and "run" sections.
#   bench/run_recovery_bench.sh [n_d ...]     env: LCRUN (default build/release/src/lcrun),
#                                                  THREADS (2), CONTAINMENT (fast), SPEC
set -euo pipefail
cd "$(dirname "$0")/.."
lcrun=${LCRUN:-build/release/src/lcrun}
threads=${THREADS:-2}
containment=${CONTAINMENT:-fast}
spec=${SPEC:-specs/puma560.lc}
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(10 14 20)
[ -x "$lcrun" ] || { echo "bench: $lcrun not found (scripts/setup.sh release, or set LCRUN)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

printf '%-5s %9s %7s %10s %11s %12s %11s %10s %12s\n' n_d cells faults recovery_s result_MiB \
  scratch_MiB store_MiB B/cell/flt peak_RSS_MiB
for nd in "${sizes[@]}"; do
  out="$work/nd$nd"
  "$lcrun" recover "$spec" --set "n_d=$nd" --containment "$containment" --threads "$threads" \
    --quiet --out "$out" >/dev/null
  python3 - "$out/results.json" "$nd" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
s = r["recovery_stage"]
run = r["run"]
mib = 1 << 20
print("%-5s %9d %7d %10.3f %11.1f %12.1f %11.2f %10.3f %12.1f" % (
    sys.argv[2], r["cells"]["in_limits"], len(r["faults"]), run["timings_s"]["recovery"], s["result_bytes"] / mib,
    run["recovery_scratch_bytes"] / mib, s["store_bytes"] / mib, s["store_bytes_per_cell_fault"],
    run["process_peak_rss_bytes"] / mib))
PY
done
echo "(threads=$threads, containment=$containment, spec=$spec; $(nproc) cores)"
