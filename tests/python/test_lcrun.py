"""The Python module against the lcrun program: every documented call of docs/python.md, the
numbers it returns against the files and answers `lcrun` writes for the same spec, and bad
inputs raising lcrun.Error with the program's message. Run by ctest (tests/python.cmake), which
sets PYTHONPATH to the built module and LCRUN_PATH to the program."""

import csv
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import lcrun

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LCRUN = os.environ["LCRUN_PATH"]
FAULTS = os.path.join(ROOT, "specs", "planar3r_faults.lc")  # frozen, pairs, a static fault, FT + JI
TIME = os.path.join(ROOT, "specs", "planar2r_time_window.lc")  # time-extended


def lcrun_cli(*args, check=True):
    p = subprocess.run([LCRUN, *args], capture_output=True, text=True, cwd=ROOT)
    if check:
        assert p.returncode == 0, p.stderr
    return p


def without_run(results):
    """results.json without its process facts (docs/architecture.md: "run" only differs)."""
    return {k: v for k, v in results.items() if k != "run"}


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def same_value(field, text):
    """One structured-array field against the CSV text lcrun wrote for it."""
    if isinstance(field, (np.bool_, bool)):
        return text == ("true" if field else "false")
    if isinstance(field, (np.integer, int)):
        return text == ("" if field == -1 else str(int(field)))
    if isinstance(field, (np.floating, float)):
        return (text == "" and math.isnan(field)) or (text != "" and float(text) == field)
    return str(field) == text


def assert_rows_equal(array, rows):
    assert len(array) == len(rows)
    assert list(array.dtype.names) == list(rows[0].keys()) if rows else True
    for i, row in enumerate(rows):
        for name, text in row.items():
            assert same_value(array[i][name], text), (i, name, array[i][name], text)


@pytest.fixture(scope="module")
def faults_spec():
    return lcrun.compile(FAULTS, set={"n_d": 10})


@pytest.fixture(scope="module")
def faults_run(faults_spec):
    return lcrun.run(faults_spec, threads=2)


@pytest.fixture(scope="module")
def faults_out(tmp_path_factory):
    """The same spec run by the program, with cells.csv."""
    out = str(tmp_path_factory.mktemp("faults") / "out")
    lcrun_cli("run", FAULTS, "--set", "n_d=10", "--threads", "1", "--export-cells", "--quiet",
              "--out", out)
    return out


# ---- compile and eval ----------------------------------------------------------------------

def test_compile_reads_the_spec_and_its_overrides(faults_spec):
    assert faults_spec.name == "planar3r_faults"
    assert faults_spec.n_d == 10
    assert faults_spec.joints == ["shoulder", "elbow", "wrist"]
    assert "frozen(1,2)" in faults_spec.faults and "wall" in faults_spec.faults
    assert faults_spec.sets == ["n_d=10"]
    assert not faults_spec.time_extended
    assert lcrun.compile(FAULTS).n_d == 12
    assert "planar3r_faults" in repr(faults_spec)


def test_n_d_per_joint_is_a_list():
    # grid { n_d = [..] } (docs/semantics.md 3): one n_d per task joint, also through set=.
    per_joint = os.path.join(ROOT, "specs", "planar3r_per_joint.lc")
    assert lcrun.compile(per_joint).n_d == [8, 12, 6]
    assert lcrun.compile(per_joint, set={"n_d": [4, 6, 6]}).n_d == [4, 6, 6]
    with pytest.raises(lcrun.Error, match="vector of 3, but --set gives a vector of 2"):
        lcrun.compile(per_joint, set={"n_d": [4, 6]})


def test_set_values_are_written_as_the_language_reads_them():
    assert lcrun.compile(FAULTS, set={"n_d": 8.0}).n_d == 8
    assert lcrun.compile(FAULTS, set={"n_d": "6"}).n_d == 6
    with pytest.raises(TypeError, match="is a bool"):
        lcrun.compile(FAULTS, set={"n_d": True})
    with pytest.raises(TypeError, match="dict value"):
        lcrun.compile(FAULTS, set={"n_d": {}})


