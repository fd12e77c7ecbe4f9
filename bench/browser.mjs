// Browser benchmark: what the user downloads (the module and its glue, gzipped), the first
// drawn walk after navigation over fresh loads, the planning pipeline and the physics replay
// (web/pkg-physics) timed inside headless Chromium, and the playground's drag-to-repaint latency
// (pointer event → frame drawn) over 100 drags. The page is opened with the benchmark flag
// (?bench), which makes its latency probes (web/probes.js). Prints numbers; asserts nothing
// about time. Run by scripts/bench.sh after scripts/build-web.sh.
//   node bench/browser.mjs [--baseline DIR]
// DIR: another build of the page (a web/ directory with its app.js and pkg/, e.g. main's: `git
// archive main web | tar -x -C /tmp/base` and the built files copied in), whose first drawn walk
// is measured in the same run, its loads alternating with this build's; the ratio of the
// medians is printed.
import fs from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import { WEB, launchChromium, serveWeb } from '../tests/e2e/harness.mjs';

const DRAGS = 100;
const REPS = 200;
const LOADS = 9;
const FIRST_WALK = 'zmpwalk:first-walk'; // web/probes.js

const at = process.argv.indexOf('--baseline');
const baselineDir = at > 0 ? path.resolve(process.argv[at + 1]) : null;

const { server, origin } = await serveWeb();
const baseline = baselineDir ? await serveWeb(baselineDir) : null;
const browser = await launchChromium();
const problems = [];
const watch = (p) => {
  p.on('pageerror', (e) => problems.push(e.message));
  p.on('console', (m) => m.type() === 'error' && problems.push(m.text()));
  return p;
};

// The first drawn walk: the end of the first frame that paints the top view with a walk, from
// the navigation's start, over fresh loads (a new browser context each: no cache, no compiled
// code kept); the median of 9 (the loads of one run spread widely on this machine). With a
// baseline its loads alternate with this build's, each round in the other order. Where the time
// went (this build's marks: main.js, state.js PHASES, probes.js): the page's script starts
// (app.js fetched and evaluated), the .wasm has arrived, the module is instantiated, the page is
// built, the first plan is open (planned, saved, its panels filled), the top view is drawn (the
// frame's script).
async function firstWalkLoad(site) {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = watch(await ctx.newPage());
  // Not waiting for the load event: the evaluate below, sent then, ran between the first frame
  // and its end-of-frame message (inside the interval measured). Sent at the commit, it
  // runs while the page waits for its files.
  await p.goto(`${site}/?bench`, { waitUntil: 'commit' });
  // Waited for with a plain expression (no function: playwright would first inject its own
  // script into the page, and compile it on the page's thread inside the interval
  // measured).
  await p.evaluate(`new Promise((resolve) => {
    const drawn = () => performance.getEntriesByName('${FIRST_WALK}').length > 0;
    if (drawn()) resolve();
    else new PerformanceObserver((_, o) => drawn() && (o.disconnect(), resolve())).observe({ type: 'mark' });
  })`);
  const load = await p.evaluate((name) => {
    const at = (n) => performance.getEntriesByName(n)[0]?.startTime;
    const wasm = performance.getEntriesByType('resource').find((r) => r.name.endsWith('.wasm'));
    return {
      first_walk_ms: at(name),
      script_ms: at('zmpwalk:script'),
      wasm_ms: wasm?.responseEnd,
      module_ms: at('zmpwalk:module'),
      built_ms: at('zmpwalk:built'),
      opened_ms: at('zmpwalk:opened'),
      top_ms: at('zmpwalk:top-view'),
    };
  }, FIRST_WALK);
  await ctx.close();
  return load;
}

const loads = [];
const baselineLoads = [];
for (let i = 0; i < LOADS; i++) {
  if (!baseline) {
    loads.push(await firstWalkLoad(origin));
  } else if (i % 2 === 0) {
    loads.push(await firstWalkLoad(origin));
    baselineLoads.push(await firstWalkLoad(baseline.origin));
  } else {
    baselineLoads.push(await firstWalkLoad(baseline.origin));
    loads.push(await firstWalkLoad(origin));
  }
}

const page = watch(await (await browser.newContext({ viewport: { width: 1280, height: 800 } })).newPage());
await page.goto(`${origin}/?bench`);
await page.waitForSelector('body[data-ready="true"]');

