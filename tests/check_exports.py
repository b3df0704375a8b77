#!/usr/bin/env python3
"""Recomputes, independently of lcrun's C++ code, every number an lcrun run exports, from the
exported files alone, and fails on any disagreement.

    check_exports.py OUTDIR        (OUTDIR from `lcrun SPEC --export-cells --out OUTDIR`)
    check_exports.py --lcrun PATH SPEC [--set NAME=VALUE ...]
                                   (runs lcrun into a temporary folder first: the ctests)

Reads cells.csv, results.json, recovery.lcrec (docs/recovery_format.md), ft_path.csv and
ji_path.csv, and checks against docs/semantics.md:
  - cell counts and the Lw histogram of results.json against cells.csv;
  - per fault: components of the face graph (slices rod(v, J) for frozen sets, the applicable
    cells for static faults), targets = cells of maximal util_hi (within 1e-12), L = that
    maximum, L_lo = the target's util_lo, every cell's stored next hop: a face neighbour in its
    component, one breadth-first step nearer a target, the first such in (joint ascending, -1
    before +1) order (docs/semantics.md 5, decision in docs/recovery_format.md);
  - static faults (docs/semantics.md 4): every inside cell is either in FCT|w (a recovery motion) or
    violated at once (code 0xFD, L = L_lo = 0); anchored faults violate nowhere;
  - L_lo per cell = util_lo of the target its next hops end at (eq. 11);
  - Lw = min over applicable faults of L (of L_lo with `longevity = guaranteed`), worst fault =
    the first fault attaining it (eq. 8);
  - perf (eq. 15), V0 (ties within goal_tol), and the FT path: face-connected, ends in V0, each
    step's numbers equal cells.csv's, and its sorted perf list equals the optimum of the
    sorted-minimum order over all paths from the start cell to V0, found here by a separate
    Dijkstra over explicit lists (docs/semantics.md 6); the reported dip after its best Lw;
  - the start and JI samples: the holding inside cell of best perf (a point on a lattice plane
    lies in several), else the nearest; both motions start at the snapped cell's point nearest
    to the start; JI steps that violate the task count as 0 (docs/semantics.md 7), a sample inside
    an inside cell never violates; the JI steps carry their cells' numbers otherwise; summary
    means equal the paths' means;
  - ft_trajectory.csv / .json (docs/trajectories.md): the same points in both, each in the
    closed box of an inside FT cell, times whole nanoseconds and increasing, every segment
    between waypoints max_j |dq_j| / max_speed long, samples on the segments at multiples of the
    period, no joint faster than max_speed, the motion's start first and the path's end last;
    none for a time-extended run (results.json says why);
  - cell centres in degrees are (origin * n_d + (2k + 1) * 180) / n_d exactly (round values
    stay round).
A time-extended run (results.json has "time"; docs/semantics.md 9, docs/time.md) is checked from
its cells.csv (one row per space-time cell), recovery.lcrec (format version 6), results.json
and the path files:
  - ids k * N + c, slice intervals k*T/n_t, statuses (also the file's), counts, inside cells
    per slice, tau, the speed bound;
  - U by a backward recursion over the slices from the statuses alone, and its stored next
    hops (largest U, then fewest cell changes, then stay, joint ascending, -1 before +1);
  - per fault the same recursion: frozen sets move only the other joints; a static fault runs
    in its region FCT|w, taken as the inside cells where its L is not 0 (cells.csv records
    FCT|w no other way; on the region L >= the cell's slice end > 0), its violated-at-once
    counts (all slices, slice 0) and code 0xFD there; every L and stored next hop;
  - L_w = the minimum of the faults' L, worst fault the first attaining it (U without faults);
    perf = L_w (the default perf);
  - the FT path: from the start cell at slice 0 to the last slice it reaches, the optimum of
    the sorted-minimum order with its tie rules, by a dynamic programme written here; every
    FT and JI step's slice, cell, centre, U, L_w, perf, worst fault and recovery endpoint;
  - JI: samples on the segment at (k + 1/2) / n_t, t = (k + 1/2) * tau, the cell holding the
    sample or the nearest inside cell of its slice (in_cell), no violation strictly inside an
    inside space-time cell, the violation and snapped-step counts, the means; the CSVs.
Only the standard library: runs wherever the tests run.
"""

import bisect
import csv
import heapq
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
from collections import deque


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)


def num(text):
    return float(text) if text != "" else math.nan


