// SPDX-License-Identifier: Apache-2.0
// The live page of `cellnet web` in a real browser: Debian's chromium, headless, driven by playwright-core (no
// browser download). Each test runs real cells (`cellnet run`) and a real `cellnet web` beside them.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { BINARY, SOURCE, SHOTS, LIMIT_MS, scratch, start, cellnet, until, status, serve, open, launchBrowser, closeAll,
  writeLargeRecord } from './page_driver.mjs';

function onlyTo(page, origin) {
  for (const u of page.requests) {
    assert.ok(u.startsWith(origin + '/') || u.startsWith(origin.replace('http:', 'ws:') + '/'),
      'the page asked another host: ' + u);
  }
}

/// Clicks a node of the net where the page drew it.
async function clickNode(page, id) {
  const box = await page.locator('#graph').boundingBox();
  const at = await page.evaluate((node) => window.cellnetPage.graph().getElementById(node).renderedPosition(), id);
  await page.mouse.click(box.x + at.x, box.y + at.y);
}

/// One raw HTTP request, so that nothing normalises the target on the way.
function raw(origin, lines) {
  const { hostname, port } = new URL(origin);
  return new Promise((resolve, reject) => {
    const socket = net.connect(Number(port), hostname, () => socket.write(lines.join('\r\n') + '\r\n\r\n'));
    let data = '';
    socket.on('data', (d) => {
      data += d;
      // An accepted upgrade stays open: its head is the whole answer.
      if (data.startsWith('HTTP/1.1 101') && data.includes('\r\n\r\n')) {
        socket.destroy();
        resolve(data);
      }
    });
    socket.on('end', () => resolve(data));
    socket.on('error', reject);
    socket.setTimeout(20_000, () => { socket.destroy(); resolve(data); });
  });
}

function rawGet(origin, target, headers = []) {
  return raw(origin, ['GET ' + target + ' HTTP/1.1', 'Host: ' + new URL(origin).host, 'Connection: close', ...headers]);
}

const statusCode = (response) => Number(response.split(' ')[1]);
const bodyOf = (response) => response.slice(response.indexOf('\r\n\r\n') + 4);

/// A small cell of scripted devices: `go` waits for the operator's start, the hand's CLOSE fails (an alarm no
/// transition handles, which holds the cell until acknowledged), `again` waits on the gate `gate`.
function writeOperatorCell(cell) {
  const dir = path.join(scratch, cell);
  fs.mkdirSync(dir, { recursive: true });
  fs.writeFileSync(path.join(dir, 'net.yaml'), `net: web_operator
places:
  - {id: idle, tokens: 1}
  - id: move
    action: {device: arm, command: MOVE, timeout: 300}
  - {id: moved}
  - id: grip
    action: {device: hand, command: CLOSE}
  - {id: gripped}
transitions:
  - {id: go, in: [idle], out: [move], permissive: [start]}
  - {id: arrive, in: [move], out: [moved]}
  - {id: close, in: [moved], out: [grip]}
  - {id: closed, in: [grip], out: [gripped]}
  - {id: again, in: [gripped], out: [idle], permissive: [gate]}
`);
  writeCellFile(dir, cell, ['{name: arm, plugin: scripted, params: {duration: 1.0}}',
    '{name: hand, plugin: scripted, params: {duration: 0.5, fail.CLOSE: 1, fail_reason.CLOSE: "gripper jammed"}}']);
  return dir;
}

/// The cell file of a test cell in DIR: its net.yaml beside it, these devices (each a YAML flow mapping).
function writeCellFile(dir, cell, devices) {
  fs.writeFileSync(path.join(dir, 'cell.yaml'), `cell: ${cell}\nnet: net.yaml\nplugin_dirs: [${BINARY}/lib]\ndevices:\n`
    + devices.map((d) => '  - ' + d + '\n').join('') + 'limits: {heartbeat_s: 5}\n');
}

/// Runs the cell of DIR (cell.yaml) and waits until it answers.
async function runCellIn(dir, cell) {
  const run = start(['run', 'cell.yaml'], 'run', dir);
  await until('cell ' + cell, () => status(cell));
  return run;
}

/// Runs the operator cell named PREFIX + pid; returns {cell, run}.
async function runOperatorCell(prefix) {
  const cell = prefix + process.pid;
  const run = await runCellIn(writeOperatorCell(cell), cell);
  return { cell, run };
}

async function stopCell(cell, run) {
  cellnet('stop', cell);
  await run.exited;
}

function netDrawn(page) {
  return until('the net drawn', () => page.evaluate(() => window.cellnetPage.graph()?.nodes().length >= 10));
}

before(launchBrowser);

after(closeAll);

