// SPDX-License-Identifier: Apache-2.0
// The live page of `cellnet web`: one WebSocket to the server that attaches to the cell; everything drawn here
// comes from its frames (snapshot, events, status, cell, reply). No other host is ever asked for anything.
// With `cellnet web --replay RECORD` the snapshot carries a whole record and the page plays it itself.
'use strict';

const state = {
  net: null, // the cell's `net` answer
  marked: {}, // place -> tokens
  firings: {}, // transition -> count
  lastStatus: {}, // place -> {status, message, seq, t}
  commandStart: {}, // place -> cell time of its running command
  status: null, // the cell's last `status` answer
  readOnly: true,
  cellTime: 0, // cell time of the last frame
  frameAt: 0, // Date.now() of the last frame
  selected: null, // {kind: 'transition'|'place', id}
  log: [],
  nextId: 1,
  pending: {}, // action id -> what was asked
  replies: [], // every reply, for the tests
  bars: [], // the timeline: {device, place, command, seq, start, end, outcome}, oldest first
  openBars: {}, // place -> its bar while the command runs
  cycles: [], // cell times at which the marking came back to the initial one
  away: false, // the marking left the initial one since the last cycle
  mode: 'live', // or 'replay'
  replay: null, // {events, initial, t0, t1, applied, t, playing, timer}
  layoutMs: 0, // how long the last layout of the net took
  drawMs: 0, // and the whole drawing of it (elements, layout, labels, fit, to the first frame painted)
  constructMs: 0, // of which: up to the elements added to cytoscape (the layout of a large net included)
  refreshMs: 0, // the first refresh of tokens and classes
  fitMs: 0, // up to the view fitted (the rest of drawMs is the browser's first frames)
  collapsed: new Set(), // macro places drawn as one node (their ids, from the net answer's `macros`)
  dragged: 0, // nodes the user moved since the net was drawn (or its layout saved)
};
const LOG_SHOWN = 400;
const BARS_KEPT = 2000;
const TIMELINE_WINDOW_S = 60; // the live timeline shows the last minute
const REPLAY_TICK_MS = 50;
const DAGRE_NODES = 400; // above this many places and transitions the page lays the net out itself
const params = new URLSearchParams(location.search);
const token = params.get('token') || (document.cookie.match(/(?:^|; )cellnet_token=([^;]*)/) || [])[1] || '';
let socket = null;
let cy = null;

const $ = (id) => document.getElementById(id);
const placeNode = (id) => 'p:' + id;
const macroNode = (id) => 'm:' + id;
const transitionNode = (id) => 't:' + id;

function text(tag, content, cls) {
  const e = document.createElement(tag);
  e.textContent = content;
  if (cls) e.className = cls;
  return e;
}

function nowCellTime() {
  if (state.replay) return state.replay.t;
  const scale = state.net ? state.net.time_scale || 1 : 1;
  return state.cellTime + ((Date.now() - state.frameAt) / 1000) * scale;
}

// ---- the net ------------------------------------------------------------------------------------------------

function deviceName(index) {
  return index >= 0 && state.net ? state.net.devices[index] : null;
}

function placeLabel(p) {
  const tokens = state.marked[p.id] || 0;
  let label = p.id + (tokens > 0 ? '\n' + (tokens > 1 ? '● ×' + tokens : '●') : '');
  if (p.device >= 0) {
    label += '\n' + deviceName(p.device) + ' ' + p.command;
    if (state.commandStart[p.id] !== undefined && tokens > 0) {
      label += ' ' + Math.max(0, nowCellTime() - state.commandStart[p.id]).toFixed(1) + ' s';
    }
  }
  return label;
}

function transitionLabel(t) {
  return t.id + ' (' + (state.firings[t.id] || 0) + ')';
}

/// Marking-enabled: every input holds its weight (the gates are the cell's; `why` tells them).
function markingEnabled(t) {
  return t.in.every(([p, w]) => (state.marked[state.net.places[p].id] || 0) >= w);
}

/// A layered layout, left to right, in linear time for nets too large for dagre (which takes minutes at 2,000
/// places): a node's layer is its distance along the arcs from the marked places (then from any node not reached),
/// nodes in a layer in the order they were reached, so neighbours stay near each other.
function layeredPositions(net) {
  const next = new Map(); // node -> the nodes its arcs lead to
  const add = (from, to) => { if (!next.has(from)) next.set(from, []); next.get(from).push(to); };
  net.transitions.forEach((t) => {
    t.in.forEach(([p]) => add(placeNode(net.places[p].id), transitionNode(t.id)));
    t.out.forEach(([p]) => add(transitionNode(t.id), placeNode(net.places[p].id)));
  });
  const layer = new Map();
  const order = [];
  const reach = (starts) => {
    let frontier = starts.filter((n) => !layer.has(n));
    frontier.forEach((n) => { layer.set(n, 0); order.push(n); });
    while (frontier.length > 0) {
      const after = [];
      for (const n of frontier) {
        for (const m of next.get(n) || []) {
          if (layer.has(m)) continue;
          layer.set(m, layer.get(n) + 1);
          order.push(m);
          after.push(m);
        }
      }
      frontier = after;
    }
  };
  reach(net.places.filter((p) => (state.marked[p.id] || 0) > 0).map((p) => placeNode(p.id)));
  for (const p of net.places) reach([placeNode(p.id)]);
  for (const t of net.transitions) reach([transitionNode(t.id)]);
  const filled = [];
  const at = new Map();
  for (const n of order) {
    const l = layer.get(n);
    filled[l] = (filled[l] || 0) + 1;
    at.set(n, { x: l * 70, y: filled[l] * 55 });
  }
  return at;
}

