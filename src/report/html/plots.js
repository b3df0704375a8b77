// report.html's flat pictures and tables: the slice heat map, fig4, the fault table, the run's
// facts. Called by viewer.js with the page's data.
window.lcPlots = function (D, u) {
  'use strict';
  const { $, el, num } = u;
  const SVG = 'http://www.w3.org/2000/svg';  // the SVG namespace's name, not a resource
  const svg = (tag, attrs, text) => {
    const e = document.createElementNS(SVG, tag);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  };
  // red 0 -> yellow 0.5 -> green 1, as slice.svg
  const ramp = (x) => {
    const f = Math.max(0, Math.min(1, x));
    const r = f < 0.5 ? 215 : Math.round(215 - (f - 0.5) * 2 * 170), g = f < 0.5 ? Math.round(48 + f * 2 * 150) : 198;
    return 'rgb(' + r + ',' + g + ',' + (f < 0.5 ? 39 : 60) + ')';
  };
  const palette = ['#1f77b4', '#ff7f0e', '#2ca02c', '#9467bd', '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f7f', '#d62728'];
  const faultNames = (D.faults || []).map((f) => f.name);

  // ---- heat map
  function heat() {
    const T = D.time, canvas = $('heat'), ctx = canvas.getContext('2d');
    const H = T ? { axes: T.axes, cells: T.slices[0].cells, path: T.path, util_from: 'U: the no-fault longevity of each space-time cell' } : D.heat;
    if (T) {
      // A time-extended run: U in place of util, per slice (the time slider above picks it).
      $('heat-h').textContent = 'Cells: one time slice through the FT path\'s cell at that slice';
      const m = $('heat-metric');
      m.querySelector('option[value=util_hi]').textContent = 'U (longevity without a fault)';
      m.querySelector('option[value=util_lo]').remove();
    }
    if (!H) {
      $('heat-section').appendChild(el('p', {}, D.time_extended ? 'no heat map: a time-extended run (see the notes above)' : 'no heat map: the run has no FT path start cell or no stored recovery motions'));
      canvas.hidden = true;
      return;
    }
    const [ax, bx] = H.axes, na = ax.count, nb = bx.count, W = canvas.width - 60, Hh = canvas.height - 50;
    const cw = W / na, ch = Hh / nb, x0 = 50, y0 = 10;
    let byIndex = new Map(), slice = 0;
    const index = () => { byIndex = new Map(); for (const r of H.cells) byIndex.set(r[0] * nb + r[1], r); };
    index();
    if (T) {
      window.lcHeatSlice = (k) => {
        if (k === slice) return;
        slice = k; H.cells = T.slices[k].cells; index(); draw();
      };
    }
    const metric = () => $('heat-metric').value;
    const value = (r) => ({ lw: r[5], util_hi: r[4], util_lo: r[3] })[metric()];
    function colour(r) {
      const m = metric();
      if (m === 'verdict') return r[2] === 'inside' ? '#4a9' : r[2] === 'outside' ? '#ccc' : r[2] === 'mixed' ? '#d9c27a' : '#888';
      if (m === 'worst') return r[6] < 0 ? '#ddd' : palette[r[6] % palette.length];
      const v = value(r);
      return v === null ? '#ddd' : ramp(v);
    }
    function draw() {
      ctx.clearRect(0, 0, canvas.width, canvas.height);
      ctx.font = '11px sans-serif';
      for (const r of H.cells) {
        ctx.fillStyle = colour(r);
        ctx.fillRect(x0 + r[0] * cw, y0 + (nb - 1 - r[1]) * ch, cw + 0.5, ch + 0.5);
        // readable without colour: a letter for the cells that are not inside
        if (r[2] !== 'inside' && cw > 9 && ch > 9) {
          ctx.fillStyle = '#333';
          ctx.fillText(r[2] === 'outside' ? 'x' : r[2] === 'mixed' ? 'm' : '?', x0 + (r[0] + 0.35) * cw, y0 + (nb - 0.4 - r[1]) * ch);
        }
      }
      ctx.strokeStyle = '#000'; ctx.lineWidth = 2; ctx.beginPath();
      H.path.forEach((p, k) => {
        const x = x0 + (p[0] + 0.5) * cw, y = y0 + (nb - 0.5 - p[1]) * ch;
        if (k === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
      });
      ctx.stroke();
      H.path.forEach((p, k) => {
        const x = x0 + (p[0] + 0.5) * cw, y = y0 + (nb - 0.5 - p[1]) * ch;
        const here = T && T.slices[slice].step === k;
        ctx.beginPath(); ctx.arc(x, y, here ? 6 : p[2] ? 3 : 5, 0, 2 * Math.PI);
        ctx.fillStyle = p[2] ? '#000' : '#fff'; ctx.fill(); ctx.stroke();
        if (k === 0) { ctx.fillStyle = '#000'; ctx.fillText('start', x + 5, y - 5); }
      });
      ctx.fillStyle = '#000';
      ctx.fillText(ax.joint + ' (deg) ->', x0, canvas.height - 8);
      ctx.save(); ctx.translate(12, y0 + Hh); ctx.rotate(-Math.PI / 2); ctx.fillText(bx.joint + ' (deg) ->', 0, 0); ctx.restore();
      ctx.fillText(num(ax.lo_deg, 0), x0, y0 + Hh + 14);
      ctx.fillText(num(ax.lo_deg + na * ax.width_deg, 0), x0 + W - 20, y0 + Hh + 14);
      ctx.fillText(num(bx.lo_deg, 0), 18, y0 + Hh);
      ctx.fillText(num(bx.lo_deg + nb * bx.width_deg, 0), 18, y0 + 10);
      legend();
    }
    function legend() {
      const L = $('heat-legend'), m = metric();
      L.innerHTML = '';
      const item = (c, t) => { const s = el('span'); s.appendChild(el('span', { class: 'sw', style: 'background:' + c })); s.appendChild(document.createTextNode(t)); L.appendChild(s); };
      if (m === 'verdict') { item('#4a9', 'inside'); item('#ccc', 'outside, proved (marked x)'); item('#d9c27a', 'mixed (marked m)'); item('#888', 'unknown (marked ?)'); }
      else if (m === 'worst') { faultNames.forEach((n, w) => item(palette[w % palette.length], n)); item('#ddd', 'no fault applies'); }
      else { for (const v of [1, 0.75, 0.5, 0.25, 0]) item(ramp(v), num(v, 2)); item('#ddd', 'not inside / n/a'); }
      L.appendChild(el('span', {}, T ? 'black line: the FT path\'s cells on these joints (big dot: its step at this slice)' : 'black line: the FT path (rings: steps off this slice)'));
      L.appendChild(el('span', {}, 'util from: ' + H.util_from));
    }
    canvas.addEventListener('mousemove', (e) => {
      const b = canvas.getBoundingClientRect();
      const i = Math.floor((e.clientX - b.left - x0) / cw), k = nb - 1 - Math.floor((e.clientY - b.top - y0) / ch);
      const r = byIndex.get(i * nb + k);
      if (i < 0 || i >= na || k < 0 || k >= nb || !r) return;
      $('heat-row').textContent = (T ? 'slice ' + slice + ': ' : '') + ax.joint + ' ' + num(ax.lo_deg + (i + 0.5) * ax.width_deg, 1) + ' deg, ' + bx.joint + ' ' + num(bx.lo_deg + (k + 0.5) * bx.width_deg, 1) +
        ' deg (cell centre): ' + r[2] + (T ? ', U ' + num(r[4]) : ', util_lo ' + num(r[3]) + ', util_hi ' + num(r[4])) + ', L_w ' + num(r[5]) + ', worst fault ' + (r[6] >= 0 ? faultNames[r[6]] : 'none');
    });
    $('heat-metric').onchange = draw;
    draw();
  }

  // ---- fig4
  function fig4() {
    const T = D.time, rowsOf = (m) => (m ? m.rows : []);
    const ft = T ? rowsOf(T.ft) : D.ft.steps || [], ji = T ? rowsOf(T.ji) : D.ji.steps || [], box = $('fig4');
    const uk = T ? 'U' : 'util';  // a time-extended run has U, the longevity without a fault
    if (!ft.length && !ji.length) { box.textContent = 'no FT or JI path in this run'; return; }
    const W = 640, Hh = 300, x0 = 50, y0 = 15, w = W - x0 - 20, h = Hh - y0 - 40;
    const n = Math.max(ft.length, ji.length, 2);
    const vals = [].concat(ft, ji).flatMap((r) => [r[uk], r.Lw]).filter((v) => v !== null && isFinite(v));
    const lo = Math.min(0, ...vals), hi = Math.max(1, ...vals);
    const X = (i) => x0 + (i / (n - 1)) * w, Y = (v) => y0 + h - ((v - lo) / (hi - lo)) * h;
    const s = svg('svg', { width: W, height: Hh, role: 'img', 'aria-label': 'fig4: util and L_w per step' });
    s.appendChild(svg('rect', { x: x0, y: y0, width: w, height: h, fill: 'none', stroke: '#bbb' }));
    for (let k = 0; k <= 4; ++k) {
      const v = lo + ((hi - lo) * k) / 4;
      s.appendChild(svg('text', { x: x0 - 6, y: Y(v) + 4, 'text-anchor': 'end' }, num(v, 2)));
    }
    for (let i = 0; i < n; i += Math.max(1, Math.ceil(n / 10))) s.appendChild(svg('text', { x: X(i), y: y0 + h + 14, 'text-anchor': 'middle' }, String(i + 1)));
    s.appendChild(svg('text', { x: x0 + w / 2, y: Hh - 6, 'text-anchor': 'middle' }, 'step'));
    const series = [[ft, 'Lw', '#1f5fbf', '', 'FT L_w'], [ft, uk, '#1f5fbf', '6 3', 'FT ' + uk], [ji, 'Lw', '#c0392b', '', 'JI L_w'], [ji, uk, '#c0392b', '6 3', 'JI ' + uk]];
    const key = el('div', { class: 'legend' });
    for (const [rows, k, c, dash, label] of series) {
      const pts = rows.map((r, i) => [i, r[k]]).filter((p) => p[1] !== null && isFinite(p[1]));
      if (!pts.length) continue;
      s.appendChild(svg('polyline', { points: pts.map((p) => X(p[0]) + ',' + Y(p[1])).join(' '), fill: 'none', stroke: c, 'stroke-width': 2, 'stroke-dasharray': dash }));
      for (const p of pts) s.appendChild(svg(k === 'Lw' ? 'circle' : 'rect', k === 'Lw' ? { cx: X(p[0]), cy: Y(p[1]), r: 3, fill: c } : { x: X(p[0]) - 3, y: Y(p[1]) - 3, width: 6, height: 6, fill: 'none', stroke: c }));
      const sp = el('span', {}, (dash ? 'dashed, squares' : 'solid, dots') + ': ' + label);
      sp.style.color = c; key.appendChild(sp);
    }
    const cursor = svg('line', { x1: 0, x2: 0, y1: y0, y2: y0 + h, stroke: '#555', visibility: 'hidden' });
    s.appendChild(cursor);
    s.addEventListener('mousemove', (e) => {
      const b = s.getBoundingClientRect(), i = Math.round(((e.clientX - b.left - x0) / w) * (n - 1));
      if (i < 0 || i >= n) return;
      cursor.setAttribute('x1', X(i)); cursor.setAttribute('x2', X(i)); cursor.setAttribute('visibility', 'visible');
      const f = ft[i] || {}, j = ji[i] || {};
      $('fig4-row').textContent = 'step ' + (i + 1) + ': FT ' + uk + ' ' + num(f[uk]) + ', L_w ' + num(f.Lw) + ' (worst ' + (f.worst_fault || '-') + ', cell ' + (f.cell ?? '-') +
        '); JI ' + uk + ' ' + num(j[uk]) + ', L_w ' + num(j.Lw) + ' (worst ' + (j.worst_fault || '-') + ', cell ' + (j.cell ?? '-') + ')';
    });
    box.appendChild(s);
    box.appendChild(key);
  }

  // ---- tables
  function table(id, head, rows) {
    const t = $(id), tr = el('tr');
    head.forEach((h) => tr.appendChild(el('th', {}, h)));
    t.appendChild(tr);
    for (const r of rows) { const x = el('tr'); r.forEach((c) => x.appendChild(el('td', {}, String(c)))); t.appendChild(x); }
  }
  function faults() {
    table('faults', ['fault', 'kind', 'joints', 'applicable cells', 'violated at once', 'components', 'mean L', 'mean L_lo'],
      (D.faults || []).map((f) => [f.name, f.kind, (f.joints || []).join(', '), f.applicable ?? 'n/a', f.violated ?? 'n/a', f.components ?? 'n/a', num(f.mean_L), num(f.mean_L_lo)]));
  }
  function facts() {
    const F = D.facts || {}, c = F.cells || {}, sm = F.summary || {}, pc = (F.paths || {}).paper_comparison;
    const rows = [['spec', (F.spec || {}).name + ' (' + (F.spec || {}).path + ')'], ['n_d', F.n_d],
      ['joints', (D.joints || []).join(', ')], ['cells in the limits', c.in_limits], ['inside / outside / mixed / unknown', [c.inside, c.outside, c.mixed || 0, c.unknown].join(' / ')],
      ['containment', (F.containment || {}).mode], ['faults', (D.faults || []).length],
      ['FT steps, mean L_w', (sm.ft_steps ?? 'n/a') + ', ' + num(sm.ft_mean_Lw)], ['JI mean L_w', num(sm.ji_mean_Lw)],
      ['paper comparison', pc ? (pc.shown ? 'shown in the terminal summary (results.json)' : 'not shown: ' + (pc.differences || []).join('; ')) : 'n/a'],
      ['timings, threads, memory', 'in results.json\'s "run" object: left out here, so that the page is the same for any --threads']];
    table('facts', ['fact', 'value'], rows.map((r) => [r[0], r[1] === undefined ? 'n/a' : r[1]]));
    $('facts-json').textContent = JSON.stringify(F, null, 1);
  }

  heat();
  fig4();
  faults();
  facts();
};
