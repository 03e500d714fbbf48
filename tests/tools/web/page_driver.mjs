// SPDX-License-Identifier: Apache-2.0
// What the browser tests and the page's benchmark share: running cellnet beside a headless Debian chromium
// (playwright-core, no browser download), bounded waits, and the made-up records they serve.
import { spawn, execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

export const SOURCE = process.env.CELLNET_SOURCE_DIR;
export const BINARY = process.env.CELLNET_BINARY_DIR;
export const CELLNET = path.join(BINARY, 'bin', 'cellnet');
export const SHOTS = path.join(BINARY, 'web-screenshots');
export const { chromium } = createRequire(path.join(SOURCE, 'tools/web/package.json'))('playwright-core');
export const LIMIT_MS = 120_000; // every wait is bounded, and generous: the machine is busy

export const children = [];
let browser;
export const scratch = fs.mkdtempSync(path.join(os.tmpdir(), 'cellnet-web-'));
fs.mkdirSync(SHOTS, { recursive: true });

export function start(args, name, cwd = scratch) {
  const out = fs.openSync(path.join(cwd, name + '.out'), 'w');
  const err = fs.openSync(path.join(cwd, name + '.err'), 'w');
  const child = spawn(CELLNET, args, { cwd, stdio: ['ignore', out, err] });
  child.logs = { out: path.join(cwd, name + '.out'), err: path.join(cwd, name + '.err') };
  child.exited = new Promise((resolve) => child.on('exit', (code) => resolve(code)));
  children.push(child);
  return child;
}

export function cellnet(...args) {
  return execFileSync(CELLNET, args, { cwd: scratch, encoding: 'utf8' });
}

export async function until(what, check, limit = LIMIT_MS) {
  const deadline = Date.now() + limit;
  let last;
  while (Date.now() < deadline) {
    try {
      last = await check();
      if (last) return last;
    } catch (error) {
      last = error;
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error('timed out waiting for ' + what + ' (last: ' + String(last) + ')');
}

export function status(cell) {
  return JSON.parse(cellnet('status', cell, '--json'));
}

/// Starts `cellnet web CELL ARGS` and waits for the URL it prints (CELL may be `--replay=RECORD`).
export async function serve(cell, extra = [], name = 'web') {
  const web = start(['web', cell, '--port', '0', ...extra], (name + '-' + cell).replace(/[^\w-]/g, '_'));
  const url = await until('the URL of cellnet web ' + cell, () => {
    const m = fs.readFileSync(web.logs.out, 'utf8').match(/ at (http:\/\/\S+)/);
    return m && m[1];
  });
  return { web, url, origin: new URL(url).origin };
}

/// A page that records its errors and every request it makes.
export async function open(url) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  page.errors = [];
  page.requests = [];
  page.on('pageerror', (error) => page.errors.push(String(error)));
  page.on('console', (m) => { if (m.type() === 'error') page.errors.push(m.text()); });
  page.on('request', (r) => page.requests.push(r.url()));
  page.on('response', (r) => { if (r.status() >= 400) page.errors.push(r.status() + ' ' + r.url()); });
  await page.goto(url);
  return page;
}

/// Starts the browser every page of open() is made in.
export async function launchBrowser() {
  browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    chromiumSandbox: false,
    // Outside a network namespace these keep the browser itself from any other host too.
    args: ['--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1', '--no-proxy-server', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--no-first-run'],
  });
}

/// Closes the browser and kills what start() started and is still running.
export async function closeAll() {
  if (browser) await browser.close();
  for (const c of children) if (c.exitCode === null) c.kill('SIGKILL');
}

/// A record of a made-up net of `n` places and `n` transitions (a ring with a cross arc every tenth transition)
/// with one firing, for the layout check.
export function writeLargeRecord(file, n) {
  const places = [];
  const transitions = [];
  for (let i = 0; i < n; ++i) {
    places.push({ id: 'p' + i, device: -1, command: '', initial: i % 100 === 0 ? 1 : 0 });
    const out = [[(i + 1) % n, 1]];
    if (i % 10 === 0) out.push([(i + 37) % n, 1]);
    transitions.push({ id: 't' + i, in: [[i, 1]], out });
  }
  const marking = places.map((p) => p.initial);
  const net = { cell: 'large', net: { name: 'large', file: 'large.yaml', generation: 0 }, places, transitions,
    signals: [], devices: [], clock_origin_ns: 0, time_scale: 1, marking };
  const header = { type: 'header', format: 'cellnet-record', version: 1, cell: 'large', from_start: true, net };
  const marked = {};
  places.forEach((p) => { if (p.initial) marked[p.id] = 1; });
  delete marked.p0;
  marked.p1 = 1;
  const lines = [header, { n: 0, t: 1, type: 'fire', transition: 't0', seq: 1 },
    { n: 0, t: 1, type: 'marking', marked, changed: { p0: 0, p1: 1 } }, { type: 'end', reason: 'cell stopped' }];
  fs.writeFileSync(file, lines.map((l) => JSON.stringify(l)).join('\n') + '\n');
}

