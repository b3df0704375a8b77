#!/usr/bin/env bash
# Whole-pipeline time of `lcrun SPEC` (compile, decompose, recovery, paths, write) for the Puma
# spec at n_d = 10, 14, 20, broken down by stage (results.json "run"."timings_s"), plus peak memory.
#
#   bench/run_pipeline_bench.sh [LCRUN] [SPEC] [THREADS] [MODE] [N_D...]
#     LCRUN   default: the first of build/release/lcrun, build/dev/lcrun
#     SPEC    default specs/puma560.lc
#     THREADS default 2
#     MODE    certified (default) or fast
#     N_D     default 10 14 20
# Prints one row per n_d (seconds; peak resident memory of the lcrun process in MiB).
set -euo pipefail
cd "$(dirname "$0")/.."
lcrun=${1:-}
if [[ -z "$lcrun" ]]; then
  for c in build/release/lcrun build/dev/lcrun; do
    [[ -x "$c" ]] && { lcrun=$c; break; }
  done
fi
[[ -x "${lcrun:-}" ]] || { echo "lcrun not found; build it or pass its path" >&2; exit 2; }
spec=${2:-specs/puma560.lc}
threads=${3:-2}
mode=${4:-certified}
shift $(( $# < 4 ? $# : 4 ))
sizes=("$@")
[[ ${#sizes[@]} -gt 0 ]] || sizes=(10 14 20)
python3 - "$lcrun" "$spec" "$threads" "$mode" "${sizes[@]}" <<'PY'
import json, os, resource, subprocess, sys, tempfile
lcrun, spec, threads, mode, *sizes = sys.argv[1:]
print(f"{spec}, {threads} threads, {mode} containment")
cols = ["compile", "decompose", "recovery", "paths", "write", "total"]
print(f"{'n_d':>4} {'cells':>8} " + " ".join(f"{c:>9}" for c in cols) + f" {'peak_MiB':>9}")
with tempfile.TemporaryDirectory() as tmp:
    for n in sizes:
        out = os.path.join(tmp, f"n{n}")
        before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        subprocess.run([lcrun, spec, "--set", f"n_d={n}", "--threads", threads,
                        "--containment", mode, "--out", out, "--quiet"], check=True)
        peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss  # max over children so far
        r = json.load(open(os.path.join(out, "results.json")))
        t = r["run"]["timings_s"]
        print(f"{n:>4} {r['cells']['in_limits']:>8} " +
              " ".join(f"{t.get(c, float('nan')):>9.2f}" for c in cols) +
              f" {peak / 1024:>9.0f}" + ("" if peak > before else " (<= earlier)"))
PY