def test_eval_equals_lcrun_eval(faults_spec):
    q = [170, -170, 170]
    cli = json.loads(lcrun_cli("eval", FAULTS, "--set", "n_d=10", "--at", "170,-170,170").stdout)
    assert faults_spec.eval(q) == cli
    assert faults_spec.eval(np.array(q, dtype=float)) == cli


def test_eval_takes_a_time_for_time_extended_specs(faults_spec):
    window = f"{ROOT}/specs/planar2r_time_window.lc"
    spec = lcrun.compile(window)
    cli = json.loads(lcrun_cli("eval", window, "--at", "60,0", "--t", "0.4").stdout)
    assert spec.eval([60, 0], t=0.4) == cli
    assert spec.eval([60, 0])["t_from"] == "default (t = 0)"
    for bad in (math.nan, -0.1, 2.0):
        with pytest.raises(lcrun.Error, match="eval: t = "):
            spec.eval([60, 0], t=bad)
    with pytest.raises(lcrun.Error, match="the spec is time-free"):
        faults_spec.eval([170, -170, 170], t=0.5)


def test_eval_refuses_angles_that_are_not_finite(faults_spec):
    # As `lcrun eval --at` refuses them (docs/python.md): no NaN positions, no util None.
    for bad in (math.nan, math.inf, -math.inf):
        with pytest.raises(lcrun.Error, match=r"eval: q_deg\[1\] = .* is not a finite number"):
            faults_spec.eval([170, bad, 170])
    with pytest.raises(lcrun.Error, match="is not a finite number"):
        faults_spec.eval(np.array([np.nan, 0.0, 0.0]))


def test_set_accepts_numpy_arrays_and_scalars_wherever_lists_and_numbers_go():
    with_list = lcrun.compile(FAULTS, set={"goal": [1200, 600, 0], "n_d": 8})
    with_numpy = lcrun.compile(FAULTS, set={"goal": np.array([1200.0, 600.0, 0.0]),
                                            "n_d": np.int64(8)})
    assert with_numpy.sets == ["goal=[1200.0, 600.0, 0.0]", "n_d=8"]
    assert with_numpy.n_d == with_list.n_d == 8
    q = [170, -170, 170]
    assert with_numpy.eval(q) == with_list.eval(q)


def test_eval_with_the_wrong_number_of_angles_raises(faults_spec):
    with pytest.raises(lcrun.Error, match=r"eval: q_deg gives 2 values, but the spec has 3 task "
                                          r"joints \(shoulder, elbow, wrist\)"):
        faults_spec.eval([1, 2])


def test_a_spec_error_raises_the_located_diagnostic(tmp_path):
    bad = tmp_path / "bad.lc"
    bad.write_text("joints 1..2\ntask { norm(q) >= undefined_name }\n")
    cli = lcrun_cli("check", str(bad), check=False)
    assert cli.returncode == 1
    with pytest.raises(lcrun.Error) as e:
        lcrun.compile(str(bad))
    assert str(e.value) == cli.stderr.rstrip("\n")
    assert f"{bad}:2:" in str(e.value) and "error:" in str(e.value)


def test_a_bad_override_raises_the_located_diagnostic():
    with pytest.raises(lcrun.Error, match="n_dd"):
        lcrun.compile(FAULTS, set={"n_dd": 4})
    with pytest.raises(lcrun.Error, match="--set:1:"):
        lcrun.compile(FAULTS, set={"n_d": "[1,"})


