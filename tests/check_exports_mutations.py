#!/usr/bin/env python3
"""Shows that tests/check_exports.py can fail: runs lcrun on a time-extended and a time-free
spec, checks that the untouched folders pass, then changes one exported number at a time
(cells.csv, results.json, a path CSV, a next-hop code of recovery.lcrec behind a rewritten
checksum, a point, a time or the speed bound of the FT trajectory) and requires check_exports.py to refuse each copy with a message naming what is wrong.

    check_exports_mutations.py --lcrun PATH
"""

import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CHECK = os.path.join(HERE, "check_exports.py")
ROOT = os.path.dirname(HERE)


def check_exports(folder):
    r = subprocess.run([sys.executable, CHECK, folder], capture_output=True, text=True)
    return r.returncode, (r.stderr + r.stdout).strip()


def fnv_fix(data):
    """Rewrites the trailing FNV-1a 64 checksum of a recovery file."""
    h = 0xcbf29ce484222325
    for b in data[:-8]:
        h ^= b
        h = (h * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    data[-8:] = h.to_bytes(8, "little")


def edit_csv(path, pick, column, value):
    """Sets `column` of the first row `pick(row)` accepts; False when none does."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
        fields = list(rows[0].keys())
    for r in rows:
        if pick(r):
            r[column] = value
            with open(path, "w", newline="") as f:
                w = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
                w.writeheader()
                w.writerows(rows)
            return True
    return False


def edit_json(path, change):
    j = json.load(open(path))
    change(j)
    json.dump(j, open(path, "w"), indent=2)
    return True


def edit_time_code(path, which, old, new):
    """Changes the first space-time cell whose code in body `which` (0 status, 1 U, 2.. the
    faults) is `old` to `new` (format version 6: the bodies are the last 8 + k * N bytes)."""
    data = bytearray(open(path, "rb").read())
    res = json.load(open(os.path.join(os.path.dirname(path), "results.json")))
    n = res["cells"]["space_time_cells"]
    bodies = 2 + len(res["faults"])
    start = len(data) - 8 - bodies * n + which * n
    for s in range(n):
        if data[start + s] == old:
            data[start + s] = new
            fnv_fix(data)
            open(path, "wb").write(data)
            return True
    return False


def time_mutations(d):
    inside = lambda r: r["status"] == "inside"
    return [
        ("a U in cells.csv", lambda: edit_csv(f"{d}/cells.csv", lambda r: inside(r) and r["U"] == "1", "U", "0.9"),
         "U 0.9, recomputed 1"),
        ("a fault's L in cells.csv",
         lambda: edit_csv(f"{d}/cells.csv", lambda r: inside(r) and r["L_frozen(2)"] == "1" and
                          r["worst_fault"] == "frozen(1)", "L_frozen(2)", "0.8"),
         "frozen(2): space-time cell"),
        ("a worst fault in cells.csv",
         lambda: edit_csv(f"{d}/cells.csv", lambda r: inside(r) and r["worst_fault"] == "frozen(1)",
                          "worst_fault", "frozen(2)"),
         "expected"),
        ("a perf in cells.csv",
         lambda: edit_csv(f"{d}/cells.csv", lambda r: inside(r), "perf", "0.123"), "perf 0.123"),
        ("a status in cells.csv",
         lambda: edit_csv(f"{d}/cells.csv", lambda r: r["status"] == "outside", "status", "unknown"),
         "status in recovery.lcrec"),
        ("a stored U code", lambda: edit_time_code(f"{d}/recovery.lcrec", 1, 0, 0xFE), "stored U code"),
        ("a stored fault code", lambda: edit_time_code(f"{d}/recovery.lcrec", 2, 0xFE, 0), "stored code"),
        ("an FT step's perf",
         lambda: edit_json(f"{d}/results.json", lambda j: j["paths"]["ft"]["steps"][3].update(perf=0.5)),
         "FT step 4: perf 0.5"),
        ("an FT step's endpoint",
         lambda: edit_json(f"{d}/results.json",
                           lambda j: j["paths"]["ft"]["steps"][0]["endpoint"].update(k=9)),
         "FT step 1: endpoint"),
        ("the JI violation count",
         lambda: edit_json(f"{d}/results.json", lambda j: j["paths"]["ji"].update(violations=0)),
         "JI violations"),
        ("a JI step's in_cell flag",
         lambda: edit_json(f"{d}/results.json", lambda j: j["paths"]["ji"]["steps"][0].update(in_cell=False)),
         "JI step 1"),
        ("inside cells per slice",
         lambda: edit_json(f"{d}/results.json", lambda j: j["time"]["inside_per_slice"].__setitem__(2, 71)),
         "inside per slice"),
        ("a JI CSV row",
         lambda: edit_csv(f"{d}/ji_path.csv", lambda r: True, "Lw", "0.42"), "ji_path.csv step 1: Lw"),
        ("a trajectory point's time moved to the next slice",
         lambda: edit_task_time(d, 1, 0.2), "ft_trajectory point 1: t"),
        ("a faster speed bound in the trajectory",
         lambda: edit_json(f"{d}/results.json",
                           lambda j: j["trajectory"]["speed_bound_deg_per_s"].__setitem__(0, 99.0)),
         "speed bound joint 1"),
    ]


def edit_task_time(d, index, delta):
    """Shifts the task time of one point of a slice-timed ft_trajectory (CSV and JSON alike)."""
    j = json.load(open(f"{d}/ft_trajectory.json"))
    j["task_t"][index] += delta
    json.dump(j, open(f"{d}/ft_trajectory.json", "w"), indent=1)
    return edit_csv(f"{d}/ft_trajectory.csv", lambda r: r is not None and r["waypoint"] == "",
                    "t", repr(j["task_t"][index]))


def edit_trajectory_point(d, index, joint, delta):
    """Moves one point of ft_trajectory.csv and .json alike (radians and degrees)."""
    j = json.load(open(f"{d}/ft_trajectory.json"))
    j["points"][index]["positions"][joint] += delta
    json.dump(j, open(f"{d}/ft_trajectory.json", "w"), indent=1)
    new = j["points"][index]["positions"][joint]
    with open(f"{d}/ft_trajectory.csv", newline="") as f:
        rows = list(csv.DictReader(f))
        fields = list(rows[0].keys())
    rows[index][f"q{joint + 1}_rad"] = repr(new)
    rows[index][f"q{joint + 1}_deg"] = repr(new * 180 / 3.141592653589793)
    with open(f"{d}/ft_trajectory.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    return True


def free_mutations(d):
    inside = lambda r: r["status"] == "inside"
    slower = lambda j: j.update(max_speed_deg_per_s=20.0)
    return [
        ("a trajectory point moved out of its cell", lambda: edit_trajectory_point(d, 1, 0, 0.6),
         "ft_trajectory point 1: joint 1"),
        ("a trajectory point moved within its cell", lambda: edit_trajectory_point(d, 1, 1, 0.001),
         "ft_trajectory point 1: joint 2 is not on the segment"),
        ("a lower speed bound",
         lambda: edit_json(f"{d}/results.json", lambda j: slower(j["trajectory"])) and
         edit_json(f"{d}/ft_trajectory.json", slower), "over 20.0 deg/s"),
        ("a trajectory time", lambda: edit_json(f"{d}/ft_trajectory.json",
                                                lambda j: j["points"][2]["time_from_start"].update(nanosec=7)),
         "ft_trajectory point 2: CSV time_s"),
        ("an L_lo in cells.csv",
         lambda: edit_csv(f"{d}/cells.csv", lambda r: inside(r) and r["L_lo_frozen(1)"] not in ("", "0"),
                          "L_lo_frozen(1)", "0.001"),
         "L_lo"),
        ("an FT CSV row", lambda: edit_csv(f"{d}/ft_path.csv", lambda r: True, "Lw", "0.42"),
         "ft_path.csv step 1"),
    ]


def run_case(lcrun, spec, mutations, tmp, name):
    base = os.path.join(tmp, name)
    cmd = [lcrun, spec, "--export-cells", "--quiet", "--threads", "2", "--out", base]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        print(f"{' '.join(cmd)} exited {r.returncode}:\n{r.stderr}", file=sys.stderr)
        return 1
    rc, msg = check_exports(base)
    if rc != 0:
        print(f"the untouched {name} folder fails: {msg}", file=sys.stderr)
        return 1
    failures = 0
    for i in range(len(mutations(base))):
        copy = os.path.join(tmp, f"{name}_{i}")
        shutil.copytree(base, copy)
        what, mutate, expect = mutations(copy)[i]  # the edits bound to this copy
        if not mutate():
            print(f"{name}: {what}: nothing to change in this run", file=sys.stderr)
            failures += 1
            continue
        rc, msg = check_exports(copy)
        if rc == 0 or expect not in msg:
            print(f"{name}: {what}: check_exports exited {rc}: {msg!r}, expected a refusal "
                  f"naming {expect!r}", file=sys.stderr)
            failures += 1
        else:
            print(f"{name}: {what}: refused ({msg.split(': ', 2)[-1]})")
    return failures


def main():
    if len(sys.argv) != 3 or sys.argv[1] != "--lcrun":
        print(__doc__, file=sys.stderr)
        return 2
    lcrun = sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        failures = run_case(lcrun, os.path.join(ROOT, "specs/planar2r_time_window.lc"),
                            time_mutations, tmp, "time")
        failures += run_case(lcrun, os.path.join(ROOT, "specs/planar3r_faults.lc"),
                             free_mutations, tmp, "free")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
