#!/usr/bin/env bash
# Memory of the whole pipeline (issue 13): peak RSS of `lcrun SPEC --set n_d=N --threads T`
# (every stage and the written outputs, no cells.csv) at each n_d, and the bytes per cell above
# the program itself: above an n_d = 4 run of the same spec, and above 12 MiB (the issue's
# target is at most 40 bytes per cell above 12 MiB at n_d = 20 and 36). Also results.json's
# recovery_stage.result_bytes (what the recovery result keeps) and the stage times.
#   bench/run_memory_bench.sh [n_d ...]   (default 20 36; n_d = 36 takes minutes)
#     env: LCRUN (default build/release/src/lcrun), SPEC (specs/puma560.lc), THREADS (2),
#          MAX_MEMORY (--max-memory; default none: lcrun's own budget, min(RAM / 2, 8 GiB),
#          which n_d = 36 runs within since the path search's labels are checked as they grow),
#          EXPORT_CELLS=1 adds --export-cells (cells.csv: its per-fault columns are read back
#          from the codes)
# One run at a time (the machine's other work changes the times, not the peaks). The figures of
# the issue 13 change are in its report and docs/architecture.md ("Memory").
set -euo pipefail
cd "$(dirname "$0")/.."
lcrun=${LCRUN:-build/release/src/lcrun}
spec=${SPEC:-specs/puma560.lc}
threads=${THREADS:-2}
extra=()
[ -n "${MAX_MEMORY:-}" ] && extra+=(--max-memory "$MAX_MEMORY")
[ "${EXPORT_CELLS:-0}" = 1 ] && extra+=(--export-cells)
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(20 36)
[ -x "$lcrun" ] || { echo "bench: $lcrun not found (scripts/setup.sh release, or set LCRUN)" >&2; exit 1; }
command -v /usr/bin/time >/dev/null || { echo "bench: needs /usr/bin/time (apt-get install time)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run() {  # run NAME N_D: the pipeline into $work/NAME, its /usr/bin/time line in $work/NAME.time
  /usr/bin/time -f '%e %M' -o "$work/$1.time" "$lcrun" "$spec" --set "n_d=$2" --threads "$threads" \
    --quiet "${extra[@]}" --out "$work/$1" >/dev/null 2>"$work/$1.err" ||
    { cat "$work/$1.err" >&2; exit 1; }
}

run base 4
base_kb=$(tail -1 "$work/base.time" | cut -d' ' -f2)
echo "spec $spec, $threads threads; n_d = 4 (the program itself): peak RSS ${base_kb} KB"
printf '%-4s %10s %9s %11s %11s %13s %9s %9s %9s\n' n_d cells wall_s peak_KB B/c_n_d=4 \
  B/c_12MiB result_B/c recov_s paths_s
for nd in "${sizes[@]}"; do
  run "nd$nd" "$nd"
  python3 - "$work/nd$nd/results.json" "$work/nd$nd.time" "$nd" "$base_kb" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
wall, rss_kb = open(sys.argv[2]).read().split()[-2:]
nd, base_kb = sys.argv[3], int(sys.argv[4])
cells = r["cells"]["in_limits"]
rss = int(rss_kb) * 1024
t = r["run"]["timings_s"]
result = r.get("recovery_stage", {}).get("result_bytes", 0)
print("%-4s %10d %9.1f %11d %11.1f %13.1f %9.1f %9.2f %9.2f" % (
    nd, cells, float(wall), int(rss_kb), (rss - base_kb * 1024) / cells,
    (rss - 12 * 1024 * 1024) / cells, result / cells, t.get("recovery", 0), t.get("paths", 0)))
PY
done