def test_robot_root_confines_the_robot_path_as_the_cli_does(tmp_path):
    root = tmp_path / "root"
    root.mkdir()
    (root / "arm.yaml").symlink_to(os.path.join(ROOT, "specs", "robots", "puma560.yaml"))
    spec = root / "s.lc"
    spec.write_text('robot arm = "arm.yaml"\njoints 1..1\ntask { q[1] >= 0deg }\n')
    cli = lcrun_cli("check", str(spec), "--robot-root", str(root), check=False)
    assert cli.returncode == 1
    with pytest.raises(lcrun.Error) as e:
        lcrun.compile(str(spec), robot_root=str(root))
    assert str(e.value) == cli.stderr.rstrip("\n")
    assert f"{spec}:1:13: error: robot model 'arm.yaml' may not be read: it is outside" in str(
        e.value)
    assert lcrun.compile(str(spec)).path == str(spec)  # without robot_root: read
    assert lcrun.compile(str(spec), robot_root=os.path.join(ROOT, "specs")).path == str(spec)
    with pytest.raises(ValueError, match="robot_root must name a folder"):
        lcrun.compile(str(spec), robot_root="")


def test_a_missing_spec_raises():
    with pytest.raises(lcrun.Error, match="no_such_spec.lc"):
        lcrun.compile("no_such_spec.lc")


# ---- run: the same numbers as the program --------------------------------------------------

def test_cells_equal_the_programs_cells_csv(faults_run, faults_out):
    cells = faults_run.cells
    rows = read_csv(os.path.join(faults_out, "cells.csv"))
    assert len(cells) == 1000
    assert_rows_equal(cells, rows)
    assert set(np.unique(cells.status)) <= {"inside", "outside", "mixed", "unknown"}
    assert cells.dtype["Lw"] == np.float64 and cells.dtype["x1"] == np.int64
    assert "L_frozen(1,2)" in cells.dtype.names and "L_lo_wall" in cells.dtype.names


def test_paths_equal_the_programs_path_csvs(faults_run, faults_out):
    assert len(faults_run.ft_path) > 0 and len(faults_run.ji_path) > 0
    assert_rows_equal(faults_run.ft_path, read_csv(os.path.join(faults_out, "ft_path.csv")))
    assert_rows_equal(faults_run.ji_path, read_csv(os.path.join(faults_out, "ji_path.csv")))
    assert faults_run.ft_path.violates.dtype == np.bool_


def test_results_equal_the_programs_results_json(faults_run, faults_out):
    with open(os.path.join(faults_out, "results.json")) as f:
        written = json.load(f)
    assert without_run(faults_run.results) == without_run(written)
    assert faults_run.results["run"]["threads"] == 2
    assert faults_run.spec.name == "planar3r_faults" and faults_run.folder is None


def test_results_do_not_depend_on_the_thread_count(faults_spec, faults_run):
    one = lcrun.run(faults_spec, threads=1)
    assert without_run(one.results) == without_run(faults_run.results)
    for name in faults_run.cells.dtype.names:
        np.testing.assert_array_equal(one.cells[name], faults_run.cells[name])


def test_a_spec_without_a_path_block_has_no_paths():
    r = lcrun.run(lcrun.compile(os.path.join(ROOT, "specs", "planar2r_reach.lc"),
                                set={"n_d": 12}), threads=1)
    assert r.ft_path is None and r.ji_path is None
    assert int((r.cells.status == "inside").sum()) == 72  # the spec's comment counts them


def test_the_time_limit_stops_the_run(faults_spec):
    with pytest.raises(lcrun.Error, match="time limit reached during"):
        lcrun.run(faults_spec, time_limit=1e-9)


def test_bad_run_options_raise(faults_spec):
    with pytest.raises(ValueError, match="threads"):
        lcrun.run(faults_spec, threads=-1)
    for limit in (-1, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="time_limit"):
            lcrun.run(faults_spec, time_limit=limit)
    with pytest.raises(lcrun.Error, match="max-memory"):
        lcrun.run(faults_spec, max_memory="lots")
    with pytest.raises(lcrun.Error, match="memory budget"):
        lcrun.run(faults_spec, max_memory="1K")