/// For each place and transition (by index) the outermost collapsed macro it lies in, or null: the net answer
/// lists each macro before its inner ones, so the first collapsed one that holds an element is the outermost.
function collapsedOwners(net) {
  const places = new Array(net.places.length).fill(null);
  const transitions = new Array(net.transitions.length).fill(null);
  for (const m of net.macros || []) {
    if (!state.collapsed.has(m.id)) continue;
    for (const i of m.places) if (places[i] === null) places[i] = m.id;
    for (const i of m.transitions) if (transitions[i] === null) transitions[i] = m.id;
  }
  return { places, transitions };
}

/// The macro a place lies in directly (the innermost), or null.
function macroOfPlace(id) {
  const index = state.net.places.findIndex((p) => p.id === id);
  let found = null;
  for (const m of state.net.macros || []) if (m.places.includes(index)) found = m.id;
  return found;
}

/// The net's elements: a collapsed macro is one node, arcs into and out of it kept once, arcs inside dropped.
function graphElements(net) {
  const owners = collapsedOwners(net);
  const placeAt = (i) => (owners.places[i] !== null ? macroNode(owners.places[i]) : placeNode(net.places[i].id));
  const elements = [];
  const macros = new Set();
  net.places.forEach((p, i) => {
    if (owners.places[i] === null) {
      elements.push({ data: { id: placeNode(p.id), kind: 'place', ref: p.id, label: '' } });
    } else if (!macros.has(owners.places[i])) {
      macros.add(owners.places[i]);
      elements.push({ data: { id: macroNode(owners.places[i]), kind: 'macro', ref: owners.places[i], label: '' },
        first: placeNode(p.id) });
    }
  });
  const arcs = new Set();
  const arc = (id, source, target, w) => {
    if (source === target || arcs.has(source + '>' + target)) return;
    arcs.add(source + '>' + target);
    elements.push({ data: { id, source, target, label: w > 1 ? String(w) : '' } });
  };
  net.transitions.forEach((t, ti) => {
    const inside = owners.transitions[ti];
    const node = inside !== null ? macroNode(inside) : transitionNode(t.id);
    if (inside === null) elements.push({ data: { id: node, kind: 'transition', ref: t.id, label: '' } });
    t.in.forEach(([p, w], k) => arc('i' + ti + '_' + k, placeAt(p), node, w));
    t.out.forEach(([p, w], k) => arc('o' + ti + '_' + k, node, placeAt(p), w));
  });
  return elements;
}

/// The net's look. A large net labels only the nodes in view once they are large enough to read (labelInView):
/// a label costs cytoscape its measuring, seconds for all of a large net's, before its first frame.
function graphStyle(large) {
  const text = { label: 'data(label)', 'text-wrap': 'wrap', 'font-size': 10, 'text-valign': 'bottom',
    'text-margin-y': 3 };
  const look = { 'background-color': '#fff', 'border-width': 2, 'border-color': '#44505e' };
  return [
    // A large net's nodes style no text until they are labelled: each property is worked out for every node.
    { selector: 'node', style: large ? look : { ...text, ...look } },
    { selector: 'node[kind="place"]', style: { shape: 'ellipse', width: 30, height: 30 } },
    { selector: 'node[kind="macro"]', style: { shape: 'round-rectangle', width: 44, height: 30, 'border-width': 4,
      'border-style': 'double' } },
    { selector: 'node[kind="transition"]', style: { shape: 'rectangle', width: 10, height: 34,
      'background-color': '#44505e' } },
    { selector: 'node.labelled', style: text },
    { selector: 'node.marked', style: { 'background-color': '#1f5fa8', 'border-color': '#0d3566' } },
    { selector: 'node.running', style: { 'border-color': '#e08a00', 'border-width': 4 } },
    { selector: 'node.alarm', style: { 'border-color': '#b03a2e', 'border-width': 5 } },
    { selector: 'node.enabled', style: { 'background-color': '#2e8b57' } },
    { selector: 'node.firing', style: { 'background-color': '#f2b705', width: 16 } },
    { selector: 'node.match', style: { 'overlay-color': '#f2b705', 'overlay-opacity': 0.35, 'overlay-padding': 6 } },
    { selector: 'node:selected', style: { 'overlay-color': '#1f5fa8', 'overlay-opacity': 0.25, 'overlay-padding': 6 } },
    large
      // Haystack arcs (straight, no arrowhead: the layers run left to right) are the cheapest cytoscape draws.
      ? { selector: 'edge', style: { width: 1.5, 'curve-style': 'haystack', 'haystack-radius': 0, 'line-color': '#8a96a3' } }
      : { selector: 'edge', style: { width: 1.5, 'curve-style': 'bezier', 'target-arrow-shape': 'triangle',
        'line-color': '#8a96a3', 'target-arrow-color': '#8a96a3', label: 'data(label)', 'font-size': 9 } },
  ];
}

