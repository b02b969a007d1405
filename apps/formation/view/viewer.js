// formation view: replays runs from the data this page carries (docs/view.md). Nothing is
// fetched: the page works from file://. window.formationView is the page's state for
// tests and scripts: time, view, what each robot was drawn at.
(function () {
  'use strict';

  const DATA = JSON.parse(document.getElementById('formation-data').textContent);
  const RUN_COLOURS = ['#0072b2', '#d55e00', '#009e73', '#cc79a7', '#e69f00', '#56b4e9', '#000000', '#f0e442'];
  const C = {
    leader: '#d62728', leaderStroke: '#7a1010', follower: '#1f77b4', followerStroke: '#0b3c63',
    failed: '#8c8c8c', failedStroke: '#3c3c3c', obstacle: '#9a9a9a', obstacleStroke: '#444444',
    range: '#eeeeee', goal: '#2ca02c', trail: 'rgba(31, 119, 180, 0.45)', leaderTrail: 'rgba(214, 39, 40, 0.5)',
    slot: 'rgba(110, 60, 160, 0.75)', body: '#6e3ca0', link: 'rgba(90, 90, 90, 0.45)', comm: 'rgba(0, 158, 115, 0.55)',
    cut: 'rgba(200, 40, 40, 0.7)', contact: '#e69f00', escape: 'rgba(200, 120, 40, 0.25)', escapeStroke: 'rgba(200, 120, 40, 0.8)',
    grid: '#f0f0f0', axis: '#bbbbbb', heading: '#111111', path: 'rgba(214, 39, 40, 0.8)', carrot: '#6e0f0f'
  };

  // ---- data ---------------------------------------------------------------------------
  function floats(b64) {
    if (!b64) return null;
    const bin = atob(b64);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new Float32Array(bytes.buffer);
  }

  function shapeOf(o) {
    if (o.shape === 'box' || o.shape === 'polygon') return { kind: 'polygon', vertices: o.vertices };
    if (o.shape === 'wall') return { kind: 'wall', points: o.points, thickness: o.thickness };
    return { kind: 'disc', radius: o.radius };
  }

  // The point of a segment nearest to p.
  function nearestOnSegment(px, py, ax, ay, bx, by) {
    const dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
    let s = l2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / l2 : 0;
    s = Math.max(0, Math.min(1, s));
    return [ax + s * dx, ay + s * dy];
  }
  function inside(px, py, vs) {
    let c = false;
    for (let i = 0, j = vs.length - 1; i < vs.length; j = i++) {
      const [xi, yi] = vs[i], [xj, yj] = vs[j];
      if ((yi > py) !== (yj > py) && px < ((xj - xi) * (py - yi)) / (yj - yi) + xi) c = !c;
    }
    return c;
  }
  // The signed gap from a disc (x, y, r) to an obstacle's surface, and its nearest point.
  function gapTo(ob, ox, oy, x, y, r) {
    const s = ob.shape;
    if (s.kind === 'disc') {
      const d = Math.hypot(x - ox, y - oy);
      const q = d > 0 ? [ox + ((x - ox) / d) * s.radius, oy + ((y - oy) / d) * s.radius] : [ox + s.radius, oy];
      return { gap: d - s.radius - r, q };
    }
    if (s.kind === 'wall') {
      let best = { gap: Infinity, q: [ox, oy] };
      for (let k = 0; k + 1 < s.points.length; k++) {
        const a = s.points[k], b = s.points[k + 1];
        const q = nearestOnSegment(x, y, a[0] + ox, a[1] + oy, b[0] + ox, b[1] + oy);
        const g = Math.hypot(x - q[0], y - q[1]) - s.thickness / 2 - r;
        if (g < best.gap) best = { gap: g, q };
      }
      return best;
    }
    if (s.kind === 'polygon') {
      const vs = s.vertices.map(v => [v[0] + ox, v[1] + oy]);
      let best = { gap: Infinity, q: [ox, oy] };
      for (let k = 0; k < vs.length; k++) {
        const a = vs[k], b = vs[(k + 1) % vs.length];
        const q = nearestOnSegment(x, y, a[0], a[1], b[0], b[1]);
        const d = Math.hypot(x - q[0], y - q[1]);
        if (d < best.gap) best = { gap: d, q };
      }
      best.gap = (inside(x, y, vs) ? -best.gap : best.gap) - r;
      return best;
    }
    return { gap: Infinity, q: [x, y] };
  }

  class Run {
    constructor(j, index) {
      this.index = index;
      this.name = j.name;
      this.world = j.world;
      this.colour = RUN_COLOURS[index % RUN_COLOURS.length];
      this.robots = j.world.robots.map(r => r.name);
      this.n = this.robots.length;
      this.radius = j.world.robots.map(r => r.radius);
      this.t = Float64Array.from(j.t);
      this.T = this.t.length;
      this.pos = floats(j.pos);
      this.vel = floats(j.vel);
      this.cmd = floats(j.cmd);
      this.theta = floats(j.theta);
      this.slots = floats(j.slots);
      this.ref = floats(j.ref);
      this.dyn = floats(j.dyn);
      this.series = j.series;
      this.summary = j.summary || {};
      this.index0 = Math.max(0, j.world.robots.findIndex(r => r.leader));
      this.goal = j.world.goal;
      this.range = (j.world.controller && j.world.controller.obstacle_range) || 0;
      // Obstacles: the static ones for the cached layer, the dynamic ones per state.
      const dynamic = new Map((j.dynamic || []).map((name, k) => [name, k]));
      this.obstacles = (j.world.obstacles || []).map(o => ({
        name: o.name, x: o.position[0], y: o.position[1], shape: shapeOf(o), dynamic: dynamic.has(o.name) ? dynamic.get(o.name) : -1,
        x0: o.position[0], y0: o.position[1]
      }));
      // Shapes are stored in world coordinates at the start; relative to the position here.
      for (const ob of this.obstacles) {
        if (ob.shape.kind === 'polygon') ob.shape.vertices = ob.shape.vertices.map(v => [v[0] - ob.x0, v[1] - ob.y0]);
        if (ob.shape.kind === 'wall') ob.shape.points = ob.shape.points.map(v => [v[0] - ob.x0, v[1] - ob.y0]);
      }
      this.dynamicCount = (j.dynamic || []).length;
      this.mapRects = j.map_rects || [];
      this.events = (j.events || []).map(e => ({ t: +e.t, event: e.event, subject: e.subject, detail: e.detail }));
      this.escapes = j.escapes || [];
      // The path (docs/paths.md): each path the run followed, and per state the carrot and
      // which path held (the last one named until then). Without path.csv, the world's own.
      this.paths = (j.paths || []).filter(q => q.length > 1);
      const w = j.world.goal || {};
      if (!this.paths.length && w.waypoints && w.waypoints.length) {
        const lead = j.world.robots[this.index0] || {};
        if (lead.position) this.paths = [[lead.position].concat(w.waypoints, [w.position])];
      }
      this.carrot = floats(j.carrot);
      this.planAt = new Int32Array(this.T);
      for (let k = 0, cur = 0; k < this.T; k++) {
        if (this.carrot && isFinite(this.carrot[k * 3])) cur = this.carrot[k * 3];
        this.planAt[k] = Math.min(cur, Math.max(0, this.paths.length - 1));
      }
      // Faults, leaders and cut links, in time.
      const byName = new Map(this.robots.map((n, i) => [n, i]));
      this.byName = byName;
      this.failAt = new Array(this.n).fill(Infinity);
      this.failMode = new Array(this.n).fill('');
      this.leaders = [{ t: -Infinity, index: this.index0, virtual: false }];
      this.linkEvents = [];
      for (const e of this.events) {
        if (e.event === 'fail' && byName.has(e.subject)) {
          const i = byName.get(e.subject);
          this.failAt[i] = Math.min(this.failAt[i], e.t);
          this.failMode[i] = (e.detail || '').replace('mode=', '');
        } else if (e.event === 'leader') {
          this.leaders.push({ t: e.t, index: byName.has(e.subject) ? byName.get(e.subject) : -1, virtual: e.subject === 'virtual' });
        } else if ((e.event === 'link_down' || e.event === 'link_up') && byName.has(e.subject)) {
          const other = (e.detail || '').replace('with=', '');
          if (byName.has(other)) this.linkEvents.push({ t: e.t, down: e.event === 'link_down', a: byName.get(e.subject), b: byName.get(other) });
        }
      }
      // Communication: a range (centre distance) or fixed edges, from the world.
      const comm = j.world.communication || {};
      const ctrl = j.world.controller || {};
      this.commRange = typeof comm.range === 'number' ? comm.range : typeof ctrl.comm_range === 'number' ? ctrl.comm_range : null;
      const edges = comm.edges || ctrl.edges || null;
      this.commEdges = edges ? edges.map(([a, b]) => [typeof a === 'number' ? a : byName.get(a), typeof b === 'number' ? b : byName.get(b)]) : null;
      this.hasComm = this.commRange !== null || this.commEdges !== null;
      // Contacts where and when they began.
      this.contacts = (j.contacts || []).map(c => this.placeContact(c)).filter(c => c);
      this.end = this.T ? this.t[this.T - 1] : 0;
    }
    frameAt(t) {
      let lo = 0, hi = this.T - 1;
      if (hi <= 0 || t <= this.t[0]) return 0;
      if (t >= this.t[hi]) return hi;
      while (lo < hi) {
        const mid = (lo + hi + 1) >> 1;
        if (this.t[mid] <= t + 1e-9) lo = mid; else hi = mid - 1;
      }
      return lo;
    }
    x(k, i) { return this.pos[(k * this.n + i) * 2]; }
    y(k, i) { return this.pos[(k * this.n + i) * 2 + 1]; }
    leaderAt(t) {
      let l = this.leaders[0];
      for (const e of this.leaders) if (e.t <= t + 1e-9) l = e;
      return l;
    }
    obstacleAt(ob, k) {
      if (ob.dynamic < 0 || !this.dyn) return { x: ob.x, y: ob.y, present: true };
      const b = (k * this.dynamicCount + ob.dynamic) * 3;
      return { x: this.dyn[b], y: this.dyn[b + 1], present: this.dyn[b + 2] > 0.5 };
    }
    cutLinks(t) {
      const cut = new Set();
      for (const e of this.linkEvents) {
        if (e.t > t + 1e-9) break;
        const key = Math.min(e.a, e.b) + ',' + Math.max(e.a, e.b);
        if (e.down) cut.add(key); else cut.delete(key);
      }
      return cut;
    }
    placeContact(c) {
      const t = +c.t, k = this.frameAt(t), a = this.byName.get(c.a);
      if (a === undefined) return null;
      const ax = this.x(k, a), ay = this.y(k, a);
      const b = this.byName.get(c.b);
      if (b !== undefined) return { t, x: (ax + this.x(k, b)) / 2, y: (ay + this.y(k, b)) / 2, text: c.a + ' and ' + c.b };
      const ob = this.obstacles.find(o => o.name === c.b);
      if (ob) {
        const at = this.obstacleAt(ob, k);
        const g = gapTo(ob, at.x, at.y, ax, ay, 0);
        return { t, x: g.q[0], y: g.q[1], text: c.a + ' and ' + c.b };
      }
      return { t, x: ax, y: ay, text: c.a + ' and ' + c.b };
    }
    // Robot i's smallest surface gap to any other robot and any obstacle, in state k.
    clearance(k, i, t) {
      const x = this.x(k, i), y = this.y(k, i), r = this.radius[i];
      let robot = Infinity, obstacle = Infinity;
      for (let j = 0; j < this.n; j++) {
        if (j === i || (this.failMode[j] === 'remove' && this.failAt[j] <= t)) continue;
        robot = Math.min(robot, Math.hypot(x - this.x(k, j), y - this.y(k, j)) - r - this.radius[j]);
      }
      for (const ob of this.obstacles) {
        const at = this.obstacleAt(ob, k);
        if (at.present) obstacle = Math.min(obstacle, gapTo(ob, at.x, at.y, x, y, r).gap);
      }
      for (let q = 0; q + 3 < this.mapRects.length; q += 4) {
        const [x0, y0, x1, y1] = [this.mapRects[q], this.mapRects[q + 1], this.mapRects[q + 2], this.mapRects[q + 3]];
        const dx = Math.max(x0 - x, 0, x - x1), dy = Math.max(y0 - y, 0, y - y1);
        obstacle = Math.min(obstacle, Math.hypot(dx, dy) - r);
      }
      return { robot, obstacle };
    }
  }

  const runs = DATA.runs.map((j, k) => new Run(j, k));
  const tEnd = Math.max(...runs.map(r => r.end));
  const master = runs.reduce((a, b) => (b.T > a.T ? b : a), runs[0]);

  // ---- page ---------------------------------------------------------------------------
  const el = (tag, attrs, parent) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === 'text') e.textContent = v; else e.setAttribute(k, v);
    }
    if (parent) parent.appendChild(e);
    return e;
  };
  // The one rule for strings: whatever the page shows (names, event details, captions) goes
  // in as text, never as HTML. `parts`: strings (text) and [tag, text, attrs] (an element).
  const rich = (parent, parts) => {
    for (const q of parts) {
      if (typeof q === 'string') parent.appendChild(document.createTextNode(q));
      else el(q[0], Object.assign({ text: q[1] }, q[2] || {}), parent);
    }
    return parent;
  };
  const title = DATA.title || runs.map(r => r.name).join(' | ');
  el('h1', { text: title + ' - formation view' }, document.body);
  const note = el('div', { id: 'note' }, document.body);
  if (DATA.stride > 1) {
    const kept = runs.reduce((s, r) => s + r.T, 0), all = runs.reduce((s, r) => s + (DATA.runs[r.index].states || r.T), 0);
    note.textContent = 'Decimated: 1 in ' + DATA.stride + ' recorded states kept (' + kept + ' of ' + all + '), to fit ' +
      (DATA.max_bytes / 1e6).toPrecision(3) + ' MB (formation view --max-size); the charts likewise. Trails join the kept states.';
  }
  const scenes = el('div', { id: 'scenes' }, document.body);
  const panels = runs.map(run => {
    const p = el('div', { class: 'panel' }, scenes);
    const cap = el('div', { class: 'caption' }, p);
    const s = run.summary;
    // What drives the robots: the strategy, each robot model but the double integrator
    // (with its preset), the safety filter.
    const law = [(run.world.controller && run.world.controller.type) || ''];
    for (const r of run.world.robots || []) {
      const m = r.model || {};
      if (!m.type || m.type === 'double_integrator') continue;
      const name = m.type + (m.preset ? ' (' + m.preset + ')' : '');
      if (!law.includes(name)) law.push(name);
    }
    if (run.world.safety && run.world.safety.type) law.push(run.world.safety.type);
    rich(el('span', {}, cap), [['b', run.name, { style: 'color:' + run.colour }], ' ' + law.filter(x => x).join(', ')]);
    const facts = [];
    if (s.reached_goal !== undefined) facts.push(s.reached_goal ? 'goal at ' + fmt(s.time_to_goal) + ' s' : 'goal not reached');
    if (s.collision_free !== undefined) facts.push(s.collision_free ? 'no contact' : (s.contacts && s.contacts.count !== undefined ? s.contacts.count : 'some') + ' contacts');
    el('span', { text: facts.join(', ') }, cap);
    const canvas = el('canvas', {}, p);
    return { run, el: p, canvas, ctx: canvas.getContext('2d'), w: 0, h: 0, staticLayer: null, staticKey: '', trail: null, trailKey: '', trailView: null, trailUpTo: -1, drawn: [] };
  });

  const controls = el('div', { id: 'controls' }, document.body);
  const bBack = el('button', { id: 'back', title: 'Step back (Left)', text: '\u25c0\u2758' }, controls);
  const bPlay = el('button', { id: 'play', title: 'Play or pause (Space)', text: '\u25b6' }, controls);
  const bFwd = el('button', { id: 'forward', title: 'Step forward (Right)', text: '\u2758\u25b6' }, controls);
  const speedSel = el('select', { id: 'speed', title: 'Playback speed (Up, Down)' }, controls);
  const SPEEDS = [0.25, 0.5, 1, 2, 4, 8, 16];
  for (const s of SPEEDS) el('option', { value: String(s), text: s + 'x' }, speedSel);
  speedSel.value = '1';
  const timeLabel = el('span', { id: 'time' }, controls);
  const track = el('div', { id: 'track' }, controls);
  const ticks = el('div', { id: 'ticks' }, track);
  const slider = el('input', { id: 'slider', type: 'range', min: '0', max: '100000', step: '1', value: '0' }, track);
  const bFit = el('button', { id: 'fit', title: 'Fit the view to the run (0)', text: 'fit' }, controls);

  const LAYERS = [
    ['obstacles', 'obstacles', true], ['ranges', 'influence ranges', true], ['trails', 'trails', true],
    ['slots', 'slots', true], ['body', 'virtual body', true], ['links', 'leader links', true],
    ['comm', 'communication', true], ['contacts', 'contacts', true], ['escapes', 'escape discs', true],
    ['headings', 'headings', true], ['path', 'path and carrot', true], ['names', 'names', false]
  ];
  const layers = {};
  const layerBox = el('div', { id: 'layers' }, document.body);
  for (const [key, text, on] of LAYERS) {
    layers[key] = on;
    const lab = el('label', {}, layerBox);
    const cb = el('input', { type: 'checkbox', id: 'layer-' + key }, lab);
    cb.checked = on;
    lab.appendChild(document.createTextNode(' ' + text));
    cb.addEventListener('change', () => { layers[key] = cb.checked; invalidate(); });
  }

  const chartBox = el('div', { id: 'charts' }, document.body);
  // A chart only where some run can have it: a shape, two robots, an obstacle or a map.
  const shaped = runs.some(r => r.world.formation), pairs = runs.some(r => r.n > 1),
    bodies = runs.some(r => r.obstacles.length > 0 || r.mapRects.length > 0);
  const CHARTS = [
    ['shape_error', 'shape error (m)', shaped], ['tracking_error', 'tracking error (m)', shaped],
    ['robot_robot', 'smallest robot-robot clearance (m)', pairs], ['robot_obstacle', 'smallest robot-obstacle clearance (m)', bodies]
  ].filter(c => c[2]);
  const charts = CHARTS.map(([key, label]) => ({ key, label, canvas: el('canvas', { id: 'chart-' + key }, chartBox), image: null, box: null }));
  const keyBox = el('div', { id: 'key' }, document.body);
  if (runs.length > 1) for (const r of runs) rich(el('span', {}, keyBox), [['i', '', { style: 'background:' + r.colour }], r.name]);
  const kbd = k => ['kbd', k];
  rich(el('div', { id: 'help' }, document.body), [
    kbd('Space'), ' play or pause, ', kbd('\u2190'), ' ', kbd('\u2192'), ' step, ', kbd('\u2191'), ' ', kbd('\u2193'), ' speed, ',
    kbd('+'), ' ', kbd('-'), ' zoom, ', kbd('0'), ' fit, ', kbd('F'), ' stop following. Wheel: zoom at the cursor; drag: pan; ' +
      'click a robot: follow it; click a chart: go to that time. Made by formation view.']);
  const tip = el('div', { id: 'tip' }, document.body);

  function fmt(v, d) {
    if (v === null || v === undefined || !isFinite(v)) return '-';
    return Number(v).toFixed(d === undefined ? 2 : d);
  }

  // ---- state --------------------------------------------------------------------------
  const state = { t: 0, playing: false, speed: 1, view: { cx: 0, cy: 0, s: 1 }, follow: null, hover: null };
  let drawCount = 0, lastDrawMs = 0, firstFrameMs = null;
  const drawTimes = [];

  // The action's extent: every robot's path, the goal, the static discs near them, and
  // the room they are in.
  function fitView() {
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    const add = (x, y, r) => { x0 = Math.min(x0, x - r); y0 = Math.min(y0, y - r); x1 = Math.max(x1, x + r); y1 = Math.max(y1, y + r); };
    for (const run of runs) {
      for (let k = 0; k < run.T; k++) for (let i = 0; i < run.n; i++) add(run.x(k, i), run.y(k, i), run.radius[i]);
      const g = run.goal.position, tol = run.goal.tolerance || 0;
      add(g[0], g[1], tol);
    }
    for (const run of runs)
      for (const ob of run.obstacles) {
        if (ob.shape.kind !== 'disc') continue;
        const r = ob.shape.radius + run.range;
        if (ob.x + r > x0 && ob.x - r < x1 && ob.y + r > y0 && ob.y - r < y1 && 2 * r < Math.max(x1 - x0, y1 - y0)) add(ob.x, ob.y, r);
      }
    // The room round the action: every static wall, box or polygon, and the map's cells,
    // whose extent meets the action's, whole (so a lab's walls are all in view).
    const ax0 = x0, ay0 = y0, ax1 = x1, ay1 = y1;
    const room = (bx0, by0, bx1, by1) => {
      if (bx1 >= ax0 && bx0 <= ax1 && by1 >= ay0 && by0 <= ay1) { add(bx0, by0, 0); add(bx1, by1, 0); }
    };
    for (const run of runs) {
      for (const ob of run.obstacles) {
        if (ob.dynamic >= 0 || ob.shape.kind === 'disc') continue;
        const pts = ob.shape.kind === 'wall' ? ob.shape.points : ob.shape.vertices || [];
        const grow = ob.shape.kind === 'wall' ? ob.shape.thickness / 2 : 0;
        let bx0 = Infinity, by0 = Infinity, bx1 = -Infinity, by1 = -Infinity;
        for (const v of pts) {
          bx0 = Math.min(bx0, ob.x + v[0] - grow); by0 = Math.min(by0, ob.y + v[1] - grow);
          bx1 = Math.max(bx1, ob.x + v[0] + grow); by1 = Math.max(by1, ob.y + v[1] + grow);
        }
        if (isFinite(bx0)) room(bx0, by0, bx1, by1);
      }
      let mx0 = Infinity, my0 = Infinity, mx1 = -Infinity, my1 = -Infinity;
      for (let q = 0; q + 3 < run.mapRects.length; q += 4) {
        mx0 = Math.min(mx0, run.mapRects[q]); my0 = Math.min(my0, run.mapRects[q + 1]);
        mx1 = Math.max(mx1, run.mapRects[q + 2]); my1 = Math.max(my1, run.mapRects[q + 3]);
      }
      if (isFinite(mx0)) room(mx0, my0, mx1, my1);
    }
    if (!isFinite(x0)) { x0 = -1; y0 = -1; x1 = 1; y1 = 1; }
    const pad = 0.06 * Math.max(x1 - x0, y1 - y0, 1);
    setView(x0 - pad, y0 - pad, x1 + pad, y1 + pad);
  }
  function setView(x0, y0, x1, y1) {
    const p = panels[0];
    const s = Math.min(p.w / Math.max(1e-9, x1 - x0), p.h / Math.max(1e-9, y1 - y0));
    state.view = { cx: (x0 + x1) / 2, cy: (y0 + y1) / 2, s };
    invalidate();
  }
  const toPx = (p, x, y) => [p.w / 2 + (x - state.view.cx) * state.view.s, p.h / 2 - (y - state.view.cy) * state.view.s];
  const toWorld = (p, X, Y) => [state.view.cx + (X - p.w / 2) / state.view.s, state.view.cy - (Y - p.h / 2) / state.view.s];

  function layout() {
    const width = scenes.clientWidth;
    const each = Math.max(120, Math.floor((width - 8 * (panels.length - 1)) / panels.length) - 2);
    const h = Math.max(160, Math.min(Math.round(each * 0.62), Math.round(window.innerHeight * 0.58)));
    const dpr = window.devicePixelRatio || 1;
    for (const p of panels) {
      p.w = each; p.h = h;
      p.canvas.style.width = each + 'px'; p.canvas.style.height = h + 'px';
      p.canvas.width = Math.round(each * dpr); p.canvas.height = Math.round(h * dpr);
      p.dpr = dpr;
      p.staticKey = ''; p.trailKey = ''; p.trail = null;  // a new size: no old layer to move
    }
    const cw = Math.max(200, Math.floor((chartBox.clientWidth - 12) / 2));
    for (const c of charts) {
      c.w = cw; c.h = 150;
      c.canvas.style.height = c.h + 'px';
      c.canvas.width = Math.round(cw * dpr); c.canvas.height = Math.round(c.h * dpr);
      c.dpr = dpr;
      c.image = null;
    }
  }

  // ---- drawing --------------------------------------------------------------------------
  function layerCanvas(p) {
    const c = document.createElement('canvas');
    c.width = p.canvas.width; c.height = p.canvas.height;
    const ctx = c.getContext('2d');
    ctx.setTransform(p.dpr, 0, 0, p.dpr, 0, 0);
    return { c, ctx };
  }
  function viewKey() { return state.view.cx + ',' + state.view.cy + ',' + state.view.s; }

  function shapePath(ctx, p, ob, x, y, grow) {
    const s = ob.shape, sc = state.view.s;
    if (s.kind === 'disc') {
      const [X, Y] = toPx(p, x, y);
      ctx.moveTo(X + (s.radius + grow) * sc, Y);
      ctx.arc(X, Y, Math.max(0.5, (s.radius + grow) * sc), 0, 2 * Math.PI);
    } else if (s.kind === 'polygon') {
      s.vertices.forEach((v, k) => { const [X, Y] = toPx(p, v[0] + x, v[1] + y); if (k) ctx.lineTo(X, Y); else ctx.moveTo(X, Y); });
      ctx.closePath();
    }
  }
  // An obstacle: filled, outlined; grown by `grow` (its influence range) when asked.
  function drawObstacle(ctx, p, ob, x, y, grow, fill, stroke) {
    const s = ob.shape, sc = state.view.s;
    ctx.lineJoin = 'round'; ctx.lineCap = 'round';
    if (s.kind === 'wall') {
      ctx.beginPath();
      s.points.forEach((v, k) => { const [X, Y] = toPx(p, v[0] + x, v[1] + y); if (k) ctx.lineTo(X, Y); else ctx.moveTo(X, Y); });
      if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = Math.max(1.5, (s.thickness + 2 * grow) * sc) + 1.5; ctx.stroke(); }
      ctx.strokeStyle = fill; ctx.lineWidth = Math.max(1, (s.thickness + 2 * grow) * sc); ctx.stroke();
      return;
    }
    ctx.beginPath();
    shapePath(ctx, p, ob, x, y, grow);
    if (s.kind === 'polygon' && grow > 0) { ctx.strokeStyle = fill; ctx.lineWidth = 2 * grow * sc; ctx.stroke(); }
    ctx.fillStyle = fill; ctx.fill();
    if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = 1.2; ctx.stroke(); }
  }

  function drawStatic(p) {
    const run = p.run, { c, ctx } = layerCanvas(p);
    ctx.fillStyle = '#ffffff'; ctx.fillRect(0, 0, p.w, p.h);
    // A grid of 1-2-5 metres, about every 80 px.
    const raw = 80 / state.view.s, mag = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 5, 10].map(m => m * mag).find(v => v >= raw);
    const [wx0, wy1] = toWorld(p, 0, 0), [wx1, wy0] = toWorld(p, p.w, p.h);
    ctx.strokeStyle = C.grid; ctx.lineWidth = 1; ctx.beginPath();
    for (let x = Math.ceil(wx0 / step) * step; x <= wx1; x += step) { const [X] = toPx(p, x, 0); ctx.moveTo(X, 0); ctx.lineTo(X, p.h); }
    for (let y = Math.ceil(wy0 / step) * step; y <= wy1; y += step) { const [, Y] = toPx(p, 0, y); ctx.moveTo(0, Y); ctx.lineTo(p.w, Y); }
    ctx.stroke();
    const a = run.world.arena;
    if (a && a.min) {
      const [X0, Y0] = toPx(p, a.min[0], a.max[1]), [X1, Y1] = toPx(p, a.max[0], a.min[1]);
      ctx.strokeStyle = C.axis; ctx.setLineDash([4, 4]); ctx.strokeRect(X0, Y0, X1 - X0, Y1 - Y0); ctx.setLineDash([]);
    }
    const statics = run.obstacles.filter(o => o.dynamic < 0);
    if (layers.ranges && run.range > 0) {
      for (const ob of statics) drawObstacle(ctx, p, ob, ob.x, ob.y, run.range, C.range, null);
      ctx.fillStyle = C.range;
      for (let q = 0; q + 3 < run.mapRects.length; q += 4) {
        const [X0, Y0] = toPx(p, run.mapRects[q] - run.range, run.mapRects[q + 3] + run.range);
        const [X1, Y1] = toPx(p, run.mapRects[q + 2] + run.range, run.mapRects[q + 1] - run.range);
        ctx.fillRect(X0, Y0, X1 - X0, Y1 - Y0);
      }
    }
    if (layers.obstacles) {
      for (const ob of statics) drawObstacle(ctx, p, ob, ob.x, ob.y, 0, C.obstacle, C.obstacleStroke);
      ctx.fillStyle = C.obstacle;
      for (let q = 0; q + 3 < run.mapRects.length; q += 4) {
        const [X0, Y0] = toPx(p, run.mapRects[q], run.mapRects[q + 3]);
        const [X1, Y1] = toPx(p, run.mapRects[q + 2], run.mapRects[q + 1]);
        ctx.fillRect(X0, Y0, Math.max(0.5, X1 - X0), Math.max(0.5, Y1 - Y0));
      }
    }
    // The goal, where the world put it.
    const g = run.goal.position, [GX, GY] = toPx(p, g[0], g[1]), gr = Math.max(3, (run.goal.tolerance || 0) * state.view.s);
    ctx.strokeStyle = C.goal; ctx.lineWidth = 1.5; ctx.beginPath(); ctx.arc(GX, GY, gr, 0, 2 * Math.PI); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(GX - 5, GY - 5); ctx.lineTo(GX + 5, GY + 5); ctx.moveTo(GX - 5, GY + 5); ctx.lineTo(GX + 5, GY - 5); ctx.stroke();
    // The axis numbers last, on a white band along the bottom and the left edge, so that
    // no wall or map cell hides them.
    ctx.font = '11px sans-serif';
    ctx.fillStyle = 'rgba(255, 255, 255, 0.85)';
    ctx.fillRect(0, p.h - 15, p.w, 15);
    let left = 0;
    for (let y = Math.ceil(wy0 / step) * step; y <= wy1; y += step) left = Math.max(left, ctx.measureText(+y.toFixed(6) + '').width);
    ctx.fillRect(0, 0, left + 5, p.h - 15);
    ctx.fillStyle = '#666';
    for (let x = Math.ceil(wx0 / step) * step; x <= wx1; x += step) { const [X] = toPx(p, x, 0); if (X > left + 5) ctx.fillText(+x.toFixed(6) + '', X + 2, p.h - 3); }
    for (let y = Math.ceil(wy0 / step) * step; y <= wy1; y += step) { const [, Y] = toPx(p, 0, y); if (Y < p.h - 15) ctx.fillText(+y.toFixed(6) + '', 2, Y - 2); }
    p.staticLayer = c;
    p.staticKey = viewKey() + JSON.stringify([layers.obstacles, layers.ranges]);
  }

  // Trails of states [from, k] as lines into ctx, in the current view.
  function strokeTrails(p, ctx, from, k) {
    const run = p.run;
    ctx.lineWidth = 1.3; ctx.lineJoin = 'round';
    for (const leaderPass of [false, true]) {
      ctx.beginPath();
      for (let i = 0; i < run.n; i++) {
        if ((i === run.index0) !== leaderPass) continue;
        let [X, Y] = toPx(p, run.x(from, i), run.y(from, i));
        ctx.moveTo(X, Y);
        for (let q = from + 1; q <= k; q++) {
          [X, Y] = toPx(p, run.x(q, i), run.y(q, i));
          ctx.lineTo(X, Y);
        }
      }
      ctx.strokeStyle = leaderPass ? C.leaderTrail : C.trail;
      ctx.stroke();
    }
  }

  // Trails up to state k, drawn into their own layer; only the new part when time runs on.
  // While a zoom or pan goes on (SETTLE_MS since the last move), the layer drawn before
  // it is shown moved and scaled to the new view instead of being drawn again; the layer
  // is drawn afresh once the view rests. Returns how to place the layer on the panel.
  function drawTrails(p, k) {
    const key = viewKey();
    if (p.trail && p.trailKey !== key && k >= p.trailUpTo && !state.follow &&
        performance.now() - lastViewMove < SETTLE_MS) {
      const a = p.trailView, v = state.view, r = v.s / a.s;
      return { r, ox: p.w / 2 * (1 - r) + (a.cx - v.cx) * v.s, oy: p.h / 2 * (1 - r) - (a.cy - v.cy) * v.s };
    }
    if (!p.trail || p.trailKey !== key || k < p.trailUpTo) {
      trailLayers++;
      p.trail = layerCanvas(p);
      p.trailKey = key;
      p.trailView = { ...state.view };
      p.trailUpTo = 0;
    }
    if (k > p.trailUpTo) {
      strokeTrails(p, p.trail.ctx, p.trailUpTo, k);
      p.trailUpTo = k;
    }
    return null;
  }

  function drawPanel(p) {
    const run = p.run, ctx = p.ctx, t = state.t, k = run.frameAt(t), sc = state.view.s;
    ctx.setTransform(p.dpr, 0, 0, p.dpr, 0, 0);
    if (p.staticKey !== viewKey() + JSON.stringify([layers.obstacles, layers.ranges])) drawStatic(p);
    ctx.drawImage(p.staticLayer, 0, 0, p.w, p.h);
    if (layers.trails) {
      const moved = drawTrails(p, k);
      if (!moved) {
        ctx.drawImage(p.trail.c, 0, 0, p.w, p.h);
      } else {
        ctx.save();
        ctx.translate(moved.ox, moved.oy);
        ctx.scale(moved.r, moved.r);
        ctx.drawImage(p.trail.c, 0, 0, p.w, p.h);
        ctx.restore();
        if (k > p.trailUpTo) strokeTrails(p, ctx, p.trailUpTo, k);  // what time added since, in the new view
      }
    }
    // Moving, added and removed obstacles where this state has them.
    for (const ob of run.obstacles) {
      if (ob.dynamic < 0) continue;
      const at = run.obstacleAt(ob, k);
      if (!at.present) continue;
      if (layers.ranges && run.range > 0) drawObstacle(ctx, p, ob, at.x, at.y, run.range, C.range, null);
      if (layers.obstacles) drawObstacle(ctx, p, ob, at.x, at.y, 0, C.obstacle, C.obstacleStroke);
    }
    if (layers.escapes && run.escapes.length) {
      ctx.beginPath();
      for (const e of run.escapes) {
        if (e.t > t + 1e-9) continue;
        const [X, Y] = toPx(p, e.x, e.y);
        ctx.moveTo(X + e.radius * sc, Y); ctx.arc(X, Y, e.radius * sc, 0, 2 * Math.PI);
      }
      ctx.fillStyle = C.escape; ctx.fill(); ctx.strokeStyle = C.escapeStroke; ctx.lineWidth = 1; ctx.stroke();
    }
    const removed = i => run.failMode[i] === 'remove' && run.failAt[i] <= t + 1e-9;
    const failed = i => run.failAt[i] <= t + 1e-9;
    const lead = run.leaderAt(t);
    const P = new Array(run.n);
    for (let i = 0; i < run.n; i++) P[i] = toPx(p, run.x(k, i), run.y(k, i));
    // Communication links: within range (a grid of cells one range wide) or the fixed edges.
    if (layers.comm && run.hasComm) {
      const cut = run.cutLinks(t);
      ctx.beginPath();
      const link = (i, j) => { ctx.moveTo(P[i][0], P[i][1]); ctx.lineTo(P[j][0], P[j][1]); };
      const cutPairs = [];
      if (run.commEdges) {
        for (const [a, b] of run.commEdges) {
          if (a === undefined || b === undefined || removed(a) || removed(b)) continue;
          if (cut.has(Math.min(a, b) + ',' + Math.max(a, b))) cutPairs.push([a, b]); else link(a, b);
        }
      } else {
        const R = run.commRange, cells = new Map();
        for (let i = 0; i < run.n; i++) {
          if (removed(i)) continue;
          const key = Math.floor(run.x(k, i) / R) + ',' + Math.floor(run.y(k, i) / R);
          if (!cells.has(key)) cells.set(key, []);
          cells.get(key).push(i);
        }
        for (let i = 0; i < run.n; i++) {
          if (removed(i)) continue;
          const cx = Math.floor(run.x(k, i) / R), cy = Math.floor(run.y(k, i) / R);
          for (let dx = -1; dx <= 1; dx++) for (let dy = -1; dy <= 1; dy++) {
            for (const j of cells.get((cx + dx) + ',' + (cy + dy)) || []) {
              if (j <= i) continue;
              if (Math.hypot(run.x(k, i) - run.x(k, j), run.y(k, i) - run.y(k, j)) > R) continue;
              if (cut.has(i + ',' + j)) cutPairs.push([i, j]); else link(i, j);
            }
          }
        }
      }
      ctx.strokeStyle = C.comm; ctx.lineWidth = 1; ctx.stroke();
      if (cutPairs.length) {
        ctx.beginPath(); for (const [a, b] of cutPairs) link(a, b);
        ctx.setLineDash([4, 3]); ctx.strokeStyle = C.cut; ctx.stroke(); ctx.setLineDash([]);
      }
    }
    // The slots r_i and the virtual body.
    if (layers.slots && run.slots) {
      ctx.beginPath();
      for (let i = 0; i < run.n; i++) {
        const sx = run.slots[(k * run.n + i) * 2], sy = run.slots[(k * run.n + i) * 2 + 1];
        if (!isFinite(sx) || !isFinite(sy)) continue;
        const [X, Y] = toPx(p, sx, sy), r = Math.max(2, run.radius[i] * sc);
        ctx.moveTo(X + r, Y); ctx.arc(X, Y, r, 0, 2 * Math.PI);
      }
      ctx.strokeStyle = C.slot; ctx.lineWidth = 1; ctx.stroke();
    }
    // The path, dashed in the leader's red, and the carrot the goal term points at.
    p.pathDrawn = null;
    if (layers.path && run.paths.length) {
      const q = run.paths[run.planAt[k]];
      ctx.beginPath();
      q.forEach((v, m) => { const [X, Y] = toPx(p, v[0], v[1]); if (m) ctx.lineTo(X, Y); else ctx.moveTo(X, Y); });
      ctx.setLineDash([6, 4]); ctx.strokeStyle = C.path; ctx.lineWidth = 1.5; ctx.stroke(); ctx.setLineDash([]);
      p.pathDrawn = { plan: run.planAt[k], points: q.length, carrot: null };
      if (run.carrot && isFinite(run.carrot[k * 3 + 1])) {
        const [X, Y] = toPx(p, run.carrot[k * 3 + 1], run.carrot[k * 3 + 2]);
        ctx.beginPath(); ctx.moveTo(X + 5, Y); ctx.lineTo(X, Y + 5); ctx.lineTo(X - 5, Y); ctx.lineTo(X, Y - 5); ctx.closePath();
        ctx.fillStyle = '#ffffff'; ctx.fill(); ctx.strokeStyle = C.carrot; ctx.lineWidth = 1.5; ctx.stroke();
        p.pathDrawn.carrot = { x: run.carrot[k * 3 + 1], y: run.carrot[k * 3 + 2], px: X, py: Y };
      }
    }
    let bodyDrawn = null;
    if (layers.body && run.ref && run.ref[k * 3 + 2] > 0.5) {
      const [X, Y] = toPx(p, run.ref[k * 3], run.ref[k * 3 + 1]);
      ctx.strokeStyle = C.body; ctx.lineWidth = 2; ctx.beginPath();
      ctx.moveTo(X - 7, Y); ctx.lineTo(X + 7, Y); ctx.moveTo(X, Y - 7); ctx.lineTo(X, Y + 7); ctx.stroke();
      ctx.beginPath(); ctx.arc(X, Y, 4, 0, 2 * Math.PI); ctx.stroke();
      bodyDrawn = { x: run.ref[k * 3], y: run.ref[k * 3 + 1], px: X, py: Y };
    }
    // Leader links.
    const leaderIndex = lead.virtual ? -1 : lead.index;
    if (layers.links && run.n > 1) {
      const from = leaderIndex >= 0 ? P[leaderIndex] : bodyDrawn ? [bodyDrawn.px, bodyDrawn.py] : null;
      if (from) {
        ctx.beginPath();
        for (let i = 0; i < run.n; i++) {
          if (i === leaderIndex || failed(i)) continue;
          ctx.moveTo(from[0], from[1]); ctx.lineTo(P[i][0], P[i][1]);
        }
        ctx.strokeStyle = C.link; ctx.lineWidth = 0.8; ctx.stroke();
      }
    }
    // Robots: followers, failed robots, the leader; headings on top.
    const drawn = [];
    const disc = (path, i) => { const r = Math.max(2, run.radius[i] * sc); path.moveTo(P[i][0] + r, P[i][1]); path.arc(P[i][0], P[i][1], r, 0, 2 * Math.PI); };
    const followers = new Path2D(), leaders = new Path2D(), down = new Path2D(), crosses = new Path2D(), heads = new Path2D();
    for (let i = 0; i < run.n; i++) {
      if (removed(i)) { drawn.push({ name: run.robots[i], x: run.x(k, i), y: run.y(k, i), px: P[i][0], py: P[i][1], role: 'removed' }); continue; }
      const role = failed(i) ? 'failed' : i === leaderIndex ? 'leader' : 'follower';
      disc(role === 'failed' ? down : role === 'leader' ? leaders : followers, i);
      const r = Math.max(2, run.radius[i] * sc);
      if (role === 'failed') {
        const d = r * 0.7;
        crosses.moveTo(P[i][0] - d, P[i][1] - d); crosses.lineTo(P[i][0] + d, P[i][1] + d);
        crosses.moveTo(P[i][0] - d, P[i][1] + d); crosses.lineTo(P[i][0] + d, P[i][1] - d);
      }
      let heading = null;
      if (run.theta) heading = run.theta[k * run.n + i];
      else {
        const vx = run.vel[(k * run.n + i) * 2], vy = run.vel[(k * run.n + i) * 2 + 1];
        if (Math.hypot(vx, vy) > 1e-3) heading = Math.atan2(vy, vx);
      }
      if (heading !== null && r >= 3) {
        const c = Math.cos(heading), s = -Math.sin(heading);
        heads.moveTo(P[i][0] + c * r * 0.45, P[i][1] + s * r * 0.45);
        heads.lineTo(P[i][0] + c * r * 1.5, P[i][1] + s * r * 1.5);
      }
      drawn.push({ name: run.robots[i], x: run.x(k, i), y: run.y(k, i), px: P[i][0], py: P[i][1], r, role, heading });
    }
    ctx.lineWidth = 1;
    ctx.fillStyle = C.follower; ctx.fill(followers); ctx.strokeStyle = C.followerStroke; ctx.stroke(followers);
    ctx.fillStyle = C.failed; ctx.fill(down); ctx.strokeStyle = C.failedStroke; ctx.stroke(down);
    ctx.strokeStyle = '#ffffff'; ctx.lineWidth = 1.4; ctx.stroke(crosses);
    ctx.lineWidth = 1;
    ctx.fillStyle = C.leader; ctx.fill(leaders); ctx.strokeStyle = C.leaderStroke; ctx.stroke(leaders);
    if (layers.headings) { ctx.strokeStyle = C.heading; ctx.lineWidth = 1.2; ctx.stroke(heads); }
    // Contacts where and when they began.
    const contactsDrawn = [];
    if (layers.contacts && run.contacts.length) {
      ctx.strokeStyle = C.contact; ctx.lineWidth = 2; ctx.beginPath();
      for (const c of run.contacts) {
        if (c.t > t + 1e-9) continue;
        const [X, Y] = toPx(p, c.x, c.y);
        ctx.moveTo(X + 6, Y); ctx.arc(X, Y, 6, 0, 2 * Math.PI);
        ctx.moveTo(X - 4, Y - 4); ctx.lineTo(X + 4, Y + 4); ctx.moveTo(X - 4, Y + 4); ctx.lineTo(X + 4, Y - 4);
        contactsDrawn.push({ t: c.t, x: c.x, y: c.y, px: X, py: Y });
      }
      ctx.stroke();
    }
    // Names, the followed and the hovered robot.
    ctx.font = '11px sans-serif'; ctx.fillStyle = '#222';
    for (const d of drawn) {
      if (d.role === 'removed') continue;
      const hl = (state.follow && state.follow.run === run.index && state.follow.name === d.name) ||
        (state.hover && state.hover.run === run.index && state.hover.name === d.name);
      if (layers.names || hl) ctx.fillText(d.name, d.px + d.r + 3, d.py - d.r - 2);
      if (hl) { ctx.strokeStyle = '#000'; ctx.lineWidth = 1.5; ctx.beginPath(); ctx.arc(d.px, d.py, d.r + 3, 0, 2 * Math.PI); ctx.stroke(); }
    }
    ctx.fillStyle = '#333'; ctx.font = '12px sans-serif';
    ctx.fillText('t = ' + run.t[k].toFixed(2) + ' s', 8, 16);
    p.drawn = drawn;
    p.frame = k;
    p.body = bodyDrawn;
    p.contactsDrawn = contactsDrawn;
    p.obstaclesDrawn = run.obstacles.filter(o => o.dynamic >= 0).map(ob => {
      const at = run.obstacleAt(ob, k), [X, Y] = toPx(p, at.x, at.y);
      return { name: ob.name, x: at.x, y: at.y, present: at.present, px: X, py: Y };
    });
  }

  // ---- charts -------------------------------------------------------------------------
  function chartScale(c) {
    let y0 = Infinity, y1 = -Infinity;
    for (const run of runs) for (const v of run.series[c.key]) if (v !== null) { y0 = Math.min(y0, v); y1 = Math.max(y1, v); }
    if (!isFinite(y0)) return null;
    if (y1 - y0 < 1e-9) { y1 = y0 + 1; }
    y0 = Math.min(0, y0);
    return { x0: 0, x1: Math.max(tEnd, 1e-9), y0, y1: y1 + 0.05 * (y1 - y0) };
  }
  function drawChartImage(c) {
    const img = document.createElement('canvas');
    img.width = c.canvas.width; img.height = c.canvas.height;
    const ctx = img.getContext('2d');
    ctx.setTransform(c.dpr, 0, 0, c.dpr, 0, 0);
    ctx.fillStyle = '#fff'; ctx.fillRect(0, 0, c.w, c.h);
    const sc = chartScale(c);
    const box = { x0: 44, y0: 16, x1: c.w - 8, y1: c.h - 22 };
    c.box = box; c.scale = sc;
    ctx.fillStyle = '#333'; ctx.font = '12px sans-serif'; ctx.fillText(c.label, box.x0, 12);
    ctx.strokeStyle = '#999'; ctx.lineWidth = 1; ctx.strokeRect(box.x0, box.y0, box.x1 - box.x0, box.y1 - box.y0);
    if (!sc) {
      const why = c.key === 'shape_error' || c.key === 'tracking_error' ? 'no formation block in these worlds, so no shape to measure'
        : 'no such pair in these worlds';
      ctx.fillStyle = '#888'; ctx.fillText(why, box.x0 + 8, (box.y0 + box.y1) / 2);
      c.image = img;
      return;
    }
    const X = t => box.x0 + ((t - sc.x0) / (sc.x1 - sc.x0)) * (box.x1 - box.x0);
    const Y = v => box.y1 - ((v - sc.y0) / (sc.y1 - sc.y0)) * (box.y1 - box.y0);
    ctx.font = '11px sans-serif'; ctx.fillStyle = '#666';
    for (let q = 0; q <= 4; q++) {
      const v = sc.y0 + (q / 4) * (sc.y1 - sc.y0), y = Y(v);
      ctx.fillText(+v.toPrecision(3) + '', 2, y + 3);
      ctx.strokeStyle = '#f0f0f0'; ctx.beginPath(); ctx.moveTo(box.x0, y); ctx.lineTo(box.x1, y); ctx.stroke();
    }
    for (let q = 0; q <= 5; q++) {
      const t = (q / 5) * sc.x1, text = +t.toPrecision(3) + ' s';
      ctx.textAlign = q === 0 ? 'left' : q === 5 ? 'right' : 'center';
      ctx.fillText(text, X(t), c.h - 8);
    }
    ctx.textAlign = 'left';
    for (const run of runs) {
      const tt = run.series.t, vv = run.series[c.key];
      ctx.beginPath();
      let on = false;
      for (let q = 0; q < tt.length; q++) {
        if (vv[q] === null) { on = false; continue; }
        if (on) ctx.lineTo(X(tt[q]), Y(vv[q])); else ctx.moveTo(X(tt[q]), Y(vv[q]));
        on = true;
      }
      ctx.strokeStyle = run.colour; ctx.lineWidth = 1.5; ctx.stroke();
    }
    c.image = img;
  }
  function drawChart(c) {
    if (!c.image) drawChartImage(c);
    const ctx = c.canvas.getContext('2d');
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(c.image, 0, 0);
    if (!c.scale) return;
    ctx.setTransform(c.dpr, 0, 0, c.dpr, 0, 0);
    const x = c.box.x0 + (state.t / (c.scale.x1 - c.scale.x0)) * (c.box.x1 - c.box.x0);
    ctx.strokeStyle = '#000'; ctx.lineWidth = 1; ctx.beginPath(); ctx.moveTo(x, c.box.y0); ctx.lineTo(x, c.box.y1); ctx.stroke();
  }

  // ---- the loop -------------------------------------------------------------------------
  let dirty = true;
  function invalidate() { dirty = true; }
  // A zoom or pan: redraw now with the trails moved, and again once the view has rested.
  const SETTLE_MS = 150;
  let lastViewMove = -Infinity, settleTimer = null, trailLayers = 0;
  function viewMoved() {
    lastViewMove = performance.now();
    invalidate();
    clearTimeout(settleTimer);
    settleTimer = setTimeout(invalidate, SETTLE_MS + 10);
  }
  function draw() {
    const start = performance.now();
    if (state.follow) {
      const run = runs[state.follow.run], i = run.byName.get(state.follow.name), k = run.frameAt(state.t);
      if (i !== undefined) { state.view.cx = run.x(k, i); state.view.cy = run.y(k, i); }
    }
    for (const p of panels) drawPanel(p);
    for (const c of charts) drawChart(c);
    timeLabel.textContent = 't = ' + state.t.toFixed(2) + ' / ' + tEnd.toFixed(2) + ' s' + (state.follow ? '  following ' + state.follow.name : '');
    slider.value = String(Math.round((state.t / Math.max(tEnd, 1e-9)) * 100000));
    bPlay.textContent = state.playing ? '\u275a\u275a' : '\u25b6';
    lastDrawMs = performance.now() - start;
    drawTimes.push(lastDrawMs);
    if (drawTimes.length > 600) drawTimes.shift();
    drawCount++;
    if (firstFrameMs === null) firstFrameMs = performance.now();
    dirty = false;
  }
  let lastTick = null;
  function tick(now) {
    if (state.playing) {
      if (lastTick !== null) {
        state.t = Math.min(tEnd, state.t + ((now - lastTick) / 1000) * state.speed);
        if (state.t >= tEnd) state.playing = false;
      }
      lastTick = now;
      dirty = true;
    } else {
      lastTick = null;
    }
    if (dirty) draw();
    requestAnimationFrame(tick);
  }

  function seek(t) { state.t = Math.max(0, Math.min(tEnd, t)); invalidate(); }
  function stepBy(d) {
    const k = master.frameAt(state.t) + d;
    seek(master.t[Math.max(0, Math.min(master.T - 1, k))]);
  }
  function setSpeed(s) { state.speed = s; speedSel.value = String(s); }
  function play() { if (state.t >= tEnd) state.t = 0; state.playing = true; lastTick = null; invalidate(); }
  function pause() { state.playing = false; invalidate(); }
  function zoomAt(p, X, Y, factor) {
    const [wx, wy] = toWorld(p, X, Y);
    state.view.s *= factor;
    state.view.cx = wx - (X - p.w / 2) / state.view.s;
    state.view.cy = wy + (Y - p.h / 2) / state.view.s;
    state.follow = null;
    viewMoved();
  }

  bPlay.addEventListener('click', () => (state.playing ? pause() : play()));
  bBack.addEventListener('click', () => { pause(); stepBy(-1); });
  bFwd.addEventListener('click', () => { pause(); stepBy(1); });
  bFit.addEventListener('click', () => { state.follow = null; fitView(); });
  speedSel.addEventListener('change', () => setSpeed(+speedSel.value));
  slider.addEventListener('input', () => seek((+slider.value / 100000) * tEnd));

  // The run's events on the slider, in the run's colour.
  for (const run of runs)
    for (const e of run.events) {
      if (e.event === 'recovered') continue;
      el('span', { style: 'left:' + ((e.t / Math.max(tEnd, 1e-9)) * 100) + '%;background:' + run.colour, title: run.name + ': ' + e.t.toFixed(2) + ' s ' + e.event + ' ' + e.subject + (e.detail ? ' (' + e.detail + ')' : '') }, ticks);
    }

  function robotUnder(p, X, Y) {
    let best = null, bd = Infinity;
    for (const d of p.drawn) {
      if (d.role === 'removed') continue;
      const dist = Math.hypot(d.px - X, d.py - Y);
      if (dist <= Math.max(d.r, 5) + 2 && dist < bd) { best = d; bd = dist; }
    }
    return best;
  }
  function showTip(p, d, clientX, clientY) {
    const run = p.run, k = p.frame, i = run.byName.get(d.name);
    const vx = run.vel[(k * run.n + i) * 2], vy = run.vel[(k * run.n + i) * 2 + 1];
    const ux = run.cmd[(k * run.n + i) * 2], uy = run.cmd[(k * run.n + i) * 2 + 1];
    const cl = run.clearance(k, i, state.t);
    const num = (key, v, d) => ['span', fmt(v, d), { 'data-k': key }];
    tip.textContent = '';
    rich(tip, [['b', d.name], ' (' + d.role + (run.failMode[i] && run.failAt[i] <= state.t ? ', ' + run.failMode[i] : '') + '), ' + run.name,
      ['br', ''], 't = ', num('t', run.t[k]), ' s',
      ['br', ''], 'position ', num('x', d.x, 3), ', ', num('y', d.y, 3), ' m',
      ['br', ''], 'velocity ', num('vx', vx, 3), ', ', num('vy', vy, 3), ' m/s (|v| ' + fmt(Math.hypot(vx, vy), 3) + ')',
      ['br', ''], 'command ', num('ux', ux, 3), ', ', num('uy', uy, 3), ' m/s\u00b2 (|u| ' + fmt(Math.hypot(ux, uy), 3) + ')',
      ['br', ''], 'clearance ', num('clearance_robot', cl.robot, 3), ' m to robots, ', num('clearance_obstacle', cl.obstacle, 3), ' m to obstacles']);
    tip.style.display = 'block';
    tip.style.left = (clientX + 14) + 'px';
    tip.style.top = (clientY + 12) + 'px';
  }

  for (const p of panels) {
    let drag = null;
    p.canvas.addEventListener('wheel', ev => {
      ev.preventDefault();
      const r = p.canvas.getBoundingClientRect();
      zoomAt(p, ev.clientX - r.left, ev.clientY - r.top, Math.exp(-ev.deltaY * 0.0015));
    }, { passive: false });
    p.canvas.addEventListener('pointerdown', ev => {
      drag = { x: ev.clientX, y: ev.clientY, cx: state.view.cx, cy: state.view.cy, moved: false };
      p.canvas.setPointerCapture(ev.pointerId);
    });
    p.canvas.addEventListener('pointermove', ev => {
      const r = p.canvas.getBoundingClientRect();
      if (drag && (drag.moved || Math.hypot(ev.clientX - drag.x, ev.clientY - drag.y) > 3)) {
        drag.moved = true;
        p.canvas.classList.add('dragging');
        state.follow = null;
        state.view.cx = drag.cx - (ev.clientX - drag.x) / state.view.s;
        state.view.cy = drag.cy + (ev.clientY - drag.y) / state.view.s;
        tip.style.display = 'none';
        viewMoved();
        return;
      }
      const d = robotUnder(p, ev.clientX - r.left, ev.clientY - r.top);
      const was = state.hover;
      state.hover = d ? { run: p.run.index, name: d.name } : null;
      if (d) showTip(p, d, ev.clientX, ev.clientY); else tip.style.display = 'none';
      if ((was && was.name) !== (state.hover && state.hover.name)) invalidate();
    });
    p.canvas.addEventListener('pointerup', ev => {
      p.canvas.classList.remove('dragging');
      const r = p.canvas.getBoundingClientRect();
      if (drag && !drag.moved) {
        const d = robotUnder(p, ev.clientX - r.left, ev.clientY - r.top);
        state.follow = d ? { run: p.run.index, name: d.name } : null;
        invalidate();
      }
      drag = null;
    });
    p.canvas.addEventListener('pointerleave', () => { tip.style.display = 'none'; if (state.hover) { state.hover = null; invalidate(); } });
  }
  for (const c of charts)
    c.canvas.addEventListener('click', ev => {
      if (!c.box || !c.scale) return;
      const r = c.canvas.getBoundingClientRect();
      const x = ev.clientX - r.left;
      seek(((x - c.box.x0) / (c.box.x1 - c.box.x0)) * (c.scale.x1 - c.scale.x0));
    });
  document.addEventListener('keydown', ev => {
    if (ev.target && (ev.target.tagName === 'INPUT' && ev.target.type !== 'range' || ev.target.tagName === 'SELECT')) return;
    const p = panels[0];
    if (ev.key === ' ') { ev.preventDefault(); state.playing ? pause() : play(); }
    else if (ev.key === 'ArrowRight') { ev.preventDefault(); pause(); stepBy(1); }
    else if (ev.key === 'ArrowLeft') { ev.preventDefault(); pause(); stepBy(-1); }
    else if (ev.key === 'ArrowUp') { ev.preventDefault(); setSpeed(SPEEDS[Math.min(SPEEDS.length - 1, SPEEDS.indexOf(state.speed) + 1)]); invalidate(); }
    else if (ev.key === 'ArrowDown') { ev.preventDefault(); setSpeed(SPEEDS[Math.max(0, SPEEDS.indexOf(state.speed) - 1)]); invalidate(); }
    else if (ev.key === '+' || ev.key === '=') zoomAt(p, p.w / 2, p.h / 2, 1.25);
    else if (ev.key === '-' || ev.key === '_') zoomAt(p, p.w / 2, p.h / 2, 0.8);
    else if (ev.key === '0') { state.follow = null; fitView(); }
    else if (ev.key === 'f' || ev.key === 'F') { state.follow = null; invalidate(); }
  });
  window.addEventListener('resize', () => { const v = { ...state.view }; layout(); state.view = v; invalidate(); });

  layout();
  fitView();
  draw();
  requestAnimationFrame(tick);

  // ---- for tests and scripts ------------------------------------------------------------
  window.formationView = {
    ready: true,
    runs: runs.map(r => r.name),
    end: tEnd,
    time: () => state.t,
    seek: t => { seek(t); draw(); },
    play, pause,
    playing: () => state.playing,
    speed: () => state.speed,
    setSpeed: s => { setSpeed(s); invalidate(); },
    setView: (x0, y0, x1, y1) => { state.follow = null; setView(x0, y0, x1, y1); draw(); },
    view: () => ({ cx: state.view.cx, cy: state.view.cy, scale: state.view.s, width: panels[0].w, height: panels[0].h }),
    toPixel: (x, y) => toPx(panels[0], x, y),
    toWorld: (X, Y) => toWorld(panels[0], X, Y),
    panel: k => { const r = panels[k].canvas.getBoundingClientRect(); return { left: r.left, top: r.top, width: r.width, height: r.height }; },
    chart: key => { const c = charts.find(q => q.key === key); const r = c.canvas.getBoundingClientRect(); return { left: r.left, top: r.top, box: c.box, x1: c.scale && c.scale.x1 }; },
    robots: k => panels[k].drawn.map(d => ({ ...d })),
    frame: k => panels[k].frame,
    frameTime: k => panels[k].run.t[panels[k].frame],
    body: k => panels[k].body,
    path: k => panels[k].pathDrawn,
    contacts: k => panels[k].contactsDrawn,
    obstacles: k => panels[k].obstaclesDrawn,
    layers: () => ({ ...layers }),
    setLayer: (name, on) => { const cb = document.getElementById('layer-' + name); cb.checked = on; layers[name] = on; draw(); },
    following: () => (state.follow ? state.follow.name : null),
    redraw: () => draw(),
    stats: () => ({ draws: drawCount, last_ms: lastDrawMs, first_frame_ms: firstFrameMs, times: drawTimes.slice(), trail_layers: trailLayers }),
    zoom: factor => { zoomAt(panels[0], panels[0].w / 2, panels[0].h / 2, factor); draw(); },
    stride: DATA.stride
  };
})();