test('the carrying cell: the page shows its net and the tokens move as it fires', async () => {
  const cell = 'webc' + process.pid;
  const run = start(['run', path.join(SOURCE, 'configs/carrying-sim.yaml'), '--set', 'cell=' + cell,
    '--set', 'world.parts=5', '--set', 'world.time_scale=3'], 'run-' + cell);
  await until('the carrying cell', () => status(cell));
  const { url, origin } = await serve(cell);
  const page = await open(url);
  const places = JSON.parse(cellnet('status', cell, '--json')).marking;
  await until('the net drawn', () => page.evaluate(() => window.cellnetPage.graph()?.nodes('[kind="place"]').length),
    LIMIT_MS).then((n) => assert.equal(n, Object.keys(places).length));
  // The world panel's station, first: the camera's last look sees no part once the last one is taken.
  await until('the station panel', () => page.locator('[data-panel="station"] rect.table').isVisible());
  await until('the parts the camera sees', () => page.locator('[data-panel="station"] rect.part').count());
  await until('the arm\'s tool over the table', () => page.locator('[data-panel="station"] circle.tool').count());
  // Each part at the size the camera measured: the world makes five parts of 60 x 30 mm (plugins/sim/src/world.cpp).
  const sizes = await page.locator('[data-panel="station"] rect.part').evaluateAll((parts) =>
    parts.map((p) => [Number(p.dataset.length), Number(p.dataset.width)]));
  for (const [length, width] of sizes) {
    assert.ok(Math.abs(length - 60) < 8 && Math.abs(width - 30) < 6, 'a part measured ' + length + ' x ' + width + ' mm');
  }
  const first = await page.evaluate(() => JSON.stringify(window.cellnetPage.state.marked));
  await until('tokens to move', async () => (await page.evaluate(() => JSON.stringify(window.cellnetPage.state.marked)))
    !== first);
  await until('a firing counter to count', () => page.evaluate(() =>
    Object.values(window.cellnetPage.state.firings).some((n) => n > 0)));
  await until('a command running in an action place', () => page.evaluate(() =>
    window.cellnetPage.graph().nodes('.running').length > 0));
  await page.screenshot({ path: path.join(SHOTS, 'carrying.png') });
  assert.match(await page.locator('#cell-state').textContent(), /running/);

  // The world panel, from the devices' samples: the mobile robot moving along its planned path.
  await until('the planned path', () => page.locator('[data-panel="floor"] circle.route-point').count()
    .then((n) => n >= 2));
  const robotAt = () => page.evaluate(() => {
    const r = document.querySelector('[data-panel="floor"] g.robot');
    return r && [Number(r.dataset.x), Number(r.dataset.y)];
  });
  const robotStart = await until('the robot drawn', robotAt);
  await until('the robot to move', async () => {
    const now = await robotAt();
    return now && Math.hypot(now[0] - robotStart[0], now[1] - robotStart[1]) > 100;
  });
  await until('the robot to pass a few poses on its path', () => page.evaluate(() =>
    window.cellnetPage.world().floors['0'].track.length >= 4));
  // Along the path: every pose taken while a path was planned lies near it (the tracking controller's
  // tolerance, and a blockage's detour before the subgoals are modified).
  const track = await page.evaluate(() => window.cellnetPage.world().floors['0'].track);
  const off = track.map((p) => p.off).sort((a, b) => a - b);
  assert.ok(off[Math.floor(off.length / 2)] < 150, 'the robot keeps near its planned path: ' + JSON.stringify(track));
  // The map the robot plans on: the floor's bounds and the built-in floor's four obstacles, drawn once though
  // both trajectory controllers (mobile, mobile_trajectory) send them; one floor panel for the one robot that
  // all three of its endpoints drive.
  await until('the map', () => page.locator('[data-panel="floor"] rect.obstacle').count().then((n) => n === 4));
  assert.equal(await page.locator('[data-panel="floor"] rect.floor-bounds').count(), 1);
  assert.equal(await page.locator('[data-panel="floor"]').count(), 1);
  assert.match(await page.locator('[data-panel="floor"] .world-caption').textContent(),
    /mobile robot 0 \(mobile, mobile_tracking, mobile_trajectory\)/);
  await page.screenshot({ path: path.join(SHOTS, 'carrying-world.png') });
  assert.deepEqual(page.errors, []);
  onlyTo(page, origin);
  await page.close();
  await stopCell(cell, run);
});

