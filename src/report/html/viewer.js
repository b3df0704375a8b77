// report.html's viewer: reads the page's data (src/report/report_data.h) and draws the arm
// (frame origins computed by lcrun: no kinematics here), the heat map, fig4 and the tables.
// It loads nothing. window.lcReport is what the browser test (tests/browser/) inspects.
(function () {
  'use strict';
  const D = JSON.parse(document.getElementById('lc-data').textContent);
  const $ = (id) => document.getElementById(id);
  const num = (x, d) => (x === null || x === undefined || !isFinite(x) ? 'n/a' : Number(x).toFixed(d === undefined ? 3 : d));
  const el = (tag, attrs, text) => {
    const e = document.createElement(tag);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  };
  const faultNames = (D.faults || []).map((f) => f.name);
  const S = { t: 0, playing: false, speed: 1, last: null, step: 0, fault: 0, mode: 'paths' };

  // ---- motions: the pose shown at time t (between two points, origins interpolated linearly;
  // the points are the trajectory's rate samples, so that is a fraction of a degree)
  function duration(m) { return m && m.t.length ? m.t[m.t.length - 1] : 0; }
  function poseAt(m, t) {
    if (!m || !m.t.length) return null;
    const n = m.t.length;
    // A time-extended run's steps (t: their slice): each shown until the next, not blended.
    if (m.discrete) {
      let i = 0;
      while (i + 1 < n && m.t[i + 1] <= t) ++i;
      return { i: i, q: m.q[i], frames: m.frames ? m.frames[i] : null };
    }
    if (t <= m.t[0]) return { i: 0, q: m.q[0], frames: m.frames ? m.frames[0] : null };
    if (t >= m.t[n - 1]) return { i: n - 1, q: m.q[n - 1], frames: m.frames ? m.frames[n - 1] : null };
    let lo = 0, hi = n - 1;
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (m.t[mid] <= t) lo = mid; else hi = mid; }
    const dt = m.t[hi] - m.t[lo], f = dt > 0 ? (t - m.t[lo]) / dt : 0;
    if (f === 0) return { i: lo, q: m.q[lo], frames: m.frames ? m.frames[lo] : null };
    const mix = (a, b) => a.map((x, k) => x + f * (b[k] - x));
    let frames = null;
    if (m.frames && m.frames[lo] && m.frames[hi]) frames = m.frames[lo].map((p, k) => mix(p, m.frames[hi][k]));
    return { i: lo + f, q: mix(m.q[lo], m.q[hi]), frames: frames };
  }
  function recovery() {
    const r = D.recovery && D.recovery[S.step];
    return r ? r.faults[S.fault] : null;
  }
  // A time-extended run: the FT arm plays its slice-timed trajectory (S.t in seconds) when the
  // run wrote one, else S.t is the slice index; the JI arm (no trajectory) stands at the JI step
  // of the current slice.
  const T = D.time, timed = !!(T && D.ft.motion && D.ft.motion.slices);
  if (T) for (const m of [T.ft, T.ji]) if (m) m.discrete = true;
  function ftMotion() { return T ? (timed ? D.ft.motion : T.ft) : S.mode === 'recovery' && recovery() ? recovery().motion : D.ft.motion; }
  function sliceNow() {
    if (!T) return 0;
    if (!timed) return Math.min(T.n_t - 1, Math.floor(S.t));
    const m = D.ft.motion, p = poseAt(m, S.t);
    return m.slices[Math.min(m.slices.length - 1, Math.floor(p.i))];
  }
  const jiMotion = () => (T ? T.ji : D.ji.motion);
  const jiTime = () => (T ? sliceNow() : S.t);
  function total() {
    if (T) return timed ? duration(D.ft.motion) : T.n_t - 1;
    return Math.max(duration(ftMotion()), S.mode === 'recovery' ? 0 : duration(D.ji.motion));
  }

  // ---- the 3-D views
  const views = [];
  const has3d = typeof THREE !== 'undefined' && D.robot.has_frames && (!D.time_extended || !!D.time);
  const allPoints = [];
  function collect(m) { if (m && m.frames) for (const f of m.frames) if (f) for (const p of f) allPoints.push(p); }
  // One WebGL context draws both views, each then copied to its own canvas: a software WebGL
  // (a machine without a GPU) compiles the shaders once, not once per view.
  let shared = null;
  function makeView(div, motion) {
    const w = div.clientWidth || 460, h = div.clientHeight || 380;
    if (!shared) {
      shared = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
      shared.setSize(w, h);
      shared.setClearColor(0xfafafa);
    }
    const renderer = shared, canvas = el('canvas', { width: w, height: h });
    div.appendChild(canvas);
    const scene = new THREE.Scene();
    scene.add(new THREE.AmbientLight(0xffffff, 0.6));
    const sun = new THREE.DirectionalLight(0xffffff, 0.6);
    sun.position.set(1, 2, 3);
    scene.add(sun);
    const camera = new THREE.PerspectiveCamera(40, w / h, 1, 1e6);
    camera.up.set(0, 0, 1);
    const v = { div, renderer, canvas, ctx: canvas.getContext('2d'), scene, camera, motion, links: [], joints: [], trace: null, traced: null };
    const size = sceneSize();
    // The base frame: x, y, z in red, green, blue (one line material: software WebGL compiles
    // each kind of material once per view, and that is most of the page's start-up).
    [[0xd62728, 0], [0x2ca02c, 1], [0x1f5fbf, 2]].forEach(([c, k]) => {
      const end = [0, 0, 0];
      end[k] = size.r * 0.25;
      scene.add(line([[0, 0, 0], end], c));
    });
    if (D.robot.goal_mm) {
      const g = new THREE.Mesh(new THREE.OctahedronGeometry(size.r * 0.03), new THREE.MeshLambertMaterial({ color: 0x2e8b57 }));
      g.position.set(D.robot.goal_mm[0], D.robot.goal_mm[1], D.robot.goal_mm[2]);
      scene.add(g);
    }
    v.traceMaterial = new THREE.LineBasicMaterial({ color: 0x1f5fbf });
    v.radius = size.r * 0.018;
    views.push(v);
    return v;
  }
  function sceneSize() {
    let lo = [1e300, 1e300, 1e300], hi = [-1e300, -1e300, -1e300];
    for (const p of allPoints) for (let k = 0; k < 3; ++k) { lo[k] = Math.min(lo[k], p[k]); hi[k] = Math.max(hi[k], p[k]); }
    if (!allPoints.length) { lo = [-1, -1, -1]; hi = [1, 1, 1]; }
    const c = lo.map((x, k) => (x + hi[k]) / 2);
    const r = Math.max(1, Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2);
    return { c, r };
  }
  const cam = { az: -0.9, el: 0.45, zoom: 1 };
  function placeCamera(v) {
    const s = sceneSize(), d = (s.r / Math.sin((v.camera.fov * Math.PI) / 360)) * 1.05 * cam.zoom;
    v.camera.position.set(s.c[0] + d * Math.cos(cam.el) * Math.cos(cam.az), s.c[1] + d * Math.cos(cam.el) * Math.sin(cam.az), s.c[2] + d * Math.sin(cam.el));
    v.camera.lookAt(s.c[0], s.c[1], s.c[2]);
    v.camera.near = d / 100; v.camera.far = d * 100; v.camera.updateProjectionMatrix();
  }
  function material(color) { return new THREE.MeshLambertMaterial({ color }); }
  // A capsule: a cylinder from a to b (rounded by the joints' spheres).
  function setLink(mesh, a, b) {
    const va = new THREE.Vector3(a[0], a[1], a[2]), vb = new THREE.Vector3(b[0], b[1], b[2]);
    const len = va.distanceTo(vb);
    mesh.visible = len > 1e-9;
    if (!mesh.visible) return;
    mesh.position.copy(va).add(vb).multiplyScalar(0.5);
    mesh.scale.set(1, len, 1);
    mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), vb.sub(va).normalize());
  }
  function drawArm(v, frames, frozen) {
    if (!frames) return;
    while (v.joints.length < frames.length) {
      const s = new THREE.Mesh(new THREE.SphereGeometry(v.radius * 1.35, 16, 12), material(0x333333));
      v.scene.add(s); v.joints.push(s);
    }
    while (v.links.length < frames.length - 1) {
      const c = new THREE.Mesh(new THREE.CylinderGeometry(v.radius, v.radius, 1, 16), material(0x888888));
      v.scene.add(c); v.links.push(c);
    }
    frames.forEach((p, k) => {
      v.joints[k].position.set(p[0], p[1], p[2]);
      // frame k-1's origin is on joint k's axis (DH): joint j is the sphere at origin j-1
      v.joints[k].material.color.setHex(frozen.includes(k + 1) ? 0xd62728 : k === frames.length - 1 ? 0x1f5fbf : 0x333333);
      if (k > 0) setLink(v.links[k - 1], frames[k - 1], p);
    });
  }
  function line(points, color) {
    const pts = points.map((p) => (p.isVector3 ? p : new THREE.Vector3(p[0], p[1], p[2])));
    return new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({ color }));
  }
  function setTrace(v, m) {
    if (v.trace) v.scene.remove(v.trace);
    if (v.traced) v.scene.remove(v.traced);
    v.trace = v.traced = null;
    if (!m || !m.frames) return;
    const pts = m.frames.filter((f) => f).map((f) => { const p = f[f.length - 1]; return new THREE.Vector3(p[0], p[1], p[2]); });
    v.tracePts = pts;
    v.trace = line(pts, 0xbbbbbb);
    v.scene.add(v.trace);
  }
  function setTraced(v, i) {
    if (v.traced) v.scene.remove(v.traced);
    const pts = (v.tracePts || []).slice(0, Math.floor(i) + 1);
    if (pts.length < 2) { v.traced = null; return; }
    v.traced = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), v.traceMaterial);
    v.scene.add(v.traced);
  }

  // ---- the animation
  function frozenJoints() {
    if (S.mode !== 'recovery') return [];
    const f = D.faults[S.fault];
    return f && f.joints ? f.joints : [];
  }
  function render() {
    const motions = [ftMotion(), S.mode === 'recovery' ? null : jiMotion()];
    views.forEach((v, k) => {
      const pose = poseAt(motions[k] || (k === 1 ? jiMotion() : null), !motions[k] ? 0 : k === 1 ? jiTime() : S.t);
      if (pose) { drawArm(v, pose.frames, k === 0 ? frozenJoints() : []); setTraced(v, pose.i); }
      placeCamera(v);
      v.renderer.render(v.scene, v.camera);
      v.ctx.drawImage(v.renderer.domElement, 0, 0);
    });
    if (T) {
      const sl = T.slices[sliceNow()];
      $('clock').textContent = (timed ? num(S.t, 2) + ' s of ' + num(total(), 2) + ' s, ' : '') +
        'slice ' + sl.k + ' of ' + T.n_t + ': task t in [' + num(sl.t_lo, 3) + ', ' + num(sl.t_hi, 3) + ']';
      if (window.lcHeatSlice) window.lcHeatSlice(sl.k);
    } else {
      $('clock').textContent = num(S.t, 2) + ' s of ' + num(total(), 2) + ' s';
    }
    $('scrub').value = total() > 0 ? Math.round((1000 * S.t) / total()) : 0;
    $('play').textContent = S.playing ? 'pause' : 'play';
    const p = poseAt(ftMotion(), S.t);
    $('ft-caption').textContent = (S.mode === 'recovery' ? 'recovery from FT step ' + (S.step + 1) + ' under ' + faultNames[S.fault] : 'FT path') +
      (p ? ': q = (' + p.q.map((x) => num((x * 180) / Math.PI, 1)).join(', ') + ') deg' : '');
  }
  function tick(now) {
    if (S.playing) {
      if (S.last !== null) S.t += ((now - S.last) / 1000) * S.speed * (T && !timed ? 2 : 1);
      if (S.t >= total()) { S.t = total(); S.playing = false; }
    }
    S.last = S.playing ? now : null;
    render();
    if (S.playing) requestAnimationFrame(tick);
  }
  function play(on) { S.playing = on; if (on && S.t >= total()) S.t = 0; S.last = null; requestAnimationFrame(tick); }
  function seek(t) { S.t = Math.max(0, Math.min(total(), t)); render(); }
  function stepPoint(dir) {
    const m = ftMotion();
    if (!m) return;
    const i = Math.round(poseAt(m, S.t).i) + dir;
    seek(m.t[Math.max(0, Math.min(m.t.length - 1, i))]);
  }
  function showRecoveryInfo() {
    const r = recovery(), info = $('recovery-info');
    if (T) return;  // setup3d said why a time-extended run has none here
    if (!D.recovery) { info.textContent = 'no recovery motions stored for this run'; return; }
    if (!r) { info.textContent = ''; return; }
    const row = D.ft.steps[S.step] || {};
    let text = 'step ' + (S.step + 1) + ' (cell ' + D.recovery[S.step].cell + '), fault ' + r.fault + ': ';
    if (!r.applicable) text += 'not applicable here (' + r.why + ')';
    else if (r.violated) text += 'the fault violates the task at once here: L = 0, L_lo = 0, no recovery motion';
    else text += 'L = ' + num(r.L) + ', L_lo = ' + num(r.L_lo) + ' (guaranteed), ' + (r.cells.length - 1) + ' cell steps, ' +
      (r.motion ? r.motion.waypoint_indices.length + ' waypoints, ' + num(duration(r.motion), 2) + ' s' : 'no trajectory');
    text += '; this step: util ' + num(row.util) + ', L_w ' + num(row.Lw) + ' (worst fault ' + (row.worst_fault || 'none') + ')';
    info.textContent = text;
  }
  function choose(step, fault) {
    S.step = step; S.fault = fault;
    $('step').value = String(step); $('fault').value = String(fault);
    showRecoveryInfo();
  }
  function startRecovery(still) {
    const r = recovery();
    if (!r || !r.motion) { showRecoveryInfo(); return false; }
    S.mode = 'recovery';
    for (const v of views.slice(0, 1)) setTrace(v, r.motion);
    S.t = 0; render();
    if (!still) play(true);
    return true;
  }
  function backToPaths() {
    S.mode = 'paths';
    if (views[0]) setTrace(views[0], ftMotion());
    S.t = 0; play(false); render();
  }

  function setupControls() {
    $('play').onclick = () => play(!S.playing);
    $('scrub').oninput = (e) => { S.playing = false; seek((e.target.value / 1000) * total()); };
    $('speed').onchange = (e) => { S.speed = Number(e.target.value); };
    (D.ft.steps || []).forEach((row, i) => $('step').appendChild(el('option', { value: String(i) }, (i + 1) + ': cell ' + row.cell + ', L_w ' + num(row.Lw))));
    faultNames.forEach((n, w) => $('fault').appendChild(el('option', { value: String(w) }, n)));
    $('step').onchange = (e) => choose(Number(e.target.value), S.fault);
    $('fault').onchange = (e) => choose(S.step, Number(e.target.value));
    $('recover').onclick = () => startRecovery(false);
    $('back').onclick = backToPaths;
    const keys = [['space', 'play / pause'], ['left / right', 'one trajectory point back / on'], ['home / end', 'start / end'],
      ['+ / -', 'faster / slower'], ['[ / ]', 'previous / next FT step'], ['f', 'next fault'], ['r', 'play the recovery motion'],
      ['esc', 'back to the paths'], ['arrows with shift', 'turn the view'], ['z / x', 'zoom in / out']];
    $('keys').textContent = keys.map((k) => k[0] + ': ' + k[1]).join('; ');
    document.addEventListener('keydown', (e) => {
      if (e.target.tagName === 'SELECT' || e.target.tagName === 'INPUT') return;
      const steps = (D.ft.steps || []).length, speeds = [0.25, 0.5, 1, 2, 4];
      const turn = (da, de) => { cam.az += da; cam.el = Math.max(-1.5, Math.min(1.5, cam.el + de)); render(); };
      const k = e.key;
      if (k === ' ') play(!S.playing);
      else if (e.shiftKey && k === 'ArrowLeft') turn(-0.1, 0);
      else if (e.shiftKey && k === 'ArrowRight') turn(0.1, 0);
      else if (e.shiftKey && k === 'ArrowUp') turn(0, 0.1);
      else if (e.shiftKey && k === 'ArrowDown') turn(0, -0.1);
      else if (k === 'ArrowLeft') stepPoint(-1);
      else if (k === 'ArrowRight') stepPoint(1);
      else if (k === 'Home') seek(0);
      else if (k === 'End') seek(total());
      else if (k === '+' || k === '-') {
        const i = Math.max(0, Math.min(speeds.length - 1, speeds.indexOf(S.speed) + (k === '+' ? 1 : -1)));
        S.speed = speeds[i]; $('speed').value = String(S.speed);
      } else if ((k === '[' || k === ']') && steps) choose((S.step + (k === ']' ? 1 : steps - 1)) % steps, S.fault);
      else if (k === 'f' && faultNames.length) choose(S.step, (S.fault + 1) % faultNames.length);
      else if (k === 'r') startRecovery(false);
      else if (k === 'Escape') backToPaths();
      else if (k === 'z') { cam.zoom *= 0.9; render(); }
      else if (k === 'x') { cam.zoom /= 0.9; render(); }
      else return;
      e.preventDefault();
    });
    let drag = null;
    for (const v of views) {
      v.canvas.addEventListener('pointerdown', (e) => { drag = [e.clientX, e.clientY]; });
      v.canvas.addEventListener('wheel', (e) => { cam.zoom *= e.deltaY > 0 ? 1.1 : 0.9; render(); e.preventDefault(); });
    }
    window.addEventListener('pointerup', () => { drag = null; });
    window.addEventListener('pointermove', (e) => {
      if (!drag) return;
      cam.az -= (e.clientX - drag[0]) * 0.01; cam.el = Math.max(-1.5, Math.min(1.5, cam.el + (e.clientY - drag[1]) * 0.01));
      drag = [e.clientX, e.clientY]; render();
    });
  }

  function setup3d() {
    if (T) {
      $('fault-controls').hidden = true;
      $('recovery-info').textContent = 'a time-extended run: its recovery motions are (cell, slice) hops and are not drawn here; lcrun query OUT --at Q --t T --fault F answers them';
    }
    if (!has3d) {
      $('views').hidden = true;
      $('no3d').hidden = false;
      $('no3d').textContent = D.time_extended ? 'No 3-D view: time-extended motions are not shown by this page (see the notes above).' :
        'No 3-D view: ' + (D.robot.why_not || 'no robot model') + '. The cells, plots and tables below are complete.';
      return;
    }
    collect(D.ft.motion); collect(D.ji.motion);
    if (T) { collect(T.ft); collect(T.ji); }
    for (const r of D.recovery || []) for (const f of r.faults) collect(f.motion);
    makeView($('view-ft'), ftMotion());
    makeView($('view-ji'), jiMotion());
    setTrace(views[0], ftMotion());
    setTrace(views[1], jiMotion());
    if (!jiMotion()) $('ji-caption').textContent = 'JI baseline: not computed (the spec has no baseline joint_interpolated)';
    $('legend-3d').innerHTML = '';
    for (const [sw, text] of [['#333', 'dark sphere: a joint (frame origin)'], ['#888', 'grey capsule: a link between frame origins'],
      ['#d62728', 'red sphere: a frozen joint (during a recovery motion)'], ['#1f5fbf', 'blue sphere: the tool point; solid blue line: its path so far'],
      ['#bbb', 'light grey line: the whole tool path'], ['#2e8b57', 'green octahedron: the goal'], ['#e00', 'axes at the origin: the base frame (red x, green y, blue z)']]) {
      const s = el('span'); s.appendChild(el('span', { class: 'sw', style: 'background:' + sw })); s.appendChild(document.createTextNode(text));
      $('legend-3d').appendChild(s);
    }
  }

  window.lcReport = {
    data: D,
    state: S,
    ready: false,
    shownMotion: (which) => (which === 'ji' ? jiMotion() : ftMotion()),
    shownPose: (which) => poseAt(which === 'ji' ? jiMotion() : ftMotion(), which === 'ji' ? (S.mode === 'recovery' ? 0 : jiTime()) : S.t),
    slice: sliceNow,
    seek, play, choose, startRecovery, backToPaths,
    // The pixel (CSS px, from the canvas's top left) where a base-frame point (mm) is drawn.
    project: (which, p) => {
      const v = views[which === 'ji' ? 1 : 0];
      if (!v) return null;
      const x = new THREE.Vector3(p[0], p[1], p[2]).project(v.camera), r = v.canvas.getBoundingClientRect();
      return [r.left + ((x.x + 1) / 2) * r.width, r.top + ((1 - x.y) / 2) * r.height];
    },
  };

  function setupText() {
    const spec = D.spec || {};
    $('title').textContent = 'lcrun report: ' + (spec.name || '?');
    document.title = 'lcrun report: ' + (spec.name || '?');
    $('subtitle').textContent = 'spec ' + (spec.path || '?') + ' (hash ' + (spec.hash || '?') + ')';
    for (const l of D.limits || []) $('limits').appendChild(el('li', {}, l));
  }

  setupText();
  setup3d();
  setupControls();
  if (window.lcPlots) window.lcPlots(D, { $, el, num });
  choose(0, 0);
  S.t = 0;
  render();
  window.lcReport.ready = true;
})();