def read_cells(outdir):
    with open(f"{outdir}/cells.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    col = {name: i for i, name in enumerate(header)}
    dims = sum(1 for h in header if h.startswith("x") and h[1:].isdigit())
    # After worst_fault: one L_<fault> column per fault, then one L_lo_<fault> column per fault,
    # then deciding_literal (the last column).
    check(header[-1] == "deciding_literal", "cells.csv: deciding_literal is the last column")
    last = len(header) - 1
    first = col["worst_fault"] + 1 if "worst_fault" in col else last
    n_faults = (last - first) // 2
    l_cols = {header[first + k][2:]: first + k for k in range(n_faults)}
    lo_cols = {header[first + n_faults + k][5:]: first + n_faults + k for k in range(n_faults)}
    check(all(header[first + k].startswith("L_") and header[first + n_faults + k].startswith("L_lo_")
              for k in range(n_faults)) and first + 2 * n_faults == last,
          "cells.csv: L_ and L_lo_ columns")
    cells = []
    for r in body:
        cells.append({
            "id": int(r[col["id"]]),
            "x": tuple(int(r[col[f"x{j + 1}"]]) for j in range(dims)),
            "status": r[col["status"]],
            "util_lo": num(r[col["util_lo"]]),
            "util_hi": num(r[col["util_hi"]]),
            "Lw": num(r[col["Lw"]]) if "Lw" in col else math.nan,
            "worst": r[col["worst_fault"]] if "worst_fault" in col else "",
            "L": {name: num(r[i]) for name, i in l_cols.items()},
            "L_lo": {name: num(r[i]) for name, i in lo_cols.items()},
        })
    return header, dims, cells


def nd_per_joint(results):
    """results.json's n_d as one value per task joint: a number (one n_d for every joint) or
    the list of `grid { n_d = [..] }` (docs/semantics.md 3), which must have one per joint."""
    n_d, dims = results["n_d"], len(results["lattice"])
    if isinstance(n_d, list):
        check(len(n_d) == dims and all(isinstance(n, int) and n >= 1 for n in n_d),
              f"results.json n_d {n_d} for {dims} joints")
        return n_d
    check(isinstance(n_d, int) and n_d >= 1, f"results.json n_d {n_d}")
    return [n_d] * dims


def read_store_header(path, version):
    """The framing both versions share (docs/recovery_format.md): magic, version, size, spec
    hash, the FNV-1a 64 checksum, the lattice header (version 4 or 5: one n_d per axis).
    Returns the bytes, the header (its "n_d" a list, one per axis) and the offset after the
    lattice's cell count."""
    data = open(path, "rb").read()
    check(data[:8] == b"LCREC\r\n\x1a", "recovery.lcrec: bad magic")
    got, _, size, spec_hash = struct.unpack_from("<IIQQ", data, 8)
    check(got == version, f"recovery.lcrec: version {got}, expected {version}")
    check(size == len(data), "recovery.lcrec: size field")
    # FNV-1a 64 checksum over everything before the last 8 bytes.
    h = 0xcbf29ce484222325
    for b in data[:-8]:
        h ^= b
        h = (h * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    check(struct.unpack_from("<Q", data, len(data) - 8)[0] == h, "recovery.lcrec: checksum")
    reserved, dims = struct.unpack_from("<II", data, 32)
    check(reserved == 0, "recovery.lcrec: the reserved lattice word is not 0")
    (origin,) = struct.unpack_from("<d", data, 40)
    off = 48
    axes = []
    for _ in range(dims):
        k0, count, flags, n_d, zero, width, lo = struct.unpack_from("<qiiIIdd", data, off)
        check(flags in (0, 1), f"recovery.lcrec: axis flags {flags}")
        check(zero == 0 and n_d >= 1, f"recovery.lcrec: axis n_d {n_d}, reserved {zero}")
        check(abs(width - 2 * math.pi / n_d) <= 1e-15, f"recovery.lcrec: axis width {width}")
        axes.append({"k0": k0, "count": count, "n_d": n_d, "width": width, "lo": lo,
                     "wraps": flags == 1})
        off += 40
    (n_cells,) = struct.unpack_from("<Q", data, off)
    return data, {"n_d": [a["n_d"] for a in axes], "dims": dims, "origin": origin, "axes": axes,
                  "n_cells": n_cells, "hash": spec_hash}, off + 8


def read_fault_identity(data, off):
    """kind, reserved, name, frozen joints; returns the fault and the offset after it."""
    kind = data[off]
    off += 4
    (n,) = struct.unpack_from("<I", data, off)
    name = data[off + 4:off + 4 + n].decode()
    off += 4 + n
    (k,) = struct.unpack_from("<I", data, off)
    frozen = list(struct.unpack_from(f"<{k}I", data, off + 4))
    return {"kind": kind, "name": name, "frozen": frozen}, off + 4 + 4 * k


def read_store(path):
    data, head, off = read_store_header(path, 4)
    n_cells = head["n_cells"]
    (n_faults,) = struct.unpack_from("<I", data, off)
    off += 4
    faults = []
    for _ in range(n_faults):
        f, off = read_fault_identity(data, off)
        components, applicable, targets = struct.unpack_from("<IQQ", data, off)
        off += 20
        f.update({"components": components, "applicable": applicable, "n_targets": targets})
        faults.append(f)
    for f in faults:
        f["codes"] = data[off:off + n_cells]
        off += n_cells
        f["target_L"] = [struct.unpack_from("<dd", data, off + 16 * i) for i in range(f["n_targets"])]
        off += 16 * f["n_targets"]
    check(off == len(data) - 8, "recovery.lcrec: layout does not add up")
    head["faults"] = faults
    return head


# Per joint: does its lattice wrap (a continuous joint, docs/semantics.md 3: the last cell and
# the first are face neighbours)? Set by main from results.json and checked against the store.
WRAPS = []


def neighbours(x, counts, joints=None):
    """Face neighbours in (joint ascending, -1 before +1) order, with the move's code."""
    for j in range(len(counts)):
        if joints is not None and j not in joints:
            continue
        for d, code in ((-1, 2 * j), (1, 2 * j + 1)):
            y = list(x)
            y[j] += d
            if WRAPS[j]:
                y[j] %= counts[j]
            if 0 <= y[j] < counts[j] and y[j] != x[j]:
                yield tuple(y), code


def steps_apart(a, b, counts):
    """Face steps between two cells' indices, the short way round on wrapping joints."""
    total = 0
    for j, (p, q) in enumerate(zip(a, b)):
        d = abs(p - q)
        total += min(d, counts[j] - d) if WRAPS[j] else d
    return total


def near(j, q, ref):
    """q (deg) moved by whole turns to within half a turn of ref on a wrapping joint."""
    return q - 360.0 * round((q - ref) / 360.0) if WRAPS[j] else q


def check_recovery(cells, by_x, counts, store, results):
    dims = len(counts)
    for w, f in enumerate(store["faults"]):
        name = f["name"]
        meta = results["faults"][w]
        check(meta["name"] == name, f"fault {w}: results.json names {meta['name']}, file {name}")
        free = None if f["kind"] == 1 else set(range(dims)) - set(f["frozen"])
        # docs/semantics.md 4 (revised): a static fault violates the task at once at the inside cells
        # outside FCT|w (code 0xFD): L = L_lo = 0 there; the rest of the inside cells recover.
        violated = {c["x"] for c in cells if f["codes"][c["id"]] == 0xFD}
        inside_all = {c["x"] for c in cells if c["status"] == "inside"}
        check(violated <= inside_all, f"{name}: a violated cell is not inside")
        check(f["kind"] == 1 or not violated, f"{name}: an anchored fault violates cells")
        check(len(violated) == meta["violated"],
              f"{name}: {len(violated)} violated cells, results.json {meta['violated']}")
        for x in violated:
            c = by_x[x]
            check(c["L"][name] == 0 and c["L_lo"][name] == 0,
                  f"{name}: violated cell {c['id']} has L {c['L'][name]}, L_lo {c['L_lo'][name]}")
        applicable = {c["x"] for c in cells if c["status"] == "inside"
                      and not math.isnan(c["L"][name]) and c["x"] not in violated}
        check(f["kind"] != 1 or applicable | violated == inside_all,
              f"{name}: inside cells neither recovering nor violated")
        check((meta["warning"] is not None) == (f["kind"] == 1 and not applicable and bool(violated)),
              f"{name}: warning {meta['warning']!r} for {len(applicable)} surviving cells")
        check(len(applicable) == f["applicable"] == meta["applicable"],
              f"{name}: applicable cells {len(applicable)} (cells.csv), {f['applicable']} (file), "
              f"{meta['applicable']} (results.json)")
        comp = {}
        n_comp = 0
        for start in sorted(applicable):
            if start in comp:
                continue
            members = [start]
            comp[start] = n_comp
            dq = deque([start])
            while dq:
                x = dq.popleft()
                for y, _ in neighbours(x, counts, free):
                    if y in applicable and y not in comp:
                        comp[y] = n_comp
                        members.append(y)
                        dq.append(y)
            best = max(by_x[m]["util_hi"] for m in members)
            targets = {m for m in members if by_x[m]["util_hi"] >= best - 1e-12}
            dist = {t: 0 for t in targets}
            dq = deque(sorted(targets))
            while dq:
                x = dq.popleft()
                for y, _ in neighbours(x, counts, free):
                    if y in comp and comp[y] == n_comp and y not in dist:
                        dist[y] = dist[x] + 1
                        dq.append(y)
            for m in members:
                c = by_x[m]
                check(c["L"][name] == best,
                      f"{name}: cell {c['id']} L = {c['L'][name]}, component maximum util_hi {best}")
                code = f["codes"][c["id"]]
                if m in targets:
                    check(code == 0xFE, f"{name}: target cell {c['id']} has code {code}")
                    continue
                want = next(code for y, code in neighbours(m, counts, free)
                            if y in dist and comp.get(y) == n_comp and dist[y] == dist[m] - 1)
                check(code == want, f"{name}: cell {c['id']} next-hop code {code}, expected {want}")
            n_comp += 1
        check(n_comp == f["components"] == meta["components"],
              f"{name}: {n_comp} components, file {f['components']}, results.json {meta['components']}")
        for c in cells:
            if c["x"] not in applicable and c["x"] not in violated:
                check(f["codes"][c["id"]] == 0xFF, f"{name}: inapplicable cell {c['id']} has a code")
        # eq. 11: L_lo of a cell is util_lo of the target its next hops end at.
        for x in applicable:
            c = by_x[x]
            y = x
            while f["codes"][by_x[y]["id"]] != 0xFE:
                code = f["codes"][by_x[y]["id"]]
                y = tuple((v + ((1 if code & 1 else -1) if j == code >> 1 else 0)) %
                          (counts[j] if WRAPS[j] else 1 << 62) for j, v in enumerate(y))
            check(c["L_lo"][name] == by_x[y]["util_lo"],
                  f"{name}: cell {c['id']} L_lo {c['L_lo'][name]}, target util_lo {by_x[y]['util_lo']}")
        # Stored target L / L_lo: targets in increasing cell id.
        target_ids = sorted(c["id"] for c in cells if f["codes"][c["id"]] == 0xFE)
        check(len(target_ids) == f["n_targets"], f"{name}: target count")
        for cid, (L, L_lo) in zip(target_ids, f["target_L"]):
            c = cells[cid]
            check(L == c["L"][name], f"{name}: stored L of target {cid}")
            check(L_lo == c["util_lo"], f"{name}: stored L_lo of target {cid} is not its util_lo")
    names = [f["name"] for f in store["faults"]]
    longevity = results["longevity"]
    check(longevity in ("paper", "guaranteed"), f"longevity {longevity}")
    key = "L" if longevity == "paper" else "L_lo"  # docs/semantics.md 5
    for c in cells:
        if c["status"] != "inside":
            continue
        values = [(c[key][n], i) for i, n in enumerate(names) if not math.isnan(c[key][n])]
        if not values:
            check(math.isnan(c["Lw"]) and c["worst"] == "", f"cell {c['id']}: Lw without a fault")
            continue
        lw, i = min(values)
        check(c["Lw"] == lw and c["worst"] == names[i],
              f"cell {c['id']}: Lw {c['Lw']} / {c['worst']}, expected {lw} / {names[i]}")


def better(a, b):
    """Sorted-minimum order on ascending lists: True if a ranks strictly above b."""
    for x, y in zip(a, b):
        if x != y:
            return x > y
    return len(a) < len(b)


class Label:
    __slots__ = ("values",)

    def __init__(self, values):
        self.values = values

    def __lt__(self, other):  # heapq pops the smallest: make "better" smallest
        return better(self.values, other.values)


def optimal_labels(inside, counts, perf, goal_tol):
    """Best sorted perf list of any face path from each cell to V0 (multi-source Dijkstra)."""
    top = max(perf.values())
    v0 = {x for x, p in perf.items() if p >= top - goal_tol}  # docs/semantics.md 6: ties within goal_tol
    label = {x: [perf[x]] for x in v0}
    heap = [(Label(label[x]), x) for x in sorted(v0)]
    heapq.heapify(heap)
    done = set()
    while heap:
        lab, x = heapq.heappop(heap)
        if x in done or lab.values != label[x]:
            continue
        done.add(x)
        for y, _ in neighbours(x, counts):
            if y not in inside or y in done:
                continue
            cand = list(lab.values)
            bisect.insort(cand, perf[y])
            if y not in label or better(cand, label[y]):
                label[y] = cand
                heapq.heappush(heap, (Label(cand), y))
    return v0, label


def check_paths(cells, by_x, counts, results, outdir):
    horizon, goal_tol = results["paths"]["horizon"], results["paths"]["goal_tol"]
    if results["paths"].get("perf") != "eq. 15":
        print(f"check_exports: custom perf ({results['paths'].get('perf')}): paths not rechecked")
        return
    inside = {c["x"] for c in cells if c["status"] == "inside"}
    perf = {}
    for x in inside:
        c = by_x[x]
        lw = c["Lw"]
        perf[x] = lw if (not math.isnan(lw) and lw < horizon - goal_tol) else horizon + c["util_lo"]
    v0, label = optimal_labels(inside, counts, perf, goal_tol)
    check(len(v0) == results["paths"]["v0"]["cells"], "V0 size")
    check(max(perf.values()) == results["paths"]["v0"]["max_perf"], "V0 perf")
    by_id = {c["id"]: c for c in cells}

    def read_path(name):
        with open(f"{outdir}/{name}", newline="") as f:
            return list(csv.DictReader(f))

    if not results["paths"].get("has_ft_path") and results["summary"]["ft_steps"] == 0:
        check(results["paths"].get("ft_message"), "no FT path and no message saying why")
        check_trajectory(cells, results, outdir)
        return
    lattice = results["lattice"]
    n_d = nd_per_joint(results)

    def centre_deg(x):  # (origin * n_d + (2k + 1) * 180) / n_d, k the absolute lattice index
        return [(a["origin_deg"] * n_d[j] + (2 * (a["k0"] + x[j]) + 1) * 180.0) / n_d[j]
                for j, a in enumerate(lattice)]

    for name, key in (("ft_path.csv", "ft_path"), ("ji_path.csv", "ji_path")):
        steps = results[key]
        rows = read_path(name)
        check(len(rows) == len(steps), f"{name}: {len(rows)} rows, results.json {len(steps)} steps")
        for s, js in zip(rows, steps):
            c = by_id[int(s["cell"])]
            what = f"{name} step {s['step']}"
            check(c["status"] == "inside", f"{what}: cell not inside")
            want_q = centre_deg(c["x"])
            check([num(s[f"q{j + 1}_deg"]) for j in range(len(want_q))] == want_q == js["q_deg"],
                  f"{what}: centre {js['q_deg']}, expected {want_q}")
            sample = [num(s[f"sample_q{j + 1}_deg"]) for j in range(len(want_q))]
            check(sample == js["sample_q_deg"], f"{what}: CSV sample_q {sample}, JSON {js['sample_q_deg']}")
            violates = s["violates"] == "true"
            check(s["violates"] in ("true", "false") and violates == js["violates"],
                  f"{what}: violates {s['violates']}, JSON {js['violates']}")
            check(s["in_cell"] == ("true" if js["in_cell"] else "false"),
                  f"{what}: in_cell {s['in_cell']}, JSON {js['in_cell']}")
            su, jsu = num(s["sample_util"]), js["sample_util"]
            check(su == jsu or (math.isnan(su) and jsu is None),
                  f"{what}: sample_util {s['sample_util']}, JSON {jsu}")
            sd = num(s["snap_distance_deg"])
            check(sd == js["snap_distance_deg"] if not js["in_cell"] else math.isnan(sd),
                  f"{what}: snap_distance_deg {s['snap_distance_deg']}")
            check(not violates or key == "ji_path", f"{what}: an FT step violates the task")
            if violates:  # docs/semantics.md 7 (revised): counted as L_w = 0, util = 0
                for csv_key in ("util", "util_hi", "Lw", "perf"):
                    check(num(s[csv_key]) == 0, f"{what}: violating step has {csv_key} {s[csv_key]}")
                check(s["worst_fault"] == "", f"{what}: violating step has a worst fault")
                continue
            for key_c, csv_key in (("util_lo", "util"), ("util_hi", "util_hi"), ("Lw", "Lw")):
                got = num(s[csv_key])
                check(got == c[key_c] or (math.isnan(got) and math.isnan(c[key_c])),
                      f"{what}: {csv_key} {got}, cells.csv {c[key_c]}")
            check(num(s["perf"]) == perf[c["x"]], f"{what}: perf")
            check(s["worst_fault"] == c["worst"], f"{what}: worst fault")
    ft = read_path("ft_path.csv")
    xs = [by_id[int(s["cell"])]["x"] for s in ft]
    for a, b in zip(xs, xs[1:]):
        check(steps_apart(a, b, counts) == 1, f"FT path: {a} -> {b} is not a face step")
    check(xs[-1] in v0, "FT path does not end in V0")
    got = sorted(perf[x] for x in xs)
    check(got == label[xs[0]],
          f"FT path is not optimal in the sorted-minimum order: its sorted perf {got[:6]}..., "
          f"the optimum {label[xs[0]][:6]}...")
    check_samples(cells, inside, perf, results)
    check_trajectory(cells, results, outdir)
    summary = results["summary"]
    ji = read_path("ji_path.csv")
    check(len(ft) == summary["ft_steps"] and len(ji) == summary["ji_steps"], "summary step counts")
    mean = lambda p: sum(num(s["Lw"]) for s in p) / len(p)
    check(abs(mean(ft) - summary["ft_mean_Lw"]) <= 1e-12, "summary ft_mean_Lw")
    if ji:
        check(abs(mean(ji) - summary["ji_mean_Lw"]) <= 1e-12, "summary ji_mean_Lw")
    check(summary["ji_violations"] == sum(1 for s in ji if s["violates"] == "true"),
          "summary ji_violations")
    # docs/semantics.md 6: a dip below the path's best Lw after it first reached it is reported.
    lws = [num(s["Lw"]) for s in ft]
    defined = [i for i in range(len(lws)) if not math.isnan(lws[i])]
    # The best is the path's largest Lw; its step the first within goal_tol of it.
    best = max(lws[i] for i in defined) if defined else math.nan
    best_i = min(i for i in defined if lws[i] >= best - goal_tol) if defined else len(lws)
    later = [(lws[i], i) for i in defined if i > best_i and lws[i] < best - goal_tol]
    dip = summary["ft_dip_after_best"]
    if defined:
        check(summary["ft_best_Lw"] == best and summary["ft_best_Lw_step"] == best_i + 1,
              f"summary ft_best_Lw {summary['ft_best_Lw']} at {summary['ft_best_Lw_step']}")
    if later:
        lw, i = min(later)
        check(dip == {"step": i + 1, "Lw": lw}, f"summary ft_dip_after_best {dip}, expected step {i + 1}")
    else:
        check(dip is None, f"summary ft_dip_after_best {dip}, expected none")


def check_trajectory(cells, results, outdir):
    """ft_trajectory.csv / .json (docs/trajectories.md): the same points in both; each in the
    closed box of an inside cell of the FT path; times whole nanoseconds, increasing, each
    segment between waypoints exactly max_j |dq_j| / max_speed rounded up to a nanosecond; rate
    samples at multiples of the period, on the straight segment; no joint faster than the bound;
    first point the motion's start, last the path's end."""
    t = results.get("trajectory")
    check(t is not None, "results.json has no trajectory entry")
    files = [f"{outdir}/ft_trajectory.csv", f"{outdir}/ft_trajectory.json"]
    if not t["written"]:
        check(t.get("reason"), "trajectory not written and no reason given")
        check(not any(os.path.exists(f) for f in files), "trajectory files written though "
              "results.json says they were not")
        return
    lattice = results["lattice"]
    n_d, n = nd_per_joint(results), len(lattice)
    by_id = {c["id"]: c for c in cells}
    ft_cells = {s["cell"] for s in results["ft_path"]}
    j = json.load(open(files[1]))
    with open(files[0], newline="") as f:
        rows = list(csv.DictReader(f))
    check(j["joint_names"] == [a["joint"] for a in lattice], "ft_trajectory.json joint_names")
    speed, rate = t["max_speed_deg_per_s"], t["sample_rate_hz"]
    check(j["max_speed_deg_per_s"] == speed and j["sample_rate_hz"] == rate,
          "ft_trajectory.json speed or rate differs from results.json")
    check(t["max_speed_from"] in ("spec", "default") and
          t["sample_rate_from"] in ("spec", "default", "--trajectory-rate"),
          f"trajectory settings' sources {t['max_speed_from']}, {t['sample_rate_from']}")
    pts = j["points"]
    check(len(pts) == len(rows) == t["points"],
          f"trajectory points: JSON {len(pts)}, CSV {len(rows)}, results.json {t['points']}")
    ns, q_rad = [], []
    for i, (p, r) in enumerate(zip(pts, rows)):
        what = f"ft_trajectory point {i}"
        tf = p["time_from_start"]
        check(isinstance(tf["sec"], int) and isinstance(tf["nanosec"], int) and
              0 <= tf["nanosec"] < 10 ** 9, f"{what}: time_from_start {tf}")
        ns.append(tf["sec"] * 10 ** 9 + tf["nanosec"])
        check(float(r["time_s"]) == ns[-1] / 1e9, f"{what}: CSV time_s {r['time_s']}, JSON {tf}")
        q = [float(r[f"q{k + 1}_rad"]) for k in range(n)]
        check(q == p["positions"], f"{what}: CSV positions {q}, JSON {p['positions']}")
        for k in range(n):
            check(abs(float(r[f"q{k + 1}_deg"]) - math.degrees(q[k])) <= 1e-9, f"{what}: q{k + 1}_deg")
        q_rad.append(q)
        cell = int(r["cell"])
        check(cell in ft_cells, f"{what}: cell {cell} is not on the FT path")
        c = by_id[cell]
        check(c["status"] == "inside", f"{what}: cell {cell} is not inside")
        for k, a in enumerate(lattice):
            lo = (a["origin_deg"] * n_d[k] + 2 * (a["k0"] + c["x"][k]) * 180.0) / n_d[k]
            hi = lo + 360.0 / n_d[k]
            x = math.degrees(q[k])
            if a["wraps"]:
                x -= 360.0 * round((x - (lo + hi) / 2) / 360.0)
            check(lo - 1e-9 <= x <= hi + 1e-9,
                  f"{what}: joint {k + 1} at {x} deg is outside its cell {cell} [{lo}, {hi}]")
    check(ns[0] == 0 and all(b - a >= 1000 for a, b in zip(ns, ns[1:])),
          "trajectory times do not increase by at least a microsecond")
    # The speed bound holds for the numbers as written, with no tolerance: radians over
    # nanoseconds, degrees over the CSV's seconds.
    q_deg = [[float(r[f"q{k + 1}_deg"]) for k in range(n)] for r in rows]
    t_s = [float(r["time_s"]) for r in rows]
    for i in range(1, len(ns)):
        dt = (ns[i] - ns[i - 1]) / 1e9
        for k in range(n):
            dq = abs(q_rad[i][k] - q_rad[i - 1][k])
            check(dq / dt <= math.radians(speed),
                  f"ft_trajectory point {i}: joint {k + 1} moves {dq} rad in {dt} s, over "
                  f"{speed} deg/s")
            dd = abs(q_deg[i][k] - q_deg[i - 1][k])
            check(dd <= speed * (t_s[i] - t_s[i - 1]),
                  f"ft_trajectory.csv row {i}: joint {k + 1} moves {dd} deg in "
                  f"{t_s[i] - t_s[i - 1]} s, over {speed} deg/s")
    way = [i for i, r in enumerate(rows) if r["waypoint"] != ""]
    check([int(rows[i]["waypoint"]) for i in way] == list(range(len(way))) == list(range(t["waypoints"])),
          "trajectory waypoint numbering")
    check(j["waypoint_indices"] == way, "ft_trajectory.json waypoint_indices")
    check(way[0] == 0 and way[-1] == len(rows) - 1, "trajectory does not start and end at waypoints")
    v = math.radians(speed)
    period = 1e9 / rate
    for a, b in zip(way, way[1:]):
        step = max(abs(q_rad[b][k] - q_rad[a][k]) for k in range(n))
        want = max(1000, math.ceil(step / (v * (1 - 1e-6)) * 1e9))  # docs/trajectories.md
        check(abs((ns[b] - ns[a]) - want) <= 1,
              f"trajectory waypoints {a} -> {b}: {ns[b] - ns[a]} ns, max step / speed gives {want}")
        for i in range(a + 1, b):
            check(math.floor(round(ns[i] / period) * period + 0.5) == ns[i],
                  f"ft_trajectory point {i}: {ns[i]} ns is not a multiple of 1/{rate} s")
            s = (ns[i] - ns[a]) / (ns[b] - ns[a])
            for k in range(n):
                want_q = q_rad[a][k] + (q_rad[b][k] - q_rad[a][k]) * s
                check(abs(q_rad[i][k] - want_q) <= 1e-12,
                      f"ft_trajectory point {i}: joint {k + 1} is not on the segment")
    times = set(ns)
    way_ns = [ns[i] for i in way]
    def near_waypoint(x):  # a sample within a microsecond of a waypoint is left out
        return any(abs(x - w) < 1000 for w in way_ns)
    missing = sum(1 for k in range(1, int(ns[-1] / period) + 1)
                  if math.floor(k * period + 0.5) < ns[-1] and math.floor(k * period + 0.5) not in times
                  and not near_waypoint(math.floor(k * period + 0.5)))
    check(missing == 0, f"ft_trajectory: {missing} rate samples missing")
    start = results["paths"]["start"]["motion_start_deg"]
    end = results["paths"]["end"]["q_deg"] if results["paths"].get("end") else results["ft_path"][-1]["q_deg"]
    check(all(abs(math.degrees(q_rad[0][k]) - start[k]) <= 1e-9 for k in range(n)),
          "trajectory does not start at the motion's start")
    check(all(abs(math.degrees(q_rad[-1][k]) - end[k]) <= 1e-9 or lattice[k]["wraps"] and
              abs((math.degrees(q_rad[-1][k]) - end[k] + 180) % 360 - 180) <= 1e-9 for k in range(n)),
          "trajectory does not end at the path's end")
    check(abs(t["duration_s"] - ns[-1] / 1e9) <= 1e-12 and j["duration_s"] == t["duration_s"],
          "trajectory duration")
    # The end's own figures (docs/paths.md): where the trajectory stops, beside the last L_w.
    e = results["summary"].get("ft_end")
    check(e is not None and t.get("end") == e and j.get("end") == e,
          "ft_end missing or different in summary, results.json trajectory, ft_trajectory.json")
    check(all(abs(math.degrees(q_rad[-1][k]) - e["q_deg"][k]) <= 1e-9 or lattice[k]["wraps"]
              for k in range(n)), f"ft_end.q_deg {e['q_deg']} is not the trajectory's end")
    check(e["Lw"] == results["ft_path"][-1]["Lw"], "ft_end.Lw is not the last step's")
    horizon, tol = results["paths"]["horizon"], results["paths"]["goal_tol"]
    check(e["goal_reached"] == (e["util"] >= horizon - tol) and
          abs(e["util_gap"] - (horizon - e["util"])) <= 1e-12, f"ft_end goal figures {e}")


def run_lcrun(argv):
    """--lcrun PATH SPEC [lcrun options]: run the pipeline into a temporary folder, check it."""
    lcrun, spec, options = argv[0], argv[1], argv[2:]
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [lcrun, spec, "--export-cells", "--quiet", "--threads", "2", "--out", tmp] + options
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            print(f"check_exports: {' '.join(cmd)} exited {r.returncode}:\n{r.stderr}",
                  file=sys.stderr)
            return 1
        return check_dir(tmp)


def check_dir(outdir):
    try:
        main(outdir)
    except Failure as e:
        print(f"check_exports: {outdir}: {e}", file=sys.stderr)
        return 1
    return 0


def check_samples(cells, inside, perf, results):
    """The start and every JI sample are evaluated in the inside cell of best perf (ties: lowest
    id) among those whose closed box holds them, or else in the nearest inside cell by
    joint-space distance of centres (docs/semantics.md 6-7); both motions start at the point of the
    start cell's box nearest to the given start; the JI samples lie evenly on the segment from
    there to the target, both ends included. A sample well inside an inside cell cannot violate
    the task (every point of an inside cell satisfies it)."""
    lattice = results["lattice"]
    lo = [a["lo_deg"] for a in lattice]
    w = [a["width_deg"] for a in lattice]
    centres = {x: [lo[j] + (x[j] + 0.5) * w[j] for j in range(len(x))] for x in inside}
    id_of = {c["x"]: c["id"] for c in cells}

    def holds(x, q, slack=1e-9):  # slack in cell widths, as runtime/paths/snap.cc's planes
        return all(lo[j] + x[j] * w[j] - slack * w[j] <= near(j, q[j], centres_of(x)[j])
                   <= lo[j] + (x[j] + 1) * w[j] + slack * w[j] for j in range(len(q)))

    def centres_of(x):
        return [lo[j] + (x[j] + 0.5) * w[j] for j in range(len(x))]

    def expect_cell(q, cell_id, in_cell, what):
        x = cells[cell_id]["x"]
        holding = [y for y in inside if holds(y, q)]
        if in_cell:
            check(x in inside and holds(x, q), f"{what}: cell {cell_id} does not hold {q}")
            best = min(holding, key=lambda y: (-perf[y], id_of[y]))
            check(x == best, f"{what}: cell {cell_id} holds {q}, but cell {id_of[best]} of "
                             f"perf {perf[best]} (or equal perf and lower id) does too")
            return
        check(not holding, f"{what}: {q} lies in an inside cell")
        d = lambda y: math.dist([near(j, p, c) for j, (p, c) in enumerate(zip(q, centres[y]))],
                                centres[y])
        best = min(d(y) for y in inside)
        check(abs(d(x) - best) <= 1e-9, f"{what}: cell {cell_id} is {d(x)} deg away, nearest {best}")

    start = results["paths"].get("start")
    ft = results.get("ft_path") or []
    if start and ft:
        expect_cell(start["q_deg"], ft[0]["cell"], not start["snapped"], "FT start")
        x = cells[ft[0]["cell"]]["x"]
        box_lo = [lo[j] + x[j] * w[j] for j in range(len(x))]
        want = [min(max(near(j, q, a + w[j] / 2), a), a + w[j])
                for j, (q, a) in enumerate(zip(start["q_deg"], box_lo))]
        got = start["motion_start_deg"]
        check(all(abs(p - q) <= 1e-9 for p, q in zip(got, want)),
              f"motion start {got}, expected the start cell's point nearest the start {want}")
        check(all(abs(p - q) <= 1e-9 for p, q in zip(ft[0]["sample_q_deg"], got)),
              "FT step 1 does not stand for the motion start")
    ji = results.get("ji_path") or []
    target = (results["paths"].get("ji_target") or {}).get("q_deg")
    if ji and target and start:
        n = len(ji)
        for i, step in enumerate(ji):
            f = i / (n - 1) if n > 1 else 0.0
            want = [a + (b - a) * f for a, b in zip(start["motion_start_deg"], target)]
            got = step["sample_q_deg"]
            check(all(abs(p - q) <= 1e-9 for p, q in zip(got, want)),
                  f"JI step {i + 1}: sample {got}, expected {want} on the segment")
            expect_cell(got, step["cell"], step["in_cell"], f"JI step {i + 1}")
            if step["violates"]:
                check(not any(holds(y, got, -1e-6) for y in inside),
                      f"JI step {i + 1}: violates the task inside inside cell")


# ---- time-extended runs (docs/semantics.md 9): results.json has "time" ------------------------

END, VIOLATED, NOT_INSIDE = 0xFE, 0xFD, 0xFF


def read_time_store(path, dims_expected):
    """recovery.lcrec format version 6 (docs/recovery_format.md): the version 4 header (the
    lattice), the time axis, the fault identities, then per space-time cell a status byte, a U
    code and one code per fault."""
    data, head, off = read_store_header(path, 6)
    check(head["dims"] == dims_expected, "recovery.lcrec: dims")
    n_q = head["n_cells"]
    n_t, _, horizon, n_st, n_faults = struct.unpack_from("<IIdQI", data, off)
    off += 28
    check(n_st == n_q * n_t, "recovery.lcrec: space-time cell count")
    faults = []
    for _ in range(n_faults):
        f, off = read_fault_identity(data, off)
        (f["violated"],) = struct.unpack_from("<Q", data, off)
        off += 8
        faults.append(f)
    status = data[off:off + n_st]
    off += n_st
    u_codes = data[off:off + n_st]
    off += n_st
    for f in faults:
        f["codes"] = data[off:off + n_st]
        off += n_st
    check(off == len(data) - 8, "recovery.lcrec: layout does not add up")
    head.update({"n_q": n_q, "n_t": n_t, "horizon": horizon, "status": status,
                 "U_codes": u_codes, "faults": faults})
    return head


def time_moves(x, counts, movable):
    """Successors of q-cell x one slice later, in the tie order of docs/semantics.md 9: stay
    (code 0), then joint ascending, -1 before +1 (code 1 + 2j + (dir > 0))."""
    yield x, 0
    for j in range(len(counts)):
        if j not in movable:
            continue
        for d, code in ((-1, 1 + 2 * j), (1, 2 + 2 * j)):
            y = list(x)
            y[j] += d
            if WRAPS[j]:
                y[j] %= counts[j]
            if 0 <= y[j] < counts[j] and y[j] != x[j]:
                yield tuple(y), code


def time_recursion(region, counts, n_t, movable):
    """U (or L under a fault) by backward recursion over slices, written out anew: for every
    (x, k) in `region`, the last slice reachable, the next hop (max last slice, then fewest
    cell changes of the continuation, then the move order) and the hop's code."""
    last, hop, changes = {}, {}, {}
    for k in range(n_t - 1, -1, -1):
        for (x, kk) in [key for key in region if key[1] == k]:
            best = (k, 0, None)  # (last, changes, code)
            if k + 1 < n_t:
                for y, code in time_moves(x, counts, movable):
                    if (y, k + 1) not in region:
                        continue
                    cand = (last[(y, k + 1)], changes[(y, k + 1)] + (code != 0), code)
                    if best[2] is None or cand[0] > best[0] or (cand[0] == best[0] and cand[1] < best[1]):
                        best = cand
            last[(x, k)], changes[(x, k)], hop[(x, k)] = best[0], best[1], best[2]
    return last, hop


def apply_code(x, code, counts):
    """The lattice index a hop code leads to; across the seam of a continuous joint (WRAPS)."""
    if code == 0:
        return x
    j, up = (code - 1) // 2, (code - 1) % 2 == 1
    y = list(x)
    y[j] += 1 if up else -1
    if WRAPS[j]:
        y[j] %= counts[j]
    return tuple(y)


def read_time_cells(outdir):
    with open(f"{outdir}/cells.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    col = {name: i for i, name in enumerate(header)}
    dims = sum(1 for h in header if h.startswith("x") and h[1:].isdigit())
    check(header[:4] == ["id", "k", "t_lo", "t_hi"] and header[-1] == "perf",
          f"cells.csv header {header[:6]}...")
    first = col["worst_fault"] + 1
    fault_cols = {header[i][2:]: i for i in range(first, len(header) - 1)}
    check(all(header[i].startswith("L_") for i in range(first, len(header) - 1)), "L_ columns")
    cells = []
    for r in body:
        cells.append({
            "id": int(r[0]), "k": int(r[1]), "t_lo": float(r[2]), "t_hi": float(r[3]),
            "x": tuple(int(r[col[f"x{j + 1}"]]) for j in range(dims)),
            "status": r[col["status"]], "U": num(r[col["U"]]), "Lw": num(r[col["Lw"]]),
            "worst": r[col["worst_fault"]], "perf": num(r[col["perf"]]),
            "L": {name: num(r[i]) for name, i in fault_cols.items()},
        })
    return dims, list(fault_cols), cells


def best_time_path(inside_u, counts, n_t, perf, start):
    """The FT path of docs/semantics.md 9 by its own dynamic programme: from (start, 0) to the
    last slice K the start reaches, the path whose perf values sorted ascending are largest in
    the sorted-minimum order, then fewest cell changes, then the move order at the first
    difference from the start."""
    last_u = inside_u
    K = last_u[(start, 0)]
    layers = [{start}]
    for k in range(K):
        layers.append({y for x in layers[k] for y, _ in time_moves(x, counts, range(len(counts)))
                       if (y, k + 1) in last_u and last_u[(y, k + 1)] >= K})
    best = {}  # (x, k) -> (sorted perf list, changes, first code)
    for k in range(K, -1, -1):
        for x in layers[k]:
            p = perf[(x, k)]
            if k == K:
                best[(x, k)] = ([p], 0, None)
                continue
            chosen = None
            for y, code in time_moves(x, counts, range(len(counts))):
                if (y, k + 1) not in best or y not in layers[k + 1]:
                    continue
                tail, ch, _ = best[(y, k + 1)]
                cand = sorted(tail + [p])
                ch += code != 0
                if chosen is None or better_same_length(cand, chosen[0]) or \
                        (cand == chosen[0] and ch < chosen[1]):
                    chosen = (cand, ch, code)
            best[(x, k)] = chosen
    path, x = [], start
    for k in range(K + 1):
        path.append(x)
        if k < K:
            x = apply_code(x, best[(x, k)][2], counts)
    return path, best[(start, 0)][0]


def better_same_length(a, b):
    for p, q in zip(a, b):
        if p != q:
            return p > q
    return False


def main_time(outdir, results):
    time = results["time"]
    n_t, horizon = time["n_t"], time["horizon"]
    check(time["mode"] == "time-extended", f"time mode {time['mode']}")
    check(time["tau"] == horizon / n_t, "tau")
    dims, fault_names, cells = read_time_cells(outdir)
    st = read_time_store(f"{outdir}/recovery.lcrec", dims)
    check(st["hash"] == int(results["spec"]["hash"], 16), "recovery.lcrec spec hash")
    check(st["n_t"] == n_t and st["horizon"] == horizon, "recovery.lcrec time axis")
    n_d = nd_per_joint(results)
    check(st["n_d"] == n_d, f"recovery.lcrec n_d {st['n_d']}, results.json {n_d}")
    store_bytes = os.path.getsize(f"{outdir}/recovery.lcrec")
    check(results["recovery_stage"]["store_bytes"] == store_bytes,
          f"recovery_stage.store_bytes {results['recovery_stage']['store_bytes']}, file {store_bytes}")
    counts = [a["count"] for a in st["axes"]]
    WRAPS[:] = [a["wraps"] for a in st["axes"]]  # continuous joints (docs/semantics.md 3)
    # results.json's lattice (as a time-free run's) against the store's axes.
    lattice = results["lattice"]
    check(len(lattice) == dims, "lattice dims")
    for j, (a, s) in enumerate(zip(lattice, st["axes"])):
        check(a["count"] == s["count"] and a["k0"] == s["k0"] and a["wraps"] == s["wraps"] and
              abs(a["lo_deg"] - math.degrees(s["lo"])) <= 1e-9 and
              abs(a["width_deg"] - 360.0 / n_d[j]) <= 1e-12,
              f"lattice joint {j + 1}: results.json {a}, recovery.lcrec {s}")
    n_q = math.prod(counts)
    check(n_q == st["n_q"] == results["cells"]["q_cells"], "q-cell count")
    check(len(cells) == n_q * n_t == results["cells"]["space_time_cells"], "cells.csv rows")
    # One cell width per slice (docs/semantics.md 9): one bound, or a list for a per-joint n_d.
    speed = time["speed_bound_deg_per_t"]
    want = [(360.0 / n) / time["tau"] for n in n_d]
    check(isinstance(speed, list) == isinstance(results["n_d"], list), "speed bound's shape")
    check(all(math.isclose(a, b, rel_tol=1e-12)
              for a, b in zip(speed if isinstance(speed, list) else [speed] * dims, want)) and
          (not isinstance(speed, list) or len(speed) == dims), f"speed bound {speed}")
    t_lo = lambda k: k * horizon / n_t  # slice edges k*T/n_t (docs/time.md)
    t_hi = lambda k: (k + 1) * horizon / n_t
    by_key = {}
    for i, c in enumerate(cells):
        check(c["id"] == i, f"cell ids: row {i} has id {c['id']}")
        cid = 0
        for j in range(dims):
            cid = cid * counts[j] + c["x"][j]
        check(c["id"] == c["k"] * n_q + cid, f"space-time cell {c['id']}: id is not k * N + c")
        check(c["t_lo"] == t_lo(c["k"]) and c["t_hi"] == t_hi(c["k"]),
              f"space-time cell {c['id']}: slice interval")
        check(st["status"][c["id"]] == {"outside": 0, "inside": 1, "unknown": 2, "mixed": 3}[c["status"]],
              f"space-time cell {c['id']}: status in recovery.lcrec")
        by_key[(c["x"], c["k"])] = c
    for status in ("inside", "outside", "mixed", "unknown"):
        n = sum(1 for c in cells if c["status"] == status)
        check(n == results["cells"][status], f"{status} count {n}, results.json {results['cells'][status]}")
    per_slice = [sum(1 for c in cells if c["k"] == k and c["status"] == "inside") for k in range(n_t)]
    check(per_slice == time["inside_per_slice"], f"inside per slice {per_slice}, results.json "
                                                 f"{time['inside_per_slice']}")
    inside = {key for key, c in by_key.items() if c["status"] == "inside"}
    value = lambda last: t_hi(last) if last >= 0 else 0.0
    # U: backward recursion over the slices from the statuses alone.
    u_last, u_hop = time_recursion(inside, counts, n_t, set(range(dims)))
    for key, c in by_key.items():
        code = st["U_codes"][c["id"]]
        if key not in inside:
            check(math.isnan(c["U"]) and math.isnan(c["Lw"]) and c["worst"] == "" and
                  math.isnan(c["perf"]) and code == NOT_INSIDE,
                  f"space-time cell {c['id']} ({c['status']}) has recovery figures")
            continue
        check(c["U"] == value(u_last[key]), f"space-time cell {c['id']}: U {c['U']}, "
                                            f"recomputed {value(u_last[key])}")
        want = END if u_hop[key] is None else u_hop[key]
        check(code == want, f"space-time cell {c['id']}: stored U code {code}, expected {want}")
    # Faults: frozen sets move only the other joints; a static fault's region FCT|w is the inside
    # cells where its L is not 0 (cells.csv has no other record of it; L > 0 on the region since
    # a cell reaches at least its own slice's end), and L = 0 is stored as code 0xFD.
    check([f["name"] for f in st["faults"]] == fault_names ==
          [f["name"] for f in results["faults"]], "fault lists of cells.csv, recovery.lcrec, results.json")
    fault_last = []
    for f, meta in zip(st["faults"], results["faults"]):
        name = f["name"]
        check(meta["kind"] == ("frozen" if f["kind"] == 0 else "static"), f"{name}: kind")
        if f["kind"] == 0:
            region, movable = inside, set(range(dims)) - set(f["frozen"])
        else:
            region, movable = {key for key in inside if by_key[key]["L"][name] != 0}, set(range(dims))
        violated = inside - region
        check(len(violated) == meta["violated_at_once"] == f["violated"],
              f"{name}: {len(violated)} violated at once, results.json {meta['violated_at_once']}, "
              f"file {f['violated']}")
        check(sum(1 for key in violated if key[1] == 0) == meta["violated_at_once_slice0"],
              f"{name}: violated at slice 0")
        last, hop = time_recursion(region, counts, n_t, movable)
        for key, c in by_key.items():
            code = f["codes"][c["id"]]
            if key not in inside:
                check(math.isnan(c["L"][name]) and code == NOT_INSIDE, f"{name}: cell {c['id']} not inside")
                continue
            if key in violated:
                check(c["L"][name] == 0 and code == VIOLATED, f"{name}: violated cell {c['id']}")
                last[key] = -1
                continue
            check(c["L"][name] == value(last[key]),
                  f"{name}: space-time cell {c['id']} L {c['L'][name]}, recomputed {value(last[key])}")
            want = END if hop[key] is None else hop[key]
            check(code == want, f"{name}: space-time cell {c['id']} stored code {code}, expected {want}")
        fault_last.append((last, hop))
    # L_w = min over the faults, the first attaining it; without faults U (docs/semantics.md 9).
    for key in inside:
        c = by_key[key]
        if not fault_names:
            check(c["Lw"] == c["U"] and c["worst"] == "", f"cell {c['id']}: Lw without faults")
            continue
        lw, i = min((c["L"][n], i) for i, n in enumerate(fault_names))
        check(c["Lw"] == lw and c["worst"] == fault_names[i],
              f"cell {c['id']}: Lw {c['Lw']} / {c['worst']}, expected {lw} / {fault_names[i]}")
    custom = time.get("perf") != "Lw"
    if not custom:
        for key in inside:
            c = by_key[key]
            check(c["perf"] == c["Lw"], f"cell {c['id']}: perf {c['perf']}, Lw {c['Lw']}")
    check_time_paths(outdir, results, st, by_key, inside, u_last, fault_last, fault_names, counts,
                     custom)
    print(f"check_exports: {outdir}: {len(cells)} space-time cells ({n_q} x {n_t}), "
          f"{len(fault_names)} faults, FT {len(results['paths'].get('ft', {}).get('steps', []))} "
          f"steps: all numbers agree")


def check_time_paths(outdir, results, st, by_key, inside, u_last, fault_last, fault_names, counts, custom):
    paths = results["paths"]
    if not paths:
        return
    n_t, horizon, dims = st["n_t"], st["horizon"], len(counts)
    axes = st["axes"]
    deg = 180.0 / math.pi
    n_q = st["n_q"]

    def x_of(cell):
        x = []
        for j in range(dims - 1, -1, -1):
            x.append(cell % counts[j])
            cell //= counts[j]
        return tuple(reversed(x))

    def centre_deg(x):
        return [(st["origin"] * deg * a["n_d"] + (2 * (a["k0"] + x[j]) + 1) * 180.0) / a["n_d"]
                for j, a in enumerate(axes)]

    def endpoint(w, x, k):
        _, hop = fault_last[w]
        while hop.get((x, k)) is not None:
            x, k = apply_code(x, hop[(x, k)], counts), k + 1
        return x, k

    def check_step(step, what, ji):
        k = step["k"]
        check(step["t_lo"] == k * horizon / n_t and step["t_hi"] == (k + 1) * horizon / n_t,
              f"{what}: slice interval")
        if ji and step["violates"]:  # docs/semantics.md 9: counted as L_w = 0
            check(step["U"] == step["Lw"] == step["perf"] == 0 and step["worst_fault"] is None and
                  step["endpoint"] is None, f"{what}: a violating step has figures")
            return
        x = x_of(step["cell"])
        c = by_key[(x, k)]
        check((x, k) in inside, f"{what}: space-time cell not inside")
        for a, b in (("U", "U"), ("Lw", "Lw"), ("perf", "perf")):
            check(step[a] == c[b], f"{what}: {a} {step[a]}, cells.csv {c[b]}")
        worst = c["worst"] or None
        check(step["worst_fault"] == worst, f"{what}: worst fault {step['worst_fault']}, cells.csv {worst}")
        check(all(abs(p - q) <= 1e-9 for p, q in zip(step["centre_deg"], centre_deg(x))),
              f"{what}: centre {step['centre_deg']}")
        if worst is None:
            check(step["endpoint"] is None, f"{what}: an endpoint without a fault")
        else:
            ex, ek = endpoint(fault_names.index(worst), x, k)
            want = {"cell": sum(v * math.prod(counts[j + 1:]) for j, v in enumerate(ex)), "k": ek}
            check(step["endpoint"] == want, f"{what}: endpoint {step['endpoint']}, expected {want}")

    ft = paths["ft"]
    steps = ft["steps"]
    for i, s in enumerate(steps):
        check(s["k"] == i, f"FT step {i + 1}: slice {s['k']}")
        check_step(s, f"FT step {i + 1}", False)
        if i > 0:
            check(all(abs(p - q) <= 1e-9 for p, q in zip(s["q_deg"], s["centre_deg"])),
                  f"FT step {i + 1}: q is not the cell centre")
    if steps:
        check(steps[0]["q_deg"] == ft["motion_start_deg"], "FT step 1 does not stand for the motion start")
        check(steps[0]["cell"] == ft["start_cell"], "FT start cell")
        start = x_of(ft["start_cell"])
        check(ft["last_slice"] == u_last[(start, 0)] == len(steps) - 1,
              f"FT path ends at slice {ft['last_slice']}; the start reaches {u_last[(start, 0)]}")
        if not custom:
            perf = {key: by_key[key]["perf"] for key in inside}
            want_path, want_list = best_time_path(u_last, counts, n_t, perf, start)
            got = [x_of(s["cell"]) for s in steps]
            check(sorted(perf[(x, k)] for k, x in enumerate(got)) == want_list,
                  "FT path is not optimal in the sorted-minimum order")
            check(got == want_path, f"FT path {got[:4]}..., the tie rule gives {want_path[:4]}...")
        mean = sum(s["Lw"] for s in steps) / len(steps)
        check(abs(mean - ft["mean_Lw"]) <= 1e-12, "FT mean_Lw")
    check_time_csv(outdir, "ft_path.csv", steps, False)
    check_time_trajectory(outdir, results, st, inside, counts, x_of, steps if ft["has_path"] else [])
    ji = paths["ji"]
    if not ji["has_path"]:
        return
    jsteps = ji["steps"]
    check(len(jsteps) == n_t, f"JI: {len(jsteps)} steps, {n_t} slices")
    start_q, target = ft["motion_start_deg"], ji["target_deg"]
    if ji["target_source"] == "ft_end":
        check(all(abs(p - q) <= 1e-9 for p, q in zip(target, steps[-1]["centre_deg"])),
              "JI target is not the FT path's last centre")
    lo = [a["lo"] * deg for a in axes]
    w = [a["width"] * deg for a in axes]
    violations = snapped = 0
    for i, s in enumerate(jsteps):
        what = f"JI step {i + 1}"
        check(s["k"] == i, f"{what}: slice")
        f = (i + 0.5) / n_t
        want = [a + f * (b - a) for a, b in zip(start_q, target)]
        check(all(abs(p - q) <= 1e-9 for p, q in zip(s["q_deg"], want)), f"{what}: sample {s['q_deg']}, "
                                                                        f"expected {want}")
        check(abs(s["t"] - (i + 0.5) * horizon / n_t) <= 1e-12, f"{what}: t")
        q = s["q_deg"]
        # The cell holding the sample, the top face belonging to the last cell (lattice.h).
        home = []
        for j in range(dims):
            u = (q[j] - lo[j]) / w[j]
            home.append(None if not (0 <= u <= counts[j]) else min(int(math.floor(u)), counts[j] - 1))
        home = None if None in home else tuple(home)
        # A sample strictly inside an inside space-time cell satisfies the task.
        deep = home is not None and (home, i) in inside and all(
            lo[j] + home[j] * w[j] + 1e-6 < q[j] < lo[j] + (home[j] + 1) * w[j] - 1e-6 for j in range(dims))
        check(not (deep and s["violates"]), f"{what}: violates the task inside an inside cell")
        violations += s["violates"]
        if s["in_cell"]:
            check(home is not None and x_of(s["cell"]) == home and (home, i) in inside,
                  f"{what}: in_cell but cell {s['cell']} does not hold the sample")
        else:
            check(home is None or (home, i) not in inside, f"{what}: snapped though its cell is inside")
            snapped += not s["violates"]
            if s["cell"] is not None:
                d = lambda x: math.dist([v / deg for v in q], [v / deg for v in centre_deg(x)])
                cands = [x for (x, k) in inside if k == i]
                check(abs(d(x_of(s["cell"])) - min(d(x) for x in cands)) <= 1e-9,
                      f"{what}: cell {s['cell']} is not the nearest inside cell of its slice")
        check_step(s, what, True)
    check(violations == ji["violations"], f"JI violations {violations}, results.json {ji['violations']}")
    check(snapped == ji["snapped_steps"], f"JI snapped steps {snapped}, results.json {ji['snapped_steps']}")
    mean = sum(s["Lw"] for s in jsteps) / len(jsteps)
    check(abs(mean - ji["mean_Lw"]) <= 1e-12, "JI mean_Lw")
    check_time_csv(outdir, "ji_path.csv", jsteps, True)


def check_time_trajectory(outdir, results, st, inside, counts, x_of, steps):
    """ft_trajectory.csv / .json of a time-extended run (docs/trajectories.md): every point's task
    time lies in the slice of the space-time cell it names, that cell is inside and its closed
    box holds the point, the cells are the FT path's in order, and no joint is faster than the
    model's speed bound (one cell width per slice) in seconds."""
    t = results.get("trajectory")
    files = [f"{outdir}/ft_trajectory.csv", f"{outdir}/ft_trajectory.json"]
    if not steps:
        check(t is None or not t["written"], "a trajectory without an FT path")
        return
    check(t is not None and t["written"], f"time-extended FT path but no trajectory: {t}")
    n_t, horizon = st["n_t"], st["horizon"]
    with open(files[0], newline="") as f:
        rows = list(csv.DictReader(f))
    j = json.load(open(files[1]))
    check(len(rows) == len(j["points"]) == len(j["task_t"]) == len(j["slices"]) == t["points"],
          "time trajectory point counts")
    per_t = t["horizon_s"] / horizon
    bound = t["speed_bound_deg_per_s"]
    for k, a in enumerate(st["axes"]):
        want = math.degrees(a["width"]) / (horizon / n_t * per_t)
        check(math.isclose(bound[k], want, rel_tol=1e-12), f"speed bound joint {k + 1}: {bound[k]}")
    path = {s["k"]: x_of(s["cell"]) for s in steps}
    dims = len(counts)
    prev = None
    for i, (r, p) in enumerate(zip(rows, j["points"])):
        what = f"ft_trajectory point {i}"
        ns = p["time_from_start"]["sec"] * 10 ** 9 + p["time_from_start"]["nanosec"]
        k, tt = int(r["k"]), float(r["t"])
        check(k == j["slices"][i] and tt == j["task_t"][i] and float(r["time_s"]) == ns / 1e9,
              f"{what}: CSV and JSON differ")
        check(k * horizon / n_t <= tt <= (k + 1) * horizon / n_t, f"{what}: t {tt} not in slice {k}")
        check(abs(tt * per_t - ns / 1e9) <= 1e-6, f"{what}: t {tt} is not its time {ns / 1e9} s")
        x = x_of(int(r["cell"]))
        check(path.get(k) == x, f"{what}: cell {r['cell']} at slice {k} is not the FT path's")
        check((x, k) in inside, f"{what}: space-time cell ({x}, {k}) is not inside")
        q = [float(r[f"q{d + 1}_rad"]) for d in range(dims)]
        check(q == p["positions"], f"{what}: positions")
        for d, a in enumerate(st["axes"]):
            lo = a["lo"] + x[d] * a["width"]
            v = q[d]
            if WRAPS[d]:
                v -= 2 * math.pi * round((v - lo - a["width"] / 2) / (2 * math.pi))
            check(lo - 1e-9 <= v <= lo + a["width"] + 1e-9, f"{what}: joint {d + 1} outside its cell")
        if prev is not None:
            dt = (ns - prev[0]) / 1e9
            check(ns - prev[0] >= 1000, f"{what}: less than a microsecond after the last point")
            for d in range(dims):
                speed = math.degrees(abs(q[d] - prev[1][d])) / dt
                check(speed <= bound[d] * (1 + 1e-6), f"{what}: joint {d + 1} at {speed} deg/s, "
                                                       f"bound {bound[d]}")
        prev = (ns, q)
    check(int(rows[-1]["k"]) == steps[-1]["k"], "the trajectory does not end in the last slice")


def check_time_csv(outdir, name, steps, ji):
    """The path CSV repeats results.json's steps (docs/time.md)."""
    with open(f"{outdir}/{name}", newline="") as f:
        rows = list(csv.DictReader(f))
    check(len(rows) == len(steps), f"{name}: {len(rows)} rows, results.json {len(steps)} steps")
    for r, s in zip(rows, steps):
        what = f"{name} step {r['step']}"
        check(int(r["k"]) == s["k"] and num(r["t_lo"]) == s["t_lo"] and num(r["t_hi"]) == s["t_hi"],
              f"{what}: slice")
        check((r["cell"] == "" and s["cell"] is None) or int(r["cell"]) == s["cell"], f"{what}: cell")
        for key in ("U", "Lw", "perf"):
            check(num(r[key]) == s[key], f"{what}: {key} {r[key]}, results.json {s[key]}")
        check(r["worst_fault"] == (s["worst_fault"] or ""), f"{what}: worst fault")
        end = s["endpoint"]
        check((r["endpoint_cell"], r["endpoint_k"]) ==
              (("", "") if end is None else (str(end["cell"]), str(end["k"]))), f"{what}: endpoint")
        q = [num(r[f"q{j + 1}_deg"]) for j in range(len(s["q_deg"]))]
        check(all(abs(a - b) <= 1e-9 for a, b in zip(q, s["q_deg"])), f"{what}: q")
        if ji:
            check(r["violates"] == ("true" if s["violates"] else "false") and
                  r["in_cell"] == ("true" if s["in_cell"] else "false"), f"{what}: flags")


def main(outdir):
    results = json.load(open(f"{outdir}/results.json"))
    if "time" in results:
        main_time(outdir, results)  # its trajectory: check_time_trajectory
        return
    header, dims, cells = read_cells(outdir)
    counts = [a["count"] for a in results["lattice"]]
    check(len(counts) == dims, "lattice dims")
    WRAPS[:] = [a["wraps"] for a in results["lattice"]]
    n_d = nd_per_joint(results)
    for j, a in enumerate(results["lattice"]):
        check(not a["wraps"] or a["count"] == n_d[j],
              f"joint {j + 1} wraps but holds {a['count']} cells, not n_d")
        check(a["width_deg"] == 360.0 / n_d[j], f"joint {j + 1}: width {a['width_deg']} deg, "
              f"n_d {n_d[j]}")
    check(len(cells) == math.prod(counts), "cells.csv rows")
    check([c["id"] for c in cells] == list(range(len(cells))), "cell ids")
    by_x = {c["x"]: c for c in cells}
    for status in ("inside", "outside", "mixed", "unknown"):
        n = sum(1 for c in cells if c["status"] == status)
        check(n == results["cells"][status], f"{status} count {n}, results.json {results['cells'][status]}")
    # Mixed-radix ids, joint 1 most significant.
    for c in cells[:: max(1, len(cells) // 97)]:
        cid = 0
        for j in range(dims):
            cid = cid * counts[j] + c["x"][j]
        check(cid == c["id"], f"cell {c['id']}: id does not follow its indices {c['x']}")
    hist = results["Lw_histogram"]
    lws = [c["Lw"] for c in cells if c["status"] == "inside" and not math.isnan(c["Lw"])]
    check(hist["cells"] == len(lws), "Lw histogram cell count")
    check(sum(hist["counts"]) == len(lws), "Lw histogram counts")
    store = read_store(f"{outdir}/recovery.lcrec")
    check(store["n_cells"] == len(cells), "recovery.lcrec cell count")
    check([a["wraps"] for a in store["axes"]] == WRAPS, "recovery.lcrec axis flags vs results.json")
    check(store["hash"] == int(results["spec"]["hash"], 16), "recovery.lcrec spec hash")
    check_recovery(cells, by_x, counts, store, results)
    check_paths(cells, by_x, counts, results, outdir)
    print(f"check_exports: {outdir}: {len(cells)} cells, {len(store['faults'])} faults, "
          f"FT {results['summary']['ft_steps']} steps: all numbers agree")


if __name__ == "__main__":
    if len(sys.argv) >= 4 and sys.argv[1] == "--lcrun":
        sys.exit(run_lcrun(sys.argv[2:]))
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(check_dir(sys.argv[1]))
