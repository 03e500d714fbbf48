// SPDX-License-Identifier: Apache-2.0
// Benchmark (not a test: nothing asserted, ctest does not run it): how long the live page takes to draw a net of
// N places and N transitions, and where the time goes, with the machine's load beside the figures.
//   CELLNET_SOURCE_DIR=$PWD CELLNET_BINARY_DIR=$PWD/build tests/tools/web/run_browser_tests.sh \
//     tests/tools/web/large_net.bench.mjs            (env BENCH_PLACES=2000 BENCH_RUNS=5)
// Each run opens the page afresh on a replay of a made-up record (page_driver.mjs writeLargeRecord).
import { test, before, after } from 'node:test';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { SHOTS, LIMIT_MS, scratch, until, serve, open, launchBrowser, closeAll, writeLargeRecord } from './page_driver.mjs';

const PLACES = Number(process.env.BENCH_PLACES || 2000);
const RUNS = Number(process.env.BENCH_RUNS || 5);

before(launchBrowser);
after(closeAll);

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

test('the page draws a net of ' + PLACES + ' places and as many transitions', async (t) => {
  const file = path.join(scratch, 'bench.rec');
  writeLargeRecord(file, PLACES);
  const { url } = await serve('--replay=' + file, [], 'bench');
  const runs = [];
  for (let i = 0; i < RUNS; ++i) {
    const load = os.loadavg()[0];
    const page = await open(url);
    await until('the net drawn', () => page.evaluate((n) => window.cellnetPage.graph()?.nodes().length === n
      && window.cellnetPage.state.drawMs > 0, 2 * PLACES), 4 * LIMIT_MS);
    const s = await page.evaluate(() => {
      const { layoutMs, constructMs, refreshMs, fitMs, drawMs } = window.cellnetPage.state;
      return { layoutMs, constructMs, refreshMs, fitMs, drawMs };
    });
    // Panning: 60 steps of 10 px, one per animation frame, as a drag would; the frames' intervals say how
    // smoothly the view follows (16.7 ms is 60 frames a second).
    const frames = await page.evaluate(async () => {
      const cy = window.cellnetPage.graph();
      const next = () => new Promise((resolve) => requestAnimationFrame(resolve));
      const times = [await next()];
      for (let i = 0; i < 60; ++i) {
        cy.panBy({ x: 10, y: 4 });
        times.push(await next());
      }
      return times.slice(1).map((t, i) => t - times[i]);
    });
    runs.push({ ...s, panMs: median(frames), panWorstMs: Math.max(...frames), load });
    await page.close();
  }
  const keys = ['layoutMs', 'constructMs', 'refreshMs', 'fitMs', 'drawMs', 'panMs', 'panWorstMs'];
  const lines = [PLACES + ' places + ' + PLACES + ' transitions, ' + RUNS + ' runs, ' + os.cpus().length + ' cores'];
  for (const r of runs) {
    lines.push(keys.map((k) => k + ' ' + r[k].toFixed(0)).join(', ') + ' (load average ' + r.load.toFixed(1) + ')');
  }
  lines.push('median: ' + keys.map((k) => k + ' ' + median(runs.map((r) => r[k])).toFixed(0)).join(', ')
    + '; paint (drawMs - fitMs) ' + median(runs.map((r) => r.drawMs - r.fitMs)).toFixed(0)
    + ' (load average now ' + os.loadavg()[0].toFixed(1) + ')');
  for (const l of lines) t.diagnostic(l);
  fs.writeFileSync(path.join(SHOTS, 'bench-large-net.txt'), lines.join('\n') + '\n');
});
