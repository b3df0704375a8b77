#!/usr/bin/env bash
# MPI and checkpoint figures (issue 14, docs/scaling.md): the whole pipeline of SPEC at N_D as
#   A  one process x 2 threads           (plain lcrun)
#   B  2 ranks x 1 thread                (mpirun -n 2, each rank bound to a core)
#   C  one process x 2 threads, --checkpoint DIR
# run in rounds A B C A B C ... (so that a slow spell of the machine hits all three), with the
# median of each; then what the 2-rank job sent (results.json run.communication) per cell, and
# the checkpoint's size per cell. The per-cell costs docs/scaling.md's model takes are printed
# too: CPU seconds per cell of the two decomposition passes, and of the stages after them.
#
#   bench/run_mpi_bench.sh [LCRUN] [SPEC] [N_D] [ROUNDS]
#     LCRUN  default build/release/src/lcrun     SPEC   default specs/puma560.lc
#     N_D    default 20                          ROUNDS default 3
set -euo pipefail
cd "$(dirname "$0")/.."
lcrun=${1:-build/release/src/lcrun}
spec=${2:-specs/puma560.lc}
nd=${3:-20}
rounds=${4:-3}
[[ -x "$lcrun" ]] || { echo "lcrun not found at $lcrun; build it (scripts/setup.sh release) or pass its path" >&2; exit 2; }
command -v mpirun >/dev/null || { echo "mpirun not found (Debian: openmpi-bin)" >&2; exit 2; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
python3 - "$lcrun" "$spec" "$nd" "$rounds" <<'PY'
import json, os, shutil, statistics, subprocess, sys, tempfile, time
lcrun, spec, nd, rounds = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
base = [spec, "--set", f"n_d={nd}", "--quiet"]
configs = {
    "A 1 x 2 threads": lambda out: [lcrun] + base + ["--threads", "2", "--out", out],
    "B 2 ranks x 1": lambda out: ["mpirun", "-n", "2", lcrun] + base + ["--threads", "1", "--out", out],
    "C 1 x 2, checkpoint": lambda out: [lcrun] + base + ["--threads", "2", "--out", out,
                                                        "--checkpoint", out + ".ck"],
}
wall = {k: [] for k in configs}
facts = {}
with tempfile.TemporaryDirectory() as tmp:
    for r in range(rounds):
        for k, make in configs.items():
            out = os.path.join(tmp, f"{k[0]}{r}")
            t0 = time.monotonic()
            subprocess.run(make(out), check=True, stderr=subprocess.DEVNULL)
            wall[k].append(time.monotonic() - t0)
            res = json.load(open(os.path.join(out, "results.json")))
            facts[k] = res
            if k.startswith("C"):
                ck = out + ".ck"
                facts["ck_bytes"] = sum(os.path.getsize(os.path.join(ck, f)) for f in os.listdir(ck))
                shutil.rmtree(ck)
            if r == 0 and not k.startswith("A"):
                # Byte-identical to A (results.json without its run measurements, the rest raw).
                a = os.path.join(tmp, "A0")
                for f in sorted(os.listdir(a)):
                    if f in ("results.json", "manifest.json"):
                        continue
                    if open(os.path.join(a, f), "rb").read() != open(os.path.join(out, f), "rb").read():
                        sys.exit(f"{k}: {f} differs from the single-process run")
                ja, jb = (json.load(open(os.path.join(d, "results.json"))) for d in (a, out))
                ja.pop("run"); jb.pop("run")
                if ja != jb:
                    sys.exit(f"{k}: results.json differs from the single-process run")
cells = facts["A 1 x 2 threads"]["cells"]["in_limits"]
inside = facts["A 1 x 2 threads"]["cells"]["inside"]
print(f"{spec}, n_d = {nd}: {cells} cells ({inside} inside); {rounds} rounds, median wall-clock "
      "seconds (all runs)")
print(f"{'config':<22} {'wall':>7} {'decompose':>10} {'classify':>9} {'utility':>8} {'after':>7}   runs")
med = {}
for k in configs:
    t = facts[k]["run"]["timings_s"]
    med[k] = statistics.median(wall[k])
    after = t["total"] - t["decompose"] - t.get("compile", 0)
    print(f"{k:<22} {med[k]:>7.2f} {t['decompose']:>10.2f} {t['classification']:>9.2f} "
          f"{t['util_bounds']:>8.2f} {after:>7.2f}   " + " ".join(f"{w:.2f}" for w in wall[k]))
a, b, c = (med[k] for k in configs)
print(f"2 ranks x 1 thread against 1 x 2 threads: {100 * (b / a - 1):+.1f} % (target: within 10 %)")
print(f"checkpoint on against off: {100 * (c / a - 1):+.1f} %; checkpoint "
      f"{facts['ck_bytes'] / cells:.2f} bytes per cell ({facts['ck_bytes'] / 2**20:.1f} MiB)")
comm = facts["B 2 ranks x 1"]["run"]["communication"]
print(f"2-rank job: {comm['messages']} messages, {comm['bytes'] / 2**20:.1f} MiB: "
      f"{comm['bytes'] / cells:.2f} bytes per cell, {comm['messages'] / cells * 1000:.2f} messages "
      "per 1000 cells")
t = facts["A 1 x 2 threads"]["run"]["timings_s"]
print(f"per-cell CPU cost (2 threads busy): classification {2e6 * t['classification'] / cells:.2f} us, "
      f"utility {2e6 * t['util_bounds'] / cells:.2f} us; after the decomposition (rank 0 alone, "
      f"wall) {1e6 * (t['total'] - t['decompose'] - t.get('compile', 0)) / cells:.3f} us")
PY
