#!/usr/bin/env python3
"""Golden-file tests for lcrun's diagnostics.

Each case is tests/diag/<kind>/<name>.lc, one folder per kind of mistake (syntax, sema, robot;
robot/models/ holds the robot files the robot cases read). The runner runs, from the
repository root,

    lcrun check tests/diag/<kind>/<name>.lc [ARGS]

and compares its stderr byte for byte with <name>.stderr beside it and its exit status with
the case's expected status. Directives are comment lines anywhere in the .lc file:

    # expect-exit: 1          expected exit status (default 1: a malformed spec)
    # args: --set n_d=0       extra arguments after the spec path (shell-like quoting)

Colour is off (NO_COLOR=1, TERM=dumb, stderr is a pipe). A case that crashes, hangs (more than
--timeout seconds) or has no .stderr file fails with a message saying so.

--update rewrites the .stderr files from lcrun's actual output (scripts/update_diag_goldens.sh
is the deliberate way to do it) and prints a diff for every golden that changed.
"""

import argparse
import difflib
import os
import re
import shlex
import signal
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXIT_RE = re.compile(r"^\s*#\s*expect-exit:\s*(\d+)\s*$")
ARGS_RE = re.compile(r"^\s*#\s*args:\s*(.*?)\s*$")


def directives(case: Path):
    """(expected exit status, extra arguments) from the case's comment lines."""
    expect_exit, args = 1, []
    for line in case.read_text(encoding="utf-8", errors="replace").splitlines():
        m = EXIT_RE.match(line)
        if m:
            expect_exit = int(m.group(1))
        m = ARGS_RE.match(line)
        if m:
            args += shlex.split(m.group(1))
    return expect_exit, args


def run_case(lcrun: str, case: Path, timeout: float):
    """Runs one case; returns (exit status or None on timeout, stderr bytes, note)."""
    rel = case.resolve().relative_to(ROOT).as_posix()
    _, args = directives(case)
    env = dict(os.environ, NO_COLOR="1", TERM="dumb")
    # Its own process group, so a hang is killed with everything it started.
    proc = subprocess.Popen([lcrun, "check", rel, *args], cwd=ROOT, env=env,
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, start_new_session=True)
    try:
        _, stderr = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        return None, b"", f"timed out after {timeout:g} s (a hang)"
    note = ""
    if proc.returncode < 0:
        note = f"killed by signal {-proc.returncode} (a crash)"
    return proc.returncode, stderr, note


def show_diff(expected: bytes, actual: bytes, name: str,
              labels=("(expected)", "(actual stderr)")) -> str:
    exp = expected.decode("utf-8", errors="replace").splitlines(keepends=True)
    act = actual.decode("utf-8", errors="replace").splitlines(keepends=True)
    diff = "".join(difflib.unified_diff(exp, act, f"{name}.stderr {labels[0]}",
                                        f"{name}.stderr {labels[1]}"))
    if not diff and expected != actual:
        diff = "(the outputs differ only in their final newline)\n"
    return diff


def check(lcrun: str, case: Path, timeout: float) -> bool:
    name = case.stem
    expect_exit, _ = directives(case)
    golden = case.with_suffix(".stderr")
    status, stderr, note = run_case(lcrun, case, timeout)
    ok = True
    if note:
        print(f"FAIL {name}: {note}")
        ok = False
    elif status != expect_exit:
        print(f"FAIL {name}: exit status {status}, expected {expect_exit}")
        ok = False
    if not golden.exists():
        print(f"FAIL {name}: no golden file {golden.relative_to(ROOT)} "
              "(scripts/update_diag_goldens.sh writes it; review it before committing)")
        sys.stdout.write(stderr.decode("utf-8", errors="replace"))
        return False
    expected = golden.read_bytes()
    if stderr != expected:
        print(f"FAIL {name}: stderr differs from {golden.relative_to(ROOT)}")
        sys.stdout.write(show_diff(expected, stderr, name))
        ok = False
    if ok:
        print(f"ok   {name}")
    return ok


def update(lcrun: str, case: Path, timeout: float) -> str:
    """Rewrites the golden; returns 'new', 'changed', 'same' or 'error'."""
    name = case.stem
    expect_exit, _ = directives(case)
    golden = case.with_suffix(".stderr")
    status, stderr, note = run_case(lcrun, case, timeout)
    if note or status != expect_exit:
        print(f"ERROR {name}: {note or f'exit status {status}, expected {expect_exit}'}; "
              "golden not written")
        return "error"
    old = golden.read_bytes() if golden.exists() else None
    if old == stderr:
        return "same"
    golden.write_bytes(stderr)
    if old is None:
        print(f"new     {name}")
        sys.stdout.write(stderr.decode("utf-8", errors="replace"))
        return "new"
    print(f"changed {name}")
    sys.stdout.write(show_diff(old, stderr, name, ("(old)", "(new)")))
    return "changed"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lcrun", required=True, help="path to the lcrun executable")
    parser.add_argument("--update", action="store_true",
                        help="rewrite the .stderr goldens from lcrun's output")
    parser.add_argument("--timeout", type=float, default=30.0, help="seconds per case")
    parser.add_argument("cases", nargs="+", type=Path, help="tests/diag/<kind>/<name>.lc files")
    opts = parser.parse_args()
    lcrun = str(Path(opts.lcrun).resolve())
    if not os.access(lcrun, os.X_OK):
        print(f"error: no lcrun executable at '{lcrun}' (build the lcrun target)",
              file=sys.stderr)
        return 2
    cases = [c if c.is_absolute() else (Path.cwd() / c) for c in opts.cases]
    for c in cases:
        if c.suffix != ".lc" or not c.is_file():
            print(f"error: '{c}' is not an .lc case", file=sys.stderr)
            return 2
    if opts.update:
        counts = {"new": 0, "changed": 0, "same": 0, "error": 0}
        for c in cases:
            counts[update(lcrun, c, opts.timeout)] += 1
        print(f"{len(cases)} cases: {counts['new']} new, {counts['changed']} changed, "
              f"{counts['same']} unchanged, {counts['error']} errors")
        return 1 if counts["error"] else 0
    failed = sum(not check(lcrun, c, opts.timeout) for c in cases)
    if len(cases) > 1:
        print(f"{len(cases) - failed} of {len(cases)} cases passed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