# ---- query and load ------------------------------------------------------------------------

QUERIES = [([170, -170, 170], "frozen(2)"), ([170, -170, 170], "frozen(3, 1)"),
           ([10, 20, 30], "wall"), ([-100, 45, 90], "frozen(1,2)")]


def cli_query(out, at, fault, *extra):
    p = lcrun_cli("query", out, "--at", ",".join(map(str, at)), "--fault", fault, *extra,
                  check=False)
    return p


@pytest.mark.parametrize("at,fault", QUERIES)
def test_query_equals_lcrun_query(faults_run, faults_out, at, fault):
    p = cli_query(faults_out, at, fault)
    assert p.returncode == 0, p.stderr
    assert faults_run.query(at, fault=fault) == json.loads(p.stdout)


def cell_centre(results, row):
    """The centre (degrees) of a cells row, from results.json "lattice"."""
    return [a["lo_deg"] + (row[f"x{j + 1}"] + 0.5) * a["width_deg"]
            for j, a in enumerate(results["lattice"])]


def test_query_at_a_cell_that_is_not_inside_raises_the_programs_message(faults_run, faults_out):
    outside = faults_run.cells[faults_run.cells.status != "inside"]
    assert len(outside) > 0
    at = cell_centre(faults_run.results, outside[0])
    p = cli_query(faults_out, at, "frozen(1)")
    assert p.returncode == 1 and "is not applicable at cell" in p.stderr
    with pytest.raises(lcrun.Error) as e:
        faults_run.query(at, fault="frozen(1)")
    assert p.stderr == "lcrun: error: " + str(e.value) + "\n"


def test_query_bad_inputs_raise_with_the_programs_message(faults_run, faults_out):
    p = cli_query(faults_out, [1, 2, 3], "frozen(7)")
    with pytest.raises(lcrun.Error) as e:
        faults_run.query([1, 2, 3], fault="frozen(7)")
    assert p.stderr == "lcrun: error: " + str(e.value) + "\n"
    assert "did you mean" in str(e.value)
    with pytest.raises(lcrun.Error, match="lies in no cell"):
        faults_run.query([1, 2, 400], fault="frozen(1)")
    with pytest.raises(lcrun.Error, match="q_deg gives 2 values; the run has 3 task joints"):
        faults_run.query([1, 2], fault="frozen(1)")
    with pytest.raises(lcrun.Error, match="time-free"):
        faults_run.query([1, 2, 3], fault="frozen(1)", t=0.5)
    with pytest.raises(TypeError):
        faults_run.query([1, 2, 3])  # fault is required


def test_load_reads_the_programs_folder(faults_run, faults_out):
    loaded = lcrun.load(faults_out)
    assert loaded.folder == faults_out and loaded.spec is None
    with open(os.path.join(faults_out, "results.json")) as f:
        assert loaded.results == json.load(f)
    for name in faults_run.cells.dtype.names:
        np.testing.assert_array_equal(loaded.cells[name], faults_run.cells[name])
    for name in faults_run.ft_path.dtype.names:
        np.testing.assert_array_equal(loaded.ft_path[name], faults_run.ft_path[name])
    for at, fault in QUERIES[:2]:
        assert loaded.query(at, fault=fault) == faults_run.query(at, fault=fault)


