// SPDX-License-Identifier: Apache-2.0
// The world panel of the live page (the paper's graphic simulation), drawn from the samples the cell's devices
// send and nothing else: the mobile robot's pose, its planned path and subgoals (a mobile device's
// `pose_estimate`, `route`, `route_point`, `subgoal`), the station table with the parts the camera sees
// (vision's `view_min`, `view_max`, `parts`, `detection`, `part_pose`), the arm's fingertips over it and its
// gripper (`tool_on_table`, the signal `DEVICE.holding`), and the parts on the robot (`summary.parts_loaded`
// less `summary.parts_delivered`). A panel no device feeds is not shown.
'use strict';

const cellnetWorld = (() => {
  const TRAIL_KEPT = 400; // poses of the robot kept for its trail
  const TRACK_KEPT = 2000; // (pose, distance to the path) pairs kept for the tests
  const MAX_ROUTE_POINTS = 64; // the mobile robot samples at most this many points of a plan (mobile_device.cpp)
  const SVG = 'http://www.w3.org/2000/svg';
  const PART = { length: 40, width: 20 }; // the trace keeps a detection's x, y and angle, not its size

  const fresh = () => ({
    robot: null, // {x, y, theta} mm, rad
    trail: [], // [x, y] of the robot, oldest first
    route: null, // {count, goal: [x, y], points: [[x, y], ...]}
    subgoal: null, // {x, y, index}
    view: { min: null, max: null }, // the camera's view of the table, mm
    parts: [], // the last look's detections: {x, y, angle}
    nextPart: null, // {x, y, angle, id}: the part vision handed on
    tool: null, // {x, y, z} fingertips in the table's frame
    holding: false,
    loaded: 0,
    delivered: 0,
    fed: new Set(), // 'floor', 'station'
    track: [], // {x, y, off}: each robot pose and its distance to the path planned then (mm)
  });
  let state = fresh();

  /// Distance from point p to the polyline `line` (mm).
  function distanceToLine(p, line) {
    let best = Infinity;
    for (let i = 0; i + 1 < line.length; ++i) {
      const [ax, ay] = line[i];
      const [bx, by] = line[i + 1];
      const dx = bx - ax;
      const dy = by - ay;
      const len2 = dx * dx + dy * dy;
      const u = len2 > 0 ? Math.max(0, Math.min(1, ((p[0] - ax) * dx + (p[1] - ay) * dy) / len2)) : 0;
      best = Math.min(best, Math.hypot(p[0] - ax - u * dx, p[1] - ay - u * dy));
    }
    return line.length === 1 ? Math.hypot(p[0] - line[0][0], p[1] - line[0][1]) : best;
  }

  /// The planned path as driven: from where the robot was when it was planned, through its subgoals.
  function routeLine() {
    return state.route ? [state.route.from, ...state.route.points].filter(Boolean) : [];
  }

  /// True when every point of the planned path is known. A page that joins while a path is planned learns
  /// only the latest `route` and `route_point` from the snapshot (of whichever device sampled them last), and a
  /// distance to part of a path, or to another device's, means nothing: only a path seen planned counts.
  function routeComplete() {
    return state.route !== null && state.route.live &&
      state.route.points.filter(Boolean).length === Math.min(state.route.count, MAX_ROUTE_POINTS);
  }

  /// One sample event {device, sample, values, snapshot}: into the world's model (snapshot: the latest value
  /// the page was sent on joining, not a sample as it came).
  function take(e) {
    const v = e.values || [];
    switch (e.sample) {
      case 'pose_estimate': {
        state.robot = { x: v[0], y: v[1], theta: v[2] };
        state.trail.push([v[0], v[1]]);
        if (state.trail.length > TRAIL_KEPT) state.trail.splice(0, state.trail.length - TRAIL_KEPT);
        const line = routeLine();
        if (line.length > 0 && routeComplete()) {
          state.track.push({ x: v[0], y: v[1], off: distanceToLine([v[0], v[1]], line) });
          if (state.track.length > TRACK_KEPT) state.track.splice(0, state.track.length - TRACK_KEPT);
        }
        state.fed.add('floor');
        break;
      }
      case 'route': state.route = { count: v[0], goal: [v[1], v[2]], points: [], live: !e.snapshot,
        from: state.robot ? [state.robot.x, state.robot.y] : null };
        state.subgoal = null;
        state.fed.add('floor'); break;
      case 'route_point': if (state.route) state.route.points[v[2]] = [v[0], v[1]]; break;
      case 'subgoal': state.subgoal = { x: v[0], y: v[1], index: v[2] }; state.fed.add('floor'); break;
      case 'view_min': state.view.min = [v[0], v[1]]; state.fed.add('station'); break;
      case 'view_max': state.view.max = [v[0], v[1]]; state.fed.add('station'); break;
      case 'parts': state.parts = []; state.fed.add('station'); break;
      case 'detection': state.parts.push({ x: v[0], y: v[1], angle: v[2] }); state.fed.add('station'); break;
      case 'part_pose': state.nextPart = { x: v[0], y: v[1], angle: v[2] }; break;
      case 'tool_on_table': state.tool = { x: v[0], y: v[1], z: v[2] }; state.fed.add('station'); break;
      case 'summary.parts_loaded': state.loaded = v[0]; break;
      case 'summary.parts_delivered': state.delivered = v[0]; break;
      default: break;
    }
  }

  /// A signal event: the gripper's `DEVICE.holding`.
  function takeSignal(e) {
    if (/\.holding$/.test(e.signal)) state.holding = Boolean(e.value);
  }

  /// The snapshot's latest value of every sample ("device.sample" -> {values, t}).
  function takeLatest(samples) {
    // route before its points, parts before detections: a snapshot names each once.
    const order = (k) => (/\.(route|parts)$/.test(k) ? 0 : 1);
    for (const key of Object.keys(samples || {}).sort((a, b) => order(a) - order(b))) {
      const dot = key.indexOf('.');
      take({ device: key.slice(0, dot), sample: key.slice(dot + 1), values: samples[key].values, snapshot: true });
    }
  }

  function reset() {
    state = fresh();
  }

  // ---- drawing ------------------------------------------------------------------------------------------------

  function el(tag, attrs, parent) {
    const e = document.createElementNS(SVG, tag);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
    if (parent) parent.append(e);
    return e;
  }

  /// A view box around `points` with a margin; y grows upwards on the floor (mm), downwards on the table.
  function frame(points, margin) {
    const xs = points.map((p) => p[0]);
    const ys = points.map((p) => p[1]);
    const x0 = Math.min(...xs) - margin;
    const y0 = Math.min(...ys) - margin;
    const w = Math.max(Math.max(...xs) - Math.min(...xs) + 2 * margin, 1);
    const h = Math.max(Math.max(...ys) - Math.min(...ys) + 2 * margin, 1);
    return { x0, y0, w, h };
  }

  function drawFloor(svg) {
    const line = routeLine();
    const points = [...state.trail, ...line];
    if (state.route) points.push(state.route.goal);
    if (state.robot) points.push([state.robot.x, state.robot.y]);
    if (points.length === 0) return;
    const f = frame(points, 250);
    const unit = Math.max(f.w, f.h) / 100; // strokes and marks scale with the view
    // Floor y points up: flip it, so the robot turns the way it does.
    svg.setAttribute('viewBox', [f.x0, -(f.y0 + f.h), f.w, f.h].join(' '));
    const g = el('g', { transform: 'scale(1,-1)' }, svg);
    if (line.length > 1) {
      el('polyline', { class: 'route', points: line.map((p) => p.join(',')).join(' '), 'stroke-width': unit * 0.8 }, g);
    }
    (state.route ? state.route.points : []).forEach((p, i) => {
      if (!p) return;
      const current = state.subgoal && state.subgoal.index === i;
      el('circle', { class: 'route-point' + (current ? ' current' : ''), cx: p[0], cy: p[1], r: unit * (current ? 2 : 1.2),
        'data-index': i }, g);
    });
    if (state.route) {
      const [gx, gy] = state.route.goal;
      el('rect', { class: 'goal', x: gx - unit * 2.5, y: gy - unit * 2.5, width: unit * 5, height: unit * 5 }, g);
    }
    if (state.trail.length > 1) {
      el('polyline', { class: 'trail', points: state.trail.map((p) => p.join(',')).join(' '), 'stroke-width': unit * 0.6 }, g);
    }
    if (state.robot) {
      const r = state.robot;
      const s = unit * 4;
      const robot = el('g', { class: 'robot', transform: 'translate(' + r.x + ',' + r.y + ') rotate(' + (r.theta * 180 / Math.PI) + ')',
        'data-x': r.x.toFixed(1), 'data-y': r.y.toFixed(1) }, g);
      el('polygon', { points: [s, 0, -s * 0.7, s * 0.7, -s * 0.7, -s * 0.7].join(' ') }, robot);
    }
  }

  function drawStation(svg) {
    const points = [];
    if (state.view.min && state.view.max) points.push(state.view.min, state.view.max);
    for (const p of state.parts) points.push([p.x, p.y]);
    if (state.tool) points.push([state.tool.x, state.tool.y]);
    if (points.length === 0) return;
    const f = frame(points, 30);
    const unit = Math.max(f.w, f.h) / 100;
    svg.setAttribute('viewBox', [f.x0, f.y0, f.w, f.h].join(' '));
    if (state.view.min && state.view.max) {
      const [x0, y0] = state.view.min;
      const [x1, y1] = state.view.max;
      el('rect', { class: 'table', x: Math.min(x0, x1), y: Math.min(y0, y1), width: Math.abs(x1 - x0), height: Math.abs(y1 - y0) }, svg);
    }
    for (const p of state.parts) {
      const next = state.nextPart && Math.hypot(state.nextPart.x - p.x, state.nextPart.y - p.y) < 1;
      el('rect', { class: 'part' + (next ? ' next' : ''), x: -PART.length / 2, y: -PART.width / 2, width: PART.length,
        height: PART.width, transform: 'translate(' + p.x + ',' + p.y + ') rotate(' + p.angle + ')' }, svg);
    }
    if (state.tool) {
      const t = state.tool;
      el('circle', { class: 'tool' + (state.holding ? ' holding' : ''), cx: t.x, cy: t.y, r: unit * 3,
        'stroke-width': unit * 0.8, 'data-z': t.z.toFixed(0) }, svg);
    }
  }

  function caption(panel) {
    if (panel === 'floor') {
      const r = state.robot;
      const on = Math.max(0, state.loaded - state.delivered);
      return 'mobile robot' + (r ? ' at ' + r.x.toFixed(0) + ', ' + r.y.toFixed(0) + ' mm' : '')
        + (state.subgoal ? ' · subgoal ' + (state.subgoal.index + 1) + ' of ' + (state.route ? state.route.count : '?') : '')
        + ' · parts on it ' + on + ' · delivered ' + state.delivered;
    }
    const t = state.tool;
    return 'station: ' + state.parts.length + ' parts seen'
      + (t ? ' · tool z ' + t.z.toFixed(0) + ' mm, gripper ' + (state.holding ? 'holding' : 'open') : '');
  }

  /// Draws the fed panels into `container` (#world); hides it when no device feeds any.
  function render(container) {
    container.hidden = state.fed.size === 0;
    for (const panel of ['floor', 'station']) {
      const box = container.querySelector('[data-panel="' + panel + '"]');
      box.hidden = !state.fed.has(panel);
      if (box.hidden) continue;
      const svg = box.querySelector('svg');
      svg.replaceChildren();
      if (panel === 'floor') drawFloor(svg); else drawStation(svg);
      box.querySelector('.world-caption').textContent = caption(panel);
    }
  }

  return { take, takeSignal, takeLatest, reset, render, state: () => state };
})();