/// The view fitted to nodes at `positions` with `padding` px around, as cy.fit does but from the positions alone:
/// cy.fit asks every element its bounding box, labels measured, which takes seconds in a large net.
function fitPositions(positions, padding) {
  const NODE_HALF = 20; // the largest node drawn (a macro, 44 x 30) half across, near enough
  let x0 = Infinity; let y0 = Infinity; let x1 = -Infinity; let y1 = -Infinity;
  for (const p of positions) {
    x0 = Math.min(x0, p.x); y0 = Math.min(y0, p.y); x1 = Math.max(x1, p.x); y1 = Math.max(y1, p.y);
  }
  if (!(x1 >= x0)) return;
  const w = cy.width();
  const h = cy.height();
  const zoom = Math.min((w - 2 * padding) / (x1 - x0 + 2 * NODE_HALF), (h - 2 * padding) / (y1 - y0 + 2 * NODE_HALF));
  cy.viewport({ zoom, pan: { x: w / 2 - zoom * (x0 + x1) / 2, y: h / 2 - zoom * (y0 + y1) / 2 } });
}

/// Zoom from which a large net's labels are drawn (its 10 px font at 8 px and more).
const LABEL_ZOOM = 0.8;

/// A large net's nodes in view get their labels (class `labelled`) when the view is near enough to read them;
/// the others lose them, so only the few hundred at most in view are ever measured.
function labelInView() {
  if (!cy) return;
  const near = cy.zoom() >= LABEL_ZOOM;
  const box = cy.extent();
  cy.batch(() => cy.nodes().forEach((n) => {
    const p = n.position();
    const show = near && p.x >= box.x1 - 50 && p.x <= box.x2 + 50 && p.y >= box.y1 - 50 && p.y <= box.y2 + 50;
    if (n.hasClass('labelled') !== show) n.toggleClass('labelled', show);
  }));
}

function buildGraph() {
  const net = state.net;
  const known = new Set((net.macros || []).map((m) => m.id));
  for (const id of state.collapsed) if (!known.has(id)) state.collapsed.delete(id);
  $('macros-toggle').hidden = known.size === 0;
  $('macros-toggle').textContent = state.collapsed.size > 0 ? 'expand macros' : 'collapse macros';
  if (cy) cy.destroy();
  const begun = performance.now();
  const elements = graphElements(net);
  const looks = nodeLooks();
  for (const e of elements) {
    const look = !e.data.source && looks.get(e.data.id);
    if (!look) continue;
    e.data.label = look.label;
    e.classes = lookClasses(look);
  }
  state.drawMs = 0;
  state.layoutMs = 0;
  // A large net is placed before the elements are made (no throw-away first layout) and drawn lighter (see
  // graphStyle), its elements added in one batch.
  const large = net.places.length + net.transitions.length > DAGRE_NODES;
  // The net file's own positions (`layout:` or `position:`): with one for every node no layout runs at all.
  const given = filePositions(net);
  const placed = elements.filter((e) => !e.data.source);
  const allGiven = placed.every((e) => given.has(e.first || e.data.id));
  if (large && !allGiven) {
    const at = layeredPositions(net);
    for (const e of placed) e.position = at.get(e.first || e.data.id);
    state.layoutMs = performance.now() - begun;
  }
  if (allGiven) for (const e of placed) e.position = Object.assign({}, given.get(e.first || e.data.id));
  for (const e of placed) delete e.first;
  cy = cytoscape({
    container: $('graph'),
    wheelSensitivity: 0.3,
    textureOnViewport: true,
    hideEdgesOnViewport: large,
    // Device pixels past one cost a large net's first frame dearly and show little at its zoom.
    pixelRatio: large ? 1 : 'auto',
    style: graphStyle(large),
  });
  cy.startBatch();
  cy.add(elements);
  cy.endBatch();
  state.constructMs = performance.now() - begun;
  if (!large && !allGiven) {
    const started = performance.now();
    cy.layout({ name: 'dagre', rankDir: 'LR', nodeSep: 18, rankSep: 45, animate: false }).run();
    state.layoutMs = performance.now() - started;
    // Nodes the file places go where it says; the layout placed the rest around them.
    cy.batch(() => cy.nodes().forEach((n) => { if (given.has(n.id())) n.position(Object.assign({}, given.get(n.id()))); }));
  }
  if (large) {
    let pending = null;
    cy.on('viewport', () => { clearTimeout(pending); pending = setTimeout(labelInView, 80); });
  }
  state.dragged = 0;
  showLayoutButton();
  cy.on('dragfree', 'node', () => { state.dragged += 1; showLayoutButton(); });
  cy.on('tap', 'node', (event) => {
    if (event.target.data('kind') === 'macro') setCollapsed(event.target.data('ref'), false);
    else select(event.target.data('kind'), event.target.data('ref'));
  });
  const refreshing = performance.now();
  refreshGraph();
  state.refreshMs = performance.now() - refreshing;
  if (large) fitPositions(placed.map((e) => e.position), 20); else cy.fit(undefined, 20);
  state.fitMs = performance.now() - begun;
  // Drawn is when the browser has painted it: cytoscape renders on the next animation frames.
  requestAnimationFrame(() => requestAnimationFrame(() => { state.drawMs = performance.now() - begun; }));
}

