#!/usr/bin/env bash
# Time-extended pipeline (docs/time.md) on specs/puma560_moving_obstacle.lc: per stage seconds
# (results.json "run"."timings_s"), space-time cells, peak resident memory and bytes per
# space-time cell at peak (issue 11's targets at n_d = n_t = 20, certified, 2 threads: <= 120 s
# end to end, <= 40 B per space-time cell).
#
#   bench/run_time_bench.sh [LCRUN] [THREADS] [N_D:N_T ...]
#     LCRUN   default: the first of build/release/lcrun, build/release/src/lcrun
#     THREADS default 2
#     N_D:N_T default 8:8 12:12 20:20
# Each size runs in a fresh process, so its peak is its own (GNU time's maximum resident set).
set -euo pipefail
cd "$(dirname "$0")/.."
lcrun=${1:-}
if [[ -z "$lcrun" ]]; then
  for c in build/release/lcrun build/release/src/lcrun; do
    [[ -x "$c" ]] && { lcrun=$c; break; }
  done
fi
[[ -x "${lcrun:-}" ]] || { echo "lcrun not found; build it or pass its path" >&2; exit 2; }
threads=${2:-2}
shift $(( $# < 2 ? $# : 2 ))
sizes=("$@")
[[ ${#sizes[@]} -gt 0 ]] || sizes=(8:8 12:12 20:20)
python3 - "$lcrun" "$threads" "${sizes[@]}" <<'PY'
import json, os, resource, subprocess, sys, tempfile, time
lcrun, threads, *sizes = sys.argv[1:]
spec = "specs/puma560_moving_obstacle.lc"
print(f"{spec}, {threads} threads, certified containment")
cols = ["compile", "decompose", "recovery", "paths", "write"]
print(f"{'n_d:n_t':>8} {'st_cells':>10} {'inside':>9} {'unknown':>8} " +
      " ".join(f"{c:>9}" for c in cols) + f" {'wall_s':>8} {'peak_MiB':>9} {'B/cell':>7}")
with tempfile.TemporaryDirectory() as tmp:
    for size in sizes:
        n_d, n_t = size.split(":")
        out = os.path.join(tmp, f"n{n_d}_{n_t}")
        # A child of its own per size: ru_maxrss of RUSAGE_CHILDREN is the maximum over all
        # children waited for, so each size is measured in a fresh python that runs one lcrun.
        probe = ("import resource,subprocess,sys;"
                 "subprocess.run(sys.argv[1:],check=True);"
                 "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
        t0 = time.monotonic()
        peak_kib = int(subprocess.run(
            [sys.executable, "-c", probe, lcrun, "run", spec, "--set", f"n_d={n_d}",
             "--set", f"n_t={n_t}", "--threads", threads, "--out", out, "--quiet"],
            check=True, capture_output=True, text=True).stdout.split()[-1])
        wall = time.monotonic() - t0
        r = json.load(open(os.path.join(out, "results.json")))
        t = r["run"]["timings_s"]
        cells = r["cells"]["space_time_cells"]
        print(f"{size:>8} {cells:>10} {r['cells']['inside']:>9} {r['cells']['unknown']:>8} " +
              " ".join(f"{t.get(c, float('nan')):>9.2f}" for c in cols) +
              f" {wall:>8.1f} {peak_kib / 1024:>9.0f} {peak_kib * 1024 / cells:>7.1f}")
PY
