"""report.html in a real browser (headless Chromium through Selenium), from file://.

For each spec: runs lcrun, opens the run's report.html and checks that it loads with no console
error and no network request, that the FT animation's points are ft_trajectory.json's, that
choosing a step and a fault plays the waypoints `lcrun query --trajectory` writes for that cell
and fault (with its L and L_lo shown), and that a screenshot of the 3-D view has the arm's
pixels where the start pose projects. Exits non-zero with what failed.

  report_browser_test.py LCRUN WORKDIR SPEC[,NAME=VALUE...] ...   (one browser for them all)
"""
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import time
import zlib

from selenium import webdriver
from selenium.webdriver.chrome.service import Service


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def png_pixels(data):
    """(width, height, rows of (r, g, b)) of an 8-bit RGB or RGBA PNG (what Chromium writes)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6), (depth, colour)
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride, rows, prev = zlib.decompress(idat), width * channels, [], None
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = prev[x] if prev is not None else 0
            c = prev[x - channels] if prev is not None and x >= channels else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x:x + 3]) for x in range(0, stride, channels)])
        prev = line
    return width, height, rows


def close(a, b, tol=1e-9):
    return len(a) == len(b) and all(abs(x - y) <= tol for x, y in zip(a, b))


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(" ".join(cmd) + " exited " + str(r.returncode) + ":\n" + r.stderr)
    return r


def browser():
    opts = webdriver.ChromeOptions()
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader", "--window-size=1280,1800", "--force-device-scale-factor=1"):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver = shutil.which("chromedriver") or "/usr/bin/chromedriver"
    return webdriver.Chrome(service=Service(driver), options=opts)


def check_no_errors_no_network(d, page_url):
    errors = [e for e in d.get_log("browser") if e["level"] == "SEVERE"]
    if errors:
        fail("console errors: " + json.dumps(errors))
    for entry in d.get_log("performance"):
        m = json.loads(entry["message"])["message"]
        if m["method"] == "Network.requestWillBeSent":
            url = m["params"]["request"]["url"]
            if url != page_url and not url.startswith(("data:", "blob:")):
                fail("the page requested " + url)
    resources = d.execute_script("return performance.getEntriesByType('resource').map(e => e.name)")
    if resources:
        fail("resource entries: " + json.dumps(resources))


def check_ft_animation(d, out):
    traj = json.load(open(os.path.join(out, "ft_trajectory.json")))
    shown = d.execute_script("return lcReport.shownMotion('ft')")
    pts = traj["points"]
    if len(shown["q"]) != len(pts):
        fail("FT animation has %d points, ft_trajectory.json %d" % (len(shown["q"]), len(pts)))
    times = [p["time_from_start"]["sec"] + p["time_from_start"]["nanosec"] * 1e-9 for p in pts]
    # The arm drawn at each point's time (what the scrub bar and the animation show).
    poses = d.execute_script("return arguments[0].map(t => { lcReport.seek(t); return lcReport.shownPose('ft').q; })", times)
    for k, p in enumerate(pts):
        if not close(poses[k], p["positions"]) or not close(shown["q"][k], p["positions"]):
            fail("FT point %d: shown %s, ft_trajectory.json %s" % (k, poses[k], p["positions"]))
    if shown["waypoint_indices"] != traj["waypoint_indices"]:
        fail("FT waypoint indices differ from ft_trajectory.json's")
    return len(pts)


def check_recovery(d, lcrun, out, work):
    steps = d.execute_script("""return (lcReport.data.recovery || []).map(r => ({at_deg: r.at_deg,
        faults: r.faults.map(f => ({fault: f.fault, applicable: f.applicable, motion: f.motion ? 1 : null}))}))""")
    checked = 0
    for i in sorted({0, len(steps) // 2}):
        for w, f in enumerate(steps[i]["faults"]):
            if not f["applicable"] or f["motion"] is None:
                continue
            # Choosing the step and the fault through the page's controls, then playing it.
            got_js = d.execute_script("""
                const [i, w] = arguments, step = document.getElementById('step'), fault = document.getElementById('fault');
                step.value = String(i); step.dispatchEvent(new Event('change'));
                fault.value = String(w); fault.dispatchEvent(new Event('change'));
                if (!lcReport.startRecovery(true)) return null;
                const m = lcReport.shownMotion('ft');
                return {q: m.q, waypoint_indices: m.waypoint_indices, info: document.getElementById('recovery-info').textContent};""", i, w)
            if got_js is None:
                fail("step %d, fault %s: the recovery did not start" % (i + 1, f["fault"]))
            shown, info = got_js, got_js["info"]
            at = ",".join(repr(x) for x in steps[i]["at_deg"])
            file = os.path.join(work, "q_%d_%d.json" % (i, w))
            ans = json.loads(run([lcrun, "query", out, "--at", at, "--fault", f["fault"], "--trajectory", file]).stdout)
            q = json.load(open(file))
            want = [q["points"][k]["positions"] for k in q["waypoint_indices"]]
            got = [shown["q"][k] for k in shown["waypoint_indices"]]
            if len(want) != len(got) or not all(close(a, b) for a, b in zip(got, want)):
                fail("step %d, fault %s: waypoints %s, lcrun query gives %s" % (i + 1, f["fault"], got, want))
            if len(shown["q"]) != len(q["points"]):
                fail("step %d, fault %s: %d points, lcrun query %d" % (i + 1, f["fault"], len(shown["q"]), len(q["points"])))
            for key in ("L", "L_lo"):
                if "%s = %.3f" % (key, ans[key]) not in info:
                    fail("step %d, fault %s: '%s = %.3f' not in %r" % (i + 1, f["fault"], key, ans[key], info))
            checked += 1
    if checked == 0:
        fail("no recovery motion was checked")
    d.execute_script("lcReport.backToPaths()")
    return checked


def check_time_slices(d, out):
    """A time-extended run: at each point of ft_trajectory.json the page names the point's slice
    and the JI arm stands at the JI step the data gives for that slice."""
    traj = json.load(open(os.path.join(out, "ft_trajectory.json")))
    t = d.execute_script("const T = lcReport.data.time; return {ji: T.ji.q, k: T.ji.t}")
    times = [p["time_from_start"]["sec"] + p["time_from_start"]["nanosec"] * 1e-9 for p in traj["points"]]
    got = d.execute_script("""return arguments[0].map(t => { lcReport.seek(t);
        return {k: lcReport.slice(), ji: lcReport.shownPose('ji').q, row: document.getElementById('clock').textContent}; })""", times)
    for i, (g, k) in enumerate(zip(got, traj["slices"])):
        step = max(j for j, kj in enumerate(t["k"]) if kj <= k or j == 0)
        if g["k"] != k or ("slice %d of" % k) not in g["row"] or not close(g["ji"], t["ji"][step]):
            fail("point %d (slice %d): the page shows slice %s (%s), JI %s, want JI step %d %s"
                 % (i, k, g["k"], g["row"], g["ji"], step, t["ji"][step]))
    return len(got)


def check_screenshot(d):
    d.execute_script("if (!lcReport.data.time_extended) lcReport.backToPaths(); lcReport.seek(0)")
    canvas = d.find_element("css selector", "#view-ft canvas")
    frames = d.execute_script("return lcReport.shownPose('ft').frames")
    rect = d.execute_script("return arguments[0].getBoundingClientRect().toJSON()", canvas)
    w, h, px = png_pixels(canvas.screenshot_as_png)
    bg = (250, 250, 250)
    lit = sum(1 for row in px for p in row if max(abs(p[k] - bg[k]) for k in range(3)) > 30)
    if lit < 50:
        fail("the 3-D view is blank (%d drawn pixels)" % lit)
    # Each link's midpoint, where the start pose projects: arm pixels there (not background).
    hits, links = 0, 0
    for a, b in zip(frames, frames[1:]):
        if math.dist(a, b) < 1:
            continue
        links += 1
        x, y = d.execute_script("return lcReport.project('ft', arguments[0])", [(a[k] + b[k]) / 2 for k in range(3)])
        cx, cy = int(x - rect["left"]), int(y - rect["top"])
        near = [px[yy][xx] for yy in range(cy - 2, cy + 3) for xx in range(cx - 2, cx + 3) if 0 <= xx < w and 0 <= yy < h]
        if any(max(abs(p[k] - bg[k]) for k in range(3)) > 30 for p in near):
            hits += 1
    if links == 0 or hits < links:
        fail("arm pixels at %d of %d link midpoints of the start pose" % (hits, links))
    return lit


def check_spec(d, lcrun, spec, sets, work):
    os.makedirs(work)
    out = os.path.join(work, "out")
    run([lcrun, spec, "--out", out, "--quiet", "--threads", "2"] + sets)
    page = os.path.join(out, "report.html")
    text = open(page, encoding="utf-8").read()
    for bad in ('src="http', "src='http", 'href="http', "href='http", "url(http", "url('http", 'url("http'):
        if bad in text:
            fail("report.html holds a resource reference: " + bad)
    url = "file://" + os.path.abspath(page)
    t0 = time.time()
    d.get(url)
    t_load = time.time() - t0
    if not d.execute_script("return window.lcReport && window.lcReport.ready"):
        fail("the viewer did not start: " + json.dumps(d.get_log("browser")))
    r = None
    n = check_ft_animation(d, out)
    if d.execute_script("return lcReport.data.time_extended"):
        check_time_slices(d, out)
        r = 0
    t_ft = time.time() - t0 - t_load
    if r is None:
        r = check_recovery(d, lcrun, out, work)
    t_rec = time.time() - t0 - t_load - t_ft
    if d.execute_script("return lcReport.data.robot.has_frames"):
        lit = check_screenshot(d)
    else:
        note = d.find_element("id", "no3d")
        if not note.is_displayed() or "No 3-D view" not in note.text or d.find_element("id", "views").is_displayed():
            fail("a spec without a robot: the page does not say it has no 3-D view")
        lit = 0
    check_no_errors_no_network(d, url)
    print("ok: %s %s: %d FT points, %d recovery motions, %d drawn pixels, report %d bytes "
          "(load %.1f s, FT %.1f s, recovery %.1f s, all %.1f s)"
          % (os.path.basename(spec), " ".join(sets), n, r, lit, len(text.encode()), t_load, t_ft,
             t_rec, time.time() - t0))


def main():
    lcrun, work = sys.argv[1:3]
    shutil.rmtree(work, ignore_errors=True)
    t0 = time.time()
    d = browser()
    print("browser started in %.1f s" % (time.time() - t0))
    try:
        for k, arg in enumerate(sys.argv[3:]):
            spec, *sets = arg.split(",")
            check_spec(d, lcrun, spec, [x for s in sets for x in ("--set", s)], os.path.join(work, str(k)))
    finally:
        d.quit()


if __name__ == "__main__":
    main()
