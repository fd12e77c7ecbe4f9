// What the end-to-end tests of the playground share (playground.test.mjs, hardware.test.mjs, each
// run by `node --test tests/e2e/` in a process of its own, side by side): a static server for web/
// on a free loopback port, one Debian Chromium with a 1280 px page, and the CLI the page's numbers
// are checked against. Every test fails on a page error, a console error or a request that leaves
// the page's own origin (assertNoProblems).
import { after, before } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { ROOT, launchChromium, serveWeb } from './harness.mjs';

let server;
export let origin;
export let browser;
let context;
export let page;
let problems = [];
export let tmp;

/** A new page in `ctx` that records errors and foreign requests into `problems`. */
export async function watchedPage(ctx) {
  const p = await ctx.newPage();
  p.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  p.on('console', (m) => m.type() === 'error' && problems.push(`console error: ${m.text()}`));
  p.on('request', (r) => !r.url().startsWith(origin) && problems.push(`request outside the page: ${r.url()}`));
  return p;
}

export async function open(p, hash = '') {
  await p.goto(`${origin}/${hash}`);
  await p.waitForSelector('body[data-ready="true"]', { timeout: 15000 });
}

export const summary = (p, key) => p.textContent(`#summary dd[data-key="${key}"]`);

export const planJson = (p) => p.evaluate(() => window.playground.planJson());

/** Page coordinates of a ground point (m) in the editor; the editor is scrolled into view first
 * when it is not all in view (between the steps' bar and the status line). */
export const at = (p, x, y) => p.evaluate(([x, y]) => {
  const r = window.playground.editor.canvas.getBoundingClientRect();
  const top = document.getElementById('path').getBoundingClientRect().bottom;
  const bottom = document.getElementById('messages').getBoundingClientRect().top;
  if (r.top < top || r.bottom > bottom) window.playground.editor.canvas.scrollIntoView({ block: 'center' });
  return window.playground.clientPoint(x, y);
}, [x, y]);

/** RGBA of the editor canvas's device pixel under a ground point. */
export async function editorPixel(p, x, y) {
  return p.evaluate(([x, y]) => {
    const { editor } = window.playground;
    const [px, py] = editor.toScreen(x, y);
    const dpr = window.devicePixelRatio || 1;
    const ctx = editor.canvas.getContext('2d');
    return Array.from(ctx.getImageData(Math.round(px * dpr), Math.round(py * dpr), 1, 1).data);
  }, [x, y]);
}

/** How many pixels of a canvas are within `tol` of a colour. */
export async function countColour(p, id, [r, g, b], tol = 40) {
  return p.evaluate(([id, r, g, b, tol]) => {
    const c = document.getElementById(id);
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (Math.abs(d[i] - r) + Math.abs(d[i + 1] - g) + Math.abs(d[i + 2] - b) < tol && d[i + 3] > 200) n++;
    }
    return n;
  }, [id, r, g, b, tol]);
}

/** The CLI binary the page's numbers are checked against: $ZMPWALK_CLI (the test command gives
 * the one its `cargo test` built: a `cargo build` here would build it again, with the features of
 * one package rather than the workspace's), else built once (the dev profile's numbers are the
 * release build's). */
export let cliBinary = process.env.ZMPWALK_CLI ? path.resolve(ROOT, process.env.ZMPWALK_CLI) : null;

export function cli(args) {
  if (!cliBinary) {
    execFileSync('cargo', ['build', '--locked', '--quiet', '--bin', 'zmpwalk'], { cwd: ROOT, stdio: 'inherit' });
    cliBinary = path.join(ROOT, 'target', 'debug', 'zmpwalk');
  }
  return execFileSync(cliBinary, args, { cwd: ROOT, encoding: 'utf8' });
}

/** The CLI's error line for `args`, which it must refuse: { message (without `error: `), field
 * (the field's path, which the CLI writes after the message in brackets, or null) }. */
export function cliError(args) {
  cli(['schema']); // (built)
  const run = spawnSync(cliBinary, args, { cwd: ROOT, encoding: 'utf8' });
  assert.equal(run.status, 1, run.stdout);
  const [, message, field] = run.stderr.trim().match(/^error: (.*?)(?: \[(\S+)\])?$/s);
  return { message, field: field ?? null };
}

