#!/usr/bin/env bash
# Certified decomposition, before and after (issue 13): the whole pipeline `lcrun SPEC --set
# n_d=N --threads T --export-cells` of two lcrun binaries, run in turn (old, new, old, new, ...)
# on the same machine, ROUNDS times each; prints the median wall time of every stage
# (results.json run.timings_s), cells per second of the decomposition, unknown cells, the peak
# RSS, and whether the two runs' cells.csv, ft_path.csv and ji_path.csv are the same bytes (if
# not: how many cells differ in status, util_lo, util_hi, and by how much at most).
#
#   bench/run_engine_bench.sh OLD_LCRUN NEW_LCRUN [N_D ...]     (default n_d: 10 14 20)
#     env: SPEC (default specs/puma560.lc), THREADS (2), ROUNDS (3)
# The old binary: build the commit before the change, e.g.
#   git worktree add --detach /tmp/old 88d6c30 && (cd /tmp/old && scripts/setup.sh release)
# Figures are recorded in docs/benchmarks.md ("Certified decomposition: before and after").
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { sed -n 2,13p "$0"; exit 2; }
old=$1 new=$2
shift 2
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(10 14 20)
spec=${SPEC:-specs/puma560.lc}
threads=${THREADS:-2}
rounds=${ROUNDS:-3}
for b in "$old" "$new"; do [ -x "$b" ] || { echo "bench: $b is not an executable" >&2; exit 2; }; done
command -v /usr/bin/time >/dev/null || { echo "bench: needs /usr/bin/time (apt-get install time)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "spec $spec, $threads threads, $rounds rounds each, medians; $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "old: $("$old" --version 2>/dev/null | head -1)   new: $("$new" --version 2>/dev/null | head -1)"
for nd in "${sizes[@]}"; do
  for r in $(seq "$rounds"); do
    for which in old new; do
      bin=$old; [ "$which" = new ] && bin=$new
      out="$work/$which-$nd"
      rm -rf "$out"
      /usr/bin/time -f '%M' -o "$work/$which-$nd-$r.rss" "$bin" "$spec" --set "n_d=$nd" \
        --threads "$threads" --quiet --export-cells --out "$out" >/dev/null 2>"$work/err" ||
        { echo "bench: $which lcrun failed at n_d = $nd:" >&2; cat "$work/err" >&2; exit 1; }
      cp "$out/results.json" "$work/$which-$nd-$r.json"
    done
  done
  python3 - "$work" "$nd" "$rounds" <<'PY'
import csv, json, os, statistics, sys
work, nd, rounds = sys.argv[1], sys.argv[2], int(sys.argv[3])
stages = ["classification", "util_bounds", "decompose", "recovery", "paths", "write", "total"]
def med(which):
    runs = [json.load(open(f"{work}/{which}-{nd}-{r}.json")) for r in range(1, rounds + 1)]
    t = {s: statistics.median(x["run"]["timings_s"].get(s, float("nan")) for x in runs) for s in stages}
    rss = statistics.median(int(open(f"{work}/{which}-{nd}-{r}.rss").read().split()[-1]) for r in range(1, rounds + 1))
    return runs[-1], t, rss / 1024
rows = {}
for which in ("old", "new"):
    rows[which] = med(which)
cells = rows["new"][0]["cells"]["in_limits"]
print(f"\nn_d = {nd}: {cells} cells")
print("       " + "".join(f"{s[:14]:>15}" for s in stages) + "  cells/s  unknown  peak MiB")
for which in ("old", "new"):
    r, t, rss = rows[which]
    print(f"{which:>6} " + "".join(f"{t[s]:15.2f}" for s in stages) +
          f" {cells / t['decompose']:8.0f} {r['cells']['unknown']:8d} {rss:9.1f}")
o, n = rows["old"][1], rows["new"][1]
print("old/new" + "".join(f"{o[s] / n[s]:15.2f}" if n[s] > 0 else f"{'-':>15}" for s in stages))
def load(which):
    return {x["id"]: x for x in csv.DictReader(open(f"{work}/{which}-{nd}/cells.csv"))}
same = {f: open(f"{work}/old-{nd}/{f}", "rb").read() == open(f"{work}/new-{nd}/{f}", "rb").read()
        for f in ("cells.csv", "ft_path.csv", "ji_path.csv") if os.path.exists(f"{work}/old-{nd}/{f}")}
print("same bytes: " + ", ".join(f"{f} {'yes' if v else 'NO'}" for f, v in same.items()))
if not same.get("cells.csv", True):
    a, b = load("old"), load("new")
    st = sum(a[k]["status"] != b[k]["status"] for k in a)
    def num(v): return float(v) if v not in ("", "nan") else float("nan")
    d = {c: [abs(num(a[k][c]) - num(b[k][c])) for k in a if a[k]["status"] == b[k]["status"] == "inside"] for c in ("util_lo", "util_hi")}
    print(f"  status differs in {st} cells; " + "; ".join(
        f"{c} differs in {sum(x > 0 for x in v)} cells (largest {max(v, default=0):.3g})" for c, v in d.items()))
PY
done