def test_load_bad_folders_raise(tmp_path, faults_out):
    with pytest.raises(lcrun.Error, match="is not a folder"):
        lcrun.load(str(tmp_path / "nothing"))
    with pytest.raises(lcrun.Error, match="results.json"):
        lcrun.load(str(tmp_path))
    # A run without --export-cells: no cells.csv, and the message says how to get one.
    out = str(tmp_path / "plain")
    lcrun_cli("run", FAULTS, "--set", "n_d=6", "--quiet", "--out", out)
    plain = lcrun.load(out)
    with pytest.raises(lcrun.Error, match="--export-cells"):
        plain.cells
    # Files of two runs in one folder are refused (the manifest), as lcrun query does.
    other = str(tmp_path / "other")
    lcrun_cli("run", FAULTS, "--set", "n_d=8", "--quiet", "--out", other)
    with open(os.path.join(other, "recovery.lcrec"), "rb") as f:
        data = f.read()
    with open(os.path.join(out, "recovery.lcrec"), "wb") as f:
        f.write(data)
    with pytest.raises(lcrun.Error, match="load: "):
        lcrun.load(out)
    # A manifest whose entry is not lcrun's: lcrun.Error naming the file, not a RuntimeError.
    with open(os.path.join(other, "manifest.json")) as f:
        manifest = json.load(f)
    manifest["files"]["results.json"] = "forged"
    with open(os.path.join(other, "manifest.json"), "w") as f:
        json.dump(manifest, f)
    with pytest.raises(lcrun.Error, match="is not a manifest lcrun wrote"):
        lcrun.load(other)


# ---- a time-extended spec ------------------------------------------------------------------

@pytest.fixture(scope="module")
def time_out(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("time") / "out")
    lcrun_cli("run", TIME, "--export-cells", "--quiet", "--out", out)
    return out


def test_a_time_extended_run_equals_the_program(time_out):
    r = lcrun.run(lcrun.compile(TIME), threads=2)
    assert r.time_extended
    with open(os.path.join(time_out, "results.json")) as f:
        assert without_run(r.results) == without_run(json.load(f))
    assert_rows_equal(r.cells, read_csv(os.path.join(time_out, "cells.csv")))
    assert_rows_equal(r.ft_path, read_csv(os.path.join(time_out, "ft_path.csv")))
    ft0 = r.ft_path[0]  # the path's first space-time cell: inside
    at = [float(ft0["q1_deg"]), float(ft0["q2_deg"])]
    t = float(ft0["t_lo"])
    p = lcrun_cli("query", time_out, "--at", f"{at[0]},{at[1]}", "--t", repr(t), "--fault",
                  "frozen(1)")
    assert r.query(at, fault="frozen(1)", t=t) == json.loads(p.stdout)
    assert lcrun.load(time_out).query(at, fault="frozen(1)", t=t) == json.loads(p.stdout)
    for name in r.cells.dtype.names:
        np.testing.assert_array_equal(lcrun.load(time_out).cells[name], r.cells[name])
    with pytest.raises(lcrun.Error, match="time-extended: give the time"):
        r.query(at, fault="frozen(1)")
    with pytest.raises(lcrun.Error, match="is after the horizon"):
        r.query(at, fault="frozen(1)", t=1e6)


# ---- the GIL and Ctrl-C --------------------------------------------------------------------

def test_run_releases_the_gil():
    s = lcrun.compile(FAULTS, set={"n_d": 16})
    ticks, stop = [], threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    th = threading.Thread(target=tick)
    th.start()
    time.sleep(0.02)
    t0 = time.monotonic()
    lcrun.run(s, threads=1)
    t1 = time.monotonic()
    stop.set()
    th.join()
    assert t1 - t0 > 0.1, "the run is too short to tell"
    assert len([t for t in ticks if t0 < t < t1]) >= 10  # another thread ran Python meanwhile


def test_ctrl_c_stops_a_run():
    script = ("import sys, lcrun\n"
              "s = lcrun.compile(sys.argv[1], set={'n_d': 48})\n"
              "print('ready', flush=True)\n"
              "lcrun.run(s, threads=1)\n"
              "print('finished', flush=True)\n")
    p = subprocess.Popen([sys.executable, "-c", script, FAULTS], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(0.5)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert "finished" not in out, "the run ended before Ctrl-C: make it longer"
    assert p.returncode != 0 and "KeyboardInterrupt" in err, err
    assert time.monotonic() - t0 < 10