/** The CLI's error message for `args` (the page has the field's path on hover). */
export function cliRefusal(args) {
  return cliError(args).message;
}

/** Writes the page's plan (every default written out) to a file for the CLI. */
export async function planFile(p, name) {
  const file = path.join(tmp, name);
  await fs.writeFile(file, await p.evaluate(() => window.playground.app.walk.planned.plan_json()));
  return file;
}

/** The text of a row of the CLI summary after its label column (`verdict           …`), with
 * the lines under it that continue it (the flash fit's, one per board). */
export function cliLine(summaryText, label) {
  const lines = summaryText.split('\n');
  const first = lines.findIndex((l) => l.startsWith(label.padEnd(18)));
  assert.ok(first >= 0, `no ${label} line in\n${summaryText}`);
  let end = first + 1;
  while (end < lines.length && lines[end].startsWith(' '.repeat(18))) end++;
  return lines.slice(first, end).map((l) => l.slice(18)).join('\n');
}

export const numbers = (text) => text.match(/-?\d+\.\d+/g).map(Number);

/** A controller as the page names it: the CLI schema's words for it (`look-ahead, preview`). */
export function controllerWords(name) {
  const kind = JSON.parse(cli(['schema', '--json'])).flatMap((g) => g.fields).find((f) => f.path === 'controller.kind');
  return kind.option_words[kind.options.indexOf(name)];
}

// Colours of web/draw.js (COLORS): the multi-mass ZMP and the first failure.
export const MULTIBODY = [0x00, 0x97, 0xa7];

export const FAILURE = [0xe0, 0x00, 0x00];

/** Waits for the next two animation frames, so the canvases show the latest state. */
export const drawn = (p) => p.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

export function assertNoProblems() {
  const found = problems;
  problems = [];
  assert.deepEqual(found, []);
}

/** Starts the server, the browser and `page` before the file's tests, and stops them after. */
export function usePage() {
  before(async () => {
    tmp = await fs.mkdtemp(path.join(os.tmpdir(), 'zmpwalk-e2e-'));
    ({ server, origin } = await serveWeb());
    browser = await launchChromium();
    context = await browser.newContext({ viewport: { width: 1280, height: 800 }, acceptDownloads: true });
    page = await watchedPage(context);
  });
  after(async () => {
    await browser?.close();
    await new Promise((resolve) => server?.close(resolve));
    if (tmp) await fs.rm(tmp, { recursive: true, force: true });
  });
}

/** A context whose pages record every layout shift from the start (buffered into window.shifts). */
export async function shiftContext(width) {
  const ctx = await browser.newContext({ viewport: { width, height: 900 } });
  await ctx.addInitScript(() => {
    window.shifts = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) {
        window.shifts.push({ value: e.value, recent: e.hadRecentInput, sources: e.sources.map((s) => s.node?.id || s.node?.className || s.node?.nodeName || '?') });
      }
    }).observe({ type: 'layout-shift', buffered: true });
  });
  return ctx;
}

/** Counts, from now on, the animation frames the page's thread runs while the progress bar `bar`
 * (an id) is shown, into window.frames: that the page keeps drawing while a worker computes is
 * what shows the work is off its thread (a count, not a duration: a loaded machine draws fewer
 * frames, never none). */
export function countFrames(p, bar) {
  return p.evaluate((bar) => {
    window.frames = 0;
    const count = () => {
      if (!document.getElementById(bar).hidden) window.frames++;
      requestAnimationFrame(count);
    };
    requestAnimationFrame(count);
  }, bar);
}

/** Imports issue 26's MG996R build (examples/plans/mg996r_build.json) from its file. */
export async function importMg996r(p) {
  await p.setInputFiles('#import', {
    name: 'mg996r_build.json',
    mimeType: 'application/json',
    buffer: await fs.readFile(path.join(ROOT, 'examples', 'plans', 'mg996r_build.json')),
  });
  await p.waitForFunction(() => document.getElementById('status').textContent === 'Imported mg996r_build.json.');
}