/// Node id -> {x, y} of every place and transition the net file positions (`layout:`, `position:`).
function filePositions(net) {
  const at = new Map();
  for (const p of net.places) if (p.position) at.set(placeNode(p.id), { x: p.position[0], y: p.position[1] });
  for (const t of net.transitions) if (t.position) at.set(transitionNode(t.id), { x: t.position[0], y: t.position[1] });
  return at;
}

function showLayoutButton() {
  const b = $('save-layout');
  b.hidden = state.readOnly || Boolean(state.replay) || !cy;
  b.textContent = 'save layout' + (state.dragged > 0 ? ' (' + state.dragged + ' moved)' : '');
}

/// Every drawn place and transition's position into the net file's `layout:` section, on the server's disk.
function saveLayout() {
  const positions = {};
  cy.nodes().forEach((n) => {
    const kind = n.data('kind');
    if (kind !== 'place' && kind !== 'transition') return;
    const p = n.position();
    positions[n.data('ref')] = [Math.round(p.x * 10) / 10, Math.round(p.y * 10) / 10];
  });
  send('save_layout', { positions });
}

/// Collapses or expands one macro place (and redraws the net).
function setCollapsed(id, on) {
  if (on) state.collapsed.add(id); else state.collapsed.delete(id);
  buildGraph();
  if (state.selected) showDetails();
}

/// Collapses every macro place (an inner one inside its outer one), or expands all when any is collapsed.
function toggleMacros() {
  const macros = (state.net && state.net.macros) || [];
  if (state.collapsed.size > 0) state.collapsed.clear();
  else for (const m of macros) state.collapsed.add(m.id);
  buildGraph();
}

function alarmPlaces() {
  const out = new Set();
  if (!state.status || !state.net) return out;
  for (const a of state.status.alarms || []) {
    const place = a.name.includes(':') ? a.name.slice(a.name.indexOf(':') + 1) : '';
    if (place) out.add(place);
  }
  return out;
}

/// What the marking, the running commands and the alarms make of the net's nodes: node id -> {label, classes}
/// (each class name -> on).
function nodeLooks() {
  const running = new Set();
  for (const d of (state.status && state.status.devices) || []) if (d.command) running.add(d.command.place);
  // A record has no status answers: what runs is what was commanded and has not ended yet.
  if (state.replay) for (const place of Object.keys(state.commandStart)) running.add(place);
  const alarms = alarmPlaces();
  const looks = new Map();
  for (const p of state.net.places) {
    looks.set(placeNode(p.id), { label: placeLabel(p), classes: { marked: (state.marked[p.id] || 0) > 0,
      running: running.has(p.id), alarm: alarms.has(p.id) } });
  }
  for (const t of state.net.transitions) {
    looks.set(transitionNode(t.id), { label: transitionLabel(t), classes: { enabled: markingEnabled(t) } });
  }
  for (const m of state.net.macros || []) {
    const members = m.places.map((i) => state.net.places[i].id);
    const tokens = members.reduce((n, id) => n + (state.marked[id] || 0), 0);
    looks.set(macroNode(m.id), { label: m.id + ' ▸' + (tokens > 0 ? '\n' + (tokens > 1 ? '● ×' + tokens : '●') : ''),
      classes: { marked: tokens > 0, running: members.some((id) => running.has(id)),
        alarm: members.some((id) => alarms.has(id)) } });
  }
  return looks;
}

/// The classes attribute of a look (the elements a graph is made of carry their looks from the start).
function lookClasses(look) {
  return Object.keys(look.classes).filter((c) => look.classes[c]).join(' ');
}

function refreshGraph() {
  if (!cy || !state.net) return;
  // Only what changed is set: a label set again costs cytoscape its style and bounding box, 4,000 times over in
  // a large net.
  const looks = nodeLooks();
  cy.batch(() => {
    for (const [id, look] of looks) {
      const node = cy.getElementById(id);
      if (node.length === 0) continue;
      if (node.data('label') !== look.label) node.data('label', look.label);
      for (const [c, on] of Object.entries(look.classes)) if (node.hasClass(c) !== on) node.toggleClass(c, on);
    }
  });
  let total = 0;
  for (const n of Object.values(state.firings)) total += n;
  $('firings').textContent = total + ' firings seen';
}

function flash(transition) {
  if (!cy) return;
  const node = cy.getElementById(transitionNode(transition));
  node.addClass('firing');
  setTimeout(() => node.removeClass('firing'), 600);
}

// ---- details: why a transition waits, what a place is ---------------------------------------------------------

function select(kind, id) {
  state.selected = { kind, id };
  showDetails();
  if (kind === 'transition') askWhy();
}

function askWhy() {
  if (state.selected && state.selected.kind === 'transition') send('why', { transition: state.selected.id });
}

