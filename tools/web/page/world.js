// SPDX-License-Identifier: Apache-2.0
// The world panel of the live page (the paper's graphic simulation), drawn from the samples the cell's devices
// send and nothing else: per mobile robot (a mobile device's `robot` names it; endpoints of one robot share its
// panel) its pose, its planned path and subgoals (`pose_estimate`, `route`, `route_point`, `subgoal`) and the map
// it plans on (`map`, `obstacle`, `map_row`), the station table with the parts the camera sees
// (vision's `view_min`, `view_max`, `parts`, `detection`, `part_pose`), the arm's fingertips over it and its
// gripper (`tool_on_table`, the signal `DEVICE.holding`), and the parts on the robot (`summary.parts_loaded`
// less `summary.parts_delivered`). A panel no device feeds is not shown.
'use strict';

const cellnetWorld = (() => {
  const TRAIL_KEPT = 400; // poses of the robot kept for its trail
  const TRACK_KEPT = 2000; // (pose, distance to the path) pairs kept for the tests
  const MAX_ROUTE_POINTS = 64; // the mobile robot samples at most this many points of a plan (mobile_device.cpp)
  const SVG = 'http://www.w3.org/2000/svg';
  const FLOOR_SAMPLES = new Set(['pose_estimate', 'route', 'route_point', 'subgoal', 'map', 'obstacle', 'map_row']);
  const PART = { length: 40, width: 20 }; // a detection of a record made before the trace kept its size

  /// One mobile robot's floor.
  const freshFloor = () => ({
    robot: null, // {x, y, theta} mm, rad
    trail: [], // [x, y] of the robot, oldest first
    route: null, // {count, goal: [x, y], points: [[x, y], ...]}
    subgoal: null, // {x, y, index}
    maps: {}, // per device (each trajectory controller plans on a map of its own): {bounds, cell, obstacles, rows}
    track: [], // {x, y, off}: each robot pose and its distance to the path planned then (mm)
  });

  const fresh = () => ({
    floors: {}, // robot key -> freshFloor()
    robotOf: {}, // device -> robot key (a device that never said is robot '0')
    view: { min: null, max: null }, // the camera's view of the table, mm
    parts: [], // the last look's detections: {x, y, angle, length, width}
    nextPart: null, // {x, y, angle, id}: the part vision handed on
    tool: null, // {x, y, z} fingertips in the table's frame
    holding: false,
    loaded: 0,
    delivered: 0,
    fed: new Set(), // 'station'; floors are fed when they are in `floors`
  });
  let state = fresh();

  /// The floor of the robot `device` drives, made on its first sample.
  function floorOf(device) {
    const key = state.robotOf[device] || '0';
    if (!state.floors[key]) state.floors[key] = freshFloor();
    return state.floors[key];
  }

  /// The map `device` sends, on `floor`.
  function mapOf(floor, device) {
    if (!floor.maps[device]) floor.maps[device] = { bounds: null, cell: 0, obstacles: [], rows: {} };
    return floor.maps[device];
  }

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
  function routeLine(floor) {
    return floor.route ? [floor.route.from, ...floor.route.points].filter(Boolean) : [];
  }

  /// True when every point of the planned path is known. A page that joins while a path is planned learns
  /// only the latest `route` and `route_point` from the snapshot (of whichever device sampled them last), and a
  /// distance to part of a path, or to another device's, means nothing: only a path seen planned counts.
  function routeComplete(floor) {
    return floor.route !== null && floor.route.live &&
      floor.route.points.filter(Boolean).length === Math.min(floor.route.count, MAX_ROUTE_POINTS);
  }

  /// A floor sample (one of FLOOR_SAMPLES) into `floor`.
  function takeFloor(e, floor, v) {
    switch (e.sample) {
      case 'pose_estimate': {
        floor.robot = { x: v[0], y: v[1], theta: v[2] };
        floor.trail.push([v[0], v[1]]);
        if (floor.trail.length > TRAIL_KEPT) floor.trail.splice(0, floor.trail.length - TRAIL_KEPT);
        const line = routeLine(floor);
        if (line.length > 0 && routeComplete(floor)) {
          floor.track.push({ x: v[0], y: v[1], off: distanceToLine([v[0], v[1]], line) });
          if (floor.track.length > TRACK_KEPT) floor.track.splice(0, floor.track.length - TRACK_KEPT);
        }
        break;
      }
      case 'route': floor.route = { count: v[0], goal: [v[1], v[2]], points: [], live: !e.snapshot,
        from: floor.robot ? [floor.robot.x, floor.robot.y] : null };
        floor.subgoal = null;
        break;
      case 'route_point': if (floor.route) floor.route.points[v[2]] = [v[0], v[1]]; break;
      case 'subgoal': floor.subgoal = { x: v[0], y: v[1], index: v[2] }; break;
      case 'map': {
        const m = mapOf(floor, e.device);
        m.bounds = [v[0], v[1], v[2], v[3]];
        m.cell = v[4];
        m.obstacles = new Array(v[5]).fill(null);
        break;
      }
      case 'obstacle': mapOf(floor, e.device).obstacles[v[4]] = [v[0], v[1], v[2], v[3]]; break;
      case 'map_row': {
        const runs = [];
        for (let i = 1; i + 1 < v.length; i += 2) runs.push([v[i], v[i + 1]]);
        mapOf(floor, e.device).rows[v[0]] = runs;
        break;
      }
      default: break;
    }
  }

  /// One sample event {device, sample, values, snapshot}: into the world's model (snapshot: the latest value
  /// the page was sent on joining, not a sample as it came).
  function take(e) {
    const v = e.values || [];
    if (e.sample === 'robot') {
      state.robotOf[e.device] = String(v[0]);
      return;
    }
    if (FLOOR_SAMPLES.has(e.sample)) {
      takeFloor(e, floorOf(e.device), v);
      return;
    }
    switch (e.sample) {
      case 'view_min': state.view.min = [v[0], v[1]]; state.fed.add('station'); break;
      case 'view_max': state.view.max = [v[0], v[1]]; state.fed.add('station'); break;
      case 'parts': state.parts = []; state.fed.add('station'); break;
      case 'detection': state.parts.push({ x: v[0], y: v[1], angle: v[2], length: v[3] || PART.length,
        width: v[4] || PART.width }); state.fed.add('station'); break;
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
    // which robot a device drives first, then route before its points, map before its obstacles, parts before
    // detections: a snapshot names each once.
    const order = (k) => (/\.robot$/.test(k) ? 0 : /\.(route|parts|map)$/.test(k) ? 1 : 2);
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

  /// The map of `floor`'s devices under the robot: the floor's bounds, the known obstacles, the seen cells. Each
  /// trajectory controller of a robot plans on a map of its own; what two of them know alike is drawn once.
  function drawMap(g, floor) {
    const drawn = new Set();
    const once = (key) => !drawn.has(key) && drawn.add(key);
    for (const m of Object.values(floor.maps)) {
      if (m.bounds && once('b' + m.bounds)) {
        const [x0, y0, x1, y1] = m.bounds;
        el('rect', { class: 'floor-bounds', x: x0, y: y0, width: x1 - x0, height: y1 - y0 }, g);
      }
      for (const o of m.obstacles) {
        if (o && once('o' + o)) el('rect', { class: 'obstacle', x: o[0], y: o[1], width: o[2] - o[0], height: o[3] - o[1] }, g);
      }
      if (!m.bounds) continue;
      for (const [row, runs] of Object.entries(m.rows)) {
        for (const [c, n] of runs) {
          if (!once('r' + [m.bounds[0], m.bounds[1], m.cell, row, c, n])) continue;
          el('rect', { class: 'seen-cell', x: m.bounds[0] + c * m.cell, y: m.bounds[1] + Number(row) * m.cell,
            width: n * m.cell, height: m.cell, 'data-row': row, 'data-col': c, 'data-cells': n }, g);
        }
      }
    }
  }

  function drawFloor(svg, floor) {
    const line = routeLine(floor);
    const points = [...floor.trail, ...line];
    if (floor.route) points.push(floor.route.goal);
    if (floor.robot) points.push([floor.robot.x, floor.robot.y]);
    for (const m of Object.values(floor.maps)) {
      if (m.bounds) points.push([m.bounds[0], m.bounds[1]], [m.bounds[2], m.bounds[3]]);
    }
    if (points.length === 0) return;
    const f = frame(points, 250);
    const unit = Math.max(f.w, f.h) / 100; // strokes and marks scale with the view
    // Floor y points up: flip it, so the robot turns the way it does.
    svg.setAttribute('viewBox', [f.x0, -(f.y0 + f.h), f.w, f.h].join(' '));
    const g = el('g', { transform: 'scale(1,-1)' }, svg);
    drawMap(g, floor);
    if (line.length > 1) {
      el('polyline', { class: 'route', points: line.map((p) => p.join(',')).join(' '), 'stroke-width': unit * 0.8 }, g);
    }
    (floor.route ? floor.route.points : []).forEach((p, i) => {
      if (!p) return;
      const current = floor.subgoal && floor.subgoal.index === i;
      el('circle', { class: 'route-point' + (current ? ' current' : ''), cx: p[0], cy: p[1], r: unit * (current ? 2 : 1.2),
        'data-index': i }, g);
    });
    if (floor.route) {
      const [gx, gy] = floor.route.goal;
      el('rect', { class: 'goal', x: gx - unit * 2.5, y: gy - unit * 2.5, width: unit * 5, height: unit * 5 }, g);
    }
    if (floor.trail.length > 1) {
      el('polyline', { class: 'trail', points: floor.trail.map((p) => p.join(',')).join(' '), 'stroke-width': unit * 0.6 }, g);
    }
    if (floor.robot) {
      const r = floor.robot;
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
      el('rect', { class: 'part' + (next ? ' next' : ''), x: -p.length / 2, y: -p.width / 2, width: p.length,
        height: p.width, 'data-length': p.length.toFixed(1), 'data-width': p.width.toFixed(1), transform: 'translate(' + p.x + ',' + p.y + ') rotate(' + p.angle + ')' }, svg);
    }
    if (state.tool) {
      const t = state.tool;
      el('circle', { class: 'tool' + (state.holding ? ' holding' : ''), cx: t.x, cy: t.y, r: unit * 3,
        'stroke-width': unit * 0.8, 'data-z': t.z.toFixed(0) }, svg);
    }
  }

  /// The devices that drive robot `key`.
  function devicesOf(key) {
    return Object.keys(state.robotOf).filter((d) => state.robotOf[d] === key).sort();
  }

  function floorCaption(key, floor) {
    const r = floor.robot;
    const on = Math.max(0, state.loaded - state.delivered);
    const devices = devicesOf(key);
    // Each controller's map counts for itself; the one that saw the most speaks for the robot.
    const cells = Math.max(0, ...Object.values(floor.maps).map((m) =>
      Object.values(m.rows).reduce((k, runs) => k + runs.reduce((j, run) => j + run[1], 0), 0)));
    return 'mobile robot ' + key + (devices.length > 0 ? ' (' + devices.join(', ') + ')' : '')
      + (r ? ' at ' + r.x.toFixed(0) + ', ' + r.y.toFixed(0) + ' mm' : '')
      + (floor.subgoal ? ' · subgoal ' + (floor.subgoal.index + 1) + ' of ' + (floor.route ? floor.route.count : '?') : '')
      + (cells > 0 ? ' · ' + cells + ' map cells seen' : '')
      + ' · parts on robots ' + on + ' · delivered ' + state.delivered;
  }

  function stationCaption() {
    const t = state.tool;
    return 'station: ' + state.parts.length + ' parts seen'
      + (t ? ' · tool z ' + t.z.toFixed(0) + ' mm, gripper ' + (state.holding ? 'holding' : 'open') : '');
  }

  /// The figure of robot `key`'s floor in `container`, made before the station's when it is new.
  function floorPanel(container, key) {
    const found = container.querySelector('[data-panel="floor"][data-robot="' + key + '"]');
    if (found) return found;
    const box = document.createElement('figure');
    box.className = 'world-panel';
    box.dataset.panel = 'floor';
    box.dataset.robot = key;
    const svg = el('svg', { 'aria-label': 'the floor of mobile robot ' + key + ': its pose, path, subgoals and map' }, box);
    svg.dataset.robot = key;
    const caption = document.createElement('figcaption');
    caption.className = 'world-caption';
    box.append(caption);
    container.insertBefore(box, container.querySelector('[data-panel="station"]'));
    return box;
  }

  /// Draws the fed panels into `container` (#world): a floor per mobile robot, the station; hides it when no
  /// device feeds any.
  function render(container) {
    const keys = Object.keys(state.floors).sort();
    container.hidden = keys.length === 0 && state.fed.size === 0;
    for (const old of container.querySelectorAll('[data-panel="floor"]')) {
      if (!state.floors[old.dataset.robot]) old.remove();
    }
    for (const key of keys) {
      const box = floorPanel(container, key);
      const svg = box.querySelector('svg');
      svg.replaceChildren();
      drawFloor(svg, state.floors[key]);
      box.querySelector('.world-caption').textContent = floorCaption(key, state.floors[key]);
    }
    const station = container.querySelector('[data-panel="station"]');
    station.hidden = !state.fed.has('station');
    if (station.hidden) return;
    const svg = station.querySelector('svg');
    svg.replaceChildren();
    drawStation(svg);
    station.querySelector('.world-caption').textContent = stationCaption();
  }

  return { take, takeSignal, takeLatest, reset, render, state: () => state };
})();