test('operator actions from the page reach the cell, and a blocked transition says why', async () => {
  const { cell, run } = await runOperatorCell('webo');
  const { web, url, origin } = await serve(cell);
  const page = await open(url);
  await netDrawn(page);

  // `go` is blocked by the start gate: clicking it shows the clause of `cellnet why`.
  await clickNode(page, 't:go');
  await until('why go waits', async () => /start/.test(await page.locator('#details-body .why-clause').first()
    .textContent()));

  // start from the page: the cell fires go, the token moves into the action place.
  await page.click('#op-start');
  await until('the answer to start', async () => /signal .*start.* →/.test(await page.locator('#op-answer').textContent()));
  await until('go fired', () => page.evaluate(() => window.cellnetPage.state.firings.go === 1));
  await until('the token in move or later', () => page.evaluate(() => {
    const m = window.cellnetPage.state.marked;
    return (m.move || m.moved || m.grip) === 1 && !m.idle;
  }));
  // The jammed gripper raises an alarm no transition handles: acknowledged from the page, it reaches the cell.
  const ack = page.locator('[data-alarm="failed:grip"] button');
  await until('the alarm on the page', () => ack.count());
  assert.ok(status(cell).held_by_alarms.includes('failed:grip'));
  await ack.click();
  await until('the cell to have the ack', () => status(cell).held_by_alarms.length === 0);
  await until('the alarm gone from the page', async () => (await ack.count()) === 0);

  // The timeline: the arm's MOVE as a bar that ended done, the hand's CLOSE as one that failed.
  await until('the arm\'s bar, done', () => page.locator('.tl-bar[data-device="arm"][data-outcome="done"]').count());
  await until('the hand\'s bar, failed', () => page.locator('.tl-bar[data-device="hand"][data-outcome="failed"]')
    .count());
  assert.match(await page.locator('.tl-bar[data-device="hand"]').first().getAttribute('title'), /grip CLOSE: failed/);

  // A forced gate shows as forced, in the cell and on the page.
  await page.selectOption('#op-signal', 'gate');
  await page.selectOption('#op-value', '1');
  await page.click('#op-force');
  await until('the force in the cell', () => status(cell).forces.some((f) => f.signal === 'gate' && f.value));
  await until('the force on the page', async () => /FORCED gate = 1/.test(
    await page.locator('[data-forced="gate"]').textContent()));
  await page.screenshot({ path: path.join(SHOTS, 'operator.png') });

  // A place's details.
  await clickNode(page, 'p:grip');
  await until('the place details', async () => /gripper jammed/.test(await page.locator('#details-body').textContent()));

  assert.deepEqual(page.errors, []);
  onlyTo(page, origin);

  // A reload of a net file on the server's disk, from the page: its answer there, the new net drawn.
  const netFile = path.join(scratch, cell, 'net.yaml');
  fs.writeFileSync(netFile, fs.readFileSync(netFile, 'utf8').replace('  - {id: gripped}\n', '  - {id: gripped}\n  - {id: spare}\n'));
  assert.match(await page.locator('#op-reload-path').inputValue(), /net\.yaml$/, 'the field holds the net\'s file');
  await page.fill('#op-reload-path', netFile);
  await page.click('#op-reload');
  await until('the reload answer', async () => /reloaded web_operator .* generation 1; analysis: \d+ states/.test(
    await page.locator('#op-answer').textContent()));
  await until('the reloaded net drawn', () => page.evaluate(() =>
    window.cellnetPage.graph().getElementById('p:spare').length === 1));

  // The server logs who did what, and so does the cell.
  const log = fs.readFileSync(web.logs.err, 'utf8');
  assert.match(log, /web: 127\.0\.0\.1:\d+ signal \{"name":"start","value":true\} -> ok/);
  const cellLog = () => fs.readFileSync(run.logs.out, 'utf8') + fs.readFileSync(run.logs.err, 'utf8');
  for (const line of [/OPERATOR signal \{"name":"start","value":true\} from web 127\.0\.0\.1:\d+/,
    /OPERATOR ack \{"alarm":"failed:grip"\} from web 127\.0\.0\.1:\d+/,
    /OPERATOR reload \{"force":false,"path":"[^"]*net\.yaml"\} from web 127\.0\.0\.1:\d+/]) {
    await until('the cell\'s log: ' + line, () => line.test(cellLog()));
  }

  // When the cell stops, the server says so and keeps serving.
  await stopCell(cell, run);
  await until('the page to say stopped', async () => /stopped/.test(await page.locator('#cell-state').textContent()));
  await until('the server to say stopped', () => /cell .* stopped; still serving/.test(fs.readFileSync(web.logs.err, 'utf8')));
  assert.equal(web.exitCode, null, 'cellnet web goes on serving');
  assert.equal(statusCode(await rawGet(origin, '/')), 200);
  await page.close();
});

test('read-only: no operator actions on the page, and none accepted', async () => {
  const { cell, run } = await runOperatorCell('webr');
  const { url } = await serve(cell, ['--read-only']);
  const page = await open(url);
  await netDrawn(page);
  assert.equal(await page.locator('#operator').isVisible(), false);
  await page.evaluate(() => window.cellnetPage.send('signal', { name: 'start', value: true }));
  const reply = await until('the refusal', () => page.evaluate(() =>
    window.cellnetPage.state.replies.find((r) => r.action === 'signal')));
  assert.equal(reply.ok, false);
  assert.equal(reply.error.code, 'read_only');
  assert.equal(status(cell).firings, 0, 'the cell never got it');
  // A reload: the page redraws the new net, and the server goes on following it.
  const netFile = path.join(scratch, cell, 'net.yaml');
  fs.writeFileSync(netFile, fs.readFileSync(netFile, 'utf8').replace('  - {id: gripped}\n', '  - {id: gripped}\n  - {id: spare}\n'));
  cellnet('reload', cell, netFile);
  await until('the reloaded net on the page', () => page.evaluate(() =>
    window.cellnetPage.state.net.net.generation === 1 && window.cellnetPage.graph().getElementById('p:spare').length === 1));
  assert.deepEqual(page.errors, []);
  await page.close();
  await stopCell(cell, run);
});

test('security: the token, the Origin, and nothing outside the page folder', async () => {
  const { cell, run } = await runOperatorCell('webs');
  const { url, origin } = await serve(cell, ['--token', 's3cret-token']);
  // Without the token, or with a wrong one: 401 and nothing else.
  for (const target of ['/', '/app.js', '/ws', '/?token=wrong']) {
    const r = await rawGet(origin, target);
    assert.equal(statusCode(r), 401, target + ': ' + r);
    assert.equal(bodyOf(r), '', target);
  }
  assert.equal(statusCode(await rawGet(origin, '/', ['Authorization: Bearer s3cret-token'])), 200);
  // The page with the token in its URL works, its scripts and WebSocket carried by the cookie.
  const page = await open(url);
  await netDrawn(page);
  assert.deepEqual(page.errors, []);
  onlyTo(page, origin);
  await page.close();
  // A WebSocket upgrade from another page's origin is refused, with the token or not.
  const upgrade = (originHeader) => raw(origin, ['GET /ws?token=s3cret-token HTTP/1.1', 'Host: ' + new URL(origin).host,
    'Upgrade: websocket', 'Connection: Upgrade', 'Sec-WebSocket-Version: 13', 'Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==',
    'Origin: ' + originHeader]);
  assert.equal(statusCode(await upgrade('http://evil.example')), 403);
  assert.equal(statusCode(await upgrade(origin)), 101);
  // Path escapes get nothing, whatever they encode.
  const secret = ['Authorization: Bearer s3cret-token'];
  for (const target of ['/../../../../etc/passwd', '/%2e%2e/%2e%2e/%2e%2e/etc/passwd', '/lib/..%2f..%2f..%2f..%2fetc%2fpasswd',
    '/..%5c..%5c..%5cetc%5cpasswd', '//etc/passwd', '/%2fetc%2fpasswd']) {
    const r = await rawGet(origin, target, secret);
    assert.equal(statusCode(r), 404, target + ': ' + r.slice(0, 200));
    assert.doesNotMatch(r, /root:/, target);
  }
  await stopCell(cell, run);
});

test('a non-loopback bind needs a token: one is generated and printed', { skip: process.env.CELLNET_NETNS !== '1' &&
  'only inside the test network namespace (nothing listens beyond loopback otherwise)' }, async () => {
  const { cell, run } = await runOperatorCell('webt');
  const { url } = await serve(cell, ['--bind', '0.0.0.0']);
  const token = new URL(url).searchParams.get('token');
  assert.match(token, /^[0-9a-f]{32}$/);
  const origin = 'http://127.0.0.1:' + new URL(url).port;
  assert.equal(statusCode(await rawGet(origin, '/')), 401);
  assert.equal(statusCode(await rawGet(origin, '/?token=' + token)), 200);
  await stopCell(cell, run);
});

/// A cell whose net has a macro place `work` (a subnet with a macro place `inner` of its own), scripted devices.
async function runMacroCell(prefix) {
  const cell = prefix + process.pid;
  const dir = path.join(scratch, cell);
  fs.mkdirSync(path.join(dir, 'subnets'), { recursive: true });
  fs.writeFileSync(path.join(dir, 'subnets', 'step.yaml'), `net: step
interface: {entry: [asked], exit: [done]}
places:
  - {id: asked}
  - id: moving
    action: {device: arm, command: MOVE, timeout: 300}
  - {id: done}
transitions:
  - {id: go, in: [asked], out: [moving]}
  - {id: arrived, in: [moving], out: [done]}
`);
  fs.writeFileSync(path.join(dir, 'subnets', 'work.yaml'), `net: work
interface: {entry: [begin], exit: [end]}
places:
  - {id: begin}
  - {id: inner, subnet: step.yaml}
  - {id: end}
transitions:
  - {id: enter, in: [begin], out: [inner]}
  - {id: leave, in: [inner], out: [end]}
`);
  fs.writeFileSync(path.join(dir, 'net.yaml'), `net: web_macro
places:
  - {id: idle, tokens: 1}
  - {id: work, subnet: subnets/work.yaml}
  - {id: finished}
transitions:
  - {id: start_work, in: [idle], out: [work], permissive: [start]}
  - {id: finish, in: [work], out: [finished]}
  - {id: again, in: [finished], out: [idle], permissive: [gate]}
`);
  writeCellFile(dir, cell, ['{name: arm, plugin: scripted, params: {duration: 600}}']);
  return { cell, run: await runCellIn(dir, cell), dir };
}

test('macro places collapse into one node and expand again', async () => {
  const { cell, run } = await runMacroCell('webm');
  const { url, origin } = await serve(cell);
  const page = await open(url);
  await netDrawn(page);
  const macros = await page.evaluate(() => window.cellnetPage.state.net.macros);
  assert.deepEqual(macros.map((m) => m.id), ['work', 'work/inner']);
  const names = await page.evaluate(() => {
    const n = window.cellnetPage.state.net;
    return n.macros.map((m) => m.places.map((i) => n.places[i].id).concat(m.transitions.map((i) => n.transitions[i].id)));
  });
  assert.deepEqual(names[1].sort(), ['work/inner/arrived', 'work/inner/asked', 'work/inner/done', 'work/inner/go',
    'work/inner/moving'].sort());
  assert.ok(names[0].includes('work/begin') && names[0].includes('work/inner/moving') && names[0].includes('work/enter'));
  const has = (id) => page.evaluate((node) => window.cellnetPage.graph().getElementById(node).length === 1, id);

  // All collapsed: `work` is one node, with the arcs of start_work and finish, and nothing of its inside.
  await page.click('#macros-toggle');
  await until('the macro drawn as one node', () => has('m:work'));
  assert.equal(await has('p:work/begin'), false);
  assert.equal(await has('m:work/inner'), false, 'the inner macro lies inside the collapsed outer one');
  const arcs = await page.evaluate(() => window.cellnetPage.graph().getElementById('m:work').connectedEdges()
    .map((e) => e.source().id() + '>' + e.target().id()).sort());
  assert.deepEqual(arcs, ['m:work>t:finish', 't:start_work>m:work']);
  // The token enters the macro: the collapsed node shows it, and the command running inside.
  cellnet('signal', cell, 'start=1');
  await until('the token inside the collapsed macro', () => page.evaluate(() =>
    window.cellnetPage.graph().getElementById('m:work').hasClass('marked')));
  await until('the command inside it running', () => page.evaluate(() =>
    window.cellnetPage.graph().getElementById('m:work').hasClass('running')));
  await page.screenshot({ path: path.join(SHOTS, 'macro-collapsed.png') });

  // A tap expands it: the outer one's places are back, the inner macro still one node.
  await clickNode(page, 'm:work');
  await until('the outer macro expanded', () => has('p:work/begin'));
  assert.equal(await has('m:work'), false);
  assert.equal(await has('m:work/inner'), true);
  // A place's details collapse the macro it lies in.
  await clickNode(page, 'p:work/begin');
  await page.click('#details-body .collapse-macro');
  await until('collapsed from the details', () => has('m:work'));
  // Expand all.
  await page.click('#macros-toggle');
  await until('everything expanded', () => has('p:work/inner/moving'));
  assert.equal(await has('m:work/inner'), false);
  assert.deepEqual(page.errors, []);
  onlyTo(page, origin);
  await page.close();
  await stopCell(cell, run);
});

test('dragged nodes are saved into the net file\'s layout section and drawn there after a reload', async () => {
  const { cell, run } = await runOperatorCell('webl');
  const netFile = path.join(scratch, cell, 'net.yaml');
  const { web, url, origin } = await serve(cell);
  const page = await open(url);
  await netDrawn(page);
  const position = (id) => page.evaluate((node) => window.cellnetPage.graph().getElementById(node).position(), id);
  const before = await position('p:idle');
  // Drag the place `idle` 60 pixels down and to the right.
  const box = await page.locator('#graph').boundingBox();
  const at = await page.evaluate(() => window.cellnetPage.graph().getElementById('p:idle').renderedPosition());
  await page.mouse.move(box.x + at.x, box.y + at.y);
  await page.mouse.down();
  await page.mouse.move(box.x + at.x + 60, box.y + at.y + 60, { steps: 6 });
  await page.mouse.up();
  await until('the save button to count the drag', async () => /1 moved/.test(await page.locator('#save-layout')
    .textContent()));
  const moved = await position('p:idle');
  assert.ok(moved.x > before.x + 5 && moved.y > before.y + 5, 'dragged: ' + JSON.stringify([before, moved]));

  await page.click('#save-layout');
  await until('the save answer', async () => /layout of 10 places and transitions saved into .*net\.yaml/.test(
    await page.locator('#op-answer').textContent()));
  const text = fs.readFileSync(netFile, 'utf8');
  assert.match(text, /^net: web_operator$/m, 'the rest of the file is kept');
  const line = text.match(/^ {2}"idle": \[(-?[\d.]+), (-?[\d.]+)\]$/m);
  assert.ok(line, 'the layout section holds idle: ' + text);
  assert.ok(Math.abs(Number(line[1]) - moved.x) < 0.2 && Math.abs(Number(line[2]) - moved.y) < 0.2);
  assert.match(fs.readFileSync(web.logs.err, 'utf8'), /save_layout of 10 positions into .*net\.yaml -> ok/);

  // The cell reloads the file: its net answer carries the positions, and the page draws every node there.
  cellnet('reload', cell, netFile);
  await until('the reloaded net drawn', () => page.evaluate(() => window.cellnetPage.state.net.net.generation === 1));
  const after = await until('idle where it was saved', async () => {
    const p = await position('p:idle');
    return Math.abs(p.x - moved.x) < 0.2 && Math.abs(p.y - moved.y) < 0.2 && p;
  });
  assert.ok(after);
  const answerIdle = await page.evaluate(() => window.cellnetPage.state.net.places.find((p) => p.id === 'idle').position);
  assert.equal(answerIdle.length, 2);

  // Only ids of the net, and no save from a read-only page.
  await page.evaluate(() => window.cellnetPage.send('save_layout', { positions: { nowhere: [1, 2] } }));
  const refused = await until('the refusal', () => page.evaluate(() =>
    window.cellnetPage.state.replies.find((r) => r.action === 'save_layout' && !r.ok)));
  assert.equal(refused.error.code, 'bad_request');
  assert.match(refused.error.message, /'nowhere' is no place or transition/);
  const ro = await serve(cell, ['--read-only'], 'web-ro');
  const roPage = await open(ro.url);
  await netDrawn(roPage);
  assert.equal(await roPage.locator('#save-layout').isVisible(), false);
  await roPage.evaluate(() => window.cellnetPage.send('save_layout', { positions: { idle: [1, 2] } }));
  const roRefused = await until('the read-only refusal', () => roPage.evaluate(() =>
    window.cellnetPage.state.replies.find((r) => r.action === 'save_layout')));
  assert.equal(roRefused.error.code, 'read_only');
  assert.deepEqual(page.errors, []);
  assert.deepEqual(roPage.errors, []);
  onlyTo(page, origin);
  await roPage.close();
  await page.close();
  await stopCell(cell, run);
});

/// The events of a record file (every line after the header that is an event).
function recordEvents(file) {
  return fs.readFileSync(file, 'utf8').split('\n').filter((l) => l).map((l) => JSON.parse(l))
    .filter((e) => !['header', 'lost', 'end'].includes(e.type));
}

test('a record played on the page: the slider, next firing, play and speed step through its firings', async () => {
  const { cell, run } = await runOperatorCell('webp');
  const dir = path.join(scratch, cell);
  const recorder = start(['trace', cell, '--record', 'run.rec'], 'recorder', dir);
  await until('the recorder following', () => /trace: following/.test(fs.readFileSync(recorder.logs.err, 'utf8')));
  cellnet('signal', cell, 'start=1');
  await until('the failed grip held', () => status(cell).held_by_alarms.includes('failed:grip'));
  cellnet('ack', cell, 'failed:grip');
  await stopCell(cell, run);
  await recorder.exited;
  const file = path.join(dir, 'run.rec');
  const events = recordEvents(file);
  const fired = events.filter((e) => e.type === 'fire').map((e) => e.transition);
  assert.ok(fired.length >= 3, 'the record holds firings: ' + fired);
  const lastMarking = events.filter((e) => e.type === 'marking').at(-1).marked;

  const { web, url, origin } = await serve('--replay=' + file, [], 'replay');
  assert.match(fs.readFileSync(web.logs.out, 'utf8'), /web: replay of .*run\.rec at http/);
  const page = await open(url);
  await netDrawn(page);
  await until('the replay bar', () => page.locator('#replay-slider').isVisible());
  assert.match(await page.locator('#cell-state').textContent(), /replay/);
  assert.equal(await page.locator('#operator').isVisible(), false);
  const model = () => page.evaluate(() => {
    const s = window.cellnetPage.state;
    return { marked: s.marked, firings: s.firings, t: s.replay.t, applied: s.replay.applied };
  });
  assert.deepEqual((await model()).marked, { idle: 1 }, 'the record starts at the initial marking');

  // Next firing: one step, the token where the first firing put it.
  await page.click('#replay-step');
  await until('the first firing', async () => (await model()).firings[fired[0]] === 1);
  assert.equal(Object.values((await model()).firings).reduce((a, b) => a + b, 0), 1);
  assert.equal((await model()).marked.move, 1);

  // The slider to its end: every firing counted, the last marking drawn, the timeline's bars there.
  await page.focus('#replay-slider');
  await page.keyboard.press('End');
  await until('the end of the record', async () => (await model()).applied === events.length);
  const end = await model();
  assert.equal(Object.values(end.firings).reduce((a, b) => a + b, 0), fired.length);
  assert.deepEqual(end.marked, lastMarking);
  assert.ok(await page.locator('.tl-bar[data-device="arm"][data-outcome="done"]').count() >= 1);
  assert.ok(await page.locator('.tl-bar[data-device="hand"][data-outcome="failed"]').count() >= 1);
  await page.screenshot({ path: path.join(SHOTS, 'replay.png') });

  // Back to the start, then play at 20x: the time runs and the firings come again, in order.
  await page.keyboard.press('Home');
  await until('the start again', async () => Object.keys((await model()).firings).length === 0);
  assert.deepEqual((await model()).marked, { idle: 1 });
  await page.selectOption('#replay-speed', '20');
  await page.click('#replay-play');
  await until('the play to reach the end', async () => (await model()).applied === events.length);
  assert.equal(Object.values((await model()).firings).reduce((a, b) => a + b, 0), fired.length);
  await until('the play to stop at the end', async () => (await page.locator('#replay-play').textContent()) === 'play');

  // A record has no cell: an action is refused, and says why.
  await page.evaluate(() => window.cellnetPage.send('signal', { name: 'start', value: true }));
  const reply = await until('the refusal', () => page.evaluate(() =>
    window.cellnetPage.state.replies.find((r) => r.action === 'signal')));
  assert.equal(reply.error.code, 'replay');
  assert.deepEqual(page.errors, []);
  onlyTo(page, origin);
  await page.close();
});

/// A record of two mobile robots' samples (the simulated world has one robot, so no cell makes one): each device
/// names its robot, plans a route of its own, drives, and sends its map, and `mob_b2` is a second controller of
/// robot 1.
function writeTwoRobotRecord(file) {
  const net = { cell: 'two', net: { name: 'two', file: 'two.yaml', generation: 0 },
    places: [{ id: 'idle', device: -1, command: '', initial: 1 }, { id: 'done', device: -1, command: '', initial: 0 }],
    transitions: [{ id: 'go', in: [[0, 1]], out: [[1, 1]] }], signals: [], devices: ['mob_a', 'mob_b', 'mob_b2'],
    clock_origin_ns: 0, time_scale: 1, marking: [1, 0] };
  const lines = [{ type: 'header', format: 'cellnet-record', version: 1, cell: 'two', from_start: true, net }];
  let n = 0;
  const sample = (t, device, name, values) => lines.push({ n: n++, t, type: 'sample', device, sample: name, values,
    count: values.length });
  sample(0.1, 'mob_a', 'robot', [0]);
  sample(0.1, 'mob_b', 'robot', [1]);
  sample(0.1, 'mob_b2', 'robot', [1]);
  sample(0.2, 'mob_a', 'map', [0, 0, 4000, 3000, 50, 1]);
  sample(0.2, 'mob_a', 'obstacle', [1000, 1000, 1500, 2000, 0]);
  sample(0.2, 'mob_b', 'map', [0, 0, 4000, 3000, 50, 2]);
  sample(0.2, 'mob_b', 'obstacle', [1000, 1000, 1500, 2000, 0]);
  sample(0.2, 'mob_b', 'obstacle', [2500, 0, 3000, 800, 1]);
  sample(0.3, 'mob_a', 'pose_estimate', [200, 200, 0]);
  sample(0.3, 'mob_b', 'pose_estimate', [3800, 2800, Math.PI]);
  sample(0.4, 'mob_a', 'route', [3, 3500, 2500]);
  for (const [i, p] of [[800, 500], [2000, 2500], [3500, 2500]].entries()) sample(0.4, 'mob_a', 'route_point', [...p, i]);
  sample(0.4, 'mob_b', 'route', [2, 300, 300]);
  for (const [i, p] of [[2000, 600], [300, 300]].entries()) sample(0.4, 'mob_b', 'route_point', [...p, i]);
  sample(1.0, 'mob_a', 'pose_estimate', [700, 480, 0.3]);
  sample(1.0, 'mob_b', 'pose_estimate', [2600, 1200, -2.8]);
  sample(1.2, 'mob_a', 'map_row', [30, 40, 3]); // the cells (40..42, 30) robot 0 saw
  sample(1.2, 'mob_b2', 'map', [0, 0, 4000, 3000, 50, 0]);
  sample(1.2, 'mob_b2', 'map_row', [10, 5, 2, 60, 1]); // robot 1's other controller: two runs of row 10
  lines.push({ n: n++, t: 1.5, type: 'fire', transition: 'go', seq: 1 },
    { n: n++, t: 1.5, type: 'marking', marked: { done: 1 }, changed: { idle: 0, done: 1 } }, { type: 'end', reason: 'cell stopped' });
  fs.writeFileSync(file, lines.map((l) => JSON.stringify(l)).join('\n') + '\n');
}

test('two mobile robots: a floor panel each, with its own pose, route and map', async () => {
  const file = path.join(scratch, 'two.rec');
  writeTwoRobotRecord(file);
  const { url, origin } = await serve('--replay=' + file, [], 'two');
  const page = await open(url);
  await until('the net drawn', () => page.evaluate(() => window.cellnetPage.graph()?.nodes().length === 3));
  await page.focus('#replay-slider');
  await page.keyboard.press('End');
  await until('the end of the record', () => page.evaluate(() => window.cellnetPage.state.marked.done === 1));
  await until('two floor panels', () => page.locator('[data-panel="floor"]').count().then((c) => c === 2));
  const floor = (robot) => page.locator('[data-panel="floor"][data-robot="' + robot + '"]');
  const robotAt = (robot) => floor(robot).locator('g.robot').evaluate((r) => [Number(r.dataset.x), Number(r.dataset.y)]);
  assert.deepEqual(await robotAt('0'), [700, 480]);
  assert.deepEqual(await robotAt('1'), [2600, 1200]);
  assert.equal(await floor('0').locator('circle.route-point').count(), 3);
  assert.equal(await floor('1').locator('circle.route-point').count(), 2);
  assert.equal(await floor('0').locator('g.robot').count(), 1, 'one robot drawn on each floor');
  assert.equal(await floor('0').locator('rect.obstacle').count(), 1);
  assert.equal(await floor('1').locator('rect.obstacle').count(), 2);
  const seen = (robot) => floor(robot).locator('rect.seen-cell').evaluateAll((cells) =>
    cells.map((c) => [Number(c.dataset.row), Number(c.dataset.col), Number(c.dataset.cells), Number(c.getAttribute('x')),
      Number(c.getAttribute('width'))]));
  assert.deepEqual(await seen('0'), [[30, 40, 3, 2000, 150]]);
  assert.deepEqual(await seen('1'), [[10, 5, 2, 250, 100], [10, 60, 1, 3000, 50]]);
  assert.match(await floor('0').locator('.world-caption').textContent(), /^mobile robot 0 \(mob_a\) at 700, 480 mm/);
  assert.match(await floor('1').locator('.world-caption').textContent(), /^mobile robot 1 \(mob_b, mob_b2\) at 2600, 1200 mm .*3 map cells seen/);
  await page.screenshot({ path: path.join(SHOTS, 'two-robots.png') });
  // Back to the start: the floors go with the samples that made them.
  await page.keyboard.press('Home');
  await until('no floor panel', () => page.locator('[data-panel="floor"]').count().then((c) => c === 0));
  assert.deepEqual(page.errors, []);
  onlyTo(page, origin);
  await page.close();
});

test('a net of 2,000 places and 2,000 transitions is laid out and drawn', async (t) => {
  const file = path.join(scratch, 'large.rec');
  writeLargeRecord(file, 2000);
  const { url } = await serve('--replay=' + file, [], 'large');
  const page = await open(url);
  await until('the large net drawn', () => page.evaluate(() => window.cellnetPage.graph()?.nodes().length === 4000
    && window.cellnetPage.state.drawMs > 0), 4 * LIMIT_MS);
  const { layoutMs, drawMs } = await page.evaluate(() => window.cellnetPage.state);
  // Beside it, in the same browser and run, the same elements drawn the way the page drew them before (all given
  // to cytoscape's constructor, straight arcs with arrowheads, every label drawn, device pixels): from the
  // making of the elements to the first frame painted, as the page's drawMs.
  const beforeMs = await page.evaluate(() => new Promise((resolve) => {
    const live = window.cellnetPage.graph();
    const elements = live.elements().map((e) => (e.isNode() ? { data: { ...e.data() }, position: { ...e.position() } }
      : { data: { ...e.data() } }));
    const box = document.createElement('div');
    box.style.cssText = 'position:fixed;left:0;top:0;width:900px;height:500px;z-index:-1';
    document.body.append(box);
    const begun = performance.now();
    const old = cytoscape({ container: box, elements, layout: { name: 'preset' }, textureOnViewport: true,
      hideEdgesOnViewport: true, style: [
        { selector: 'node', style: { label: 'data(label)', 'text-wrap': 'wrap', 'font-size': 10, 'text-valign': 'bottom',
          'text-margin-y': 3, 'background-color': '#fff', 'border-width': 2, 'border-color': '#44505e' } },
        { selector: 'node[kind="place"]', style: { shape: 'ellipse', width: 30, height: 30 } },
        { selector: 'node[kind="transition"]', style: { shape: 'rectangle', width: 10, height: 34, 'background-color': '#44505e' } },
        { selector: 'edge', style: { width: 1.5, 'curve-style': 'straight', 'target-arrow-shape': 'triangle',
          'line-color': '#8a96a3', 'target-arrow-color': '#8a96a3', label: 'data(label)', 'font-size': 9 } }] });
    old.fit(undefined, 20);
    requestAnimationFrame(() => requestAnimationFrame(() => {
      const ms = performance.now() - begun;
      old.destroy();
      box.remove();
      resolve(ms);
    }));
  }));
  // Measured, not asserted (the machine is shared): the figures go to the test's output and beside the shots.
  const figures = '2000 places + 2000 transitions: layout ' + layoutMs.toFixed(0) + ' ms, whole drawing (to the first '
    + 'frame painted) ' + drawMs.toFixed(0) + ' ms; drawn as before: ' + beforeMs.toFixed(0) + ' ms (load average '
    + os.loadavg()[0].toFixed(1) + ')';
  t.diagnostic(figures);
  fs.writeFileSync(path.join(SHOTS, 'layout-2000.txt'), figures + '\n');
  await page.click('#replay-step');
  await until('the firing', () => page.evaluate(() => window.cellnetPage.state.marked.p1 === 1));
  // Panning: drags of the view there and back, each moving it.
  const box = await page.locator('#graph').boundingBox();
  const pan = () => page.evaluate(() => window.cellnetPage.graph().pan().x);
  for (let i = 0; i < 4; ++i) {
    const before = await pan();
    const dx = i % 2 === 0 ? 200 : -200;
    // Near the top edge: the fitted net is a wide, low band in the middle, and a drag on a node moves the node.
    await page.mouse.move(box.x + 400, box.y + 12);
    await page.mouse.down();
    await page.mouse.move(box.x + 400 + dx, box.y + 16, { steps: 5 });
    await page.mouse.up();
    await until('the view to move', async () => Math.sign((await pan()) - before) === Math.sign(dx));
  }
  await page.click('#jump-active');
  await page.screenshot({ path: path.join(SHOTS, 'large.png') });
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('cellnet web of no running cell exits 5', async () => {
  const web = start(['web', 'nosuchcell' + process.pid, '--port', '0'], 'web-none');
  assert.equal(await web.exited, 5);
});