function showWhy(result) {
  if (!state.selected || state.selected.kind !== 'transition' || result.transition !== state.selected.id) return;
  const body = $('details-body');
  body.replaceChildren(text('div', 'transition ' + result.transition + ' · fired ' + (state.firings[result.transition] || 0)
    + ' times'));
  if (result.clauses.length === 0) {
    body.append(text('div', 'may fire now', 'clause why-free'));
  } else {
    body.append(text('div', result.enabled ? 'enabled but waits:' : 'cannot fire now:'));
    for (const c of result.clauses) body.append(text('div', '• ' + c.text, 'clause why-clause'));
  }
}

function showDetails() {
  const body = $('details-body');
  const sel = state.selected;
  if (!sel || !state.net) return;
  if (sel.kind === 'transition') {
    if (!body.querySelector('.clause')) body.replaceChildren(text('div', 'transition ' + sel.id + ': asking the cell…'));
    return;
  }
  const p = state.net.places.find((x) => x.id === sel.id);
  if (!p) return;
  const dl = document.createElement('dl');
  const row = (k, v) => { dl.append(text('dt', k), text('dd', v)); };
  row('place', p.id);
  row('tokens', String(state.marked[p.id] || 0));
  if (p.device >= 0) {
    row('device', deviceName(p.device));
    row('command', p.command);
    const running = ((state.status && state.status.devices) || []).find((d) => d.command && d.command.place === p.id);
    row('running', running ? 'yes (cmd ' + running.command.seq + ')' : 'no');
    const last = state.lastStatus[p.id];
    row('last end', last ? last.status + (last.message ? ': ' + last.message : '') + ' at ' + last.t.toFixed(2) + ' s'
      : '—');
  } else {
    row('action', 'none (a condition)');
  }
  body.replaceChildren(dl);
  const macro = macroOfPlace(p.id);
  if (macro) body.append(button('collapse ' + macro, () => setCollapsed(macro, true), 'collapse-macro'));
  body.dataset.place = p.id;
}

// ---- the operator's actions -------------------------------------------------------------------------------------

function send(action, args) {
  if (!socket || socket.readyState !== WebSocket.OPEN) return;
  const id = state.nextId++;
  state.pending[id] = { action, args };
  socket.send(JSON.stringify({ id, action, args, token }));
}

function showAnswer(reply) {
  const asked = state.pending[reply.id] || { action: reply.action, args: {} };
  delete state.pending[reply.id];
  state.replies.push(reply);
  if (reply.action === 'why') {
    if (reply.ok) showWhy(reply.result);
    return;
  }
  const line = $('op-answer');
  const what = reply.action + ' ' + JSON.stringify(asked.args);
  line.className = 'answer ' + (reply.ok ? 'ok' : 'refused');
  line.textContent = reply.ok ? what + ' → ' + answerText(reply.action, reply.result)
    : what + ' refused: ' + reply.error.message;
}

/// A reload's answer says what was swapped for what, with the analysis of the new net; others as they came.
function answerText(action, result) {
  if (action === 'save_layout' && result) {
    state.dragged = 0;
    showLayoutButton();
    return 'layout of ' + result.positions + ' places and transitions saved into ' + result.file;
  }
  if (action !== 'reload' || !result || !result.old || !result.new) return JSON.stringify(result);
  return 'reloaded ' + result.old.name + ' (' + result.old.hash + ') → ' + result.new.name + ' (' + result.new.hash
    + '), generation ' + result.generation
    + ((result.warnings || []).length ? '; warnings: ' + result.warnings.join('; ') : '')
    + '; analysis: ' + result.states + ' states' + (result.partial ? ' (partial)' : '');
}

function signalValue() {
  return $('op-value').value === '1';
}

function wireOperator() {
  $('op-start').onclick = () => send('signal', { name: 'start', value: true });
  $('op-estop').onclick = () => send('signal', { name: 'estop', value: true });
  $('op-set').onclick = () => send('signal', { name: $('op-signal').value, value: signalValue() });
  $('op-force').onclick = () => send('force', { name: $('op-signal').value, value: signalValue() });
  $('op-release').onclick = () => send('release', { name: $('op-signal').value });
  $('op-break').onclick = () => send('break', { transition: $('op-break-transition').value, on: true });
  $('op-unbreak').onclick = () => send('break', { transition: $('op-break-transition').value, on: false });
  $('op-continue').onclick = () => send('continue', {});
  $('op-reload').onclick = () => send('reload', { path: $('op-reload-path').value, force: $('op-reload-force').checked });
}

function fillSignals() {
  const select = $('op-signal');
  select.replaceChildren();
  for (const s of state.net.signals) {
    if (s.kind === 'place') continue;
    const o = text('option', s.name);
    o.value = s.name;
    select.append(o);
  }
}

function button(label, onclick, cls) {
  const b = text('button', label, cls);
  b.type = 'button';
  b.onclick = onclick;
  return b;
}