// The pipeline, called as the page calls it: plan JSON in, typed arrays out.
const pipeline = await page.evaluate(async (reps) => {
  const wasm = window.playground.core; // the page's module, initialised
  const second = await window.playground.files(); // the second module, for the export files
  const base = JSON.parse(wasm.default_plan_json());
  const twenty = { ...base, footprints: wasm.generate_footprints(20, 0.05, 0.08, 'forward') };
  // µs per run: the fastest of 5 batches, after a warm-up long enough for the engine to
  // compile the module's hot functions with its optimising tier.
  const time = (f) => {
    for (let i = 0; i < reps; i++) f();
    let best = Infinity;
    for (let b = 0; b < 5; b++) {
      const t0 = performance.now();
      for (let i = 0; i < reps / 5; i++) f();
      best = Math.min(best, ((performance.now() - t0) / (reps / 5)) * 1000);
    }
    return best;
  };
  const rows = [];
  for (const [name, plan] of [['default walk', base], ['20-step walk', twenty]]) {
    const json = JSON.stringify(plan);
    const probe = wasm.plan_walk(json);
    const samples = probe.summary().samples;
    probe.free();
    const plan_us = time(() => wasm.plan_walk(json).free());
    const arrays_us = time(() => {
      const w = wasm.plan_walk(json);
      w.table();
      w.figure();
      w.margins();
      w.free();
    });
    // A download: the second module plans the walk from the JSON and writes joints.csv.
    const csv_us = time(() => second.export_file(json, 'joints.csv'));
    rows.push({ name, json, dt_s: plan.sim.dt_s, samples, plan_us, arrays_us, csv_us });
  }
  return rows;
}, REPS);

// The physics replay (issue 12), called as the page's worker calls it (`simulate(plan_json)`:
// the plan planned, replayed in rapier3d, its files written), on the page's thread here: the
// fastest of 3 runs after one warm-up, on the pipeline's two walks. The simulated time is the
// steps taken × sim.dt_s.
const physicsRuns = await page.evaluate(async (walks) => {
  const physics = await import('./pkg-physics/zmpwalk_physics_web.js');
  await physics.default();
  const rows = [];
  for (const { name, json, dt_s } of walks) {
    const { steps, verdict } = physics.simulate(json);
    let best = Infinity;
    for (let i = 0; i < 3; i++) {
      const t0 = performance.now();
      physics.simulate(json);
      best = Math.min(best, performance.now() - t0);
    }
    rows.push({ name, steps, verdict, ms: best, simulated_s: steps * dt_s });
  }
  return rows;
}, pipeline.map(({ name, json, dt_s }) => ({ name, json, dt_s })));

// Drag-to-repaint: drag footprint 4 back and forth, one pointer move per frame.
await page.evaluate(() => {
  const { probes } = window.playground;
  probes.latency_ms.length = 0;
  probes.latency_from_event_ms.length = 0;
});
const fp = await page.evaluate(() => window.playground.app.plan.footprints[4]);
// The top view is the second step, below the robot's settings: in view first.
await page.evaluate(() => window.playground.editor.canvas.scrollIntoView({ block: 'center' }));
const [x0, y0] = await page.evaluate(([x, y]) => window.playground.clientPoint(x, y), [fp.x_m, fp.y_m]);
await page.mouse.move(x0, y0);
await page.mouse.down();
await page.mouse.move(x0 + 6, y0); // past the drag threshold
const frame = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
await frame();
for (let i = 0; i < DRAGS; i++) {
  await page.mouse.move(x0 + 6 + (i % 2 ? 8 : 0), y0 + (i % 4 < 2 ? 0 : 3));
  await frame();
}
await page.mouse.up();
const [latency, fromEvent] = await page.evaluate(() => {
  const { probes } = window.playground;
  return [probes.latency_ms.slice(), probes.latency_from_event_ms.slice()];
});
const [wasmFile, glueFile] = await Promise.all(['zmpwalk_bg.wasm', 'zmpwalk.js'].map((f) => fs.readFile(path.join(WEB, 'pkg', f))));
const wasmBytes = wasmFile.length;
const gz = (b) => zlib.gzipSync(b, { level: 9 }).length;
const [wasmGz, glueGz] = [gz(wasmFile), gz(glueFile)];
// The page's script: its modules and the glue, bundled and minified (scripts/build-web.sh). The
// budget counts the glue as wasm-bindgen writes it (pkg/zmpwalk.js), not its minified copy.
const appGz = gz(await fs.readFile(path.join(WEB, 'app.js')));
const [physicsGz, physicsGlueGz] = (
  await Promise.all(
    ['zmpwalk_physics_web_bg.wasm', 'zmpwalk_physics_web.js'].map((f) => fs.readFile(path.join(WEB, 'pkg-physics', f))),
  )
).map(gz);
await browser.close();
server.close();
baseline?.server.close();