function refreshOperator() {
  const s = state.status;
  if (!s) return;
  const alarms = $('op-alarms');
  alarms.replaceChildren();
  for (const a of s.alarms || []) {
    const row = document.createElement('div');
    row.className = 'row alarm-row';
    row.append(text('span', 'ALARM ' + a.name + (a.message ? ' (' + a.message + ')' : '') + (a.handled ? '' : ' [unhandled]')),
      button('ack', () => send('ack', { alarm: a.name })));
    row.dataset.alarm = a.name;
    alarms.append(row);
  }
  const choices = $('op-choices');
  choices.replaceChildren();
  for (const c of s.choices || []) {
    const row = document.createElement('div');
    row.className = 'row';
    row.append(text('span', 'choice at ' + c.conflict + ':'));
    for (const t of c.candidates) row.append(button(t, () => send('choose', { transition: t })));
    choices.append(row);
  }
  const forces = $('op-forces');
  forces.replaceChildren();
  for (const f of s.forces || []) {
    const row = document.createElement('div');
    row.className = 'row';
    row.dataset.forced = f.signal;
    row.append(text('span', 'FORCED ' + f.signal + ' = ' + (f.value ? 1 : 0) + ' (underneath ' + (f.held ? 1 : 0) + ')',
      'forced'), button('release', () => send('release', { name: f.signal })));
    forces.append(row);
  }
  $('op-breaks').style.display = state.net && state.net.allow_breakpoints ? '' : 'none';
}

// ---- the timeline: one bar per command, from command to end status, coloured by outcome ------------------------

function openBar(e) {
  const bar = { device: e.device, place: e.place, command: e.command, seq: e.seq, start: e.t, end: null, outcome: 'running' };
  state.bars.push(bar);
  if (state.bars.length > BARS_KEPT) state.bars.splice(0, state.bars.length - BARS_KEPT);
  state.openBars[e.place] = bar;
}

function closeBar(e) {
  const bar = state.openBars[e.place];
  if (!bar || bar.seq !== e.seq) return;
  bar.end = e.t;
  bar.outcome = e.status;
  delete state.openBars[e.place];
}

function initialMarking() {
  const m = {};
  if (state.net) for (const p of state.net.places) if (p.initial > 0) m[p.id] = p.initial;
  return m;
}

function sameMarking(a, b) {
  const ka = Object.keys(a).filter((k) => a[k] > 0);
  return ka.length === Object.keys(b).filter((k) => b[k] > 0).length && ka.every((k) => a[k] === b[k]);
}

/// A part's cycle ends where the marking is back to the initial one (the cells here are cyclic nets).
function noteCycle(t) {
  const home = sameMarking(state.marked, initialMarking());
  if (home && state.away) state.cycles.push(t);
  state.away = !home;
}

function cycleText() {
  const c = state.cycles;
  if (c.length < 2) return c.length === 1 ? '1 cycle' : '';
  const last = c[c.length - 1] - c[c.length - 2];
  const mean = (c[c.length - 1] - c[0]) / (c.length - 1);
  return c.length + ' cycles · last ' + last.toFixed(1) + ' s · mean ' + mean.toFixed(1) + ' s';
}

function timelineSpan() {
  if (state.replay) return [state.replay.t0, Math.max(state.replay.t1, state.replay.t0 + 0.001)];
  const now = nowCellTime();
  return [now - TIMELINE_WINDOW_S, now];
}

function renderTimeline() {
  const rows = $('timeline-rows');
  if (!state.net) return;
  const [from, to] = timelineSpan();
  const now = nowCellTime();
  const x = (t) => (100 * (Math.min(Math.max(t, from), to) - from) / (to - from)).toFixed(3) + '%';
  const devices = state.net.devices.filter((d, i) => state.net.places.some((p) => p.device === i));
  const lanes = {};
  const out = devices.map((d) => {
    const row = text('div', '', 'tl-row');
    row.dataset.device = d;
    const lane = text('div', '', 'tl-lane');
    lanes[d] = lane;
    row.append(text('span', d, 'tl-name'), lane);
    return row;
  });
  for (const b of state.bars) {
    const end = b.end === null ? now : b.end;
    if (end < from || b.start > to || !lanes[b.device]) continue;
    const bar = text('div', '', 'tl-bar');
    bar.dataset.device = b.device;
    bar.dataset.place = b.place;
    bar.dataset.outcome = b.outcome;
    bar.style.left = x(b.start);
    bar.style.width = 'calc(' + x(end) + ' - ' + x(b.start) + ')';
    bar.title = b.place + ' ' + b.command + ': ' + b.outcome + ' (' + (end - b.start).toFixed(2) + ' s)';
    lanes[b.device].append(bar);
  }
  if (state.replay) {
    for (const lane of Object.values(lanes)) {
      const cursor = text('div', '', 'tl-cursor');
      cursor.style.left = x(now);
      lane.append(cursor);
    }
  }
  rows.replaceChildren(...out);
  $('timeline-span').textContent = state.replay ? 'the whole record' : 'the last ' + TIMELINE_WINDOW_S + ' s';
  $('cycle-time').textContent = cycleText();
}

// ---- the event log ------------------------------------------------------------------------------------------

function eventText(e) {
  const t = (typeof e.t === 'number' ? e.t.toFixed(3) : '').padStart(9) + '  ';
  switch (e.type) {
    case 'fire': return t + 'fire     ' + e.transition;
    case 'marking': return t + 'marking  ' + Object.keys(e.marked).join(' ');
    case 'command': return t + 'command  ' + e.place + ' -> ' + e.device + ' ' + e.command;
    case 'status': return t + 'status   ' + e.place + ': ' + e.status + (e.message ? ': ' + e.message : '');
    case 'signal': return t + 'signal   ' + e.signal + ' = ' + (e.value ? 1 : 0);
    case 'alarm': return t + 'ALARM    ' + e.alarm + ' (place ' + e.place + ')';
    case 'force': return t + 'force    ' + e.signal + (e.forced ? ' forced to ' : ' released, now ') + (e.value ? 1 : 0);
    case 'device': return t + 'device   ' + e.device + ' ' + e.state;
    case 'reload': return t + 'RELOAD   generation ' + e.generation;
    case 'choice': return t + 'CHOICE   ' + e.transition + ' at ' + e.conflict;
    case 'break': return t + 'BREAK    ' + e.state + ' ' + e.transition;
    case 'lost': return 'LOST     ' + e.count + ' events';
    default: return t + e.type + ' ' + JSON.stringify(e);
  }
}

function logKeeps(e, filter) {
  if (!filter) return e.type !== 'marking';
  return eventText(e).toLowerCase().includes(filter);
}

function renderLog() {
  const filter = $('log-filter').value.trim().toLowerCase();
  const list = $('log');
  const items = [];
  for (let i = state.log.length - 1; i >= 0 && items.length < LOG_SHOWN; --i) {
    const e = state.log[i];
    if (!logKeeps(e, filter)) continue;
    const li = text('li', (e.n !== undefined ? '#' + e.n + ' ' : '') + eventText(e), e.type);
    items.push(li);
  }
  list.replaceChildren(...items);
}

// ---- frames from the server ---------------------------------------------------------------------------------

/// One event into the page's model; `quiet` when many are taken at once (a jump in a record): no flashing.
function takeEvent(e, quiet) {
  if (e.type === 'sample') {
    cellnetWorld.take(e); // drawn in the world panel, not logged (there are many)
    return;
  }
  state.log.push(e);
  if (e.type === 'fire') {
    state.firings[e.transition] = (state.firings[e.transition] || 0) + 1;
    if (!quiet) flash(e.transition);
  } else if (e.type === 'marking') {
    state.marked = e.marked;
    noteCycle(e.t);
  } else if (e.type === 'command') {
    state.commandStart[e.place] = e.t;
    openBar(e);
  } else if (e.type === 'status') {
    state.lastStatus[e.place] = { status: e.status, message: e.message, seq: e.seq, t: e.t };
    delete state.commandStart[e.place];
    closeBar(e);
  } else if (e.type === 'signal') {
    cellnetWorld.takeSignal(e);
  }
}

function renderWorld() {
  cellnetWorld.render($('world'));
}

function boundLog() {
  if (state.log.length > 2 * LOG_SHOWN) state.log.splice(0, state.log.length - LOG_SHOWN);
}

function setCellState(state) {
  const badge = $('cell-state');
  badge.textContent = state;
  badge.className = 'badge ' + state;
}

function takeSnapshot(frame) {
  state.net = frame.net;
  state.readOnly = frame.read_only;
  state.marked = frame.marked;
  state.firings = frame.firings;
  state.lastStatus = frame.last_status;
  state.status = frame.status;
  state.log = [];
  state.commandStart = {};
  state.bars = [];
  state.openBars = {};
  state.cycles = [];
  state.away = false;
  cellnetWorld.reset();
  cellnetWorld.takeLatest(frame.samples);
  for (const e of frame.log) {
    if (e.type === 'command') { state.commandStart[e.place] = e.t; openBar(e); }
    if (e.type === 'status') { delete state.commandStart[e.place]; closeBar(e); }
    if (e.type === 'signal') cellnetWorld.takeSignal(e);
  }
  state.log = frame.log.slice();
  document.body.classList.toggle('read-only', frame.read_only);
  $('cell-name').textContent = 'cell ' + frame.cell;
  setCellState(frame.state);
  if (state.net) {
    $('net-name').textContent = 'net ' + state.net.net.name + ' (generation ' + state.net.net.generation + ')';
    buildGraph();
    fillSignals();
    if (!$('op-reload-path').value) $('op-reload-path').value = state.net.net.file || '';
  }
  refreshOperator();
  renderLog();
  if (frame.mode === 'replay') startReplay(frame);
  showLayoutButton();
  renderTimeline();
  renderWorld();
}

// ---- a record played back (cellnet web --replay) ----------------------------------------------------------------

function startReplay(frame) {
  const events = frame.record.events;
  const t0 = events.length > 0 ? events[0].t : 0;
  const t1 = events.length > 0 ? events[events.length - 1].t : 0;
  if (state.replay) pause();
  state.replay = { events, initial: frame.marked, t0, t1, applied: 0, t: t0, playing: false, timer: null };
  $('replay').hidden = false;
  // The slider counts seconds from the record's start, its end rounded up to its step (so End reaches the last
  // event, which seek() clamps to).
  const slider = $('replay-slider');
  slider.min = '0';
  slider.max = String(Math.ceil((t1 - t0) * 100) / 100);
  slider.value = '0';
  $('cell-name').textContent = 'record of cell ' + frame.cell + (frame.record.lost > 0 ? ' (' + frame.record.lost
    + ' events lost while recording)' : '');
  seek(t0);
}