const pct = (v, p) => {
  const s = [...v].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor((p / 100) * s.length))];
};
console.log('\nChromium (headless), the pipeline as the page calls it');
console.log('walk            samples   plan_walk µs   +typed arrays µs   joints.csv µs   ns/sample (plan_walk)');
for (const r of pipeline) {
  console.log(
    `${r.name.padEnd(15)} ${String(r.samples).padStart(7)} ${r.plan_us.toFixed(1).padStart(14)} ${r.arrays_us
      .toFixed(1)
      .padStart(18)} ${r.csv_us.toFixed(1).padStart(16)} ${((r.plan_us * 1000) / r.samples).toFixed(1).padStart(22)}`,
  );
}
const stats = (v) => `p50 ${pct(v, 50).toFixed(2)} ms, p95 ${pct(v, 95).toFixed(2)} ms, max ${Math.max(...v).toFixed(2)} ms`;
console.log(`\ndrag-to-repaint over ${latency.length} drags (pointer handler → frame drawn): ${stats(latency)}`);
console.log(`  from the event's timeStamp (adds the browser holding it until the frame): ${stats(fromEvent)}`);
console.log(`.wasm size: ${wasmBytes} bytes (${(wasmBytes / 1024).toFixed(1)} KiB)`);
console.log(`download (gzip -9): zmpwalk_bg.wasm ${wasmGz} + zmpwalk.js ${glueGz} = ${wasmGz + glueGz} bytes`);
console.log(`the page's script (gzip -9): app.js ${appGz} bytes (its modules and the glue, minified)`);
console.log(`physics module (gzip -9): zmpwalk_physics_web_bg.wasm ${physicsGz} + zmpwalk_physics_web.js ${physicsGlueGz} = ${physicsGz + physicsGlueGz} bytes`);
console.log('\nChromium (headless), the physics replay as the page\'s worker calls it (plan, replay, files; fastest of 3)');
console.log('walk            steps   simulated s   wall ms   µs/step   real-time factor   verdict');
for (const r of physicsRuns) {
  console.log(
    `${r.name.padEnd(15)} ${String(r.steps).padStart(5)} ${r.simulated_s.toFixed(2).padStart(13)} ${r.ms.toFixed(1).padStart(9)} ${((r.ms * 1000) / r.steps).toFixed(1).padStart(9)} ${(r.simulated_s / (r.ms / 1000)).toFixed(1).padStart(18)}   ${r.verdict}`,
  );
}
console.log(`\nfirst drawn walk over ${LOADS} fresh loads (ms from navigation start)${baseline ? `, alternating with the baseline's (${baselineDir})` : ''}:`);
console.log('load   app.js starts    .wasm arrived   module ready    page built   plan opened   top view drawn   frame ended (first drawn walk)');
const ms = (v) => (v === undefined ? '–' : v.toFixed(1));
const row = (label, l) =>
  console.log(
    `${label.padStart(4)} ${ms(l.script_ms).padStart(15)} ${ms(l.wasm_ms).padStart(15)} ${ms(l.module_ms).padStart(14)} ${ms(l.built_ms).padStart(13)} ${ms(l.opened_ms).padStart(13)} ${ms(l.top_ms).padStart(16)} ${ms(l.first_walk_ms).padStart(14)}`,
  );
loads.forEach((l, i) => row(String(i + 1), l));
baselineLoads.forEach((l, i) => row(`b${i + 1}`, l));
const median = (v) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)];
const firstWalk = median(loads.map((l) => l.first_walk_ms));
const baselineWalk = baseline ? median(baselineLoads.map((l) => l.first_walk_ms)) : null;
const twenty = pipeline.find((r) => r.name === '20-step walk');
const goal = (what, value, limit, unit) =>
  console.log(`goal: ${what} <= ${limit} ${unit}: ${value} ${unit} (${(value / limit).toFixed(2)} of the goal)`);
console.log('');
goal('plan_walk for the 20-step walk in Chromium', twenty.plan_us.toFixed(1), 1000, 'µs');
goal('drag-to-repaint p95 (pointer handler → frame drawn)', pct(latency, 95).toFixed(2), 16, 'ms');
goal('.wasm size', wasmBytes, 250000, 'bytes');
goal('module + JS glue gzipped', wasmGz + glueGz, 170000, 'bytes');
if (baseline) {
  const ratio = firstWalk / baselineWalk;
  console.log(
    `goal: first drawn walk, median of ${LOADS} fresh loads, <= 1.2 x the baseline's: ${firstWalk.toFixed(1)} ms against ${baselineWalk.toFixed(1)} ms, ratio ${ratio.toFixed(3)}`,
  );
} else {
  console.log(`first drawn walk, median of ${LOADS} fresh loads: ${firstWalk.toFixed(1)} ms (its goal is a ratio to a baseline: --baseline DIR)`);
}
goal('physics module + JS glue gzipped', physicsGz + physicsGlueGz, 600000, 'bytes');
goal('the default walk\'s physics replay in Chromium', (physicsRuns[0].ms / 1000).toFixed(3), 1, 's');
console.log(`load average at the end: ${os.loadavg().map((l) => l.toFixed(2)).join(' ')} (${os.cpus().length} cores)`);
if (problems.length) {
  console.error(`page problems: ${problems.join('; ')}`);
  process.exitCode = 1;
}