/// The model back at the record's start.
function rewind() {
  const r = state.replay;
  state.marked = Object.assign({}, r.initial);
  state.firings = {};
  state.lastStatus = {};
  state.commandStart = {};
  state.bars = [];
  state.openBars = {};
  state.cycles = [];
  state.away = false;
  state.log = [];
  cellnetWorld.reset();
  r.applied = 0;
}

/// Shows the record at cell time `t`: every event up to it taken (from the start again when going back).
function seek(t) {
  const r = state.replay;
  const target = Math.min(Math.max(t, r.t0), r.t1);
  if (target < r.t || r.applied === 0) rewind();
  const quiet = !r.playing;
  while (r.applied < r.events.length && r.events[r.applied].t <= target) takeEvent(r.events[r.applied++], quiet);
  boundLog();
  r.t = target;
  $('replay-slider').value = String(target - r.t0);
  $('replay-time').textContent = (target - r.t0).toFixed(2) + ' / ' + (r.t1 - r.t0).toFixed(2) + ' s · event '
    + r.applied + ' of ' + r.events.length;
  refreshGraph();
  renderLog();
  renderTimeline();
  renderWorld();
  if (state.selected && state.selected.kind === 'place') showDetails();
}

function pause() {
  const r = state.replay;
  clearInterval(r.timer);
  r.playing = false;
  r.timer = null;
  $('replay-play').textContent = 'play';
}

function play() {
  const r = state.replay;
  if (r.t >= r.t1) seek(r.t0);
  r.playing = true;
  $('replay-play').textContent = 'pause';
  let last = Date.now();
  r.timer = setInterval(() => {
    const now = Date.now();
    const step = ((now - last) / 1000) * Number($('replay-speed').value);
    last = now;
    seek(r.t + step);
    if (r.t >= r.t1) pause();
  }, REPLAY_TICK_MS);
}

function nextFiring() {
  const r = state.replay;
  let i = r.applied;
  while (i < r.events.length && r.events[i].type !== 'fire') ++i;
  if (i < r.events.length) seek(r.events[i].t);
}

function wireReplay() {
  $('replay-play').onclick = () => (state.replay.playing ? pause() : play());
  $('replay-step').onclick = nextFiring;
  $('replay-slider').addEventListener('input', () => seek(state.replay.t0 + Number($('replay-slider').value)));
}

function onFrame(frame) {
  if (typeof frame.t === 'number') {
    state.cellTime = frame.t;
    state.frameAt = Date.now();
  }
  switch (frame.type) {
    case 'snapshot': takeSnapshot(frame); break;
    case 'events':
      for (const e of frame.events) takeEvent(e);
      boundLog();
      refreshGraph();
      renderLog();
      renderTimeline();
      renderWorld();
      if (state.selected) { showDetails(); askWhy(); }
      break;
    case 'status':
      state.status = frame.status;
      refreshGraph();
      refreshOperator();
      if (state.selected && state.selected.kind === 'place') showDetails();
      break;
    case 'cell': setCellState(frame.state); break;
    case 'reply': showAnswer(frame); break;
    default: break;
  }
}

function connect() {
  const url = 'ws://' + location.host + '/ws' + (token ? '?token=' + encodeURIComponent(token) : '');
  socket = new WebSocket(url);
  socket.onmessage = (message) => onFrame(JSON.parse(message.data));
  socket.onopen = () => $('clock').classList.remove('muted');
  socket.onclose = () => {
    setCellState('disconnected');
    setTimeout(connect, 1000);
  };
}

// ---- search and view ------------------------------------------------------------------------------------------

function search() {
  if (!cy) return;
  const q = $('search').value.trim().toLowerCase();
  cy.nodes().removeClass('match');
  if (!q) return;
  const found = cy.nodes().filter((n) => n.data('ref').toLowerCase().includes(q));
  found.addClass('match');
  if (found.length > 0) cy.animate({ fit: { eles: found, padding: 60 } }, { duration: 200 });
}

function jumpToActive() {
  if (!cy) return;
  const active = cy.nodes('.marked');
  if (active.length > 0) cy.animate({ fit: { eles: active, padding: 80 } }, { duration: 200 });
}

function tickClock() {
  $('clock').textContent = state.net ? 't = ' + nowCellTime().toFixed(1) + ' s' : '';
  if (state.replay) return;
  if (state.status && state.status.devices.some((d) => d.command)) refreshGraph();
  renderTimeline();
}

cytoscape.use(cytoscapeDagre);
wireOperator();
wireReplay();
$('search').addEventListener('input', search);
$('jump-active').onclick = jumpToActive;
$('fit').onclick = () => cy && cy.fit(undefined, 20);
$('macros-toggle').onclick = toggleMacros;
$('save-layout').onclick = saveLayout;
$('log-filter').addEventListener('input', renderLog);
setInterval(tickClock, 250);
connect();
window.cellnetPage = { state, graph: () => cy, send, world: () => cellnetWorld.state() };
