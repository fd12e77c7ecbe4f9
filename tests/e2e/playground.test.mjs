// End-to-end tests of the playground's planner (web/) in Debian's Chromium, driven by
// playwright-core: editing footprints, the settings, the summary and its words, links and storage,
// the layout at three widths. What they share is in page.mjs; hardware.test.mjs, run beside this
// file, has the servos, the firmware and the physics replay.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createHash } from 'node:crypto';
import fs from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { ROOT } from './harness.mjs';
import {
  assertNoProblems,
  at,
  browser,
  cli,
  cliError,
  cliLine,
  controllerWords,
  countColour,
  countFrames,
  drawn,
  editorPixel,
  FAILURE,
  importMg996r,
  MULTIBODY,
  numbers,
  open,
  origin,
  page,
  planFile,
  planJson,
  shiftContext,
  summary,
  tmp,
  usePage,
  watchedPage,
} from './page.mjs';

usePage();

test("index.html's inline script is the one its Content-Security-Policy allows", async () => {
  const html = await fs.readFile(path.join(ROOT, 'web', 'index.html'), 'utf8');
  const scripts = [...html.matchAll(/<script>([\s\S]*?)<\/script>/g)].map((m) => m[1]);
  assert.equal(scripts.length, 1);
  const hash = createHash('sha256').update(scripts[0]).digest('base64');
  const csp = html.match(/http-equiv="Content-Security-Policy"\s+content="([^"]*)"/)[1];
  assert.ok(csp.includes(`'sha256-${hash}'`), `the CSP's script-src must name 'sha256-${hash}': ${csp}`);
});

test('the default walk loads and is drawn', async () => {
  await open(page);
  assert.equal(await summary(page, 'footprints'), '11 (9 steps)');
  assert.equal(await summary(page, 'duration'), '7.500 s');
  assert.match(await summary(page, 'margin'), /inside the support area/);
  await drawn(page);
  // Inside footprint 0 (right, at x 0, y −0.04) away from the paths: the right foot's red.
  const [r0, g0, b0] = await editorPixel(page, -0.035, -0.058);
  assert.ok(r0 > g0 + 30 && r0 > b0 + 30, `footprint 0 pixel ${[r0, g0, b0]}`);
  // Inside footprint 1 (left, at x 0, y 0.04): the left foot's blue.
  const [r1, g1, b1] = await editorPixel(page, -0.035, 0.058);
  assert.ok(b1 > r1 + 30 && b1 > g1, `footprint 1 pixel ${[r1, g1, b1]}`);
  // The COM path (#6c3483) in the top view, the model ZMP (#1e8449) in the plots, the right
  // leg (#c0392b) in the stick figure.
  assert.ok((await countColour(page, 'editor', [0x6c, 0x34, 0x83])) > 300, 'COM path drawn');
  assert.ok((await countColour(page, 'plots', [0x1e, 0x84, 0x49])) > 300, 'model ZMP plotted');
  assert.ok((await countColour(page, 'figure', [0xc0, 0x39, 0x2b])) > 100, 'stick figure drawn');
  // The verification: the verdict, and the multi-mass ZMP drawn in the top view and the plots.
  assert.equal(await summary(page, 'verdict'), 'STABLE');
  assert.match(await summary(page, 'mb-margin'), /^\d+\.\d{3} mm at t = \d+\.\d{3} s \(required 5\.000 mm\)$/);
  assert.ok((await countColour(page, 'editor', MULTIBODY)) > 300, 'multi-mass ZMP drawn');
  assert.ok((await countColour(page, 'plots', MULTIBODY)) > 300, 'multi-mass ZMP plotted');
  assert.equal(await countColour(page, 'editor', FAILURE), 0, 'no failure marked');
  // The comparison table fills in a moment after planning.
  await page.waitForSelector('#compare tbody tr[data-controller="exact"]:not([data-pending])');
  assert.equal(await page.locator('#compare tbody tr').count(), 3);
  // The verdict column: the paper's servo leaves the feet on this walk, preview and exact do not.
  const verdicts = await page.$$eval('#compare tbody tr', (rows) => rows.map((r) => r.cells[5].textContent));
  assert.match(verdicts[0], /^UNSTABLE \(-?\d+\.\d\)$/);
  assert.match(verdicts[1], /^stable \(\d+\.\d\)$/);
  assert.match(verdicts[2], /^stable \(\d+\.\d\)$/);
  assertNoProblems();
});

test('add, drag and delete a footprint by mouse; undo and redo', async () => {
  // Add: a double-click on empty ground ahead of the final stance appends a left footprint.
  const [ax, ay] = await at(page, 0.45, 0.04);
  await page.mouse.dblclick(ax, ay);
  assert.equal(await summary(page, 'footprints'), '12 (10 steps)');
  assert.equal(await summary(page, 'duration'), '8.100 s');
  let plan = JSON.parse(await planJson(page));
  assert.deepEqual(plan.footprints.at(-1), { side: 'left', x_m: 0.45, y_m: 0.04 });
  // The walk ends with the COM between the last two footprints (0.4, −0.04) and (0.45, 0.04).
  const comEnd = async () => (await summary(page, 'com-end')).match(/-?\d+\.\d+/g).map(Number);
  let [cx, cy] = await comEnd();
  assert.ok(Math.abs(cx - 0.425) < 2e-3 && Math.abs(cy) < 2e-3, `COM end ${cx}, ${cy}`);

  // Drag it 2 cm forward and 2 cm left.
  await page.mouse.move(ax, ay);
  await page.mouse.down();
  const [bx, by] = await at(page, 0.47, 0.06);
  await page.mouse.move(bx, by, { steps: 8 });
  await page.mouse.up();
  plan = JSON.parse(await planJson(page));
  assert.deepEqual(plan.footprints.at(-1), { side: 'left', x_m: 0.47, y_m: 0.06 });
  assert.equal(await page.inputValue('#sel-x'), '0.47');
  [cx, cy] = await comEnd();
  assert.ok(Math.abs(cx - 0.435) < 2e-3 && Math.abs(cy - 0.01) < 2e-3, `COM end ${cx}, ${cy}`);

  // Delete it with the keyboard (it is selected).
  await page.keyboard.press('Delete');
  assert.equal(await summary(page, 'footprints'), '11 (9 steps)');
  assert.equal(await summary(page, 'duration'), '7.500 s');

  // Undo brings it back where it was dragged; redo deletes it again; undo once more.
  await page.keyboard.press('Control+z');
  assert.equal(await summary(page, 'footprints'), '12 (10 steps)');
  assert.deepEqual(JSON.parse(await planJson(page)).footprints.at(-1), { side: 'left', x_m: 0.47, y_m: 0.06 });
  await page.keyboard.press('Control+Shift+z');
  assert.equal(await summary(page, 'footprints'), '11 (9 steps)');
  await page.keyboard.press('Control+z');
  assert.equal(await summary(page, 'footprints'), '12 (10 steps)');
  assertNoProblems();
});

test('deleting a footprint in the middle takes its pair of steps and the walk still plans', async () => {
  // Issue 27: it was refused ("side \"left\" repeats footprints[7]; sides must alternate").
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const before = JSON.parse(await planJson(p)).footprints;
  const [fx, fy] = await at(p, before[4].x_m, before[4].y_m);
  await p.mouse.click(fx, fy);
  await p.keyboard.press('Delete');
  const after = JSON.parse(await planJson(p)).footprints;
  assert.equal(after.length, before.length - 2);
  for (let k = 1; k < after.length; k++) assert.notEqual(after[k].side, after[k - 1].side, `footprint ${k}`);
  assert.equal(await summary(p, 'footprints'), `${after.length} (${after.length - 2} steps)`);
  assert.equal(await summary(p, 'verdict'), 'STABLE');
  await p.keyboard.press('Control+z');
  assert.deepEqual(JSON.parse(await planJson(p)).footprints, before);
  await ctx.close();
  assertNoProblems();
});

test('while a footprint is dragged the plots off screen are left as they were; the drag\'s end repaints them', async () => {
  // 600 px high: with the top view in the middle, the plots (the next step) start below the screen.
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 600 } });
  const p = await watchedPage(ctx);
  await open(p);
  const frames = (n) => p.evaluate((n) => new Promise((resolve) => {
    const next = () => (--n ? requestAnimationFrame(next) : resolve());
    requestAnimationFrame(next);
  }), n);
  // A digest of the plots' pixels, and whether the canvas is on screen.
  const plots = () => p.evaluate(() => {
    const c = document.getElementById('plots');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let h = 0;
    for (let i = 0; i < d.length; i += 4) h = (h * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) >>> 0;
    const r = c.getBoundingClientRect();
    return { h, onScreen: r.bottom > 0 && r.top < innerHeight };
  });
  const fp = await p.evaluate(() => window.playground.app.plan.footprints[4]);
  const [x, y] = await at(p, fp.x_m, fp.y_m);
  await frames(4);
  const before = await plots();
  assert.equal(before.onScreen, false, 'the plots are below the top view');
  await p.mouse.move(x, y);
  await p.mouse.down();
  // Moves with frames between them: each frame without a move is one the rest may use.
  for (const dx of [8, 16, 24, 32]) {
    await p.mouse.move(x + dx, y);
    await frames(3);
  }
  assert.notEqual(JSON.parse(await planJson(p)).footprints[4].x_m, fp.x_m, 'the footprint moved');
  assert.equal((await plots()).h, before.h, 'the plots off screen wait for the drag to end');
  await p.mouse.up();
  await frames(4);
  assert.notEqual((await plots()).h, before.h, 'the drag\'s end repaints the plots for the walk dragged to');
  await ctx.close();
  assertNoProblems();
});

test('a refused edit highlights the footprint and keeps the last valid walk', async () => {
  const before = await planJson(page);
  // Select footprint 4 (left, at x 0.1, y 0.04) and move it right of the right foot.
  const [x, y] = await at(page, 0.1, 0.055);
  await page.mouse.click(x, y);
  assert.equal(await page.textContent('#selection-title'), 'footprint 4 (left)');
  await page.fill('#sel-y', '-0.06');
  await page.waitForSelector('#error:not([hidden])');
  const error = await page.textContent('#error');
  assert.match(error, /^footprint 4 \(left, y -0\.06 m\) must be left of footprint 3/);
  assert.match(error, /footprint 4 highlighted/);
  assert.match(await summary(page, 'stale'), /last valid walk/);
  await drawn(page);
  // The refused footprint is drawn in the error red, at its new place.
  const [r, g, b] = await editorPixel(page, 0.13, -0.075);
  assert.ok(r > 200 && g < 140 && b < 140, `highlighted footprint pixel ${[r, g, b]}`);
  // The last valid walk is still drawn: the COM path is on the canvas.
  assert.ok((await countColour(page, 'editor', [0x6c, 0x34, 0x83])) > 300, 'COM path still drawn');
  await page.click('#undo');
  await page.waitForSelector('#error[hidden]', { state: 'attached' });
  assert.equal(await planJson(page), before);
  await page.keyboard.press('Escape');
  assertNoProblems();
});

test('every setting re-plans at once', async () => {
  await page.selectOption('#set-controller-kind', 'exact');
  assert.equal(await summary(page, 'controller'), 'exact solution, exact');
  assert.match(await summary(page, 'zmp-error'), /^x 0\.000 mm, y 0\.000 mm$/);
  await page.waitForSelector('#compare tbody tr.current[data-controller="exact"]:not([data-pending])');
  await page.fill('#set-timing-single_support_s', '0.6');
  assert.equal(await summary(page, 'duration'), '9.100 s');
  await page.fill('#set-timing-single_support_s', '0.5');
  await page.selectOption('#set-controller-kind', 'preview');
  assert.equal(await summary(page, 'duration'), '8.100 s');
  assert.equal(await summary(page, 'controller'), 'look-ahead, preview');
  assertNoProblems();
});

test('a bad import says why and keeps the plan', async () => {
  const before = await planJson(page);
  await page.setInputFiles('#import', {
    name: 'bad.json',
    mimeType: 'application/json',
    buffer: Buffer.from('{"robot": {"shin_m": 0.1}}'),
  });
  await page.waitForSelector('#status:not([hidden])');
  const status = await page.textContent('#status');
  assert.match(status, /^Import of bad\.json refused, the current plan is unchanged: plan JSON: robot\.shin_m: unknown field `shin_m`/);
  assert.equal(await planJson(page), before);
  assert.equal(await summary(page, 'footprints'), '12 (10 steps)');
  assertNoProblems();
});

test('a reload and the shared link keep the edited plan', async () => {
  const edited = await planJson(page);
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  assert.equal(await planJson(page), edited);
  assert.equal(await summary(page, 'footprints'), '12 (10 steps)');
  // The link alone (another browser profile, nothing stored) opens the same plan.
  const link = page.url();
  assert.match(link, /#plan=[A-Za-z0-9_-]+$/);
  const other = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(other);
  await p.goto(link);
  await p.waitForSelector('body[data-ready="true"]');
  assert.equal(await planJson(p), edited);
  await other.close();
  assertNoProblems();
});

test('the start-up: its steps in order, the first plan drawn once, no layout shift; a reload opens the edited plan the same way', async () => {
  const ctx = await shiftContext(1280);
  // How often each canvas is painted (each drawing starts by clearing its canvas).
  await ctx.addInitScript(() => {
    window.paints = {};
    const clear = CanvasRenderingContext2D.prototype.clearRect;
    CanvasRenderingContext2D.prototype.clearRect = function (...args) {
      if (this.canvas.id) window.paints[this.canvas.id] = (window.paints[this.canvas.id] ?? 0) + 1;
      return clear.apply(this, args);
    };
  });
  const p = await watchedPage(ctx);
  /** The start-up's marks (main.js, state.js PHASES) and the paints, once the page has settled:
   * ready, its comparison in, two frames drawn. */
  const started = async (footprints) => {
    await p.waitForSelector('body[data-ready="true"]');
    await p.waitForSelector('#compare tbody tr[data-controller="exact"]:not([data-pending])');
    await drawn(p);
    assert.equal(await summary(p, 'footprints'), footprints);
    return p.evaluate(() => ({
      marks: performance.getEntriesByType('mark').map((m) => m.name).filter((n) => n.startsWith('zmpwalk:')),
      phase: window.playground.app.phase,
      paints: window.paints,
      shifts: window.shifts,
    }));
  };
  const expected = {
    marks: ['zmpwalk:script', 'zmpwalk:module', 'zmpwalk:built', 'zmpwalk:opened', 'zmpwalk:ready'],
    phase: 'ready',
    paints: { editor: 1, plots: 1, figure: 1, 'sim-figure': 1 },
    shifts: [],
  };
  await p.goto(`${origin}/`);
  assert.deepEqual(await started('11 (9 steps)'), expected);
  // The plan opened is saved at once (not an edit: nothing to undo).
  assert.equal(await p.evaluate(() => localStorage.getItem('zmpwalk.plan')), await planJson(p));
  assert.match(p.url(), /#plan=[A-Za-z0-9_-]+$/);
  assert.equal(await p.isDisabled('#undo'), true);
  // An edit (a footprint added ahead of the final stance), then a reload: the edited plan opens,
  // in the same order, drawn once.
  const [x, y] = await at(p, 0.45, 0.04);
  await p.mouse.dblclick(x, y);
  await p.waitForFunction(() => window.playground.app.plan.footprints.length === 12 && !window.playground.app.error);
  const edited = await planJson(p);
  await p.reload();
  assert.deepEqual(await started('12 (10 steps)'), expected);
  assert.equal(await planJson(p), edited);
  assert.equal(await p.isDisabled('#undo'), false);
  await ctx.close();
  assertNoProblems();
});

test('the example plans: the page\'s summary is the CLI\'s, row for row; a bad plan\'s error is the CLI\'s error line', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const imported = async (file) => {
    await p.setInputFiles('#import', file);
    await p.waitForFunction((name) => document.getElementById('status').textContent.includes(name), path.basename(file));
  };
  // The plan the page refuses (edited from the default walk), in the CLI: the same message, and
  // the field the CLI names is the one the page names on hover (#error's title).
  const refused = async (name) => {
    await p.waitForSelector('#error:not([hidden])');
    const file = path.join(tmp, name);
    await fs.writeFile(file, await planJson(p));
    return { text: await p.textContent('#error'), field: await p.getAttribute('#error', 'title'), cli: cliError(['plan', file]) };
  };
  // A negative length, typed.
  await p.fill('#set-robot-shank_m', '-0.05');
  const length = await refused('negative-length.json');
  assert.deepEqual([length.text, length.field], [length.cli.message, length.cli.field]);
  assert.equal(length.field, 'robot.shank_m');
  await p.fill('#set-robot-shank_m', '0.1');
  await p.waitForSelector('#error[hidden]', { state: 'attached' });
  // A footprint on the other foot's side, typed: the page adds which footprint it marks.
  await p.evaluate(() => window.playground.app.select(4));
  await p.fill('#sel-y', '0.04');
  const footprint = await refused('bad-footprint.json');
  assert.deepEqual([footprint.text, footprint.field], [`${footprint.cli.message} (footprint 5 highlighted)`, footprint.cli.field]);
  assert.equal(footprint.field, 'footprints[4].y_m');
  await p.fill('#sel-y', '-0.04');
  await p.waitForSelector('#error[hidden]', { state: 'attached' });
  // An unknown field, imported: the status line says why, in the CLI's words (its line and
  // column are the file's).
  const unknown = path.join(tmp, 'unknown-field.json');
  await fs.writeFile(unknown, JSON.stringify({ ...JSON.parse(await planJson(p)), robot: { shank_mm: 0.1 } }, null, 2));
  await imported(unknown);
  const status = await p.textContent('#status');
  const { message } = cliError(['plan', unknown]);
  assert.match(message, /unknown field `shank_mm`/);
  assert.ok(status.endsWith(`: ${message}`), `${status}\ndoes not end with the CLI's\n${message}`);
  // The example plans, imported.
  const dir = path.join(ROOT, 'examples', 'plans');
  const examples = (await fs.readdir(dir)).filter((f) => f.endsWith('.json'));
  assert.ok(examples.length >= 2, examples.join());
  // Every row of the page's summary is the CLI summary's line under its label (the flash fit
  // one line per board); what can help a failed verdict the CLI says in its answer.
  const CLI_LABELS = {
    controller: 'controller', footprints: 'footprints', duration: 'duration', samples: 'samples',
    'zmp-error': 'max |ZMP - ref|', margin: 'support margin', 'mb-error': 'multi-mass ZMP',
    'mb-margin': 'multi-mass margin', verdict: 'verdict', correction: 'correction',
    'com-end': 'COM at the end', 'peak-speed': 'peak joint speed', servo: 'servos',
    fk: 'FK of the table', flash: 'flash fit',
  };
  for (const name of examples) {
    await imported(path.join(dir, name));
    const text = cli(['plan', path.join(dir, name)]);
    const rows = await p.$$eval('#summary dd', (dds) => dds.map((dd) => [dd.dataset.key, dd.textContent]));
    assert.ok(rows.some(([key]) => key === 'verdict'), name);
    for (const [key, value] of rows.filter(([key]) => key !== 'hint')) {
      assert.ok(CLI_LABELS[key], `${name}: a summary row ${key} the CLI has no label for`);
      assert.equal(value, cliLine(text, CLI_LABELS[key]), `${name}: ${key}`);
    }
  }
  await ctx.close();
  assertNoProblems();
});

test('the downloaded files equal the CLI files for the same plan', async () => {
  const cliOut = path.join(tmp, 'cli');
  cli(['plan', await planFile(page, 'plan.json'), '--out', cliOut]);
  for (const name of ['joints.csv', 'result.json', 'gait.h', 'stabilizer.h', 'joints_fixed.csv', 'loads.csv']) {
    const [download] = await Promise.all([page.waitForEvent('download'), page.click(`#downloads button[data-file="${name}"]`)]);
    assert.equal(download.suggestedFilename(), name);
    const saved = path.join(tmp, `page-${name}`);
    await download.saveAs(saved);
    const [fromPage, fromCli] = await Promise.all([fs.readFile(saved), fs.readFile(path.join(cliOut, name))]);
    assert.ok(fromPage.length > 1000, `${name}: ${fromPage.length} bytes`);
    assert.ok(fromPage.equals(fromCli), `${name}: the page's ${fromPage.length} bytes differ from the CLI's ${fromCli.length}`);
  }
  assertNoProblems();
});

/** The link of a plan text (#plan=base64url). */
const linkOf = (json) => `#plan=${Buffer.from(json).toString('base64url')}`;

/** Opens the page anew (a load, not a hash change) with `hash`. */
async function reopen(p, hash) {
  await p.goto('about:blank');
  await open(p, hash);
}

test('a bad link keeps the stored plan, says why and offers its text to copy', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  await ctx.grantPermissions(['clipboard-read', 'clipboard-write'], { origin });
  const p = await watchedPage(ctx);
  await open(p);
  // The user's robot: shank 0.12 m.
  await p.fill('#set-robot-shank_m', '0.12');
  await p.press('#set-robot-shank_m', 'Tab');
  const mine = await planJson(p);
  const truncated = mine.slice(0, 200);
  await reopen(p, linkOf(truncated));
  assert.match(await p.textContent('#status'), /^The plan in the link could not be opened \(plan JSON: .*EOF.*\); your stored plan is open, unchanged\.$/);
  assert.equal(await planJson(p), mine);
  assert.equal(await p.evaluate(() => localStorage.getItem('zmpwalk.plan')), mine);
  assert.equal(await p.isVisible('#unopened'), true);
  assert.equal(await p.inputValue('#unopened-text'), truncated);
  assert.match(await p.textContent('#unopened-why'), /^From the link: plan JSON: /);
  await p.click('#unopened-copy');
  await p.waitForFunction(() => document.getElementById('status').textContent.startsWith('Copied'));
  assert.equal(await p.evaluate(() => navigator.clipboard.readText()), truncated);
  await p.click('#unopened-close');
  assert.equal(await p.isVisible('#unopened'), false);
  // Not base64 at all: the same, the raw text offered.
  await reopen(p, '#plan=not-a-plan!');
  assert.equal(await planJson(p), mine);
  assert.equal(await p.inputValue('#unopened-text'), 'not-a-plan!');

  // A stored plan that cannot be opened: the default walk, the text kept aside and offered.
  await p.evaluate(() => localStorage.setItem('zmpwalk.plan', '{"footprints": 3}'));
  await reopen(p, '');
  assert.match(await p.textContent('#status'), /^The plan in this browser's storage could not be opened \(plan JSON: footprints: invalid type/);
  assert.equal(await summary(p, 'footprints'), '11 (9 steps)');
  assert.equal(await p.inputValue('#unopened-text'), '{"footprints": 3}');
  assert.equal(await p.evaluate(() => localStorage.getItem('zmpwalk.unopened')), '{"footprints": 3}');
  await ctx.close();
  assertNoProblems();
});

test('a link that opens can be undone back to the stored plan; a corrupt undo history is dropped with a message', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  await p.fill('#set-robot-shank_m', '0.12');
  await p.press('#set-robot-shank_m', 'Tab');
  const mine = await planJson(p);
  const other = JSON.stringify({ ...JSON.parse(mine), footprints: JSON.parse(mine).footprints.slice(0, 6) });
  await reopen(p, linkOf(other));
  assert.equal(await summary(p, 'footprints'), '6 (4 steps)');
  assert.match(await p.textContent('#status'), /Undo brings back the plan this browser had/);
  await p.click('#undo');
  assert.equal(await planJson(p), mine);

  await p.evaluate(() => localStorage.setItem('zmpwalk.undo', '{"undo": [42], "redo": []}'));
  await reopen(p, '');
  assert.match(await p.textContent('#status'), /^The undo history in this browser's storage could not be read \(not two lists of plans\); it starts empty\.$/);
  assert.equal(await planJson(p), mine);
  assert.equal(await p.isDisabled('#undo'), true);
  await p.evaluate(() => localStorage.setItem('zmpwalk.undo', '{"undo": ['));
  await reopen(p, '');
  assert.match(await p.textContent('#status'), /undo history .* could not be read/);
  assert.equal(await planJson(p), mine);
  await ctx.close();
  assertNoProblems();
});

test('a refused plan disables the downloads and the verdict says REFUSED, not STABLE', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  assert.equal(await summary(p, 'verdict'), 'STABLE');
  assert.equal(await p.isDisabled('#downloads button[data-file="gait.h"]'), false);
  await p.fill('#set-robot-shank_m', '0');
  await p.waitForSelector('#error:not([hidden])');
  assert.match(await summary(p, 'verdict'), /^REFUSED: the edited plan cannot be planned/);
  assert.equal(await p.getAttribute('#summary dd[data-key="verdict"]', 'class'), 'bad');
  const disabled = await p.$$eval('#downloads button', (bs) => bs.map((b) => b.disabled));
  assert.ok(disabled.length >= 6 && disabled.every(Boolean), `downloads disabled: ${disabled}`);
  assert.match(await p.textContent('#downloads-note'), /^Downloads are off: the edited plan is refused/);
  // The field says it in words, with the unit and the range, under the input; the status line
  // says the same, the field's path on hover (issue 27: keys like `robot.shank_m:` were jargon).
  const words = 'shank length (ankle to knee), l1 must be more than 0 m and at most 100 m, got 0';
  assert.equal(await p.textContent('#set-robot-shank_m-msg'), words);
  assert.equal(await p.textContent('#error'), words);
  assert.equal(await p.getAttribute('#error', 'title'), 'robot.shank_m');
  // An empty field is said to be empty.
  await p.fill('#set-robot-shank_m', '');
  await p.waitForFunction(() => /is empty/.test(document.getElementById('error').textContent));
  assert.equal(await p.textContent('#set-robot-shank_m-msg'), 'shank length (ankle to knee), l1 is empty; type a number, which must be more than 0 m and at most 100 m');
  await p.fill('#set-robot-shank_m', '0.1');
  await p.waitForSelector('#error[hidden]', { state: 'attached' });
  assert.equal(await p.isDisabled('#downloads button[data-file="gait.h"]'), false);
  assert.equal(await summary(p, 'verdict'), 'STABLE');
  await ctx.close();
  assertNoProblems();
});

test('a decimal comma is read as a decimal point; text that is no number is refused at its field', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  await p.fill('#set-robot-shank_m', '0,12');
  await p.press('#set-robot-shank_m', 'Tab');
  assert.equal(JSON.parse(await planJson(p)).robot.shank_m, 0.12);
  assert.equal(await p.inputValue('#set-robot-shank_m'), '0.12');
  const before = await planJson(p);
  await p.fill('#set-robot-thigh_m', '0.1.2');
  assert.match(await p.textContent('#set-robot-thigh_m-msg'), /^“0\.1\.2” is not a number/);
  assert.equal(await planJson(p), before);
  await p.press('#set-robot-thigh_m', 'Tab');
  // The selected footprint's fields too.
  await p.evaluate(() => window.scrollTo(0, 0));
  const [x, y] = await at(p, 0.1, 0.04);
  await p.mouse.click(x, y);
  await p.fill('#sel-y', '0,05');
  await p.press('#sel-y', 'Tab');
  assert.equal(JSON.parse(await planJson(p)).footprints[3].y_m, 0.05);
  // Degrees beside radians under a joint-limit input.
  assert.equal(await p.textContent('#set-robot-joint_limits_rad-knee-1-msg'), `= ${((JSON.parse(before).robot.joint_limits_rad.knee[1] * 180) / Math.PI).toFixed(1)}°`);
  await ctx.close();
  assertNoProblems();
});

test('a COM height the legs cannot reach names the robot, not a footprint', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  await p.fill('#set-robot-com_height_m', '0.5');
  await p.waitForSelector('#error:not([hidden])');
  const error = await p.textContent('#error');
  assert.match(error, /^the robot cannot stand: at a pelvis height of 0\.5 m the hips are 0\.4\d+ m above the ankles/);
  assert.doesNotMatch(error, /footprint/);
  assert.equal(await p.evaluate(() => window.playground.app.error.footprint), null);
  assert.match(await p.textContent('#set-robot-com_height_m-msg'), /^the robot cannot stand/);
  await ctx.close();
  assertNoProblems();
});

test('the generator\'s steps are the steps the summary counts', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  await p.fill('#gen-steps', '12');
  await p.click('#generator button[type="submit"]');
  assert.equal(await summary(p, 'footprints'), '14 (12 steps)');
  await p.fill('#gen-stride', '0,04');
  await p.selectOption('#gen-direction', 'left');
  await p.click('#generator button[type="submit"]');
  assert.equal(await summary(p, 'footprints'), '14 (12 steps)');
  assert.equal(JSON.parse(await planJson(p)).footprints[2].y_m, 0.08);
  await ctx.close();
  assertNoProblems();
});

test('beside the generator: the distance and time of the walk, as the CLI says; the generator takes a distance', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const walked = () => p.textContent('#walked');
  assert.equal(await walked(), '9 steps, 0.400 m in 7.500 s');
  assert.equal(await walked(), cliLine(cli(['plan', await planFile(p, 'walked.json')]), 'walk'));
  // The user's walk (issue 27): 6 steps of 5 cm go 25 cm, and the field says so before Replace.
  await p.fill('#gen-steps', '6');
  assert.equal(await p.inputValue('#gen-distance'), '0.25');
  // 30 cm wanted: typed with its unit, the distance sets the steps.
  await p.fill('#gen-distance', '30 cm');
  assert.equal(await p.inputValue('#gen-steps'), '7');
  await p.click('#generator button[type="submit"]');
  assert.match(await walked(), /^7 steps, 0\.300 m in \d+\.\d{3} s$/);
  // A stride that does not divide it: the fewest steps of at most 4.5 cm, shrunk to walk it exactly.
  await p.fill('#gen-stride', '0.045');
  await p.fill('#gen-distance', '0.3');
  assert.equal(await p.inputValue('#gen-steps'), '8');
  await p.click('#generator button[type="submit"]');
  const footprints = JSON.parse(await planJson(p)).footprints;
  assert.ok(Math.abs(footprints.at(-1).x_m - 0.3) < 1e-9, footprints.at(-1).x_m);
  assert.ok(Math.abs(footprints[3].x_m - footprints[2].x_m - 0.3 / 7) < 1e-9);
  assert.match(await walked(), /^8 steps, 0\.300 m in /);
  assert.equal(await walked(), cliLine(cli(['plan', await planFile(p, 'walked-8.json')]), 'walk'));
  // A distance of 0 is refused with its field, and the plan stays.
  const before = await planJson(p);
  await p.fill('#gen-distance', '0');
  await p.click('#generator button[type="submit"]');
  assert.equal(await p.textContent('#status'), 'Generator: distance must be more than 0 m, got 0');
  assert.equal(await planJson(p), before);
  await ctx.close();
  assertNoProblems();
});

test('plain words first, the symbol after: labels, choices, messages; the plan JSON key on hover', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const schema = JSON.parse(cli(['schema', '--json'])).flatMap((g) => g.fields);
  const field = (path) => schema.find((f) => f.path === path);
  // Issue 27: "zc, l1/l2/l3, qe, r" were labels of their own.
  for (const [path, words] of [
    ['robot.shank_m', 'shank length (ankle to knee), l1 [m]'],
    ['robot.thigh_m', 'thigh length (knee to hip), l2 [m]'],
    ['robot.hip_width_m', 'hip width (hip joint to hip joint), l3 [m]'],
    ['robot.com_height_m', 'pelvis height (the centre of mass), zc [m]'],
    ['controller.qe', 'ZMP error weight, qe'],
    ['controller.r', 'input weight (jerk), r'],
  ]) {
    const id = `set-${path.replaceAll('.', '-')}`;
    assert.equal(await p.textContent(`label[for="${id}"]`), words);
    assert.ok((await p.getAttribute(`#${id}`, 'title')).startsWith(`${path}: `), path);
  }
  // Choices in words, the plan's name after, as the core says them ("lq_servo, preview, exact,
  // q15/qN, rc_pwm_us" were bare names).
  for (const path of ['controller.kind', 'export.format', 'export.servo.preset']) {
    const id = `#set-${path.replaceAll('.', '-')}`;
    const shown = await p.$$eval(`${id} option`, (os) => os.map((o) => [o.value, o.textContent]));
    assert.deepEqual(shown, field(path).options.map((o, i) => [o, field(path).option_words[i]]));
  }
  assert.equal(field('controller.kind').option_words[1], 'look-ahead, preview');
  assert.equal(field('export.format').option_words[0], 'fraction of π, q15');
  assert.equal(field('export.servo.preset').option_words[0], 'RC pulse µs, rc_pwm_us');
  assert.equal(await summary(p, 'controller'), 'look-ahead, preview');
  // A message names the field in words, the footprint by its number from 1; the key on hover.
  await p.fill('#set-robot-thigh_m', '-0.1');
  await p.waitForSelector('#error:not([hidden])');
  assert.equal(await p.textContent('#error'), 'thigh length (knee to hip), l2 must be more than 0 m and at most 100 m, got -0.1');
  assert.equal(await p.getAttribute('#error', 'title'), 'robot.thigh_m');
  await p.fill('#set-robot-thigh_m', '0.1');
  await p.waitForSelector('#error[hidden]', { state: 'attached' });
  await p.evaluate(() => window.playground.app.change((plan) => (plan.footprints[2].x_m = 0.3)));
  await p.waitForSelector('#error:not([hidden])');
  assert.match(await p.textContent('#error'), /^footprint 3 \(right leg\) at t = [\d.]+ s: the hip is [\d.]+ m from the ankle/);
  assert.equal(await p.getAttribute('#error', 'title'), 'footprints[2].x_m');
  await ctx.close();
  assertNoProblems();
});

test('clicks: empty ground deselects (adds nothing), a double-click adds; the hint names every gesture', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const [x, y] = await at(p, 0.1, 0.04);
  await p.mouse.click(x, y);
  assert.equal(await p.evaluate(() => window.playground.app.selected), 3);
  const before = await planJson(p);
  const [gx, gy] = await at(p, -0.05, 0);
  await p.mouse.click(gx, gy);
  assert.equal(await p.evaluate(() => window.playground.app.selected), null);
  assert.equal(await planJson(p), before);
  assert.equal(await p.textContent('#selection-title'), 'no footprint selected');
  await p.mouse.click(x, y);
  await p.keyboard.press('Escape');
  assert.equal(await p.evaluate(() => window.playground.app.selected), null);
  const [ax, ay] = await at(p, 0.45, 0.04);
  await p.mouse.dblclick(ax, ay);
  assert.equal(await summary(p, 'footprints'), '12 (10 steps)');
  assert.equal(await p.evaluate(() => window.playground.app.selected), 11);
  const hint = await p.textContent('#editor-hint');
  for (const words of ['Double-click the ground to add', 'click a foot to select', 'drag', 'Esc', 'deselect', 'Delete', 'undo', 'redo', 'pan', 'zoom']) {
    assert.ok(hint.includes(words), `hint names "${words}": ${hint}`);
  }
  await ctx.close();
  assertNoProblems();
});

/** The least distance of a sole's corner to the top view's edges [px] (negative: outside). */
const solesInside = (p) => p.evaluate(() => {
  const { editor } = window.playground;
  const [w, h] = [editor.canvas.clientWidth, editor.canvas.clientHeight];
  const corners = editor.soles().flat().map(([x, y]) => editor.toScreen(x, y));
  return Math.min(...corners.map(([sx, sy]) => Math.min(sx, w - sx, sy, h - sy)));
});

const editorView = (p) => p.evaluate(() => ({ ...window.playground.editor.view }));

test('the view follows the plan: a footprint added, dragged, typed or brought back outside the top view is brought in; the user\'s zoom is kept', async () => {
  // Issue 27: a double-clicked new footprint was drawn half outside the canvas.
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const MARGIN_PX = 8;
  // A double-click near the right edge: the new sole reaches past it; the view pans, at the same
  // scale (the soles fit at it).
  const v0 = await editorView(p);
  const [ax, ay] = await at(p, 0.48, 0.04);
  await p.mouse.dblclick(ax, ay);
  assert.equal(await summary(p, 'footprints'), '12 (10 steps)');
  await drawn(p);
  assert.ok((await solesInside(p)) >= MARGIN_PX, `after the double-click a sole is ${await solesInside(p)} px from the edge`);
  const v1 = await editorView(p);
  assert.equal(v1.scale, v0.scale, 'panned, not zoomed');
  assert.ok(v1.cx > v0.cx, `panned toward the new footprint: ${v0.cx} → ${v1.cx}`);

  // A drag to the top edge: the view stays while the foot is dragged (it stays under the
  // pointer), and follows once the drag ends.
  const edge = await p.evaluate(() => {
    const { editor } = window.playground;
    return editor.canvas.getBoundingClientRect().top + editor.canvas.clientTop + 4;
  });
  const [fx, fy] = await at(p, 0.48, 0.04);
  await p.mouse.move(fx, fy);
  await p.mouse.down();
  await p.mouse.move(fx, edge, { steps: 6 });
  await drawn(p);
  assert.deepEqual(await editorView(p), v1, 'the view stays during the drag');
  assert.ok((await solesInside(p)) < 0, 'the dragged sole reaches past the edge');
  await p.mouse.up();
  await drawn(p);
  assert.ok((await solesInside(p)) >= MARGIN_PX, `after the drag a sole is ${await solesInside(p)} px from the edge`);
  const v2 = await editorView(p);
  assert.equal(v2.scale, v1.scale, 'panned, not zoomed');

  // A typed coordinate far ahead: the view zooms out to take it in.
  assert.equal(await p.evaluate(() => window.playground.app.selected), 11);
  await p.fill('#sel-x', '1.5');
  await drawn(p);
  assert.ok((await solesInside(p)) >= MARGIN_PX, `after typing x a sole is ${await solesInside(p)} px from the edge`);
  const v3 = await editorView(p);
  assert.ok(v3.scale < v2.scale, `zoomed out: ${v2.scale} → ${v3.scale}`);

  // Undo brings the footprint back inside the view: nothing moves (no zoom in against the user's
  // view while every sole is in it).
  await p.click('#undo');
  await drawn(p);
  assert.ok((await solesInside(p)) >= MARGIN_PX);
  assert.deepEqual(await editorView(p), v3, 'the view stays when every sole is in it');

  // The ground dragged to pan the plan out of view, then Undo: the view comes back to the soles.
  // From the ground near the view's top right corner, 700 px to the left.
  const [gx, gy] = await p.evaluate(() => {
    const { editor } = window.playground;
    const r = editor.canvas.getBoundingClientRect();
    return [r.left + editor.canvas.clientLeft + editor.canvas.clientWidth - 10, r.top + editor.canvas.clientTop + 40];
  });
  await p.mouse.move(gx, gy);
  await p.mouse.down();
  await p.mouse.move(gx - 700, gy, { steps: 6 });
  await p.mouse.up();
  await drawn(p);
  assert.ok((await solesInside(p)) < 0, 'panned away from the plan');
  const panned = await editorView(p);
  await p.click('#undo');
  await drawn(p);
  assert.ok((await solesInside(p)) >= MARGIN_PX, `after undo a sole is ${await solesInside(p)} px from the edge`);
  assert.ok((await editorView(p)).scale <= panned.scale, 'not zoomed in');
  await ctx.close();
  assertNoProblems();
});

/** Touches on the page through the DevTools protocol: `points` [[x, y], …] in page pixels (none:
 * every finger lifted). */
async function touch(session, type, points) {
  await session.send('Input.dispatchTouchEvent', { type, touchPoints: points.map(([x, y], id) => ({ x, y, id })) });
}

test('on a touch screen the editor\'s hint names its touch gestures, and they work: double-tap, tap, one-finger drag, pinch', async () => {
  // Issue 27: on a phone the hint spoke of double-click, wheel and Ctrl+Z.
  const ctx = await browser.newContext({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });
  const p = await watchedPage(ctx);
  await open(p);
  const hints = await p.evaluate(() => window.playground.core.editor_hints());
  const hint = await p.textContent('#editor-hint');
  assert.equal(hint, hints.touch.replace(/[*[\]]/g, ''), 'the core\'s words');
  for (const word of ['double-click', 'click', 'wheel', 'ctrl', 'esc']) assert.ok(!hint.toLowerCase().includes(word), `no "${word}": ${hint}`);
  for (const words of ['Double-tap the ground to add', 'tap a foot to select', 'drag it to move', 'tap the ground to deselect', 'Delete', 'Undo', 'Redo', 'one finger to pan', 'pinch', 'zoom']) {
    assert.ok(hint.includes(words), `the hint names "${words}": ${hint}`);
  }
  // Nothing cut: the hint wraps inside the screen.
  assert.ok(await p.evaluate(() => {
    const el = document.getElementById('editor-hint');
    return el.scrollWidth <= el.clientWidth && el.getBoundingClientRect().right <= innerWidth;
  }), 'the hint fits the screen');

  // Double-tap adds, a tap on a foot selects it, a tap on the ground deselects.
  const [ax, ay] = await at(p, 0.45, 0.04);
  await p.touchscreen.tap(ax, ay);
  await p.touchscreen.tap(ax, ay);
  await p.waitForFunction(() => window.playground.app.plan.footprints.length === 12);
  assert.equal(await p.evaluate(() => window.playground.app.selected), 11);
  const [gx, gy] = await at(p, 0.2, 0.2);
  await p.touchscreen.tap(gx, gy);
  assert.equal(await p.evaluate(() => window.playground.app.selected), null);
  const [fx, fy] = await at(p, 0.2, 0.04);
  await p.touchscreen.tap(fx, fy);
  assert.equal(await p.evaluate(() => window.playground.app.selected), 5);

  const session = await ctx.newCDPSession(p);
  const plan = await planJson(p);
  // One finger dragged on the ground pans by as much, the plan unchanged.
  const view0 = await editorView(p);
  await touch(session, 'touchStart', [[gx, gy]]);
  for (let k = 1; k <= 5; k++) await touch(session, 'touchMove', [[gx - 8 * k, gy + 4 * k]]);
  await touch(session, 'touchEnd', []);
  const view1 = await editorView(p);
  assert.ok(Math.abs((view1.cx - view0.cx) * view0.scale - 40) < 1 && Math.abs((view0.cy - view1.cy) * view0.scale + 20) < 1, `panned ${JSON.stringify([view0, view1])}`);
  assert.equal(view1.scale, view0.scale);
  // Two fingers spread from 60 to 120 px apart: the view zooms twice in, the ground point under
  // their midpoint staying under it; the plan unchanged.
  const [mx, my] = await at(p, 0.2, 0);
  const under = async () => p.evaluate(([x, y]) => {
    const { editor } = window.playground;
    const r = editor.canvas.getBoundingClientRect();
    return editor.toWorld(x - r.left - editor.canvas.clientLeft, y - r.top - editor.canvas.clientTop);
  }, [mx, my]);
  const before = await under();
  await touch(session, 'touchStart', [[mx - 30, my], [mx + 30, my]]);
  for (let k = 1; k <= 6; k++) await touch(session, 'touchMove', [[mx - 30 - 5 * k, my], [mx + 30 + 5 * k, my]]);
  await touch(session, 'touchEnd', []);
  const view2 = await editorView(p);
  assert.ok(Math.abs(view2.scale / view1.scale - 2) < 0.02, `zoomed ${view1.scale} → ${view2.scale}`);
  const after = await under();
  assert.ok(1000 * Math.hypot(after[0] - before[0], after[1] - before[1]) < 1, `the point under the fingers ${before} → ${after}`);
  assert.equal(await planJson(p), plan, 'a pan and a pinch change no footprint');
  assert.equal(await p.evaluate(() => window.playground.app.selected), 5);
  await ctx.close();

  // With a mouse the hint stays the mouse's and the keyboard's.
  const mouse = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const d = await watchedPage(mouse);
  await open(d);
  const desktop = await d.textContent('#editor-hint');
  assert.equal(desktop, hints.mouse.replace(/[*[\]]/g, ''));
  for (const word of ['Double-click', 'Esc', 'Ctrl', 'wheel']) assert.ok(desktop.includes(word), `the mouse hint names "${word}"`);
  assert.equal(await d.textContent('#editor-hint b'), 'Double-click');
  await mouse.close();
  assertNoProblems();
});

test('no layout shift (CLS exactly 0) while editing, refusing and dragging; a dragged foot stays under the pointer within 1 mm', async () => {
  for (const width of [390, 1280, 1440]) {
    const ctx = await shiftContext(width);
    const p = await watchedPage(ctx);
    await open(p);
    await p.waitForSelector('#compare tbody tr[data-controller="exact"]:not([data-pending])');
    // Typing into a field, an error at it, and the fix.
    const zc = await p.inputValue('#set-robot-com_height_m');
    await p.fill('#set-robot-com_height_m', '0');
    await p.waitForSelector('#error:not([hidden])');
    await p.fill('#set-robot-com_height_m', zc);
    await p.waitForSelector('#error[hidden]', { state: 'attached' });
    await p.fill('#set-robot-shank_m', '0');
    await p.fill('#set-robot-shank_m', '0.1');
    await p.press('#set-robot-shank_m', 'Tab');
    await p.evaluate(() => window.scrollTo(0, 0));
    // Select footprint 5 at its centre and drag it by pixels, into a refused place and back.
    const f5 = JSON.parse(await planJson(p)).footprints[5];
    const [x0, y0] = await at(p, f5.x_m, f5.y_m);
    await p.mouse.move(x0, y0);
    await p.mouse.down();
    const worst = { mm: 0 };
    for (const [dx, dy] of [[8, 0], [16, -8], [24, -24], [30, 40], [12, -3], [40, -12]]) {
      await p.mouse.move(x0 + dx, y0 + dy, { steps: 3 });
      await drawn(p);
      const [f, pointer] = await p.evaluate(([cx, cy]) => {
        const { app, editor } = window.playground;
        const r = editor.canvas.getBoundingClientRect();
        const w = editor.toWorld(cx - r.left - editor.canvas.clientLeft, cy - r.top - editor.canvas.clientTop);
        return [app.plan.footprints[5], w];
      }, [x0 + dx, y0 + dy]);
      const mm = 1000 * Math.hypot(f.x_m - pointer[0], f.y_m - pointer[1]);
      worst.mm = Math.max(worst.mm, mm);
      assert.ok(mm <= 1, `${width} px, moved ${dx}, ${dy} px: footprint ${f.x_m}, ${f.y_m} is ${mm.toFixed(2)} mm from the pointer ${pointer}`);
    }
    // Onto footprint 4 (the soles overlap): refused while dragged, then out again.
    const f4 = JSON.parse(await planJson(p)).footprints[4];
    const [x4, y4] = await at(p, f4.x_m, f4.y_m);
    await p.mouse.move(x4, y4, { steps: 4 });
    await p.waitForSelector('#error:not([hidden])');
    await drawn(p);
    await p.mouse.move(x0 + 40, y0 - 12, { steps: 4 });
    await p.waitForSelector('#error[hidden]', { state: 'attached' });
    await p.mouse.up();
    await drawn(p);
    // The comparison of the new plan arrives.
    await p.waitForSelector('#compare-panel:not(.stale) #compare tbody tr[data-controller="exact"]:not([data-pending])');
    await drawn(p);
    const shifts = await p.evaluate(() => window.shifts);
    assert.deepEqual(shifts, [], `${width} px: layout shifts`);
    // The error showing at a field, for a look.
    await p.fill('#set-robot-shank_m', '0');
    await p.locator('#set-robot-shank_m').scrollIntoViewIfNeeded();
    assert.deepEqual(await p.evaluate(() => window.shifts), [], `${width} px: layout shifts after the field error`);
    await ctx.close();
  }
  assertNoProblems();
});

test('heavy legs: UNSTABLE with the failure marked; the multi-body correction makes them STABLE', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  // On ideal servos: this test is about the ZMP (2.4 kg overload the default servos' knees).
  const ideal = Buffer.from(JSON.stringify({ robot: { servo: { preset: 'ideal' } } })).toString('base64url');
  await open(p, `#plan=${ideal}`);
  for (const [part, kg] of [['pelvis', '0.6'], ['hip', '0.1'], ['knee', '0.4'], ['ankle', '0.4']]) {
    await p.fill(`#set-robot-mass_kg-${part}`, kg);
  }
  // The verdict says what the CLI says for the same plan, to the digit.
  const uncorrected = cli(['plan', await planFile(p, 'heavy.json')]);
  const verdict = await summary(p, 'verdict');
  assert.match(verdict, /^UNSTABLE: the ZMP of all the masses too close to the support area's edge at t = \d+\.\d{3} s, footprint 2 \(left\)/);
  assert.equal(verdict, cliLine(uncorrected, 'verdict'));
  assert.deepEqual(numbers(await summary(p, 'mb-margin')), numbers(cliLine(uncorrected, 'multi-mass margin')));
  assert.match(await summary(p, 'hint'), /multi-body correction/);
  await drawn(p);
  // The first failure: a marker at the multi-mass ZMP where it fails, a line in every plot.
  const failure = await p.evaluate(() => window.playground.app.walk.verification.first_failure);
  const [r, g, b] = await editorPixel(p, failure.zmp_m[0], failure.zmp_m[1]);
  assert.ok(r > 200 && g < 60 && b < 60, `failure marker pixel ${[r, g, b]}`);
  assert.ok((await countColour(p, 'editor', FAILURE)) > 150, 'failure and its support area marked');
  // (the plots also draw the required margin in that colour, unstable or not)
  const plotsMarked = await countColour(p, 'plots', FAILURE);
  await p.evaluate(() => window.scrollTo(0, 0)); // the settings inputs scrolled the page

  // The correction: a checkbox; the passes field applies only with it.
  assert.equal(await p.isEnabled('#set-verify-correction_passes'), false);
  await p.check('#set-verify-multibody_correction');
  assert.equal(await p.isEnabled('#set-verify-correction_passes'), true);
  assert.equal(await summary(p, 'verdict'), 'STABLE');
  assert.equal(JSON.parse(await planJson(p)).verify.multibody_correction, true);
  const corrected = cli(['plan', await planFile(p, 'heavy-corrected.json')]);
  const correction = await summary(p, 'correction');
  assert.match(correction, /^1 pass\(es\): .+ \(unstable before\)$/);
  assert.deepEqual(numbers(correction), numbers(cliLine(corrected, 'correction')));
  await drawn(p);
  assert.equal(await countColour(p, 'editor', FAILURE), 0, 'no failure marked');
  const plotsClear = await countColour(p, 'plots', FAILURE);
  assert.ok(plotsMarked - plotsClear > 150, `failure line in the plots: ${plotsMarked} then ${plotsClear} pixels`);
  await p.evaluate(() => window.scrollTo(0, 0)); // the settings inputs scrolled the page
  await ctx.close();
  assertNoProblems();
});

test('the fastest stable gait panel: one row per controller, as the CLI finds it; apply one', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  // A bracket the core refuses says why.
  await p.fill('#frontier-max', '0.05');
  await p.click('#frontier-run');
  await p.waitForSelector('#frontier-status.bad');
  assert.match(await p.textContent('#frontier-status'), /^frontier bracket/);
  await p.fill('#frontier-max', '20');
  const before = JSON.parse(await planJson(p));
  await p.click('#frontier-run');
  await p.waitForSelector('#frontier tr[data-controller="exact"]', { timeout: 30000 });
  assert.equal(await p.locator('#frontier tr[data-controller]').count(), 3);
  const expected = JSON.parse(cli(['frontier', await planFile(p, 'frontier.json'), '--json']));
  for (const row of expected) {
    const cells = await p.locator(`#frontier tr[data-controller="${row.controller}"] td`).allTextContents();
    const fastest = row.outcome.fastest;
    assert.deepEqual(cells.slice(0, 3), [controllerWords(row.controller), fastest.single_support_s.toFixed(3), fastest.double_support_s.toFixed(3)]);
  }
  // The search leaves the plan alone; Apply puts a row's controller and timing into it.
  assert.deepEqual(JSON.parse(await planJson(p)), before);
  const preview = expected.find((r) => r.controller === 'preview').outcome.fastest;
  await p.click('#frontier tr[data-controller="preview"] button');
  const applied = JSON.parse(await planJson(p));
  assert.equal(applied.controller.kind, 'preview');
  assert.equal(applied.timing.single_support_s, preview.single_support_s);
  assert.equal(applied.timing.double_support_s, preview.double_support_s);
  assert.notEqual(applied.timing.single_support_s, before.timing.single_support_s);
  assert.equal(await summary(p, 'verdict'), 'STABLE');
  assert.notEqual(await summary(p, 'duration'), '7.500 s');
  assert.match(await p.getAttribute('#frontier tr[data-controller="preview"]', 'class'), /current/);
  // Another edit makes the table stale: dimmed, nothing to apply until searched again.
  await p.fill('#set-timing-step_height_m', '0.025');
  await p.waitForSelector('#frontier-panel.stale');
  assert.equal(await p.isEnabled('#frontier tr[data-controller="exact"] button'), false);
  assert.equal(await p.isVisible('#frontier-stale'), true);
  await ctx.close();
  assertNoProblems();
});

test('the frontier search runs in a worker: progress, Cancel, the page draws while it runs', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const before = await planJson(p);

  // Cancel: the worker is terminated, nothing is shown, the plan is unchanged.
  await p.click('#frontier-run');
  await p.waitForFunction(() => /^Searching \w+ \(\d of 3\): walk \d+, /.test(document.getElementById('frontier-status').textContent));
  assert.equal(await p.isVisible('#frontier-progress'), true);
  assert.equal(await p.isDisabled('#frontier-run'), true);
  const workers = p.workers().length;
  assert.ok(workers >= 1, 'a worker runs the search');
  await p.click('#frontier-cancel');
  assert.equal(await p.textContent('#frontier-status'), 'Search cancelled.');
  assert.equal(await p.isVisible('#frontier-progress'), false);
  assert.equal(await p.isVisible('#frontier-cancel'), false);
  assert.equal(await p.isEnabled('#frontier-run'), true);
  assert.equal(await p.isVisible('#frontier'), false);
  await p.waitForFunction((n) => n > 0, workers); // (the terminated worker goes away)
  assert.equal(await planJson(p), before);

  // A whole search: the bar moves through the three controllers while the page keeps drawing
  // frames.
  await p.evaluate(() => {
    window.progressSeen = [];
    const bar = document.getElementById('frontier-progress');
    new MutationObserver(() => bar.value > 0 && window.progressSeen.push(bar.value)).observe(bar, { attributes: true });
  });
  await countFrames(p, 'frontier-progress');
  await p.click('#frontier-run');
  await p.waitForSelector('#frontier tr[data-controller="exact"]', { timeout: 30000 });
  const { progressSeen, framesDuring } = await p.evaluate(() => ({
    progressSeen: window.progressSeen,
    framesDuring: window.frames,
  }));
  assert.ok(progressSeen.length >= 3, `progress values ${progressSeen}`);
  assert.ok(progressSeen.at(-1) > 2, `the bar reached the third controller: ${progressSeen.at(-1)}`);
  assert.ok(framesDuring >= 3, `${framesDuring} frames drawn while the search ran`);
  assert.match(await p.textContent('#frontier-status'), /^\d+ walks planned\.$/);
  assert.equal(await p.isVisible('#frontier-progress'), false);
  // The result applies as before.
  await p.click('#frontier tr[data-controller="exact"] button');
  assert.equal(JSON.parse(await planJson(p)).controller.kind, 'exact');
  assert.match(await p.getAttribute('#frontier tr[data-controller="exact"]', 'class'), /current/);
  await ctx.close();
  assertNoProblems();
});

test('the comparison comes from the worker after an edit, dimmed until it is the plan\'s', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  await p.waitForSelector('#compare tbody tr.current[data-controller="preview"]:not([data-pending])');
  assert.equal(await p.getAttribute('#compare-panel', 'class'), '');
  const margins = () => p.$$eval('#compare tbody tr', (rows) => rows.map((r) => r.cells[2].textContent));
  const wide = await margins();
  // Narrower feet change every controller's margins; until the worker answers for the
  // new plan the old rows are dimmed, then they are replaced.
  await p.evaluate(() => {
    window.staleSeen = false;
    const panel = document.getElementById('compare-panel');
    new MutationObserver(() => panel.classList.contains('stale') && (window.staleSeen = true)).observe(panel, { attributes: true });
  });
  // The page's background worker (web/worker.js) counts the comparisons it is asked for.
  const worker = p.workers().find((w) => new URL(w.url()).pathname === '/worker.js');
  assert.ok(worker, `the background worker: ${p.workers().map((w) => w.url())}`);
  await worker.evaluate(() => {
    self.compares = 0;
    self.addEventListener('message', ({ data }) => data.job === 'compare' && self.compares++);
  });
  await p.fill('#set-robot-foot_width_m', '0.04');
  await p.press('#set-robot-foot_width_m', 'Tab'); // the edit ends: the comparison is asked for
  await p.waitForFunction((old) => {
    const rows = [...document.querySelectorAll('#compare tbody tr')].map((r) => r.cells[2].textContent);
    return !document.getElementById('compare-panel').classList.contains('stale') && rows.join() !== old.join();
  }, wide);
  assert.equal(await p.evaluate(() => window.staleSeen), true);
  assert.notDeepEqual(await margins(), wide);
  // The three walks of the comparison ran in the worker.
  assert.ok((await worker.evaluate(() => self.compares)) >= 1, 'the worker was asked for the comparison');
  await ctx.close();
  assertNoProblems();
});

test('after the split: undo, redo, storage and the link follow every committed edit', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const initial = await planJson(p);
  assert.equal(await p.isDisabled('#undo'), true);
  assert.equal(await p.isDisabled('#redo'), true);
  const stored = () => p.evaluate(() => localStorage.getItem('zmpwalk.plan'));
  const linked = () => p.evaluate(() => {
    const b64 = location.hash.slice('#plan='.length).replace(/-/g, '+').replace(/_/g, '/');
    return new TextDecoder().decode(Uint8Array.from(atob(b64), (c) => c.charCodeAt(0)));
  });
  // A typing session in a setting is one undo step, and its end is stored and linked.
  await p.fill('#set-timing-step_height_m', '0.03');
  await p.press('#set-timing-step_height_m', 'Tab');
  const typed = await planJson(p);
  assert.equal(JSON.parse(typed).timing.step_height_m, 0.03);
  assert.equal(await stored(), typed);
  assert.equal(await linked(), typed);
  // A drag is one more.
  await p.evaluate(() => window.scrollTo(0, 0)); // the settings input scrolled the page
  const [x, y] = await at(p, 0.1, 0.04);
  await p.mouse.move(x, y);
  await p.mouse.down();
  const [x2, y2] = await at(p, 0.12, 0.05);
  await p.mouse.move(x2, y2, { steps: 5 });
  await p.mouse.up();
  const dragged = await planJson(p);
  assert.deepEqual(JSON.parse(dragged).footprints[3], { side: 'left', x_m: 0.12, y_m: 0.05 });
  assert.equal(await stored(), dragged);
  // Undo twice: back to the opening plan, stored and linked as well; redo once.
  await p.click('#undo');
  assert.equal(await planJson(p), typed);
  await p.click('#undo');
  assert.equal(await planJson(p), initial);
  assert.equal(await stored(), initial);
  assert.equal(await linked(), initial);
  assert.equal(await p.isDisabled('#undo'), true);
  await p.click('#redo');
  assert.equal(await planJson(p), typed);
  // A reload opens what was stored last, and its undo history: undo, then redo again.
  await p.reload();
  await p.waitForSelector('body[data-ready="true"]');
  assert.equal(await planJson(p), typed);
  assert.equal(await p.isDisabled('#undo'), false);
  assert.equal(await p.isDisabled('#redo'), false); // the dragged plan, undone before the reload
  await p.click('#undo');
  assert.equal(await planJson(p), initial);
  await p.click('#redo');
  assert.equal(await planJson(p), typed);
  // A plan put into the link by hand is opened as an import, and can be undone.
  const other = JSON.stringify({ ...JSON.parse(initial), footprints: JSON.parse(initial).footprints.slice(0, 6) });
  await p.evaluate((json) => {
    const bytes = new TextEncoder().encode(json);
    location.hash = `plan=${btoa(String.fromCharCode(...bytes)).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '')}`;
  }, other);
  await p.waitForFunction(() => document.getElementById('status').textContent === 'Imported the link.');
  assert.equal(await summary(p, 'footprints'), '6 (4 steps)');
  await p.click('#undo');
  assert.equal(await planJson(p), typed);
  await ctx.close();
  assertNoProblems();
});

test('the settings form is the core\'s schema; a refused field is marked from its path', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  // One fieldset per schema group and one input per field, in the schema's order, labelled with
  // its unit, an enum's options and a number's bounds from the schema.
  const { schema, form } = await p.evaluate(async () => {
    const schema = window.playground.core.plan_schema();
    const form = [...document.querySelectorAll('.settings fieldset')].map((fs) => ({
      id: fs.dataset.group,
      legend: fs.querySelector('legend').textContent,
      // (the fields; the servo group's per-joint table is tested on its own)
      fields: [...fs.querySelectorAll(":scope > .field > input, :scope > .field > select")].map((el) => ({
        path: el.dataset.path,
        label: document.querySelector(`label[for="${el.id}"]`).textContent,
        type: el.tagName === 'SELECT' ? 'select' : el.type,
        inputMode: el.inputMode || null,
        options: el.tagName === 'SELECT' ? [...el.options].map((o) => o.value) : null,
      })),
    }));
    return { schema, form };
  });
  assert.ok(schema.length >= 7, `${schema.length} groups`);
  assert.deepEqual(form.map((g) => [g.id, g.legend]), schema.map((g) => [g.id, g.legend]));
  // Numbers are text inputs (a decimal comma is read, not dropped); the core says the range.
  const type = { number: 'text', integer: 'text', boolean: 'checkbox', enum: 'select' };
  schema.forEach((g, i) => {
    assert.deepEqual(
      form[i].fields,
      g.fields.map((f) => ({
        path: f.path,
        label: f.unit ? `${f.label} [${f.unit}]` : f.label,
        type: type[f.kind],
        inputMode: type[f.kind] === 'text' ? 'decimal' : null,
        options: f.options,
      })),
    );
  });
  // Each input shows the plan's value at its path.
  const plan = JSON.parse(await planJson(p));
  const value = (path) => path.split('.').reduce((o, k) => o[k], plan);
  assert.equal(await p.inputValue('#set-robot-joint_limits_rad-knee-1'), String(value('robot.joint_limits_rad.knee.1')));
  assert.equal(await p.inputValue('#set-export-format'), value('export.format'));

  // A field applies only where the schema says: the weights and the horizon not for exact.
  await p.selectOption('#set-controller-kind', 'exact');
  for (const f of ['qe', 'r', 'preview_s', 'lead_s']) assert.equal(await p.isDisabled(`#set-controller-${f}`), true, f);
  await p.selectOption('#set-controller-kind', 'lq_servo');
  assert.equal(await p.isEnabled('#set-controller-lead_s'), true);
  assert.equal(await p.isDisabled('#set-controller-preview_s'), true);

  // A refused value marks its field (the error's `field`), nothing else, and the message says it.
  const marked = () => p.$$eval('.settings [data-path].bad', (els) => els.map((el) => el.dataset.path));
  await p.fill('#set-robot-shank_m', '0');
  await p.waitForSelector('#error:not([hidden])');
  assert.equal(await p.evaluate(() => window.playground.app.error.field), 'robot.shank_m');
  assert.deepEqual(await marked(), ['robot.shank_m']);
  assert.match(await p.textContent('#error'), /^shank length \(ankle to knee\), l1 /);
  await p.fill('#set-robot-shank_m', '0.1');
  await p.waitForSelector('#error[hidden]', { state: 'attached' });
  assert.deepEqual(await marked(), []);
  // A joint-limit pair is one field: a lower limit above the upper marks both of its inputs.
  await p.fill('#set-robot-joint_limits_rad-knee-0', '3');
  await p.waitForSelector('#error:not([hidden])');
  assert.equal(await p.evaluate(() => window.playground.app.error.field), 'robot.joint_limits_rad.knee');
  assert.deepEqual(await marked(), ['robot.joint_limits_rad.knee.0', 'robot.joint_limits_rad.knee.1']);
  // One value of the pair missing marks that input alone (the error's path ends in `knee[0]`).
  await p.fill('#set-robot-joint_limits_rad-knee-0', '');
  await p.waitForFunction(() => window.playground.app.error?.field === 'robot.joint_limits_rad.knee[0]');
  assert.deepEqual(await marked(), ['robot.joint_limits_rad.knee.0']);
  await p.fill('#set-robot-joint_limits_rad-knee-0', '3');
  await p.evaluate(() => window.scrollTo(0, 0));
  await ctx.close();
  assertNoProblems();
});

test('a stored plan unlike the default opens with every setting showing its value, in all four steps, also back from another page', async () => {
  // The inputs are built showing their fields' defaults, and a value is written only where the
  // plan's differs: every field must still show the plan's value (or be empty where the plan
  // leaves an optional field out).
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const stored = await p.evaluate(() => {
    const plan = JSON.parse(window.playground.core.default_plan_json());
    plan.robot.shank_m = 0.11; // step 1: a number
    plan.robot.hip_yaw = true; // a boolean, which enables the hip yaws' fields
    plan.robot.servo.joints = { r_knee: { stall_torque_nm: 5 } }; // a per-joint override
    plan.timing.single_support_s = 0.55; // step 2
    plan.controller.kind = 'exact'; // step 3: an enum
    plan.verify.multibody_correction = true;
    plan.export.board = 'arduino_mega'; // step 4
    plan.export.servo.joints = { l_knee: { zero: 1520 } }; // the calibration table
    return JSON.stringify(plan);
  });
  await p.evaluate((json) => localStorage.setItem('zmpwalk.plan', json), stored);
  await open(p); // without the link (the default walk's, which would open instead)
  assert.deepEqual(JSON.parse(await planJson(p)), JSON.parse(stored));
  const { checked, wrong } = await fieldsShowing(p);
  assert.deepEqual(wrong, []);
  for (const path of ['robot.shank_m', 'robot.hip_yaw', 'robot.servo.joints.r_knee.stall_torque_nm', 'timing.single_support_s',
    'controller.kind', 'verify.multibody_correction', 'export.board', 'export.servo.joints.l_knee.zero']) {
    assert.ok(checked.includes(path), `${path} is among the fields checked`);
  }
  assert.equal(await p.inputValue('#set-export-servo-joints-l_knee-zero'), '1520');
  // The per-joint table, folded for a plan without overrides, is open for this one.
  assert.equal(await p.$eval('#servo-joints-box', (d) => d.open), true);
  assert.equal(await p.textContent('#servo-joints-box summary'), 'Per joint: 1 set (empty: the value above)');
  // Back from another page the browser may restore what the fields held when the page was left
  // (the form's state) over the plan the page opens: here the stored plan changed meanwhile (as
  // another tab's edit does) and the link is gone, so the fields held other values.
  await p.fill('#set-robot-shank_m', '0.12');
  await p.press('#set-robot-shank_m', 'Tab');
  await p.selectOption('#set-controller-kind', 'preview');
  await p.uncheck('#set-verify-multibody_correction');
  await p.fill('#set-export-servo-joints-l_knee-zero', '1480');
  await p.press('#set-export-servo-joints-l_knee-zero', 'Tab');
  await p.evaluate(() => window.playground.app.select(2));
  await p.fill('#sel-x', '0.13');
  await p.press('#sel-x', 'Tab');
  await p.selectOption('#speed', '2');
  assert.notDeepEqual(JSON.parse(await planJson(p)), JSON.parse(stored));
  await p.evaluate((json) => {
    history.replaceState(null, '', location.pathname);
    localStorage.setItem('zmpwalk.plan', json);
  }, stored);
  await p.goto('about:blank'); // (a page of the origin without an icon of its own asks for /favicon.ico)
  await p.goBack();
  await p.waitForSelector('body[data-ready="true"]');
  assert.deepEqual(JSON.parse(await planJson(p)), JSON.parse(stored));
  assert.deepEqual((await fieldsShowing(p)).wrong, [], 'back from another page');
  // Nothing selected: the selected footprint's fields are empty. The players play at the speed
  // shown (the speed chosen before went with the page).
  assert.deepEqual(await p.$$eval('#selection input', (els) => els.map((el) => el.value).filter((v) => v !== '')), []);
  assert.equal(await p.inputValue('#speed'), String(await p.evaluate(() => window.playground.app.speed)));
  await ctx.close();
  assertNoProblems();
});

/** The settings' inputs (and the calibration table's) and those that do not show the plan's
 * value (or its default, or empty where the plan leaves an optional field out). */
function fieldsShowing(p) {
  return p.evaluate(() => {
    const plan = window.playground.app.plan;
    const get = (path) => path.split('.').reduce((o, key) => o?.[key], plan);
    const schema = new Map(window.playground.core.plan_schema().flatMap((g) => g.fields).map((f) => [f.path, f]));
    const inputs = [...document.querySelectorAll('.settings [data-path], #calibration [data-path]')];
    const wrong = inputs.flatMap((el) => {
      const v = get(el.dataset.path) ?? schema.get(el.dataset.path)?.default ?? null;
      const shown = el.type === 'checkbox' ? el.checked : el.value;
      const want = el.type === 'checkbox' ? v === true : v === null ? '' : String(v);
      return shown === want ? [] : [`${el.dataset.path} shows ${JSON.stringify(shown)}, the plan has ${JSON.stringify(want)}`];
    });
    return { checked: inputs.map((el) => el.dataset.path), wrong };
  });
}

test('the page at 390, 1280 and 1440 px wide: one column on a phone, nothing wider than the screen', async () => {
  for (const width of [390, 1280, 1440]) {
    const ctx = await browser.newContext({ viewport: { width, height: 900 } });
    const p = await watchedPage(ctx);
    await open(p);
    await p.waitForSelector('#compare tbody tr[data-controller="exact"]:not([data-pending])');
    await drawn(p);
    assert.equal(await p.evaluate(() => document.documentElement.scrollWidth), width, `${width} px: no horizontal scroll`);
    const [editor, aside] = await p.evaluate(() => ['#editor', 'aside'].map((s) => document.querySelector(s).getBoundingClientRect().left));
    if (width < 1260) assert.ok(Math.abs(editor - aside) < 20, `${width} px: one column (${editor}, ${aside})`);
    else assert.ok(aside > editor + 600, `${width} px: two columns (${editor}, ${aside})`);
    await ctx.close();
  }
  assertNoProblems();
});

test('turning: hip yaw joints, a turn in place from the generator, a rotate handle, a typed yaw', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  // Without hip yaw the yaw field is off and a turn is refused with the core's words.
  await p.click('#editor', { position: { x: 5, y: 5 } });
  await p.selectOption('#gen-direction', 'turn-left');
  assert.equal(await p.isDisabled('#gen-angle'), false);
  assert.equal(await p.isDisabled('#gen-steps'), true);
  await p.click('#generator button[type="submit"]');
  assert.match(await p.textContent('#status'), /^Generator: footprint 3: a heading of 1\.5707963267948966 rad turns the sole, which needs hip yaw joints, and the robot has none/);
  // The robot gets its hip yaws (Settings): the same turn now plans, stable.
  await p.check('#set-robot-hip_yaw');
  assert.equal(JSON.parse(await planJson(p)).robot.hip_yaw, true);
  assert.equal(await p.inputValue('#set-robot-joint_limits_rad-hip_yaw-0'), '-1');
  assert.equal(await p.isDisabled('#set-robot-servo-joints-r_hip_yaw-stall_torque_nm'), false);
  await p.click('#generator button[type="submit"]');
  assert.equal(await p.textContent('#status'), 'Generator: 6 footprints (4 steps).');
  const plan = JSON.parse(await planJson(p));
  assert.equal(plan.footprints.length, 6);
  assert.ok(Math.abs(plan.footprints.at(-1).yaw_rad - Math.PI / 2) < 1e-12);
  assert.equal(await summary(p, 'verdict'), 'STABLE');
  const joints = await p.evaluate(() => window.playground.app.walk.joints);
  assert.deepEqual(joints.slice(0, 2), ['r_hip_yaw', 'r_hip_roll']);
  // The CLI plans the page's plan to the same verdict.
  assert.match(cliLine(cli(['plan', await planFile(p, 'turn.json')]), 'verdict'), /^STABLE/);
  for (const width of [390, 1280, 1440]) {
    await p.setViewportSize({ width, height: 900 });
    await p.evaluate(() => window.playground.app.setTime(2.0));
    await p.click('#fit-view');
    await drawn(p);
  }
  await p.setViewportSize({ width: 1280, height: 800 });
  await p.evaluate(() => window.scrollTo(0, 0));
  await p.click('#fit-view');
  await drawn(p);
  // The rotate handle of footprint 4 (at its arrow's tip, clear of the other handles) turns it
  // to face the pointer.
  const tip = await p.evaluate(() => {
    const { editor, app } = window.playground;
    return editor.arrowTip(app.plan.footprints[4]);
  });
  const f4 = plan.footprints[4];
  const [hx, hy] = await at(p, ...tip);
  const [tx, ty] = await at(p, f4.x_m + 0.05, f4.y_m);
  const handle = await p.evaluate(([x, y]) => {
    const { editor } = window.playground;
    const r = editor.canvas.getBoundingClientRect();
    return editor.hitHandle(x - r.left - editor.canvas.clientLeft, y - r.top - editor.canvas.clientTop);
  }, [hx, hy]);
  assert.equal(handle, 4);
  await p.mouse.move(hx, hy);
  await p.mouse.down();
  await p.mouse.move((hx + tx) / 2, (hy + ty) / 2);
  await p.mouse.move(tx, ty);
  await p.mouse.up();
  const turned = JSON.parse(await planJson(p)).footprints[4];
  assert.equal(turned.x_m, f4.x_m);
  assert.ok(Math.abs(turned.yaw_rad) <= 0.002, `${turned.yaw_rad}`);
  assert.equal(await p.evaluate(() => window.playground.app.selected), 4);
  // The selected footprint's yaw, typed in degrees.
  await p.fill('#sel-yaw', '12,5');
  await p.press('#sel-yaw', 'Tab');
  const typed = JSON.parse(await planJson(p)).footprints[4];
  assert.ok(Math.abs(typed.yaw_rad - (12.5 * Math.PI) / 180) < 1e-12, `${typed.yaw_rad}`);
  assert.equal(await p.inputValue('#sel-yaw'), '12.5');
  // Soles that overlap are refused with the core's words, the footprint highlighted.
  await p.fill('#sel-x', '0.03');
  await p.press('#sel-x', 'Tab');
  assert.match(await p.textContent('#error'), /^footprint 4 and footprint 5 \(a stance\): the soles overlap by .* \(footprint 5 highlighted\)$/);
  await ctx.close();
  assertNoProblems();
});

// ---- the first-run path and step 4, into the robot (issue 16) ----

test('the first-run path: four steps in order, each a section the bar goes to; the robot\'s settings first', async () => {
  for (const width of [390, 1280]) {
    const ctx = await browser.newContext({ viewport: { width, height: 900 } });
    const p = await watchedPage(ctx);
    await open(p);
    const links = await p.$$eval('#path a', (as) => as.map((a) => [a.textContent, a.hash]));
    assert.deepEqual(links, [
      ['1 Your robot', '#step-robot'],
      ['2 Your steps', '#step-steps'],
      ['3 Will it walk?', '#step-walk'],
      ['4 Into your robot', '#step-export'],
    ]);
    // The steps down the page in that order, each holding its part.
    const steps = await p.$$eval('main > .step', (ss) => ss.map((s) => [s.id, s.getBoundingClientRect().top + window.scrollY]));
    assert.deepEqual(steps.map(([id]) => id), links.map(([, hash]) => hash.slice(1)));
    for (let i = 1; i < steps.length; i++) assert.ok(steps[i][1] > steps[i - 1][1], `${width} px: ${steps[i][0]} below ${steps[i - 1][0]}`);
    const parts = {
      'step-robot': ['#set-robot-shank_m', '#set-robot-mass_kg-pelvis', '#set-robot-servo-preset', '#set-robot-joint_limits_rad-knee-1', '#figure'],
      'step-steps': ['#editor', '#generator', '#set-timing-single_support_s'],
      'step-walk': ['#plots', '#summary', '#compare', '#frontier-panel', '#set-controller-kind', '#set-verify-min_margin_m'],
      'step-export': ['#set-export-board', '#set-export-servo-preset', '#flash-fit', '#calibration', '#bundle', '#downloads', '#import'],
    };
    for (const [step, selectors] of Object.entries(parts)) {
      for (const sel of selectors) assert.equal(await p.$eval(sel, (el) => el.closest('.step').id), step, `${width} px: ${sel}`);
    }
    // The first settings of the page are the robot's: its geometry, then its masses.
    const first = await p.$$eval('[data-path]', (els) => els.slice(0, 11).map((el) => el.dataset.path));
    assert.deepEqual(first.slice(0, 2), ['robot.shank_m', 'robot.thigh_m']);
    assert.ok(first.every((path) => /^robot\.(\w+_m|hip_yaw|mass_kg\.\w+)$/.test(path)), first.join());
    // The bar takes each step's title to just below it, and leaves the plan's link as it was.
    const url = p.url();
    for (const [, hash] of [...links].reverse()) {
      await p.click(`#path a[href="${hash}"]`);
      const [title, bar] = await p.evaluate((id) => [
        document.querySelector(`${id} .step-title`).getBoundingClientRect().top,
        document.getElementById('path').getBoundingClientRect().bottom,
      ], hash);
      assert.ok(title >= bar && title <= bar + 12, `${width} px: ${hash} title at ${title}, the bar ends at ${bar}`);
      assert.equal(await p.evaluate(() => document.activeElement.closest('.step')?.id), hash.slice(1));
      assert.equal(p.url(), url);
    }
    assert.equal(await p.evaluate(() => document.documentElement.scrollWidth), width, `${width} px: no horizontal scroll`);
    await ctx.close();
  }
  assertNoProblems();
});

// ---- issue 27: what a first-time user tripped over on the page ----

test('a typed unit is read when it is one of the field\'s quantity, else refused; refused text never enters the plan', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const plan = async () => JSON.parse(await planJson(p));
  const thigh = '#set-robot-thigh_m';
  const before = (await plan()).robot.thigh_m;
  // Typed key by key, as a user does: "10" on the way to "10cm" is 10 m, "10c" is no value, and
  // the plan must not keep the 10 m (it did, and the COM height was marked for it).
  await p.click(thigh, { clickCount: 3 });
  await p.keyboard.type('10c');
  await p.waitForFunction((id) => document.querySelector(`${id}-msg`).textContent.includes('“10c”'), thigh);
  assert.equal((await plan()).robot.thigh_m, before);
  assert.equal(await p.evaluate(() => window.playground.app.error), null);
  assert.deepEqual(await p.$$eval('.settings [data-path].bad', (els) => els.map((el) => el.dataset.path)), ['robot.thigh_m']);
  assert.equal(await p.textContent('#error'), await p.textContent(`${thigh}-msg`));
  assert.equal(await p.textContent(`${thigh}-msg`), '“10c”: this field reads m, cm or mm, not “c”');
  await p.keyboard.type('m');
  await p.waitForFunction(() => JSON.parse(window.playground.planJson()).robot.thigh_m === 0.1);
  assert.equal(await p.textContent(`${thigh}-msg`), '');
  assert.equal(await p.isHidden('#error'), true);
  await p.press(thigh, 'Tab');
  assert.equal(await p.inputValue(thigh), '0.1');
  // Each unit the issue names, in a field of its quantity.
  for (const [id, text, key, want] of [
    ['#set-robot-shank_m', '100 mm', ['robot', 'shank_m'], 0.1],
    ['#set-robot-shank_m', '0.1 m', ['robot', 'shank_m'], 0.1],
    ['#set-robot-joint_limits_rad-knee-1', '120°', ['robot', 'joint_limits_rad', 'knee', 1], (120 * Math.PI) / 180],
    ['#set-robot-joint_limits_rad-knee-1', '100 deg', ['robot', 'joint_limits_rad', 'knee', 1], (100 * Math.PI) / 180],
    ['#set-timing-single_support_s', '300 ms', ['timing', 'single_support_s'], 0.3],
    ['#set-timing-single_support_s', '0,4', ['timing', 'single_support_s'], 0.4],
  ]) {
    await p.fill(id, text);
    await p.press(id, 'Tab');
    const got = key.reduce((o, k) => o[k], await plan());
    assert.ok(Math.abs(got - want) < 1e-12, `${text}: ${got}`);
  }
  // A unit of another quantity is refused, and the plan keeps the value before it.
  const shank = (await plan()).robot.shank_m;
  await p.fill('#set-robot-shank_m', '5 kg');
  assert.equal(await p.textContent('#set-robot-shank_m-msg'), '“5 kg”: this field reads m, cm or mm, not “kg”');
  assert.equal((await plan()).robot.shank_m, shank);
  await ctx.close();
  assertNoProblems();
});

test('the status line says what the field says; a message goes once it no longer applies', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const shank = '#set-robot-shank_m';
  const before = JSON.parse(await planJson(p)).robot.shank_m;
  await p.fill(shank, '-0.1');
  await p.waitForSelector('#error:not([hidden])');
  assert.match(await p.textContent('#error'), /got -0\.1$/);
  await p.fill(shank, 'abc');
  // The field refuses "abc": the plan is back at its value before the typing, and the status
  // line says what the field says (it said "got -0.1").
  await p.waitForFunction(() => /“abc”/.test(document.getElementById('error').textContent));
  assert.equal(await p.textContent('#error'), await p.textContent(`${shank}-msg`));
  assert.equal(JSON.parse(await planJson(p)).robot.shank_m, before);
  assert.equal(await p.evaluate(() => window.playground.app.error), null);
  // Leaving the field shows the plan's value again, and the message goes with the text.
  await p.press(shank, 'Tab');
  assert.equal(await p.inputValue(shank), String(before));
  assert.equal(await p.isHidden('#error'), true);
  // The generator's message stays until the next edit.
  await p.click('#generator button[type="submit"]');
  assert.match(await p.textContent('#status'), /^Generator: /);
  await p.fill('#set-robot-thigh_m', '0.11');
  assert.equal(await p.isHidden('#status'), true);
  // The selected footprint's fields too.
  await p.evaluate(() => window.scrollTo(0, 0));
  const [x, y] = await at(p, 0.1, 0.04);
  await p.mouse.click(x, y);
  const footprint = JSON.parse(await planJson(p)).footprints[3];
  await p.fill('#sel-x', '12 cm');
  assert.equal(JSON.parse(await planJson(p)).footprints[3].x_m, 0.12);
  await p.fill('#sel-x', '12 kg');
  assert.equal(await p.textContent('#selection-msg'), '“12 kg”: this field reads m, cm or mm, not “kg”');
  // Outlined in red, the field typed into alone.
  const border = (id) => p.$eval(id, (el) => getComputedStyle(el).borderTopColor);
  assert.equal(await border('#sel-x'), 'rgb(180, 35, 24)'); // --bad
  assert.notEqual(await border('#sel-y'), await border('#sel-x'));
  assert.equal(await p.textContent('#error'), await p.textContent('#selection-msg'));
  assert.equal(JSON.parse(await planJson(p)).footprints[3].x_m, footprint.x_m);
  await ctx.close();
  assertNoProblems();
});

test('after a reload the generator shows the steps of the plan opened, not the page\'s default', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  assert.equal(await p.inputValue('#gen-steps'), String(JSON.parse(await planJson(p)).footprints.length - 2));
  await p.fill('#gen-steps', '7');
  await p.click('#generator button[type="submit"]');
  assert.equal(await summary(p, 'footprints'), '9 (7 steps)');
  await p.fill('#gen-steps', '3'); // typed, not generated: the plan still walks 7
  await p.reload();
  await p.waitForSelector('body[data-ready="true"]');
  assert.equal(await summary(p, 'footprints'), '9 (7 steps)');
  assert.equal(await p.inputValue('#gen-steps'), '7');
  await ctx.close();
  assertNoProblems();
});

test('a calibration cell of a joint the robot does not have shows no placeholder (it showed ∞)', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  assert.equal(JSON.parse(await planJson(p)).robot.hip_yaw ?? false, false);
  for (const key of ['zero', 'sign']) {
    const placeholder = (joint) => p.$eval(`#set-export-servo-joints-${joint}-${key}`, (el) => el.placeholder);
    assert.equal(await placeholder('r_hip_yaw'), '');
    assert.notEqual(await placeholder('r_knee'), '');
  }
  await ctx.close();
  assertNoProblems();
});

test('generated footprints are shown to the millimetre (a sum of strides is not the decimal typed)', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  await p.click('#generator button[type="submit"]');
  const plan = JSON.parse(await planJson(p));
  // 0.05 + 0.05 + 0.05 is 0.15000000000000002.
  const i = plan.footprints.findIndex((f) => String(f.x_m).length > 6);
  assert.ok(i > 0, JSON.stringify(plan.footprints));
  await p.evaluate((i) => window.playground.app.select(i), i);
  assert.equal(await p.inputValue('#sel-x'), String(Number(plan.footprints[i].x_m.toFixed(3))));
  assert.ok((await p.inputValue('#sel-x')).length <= 5);
  await ctx.close();
  assertNoProblems();
});

test('Apply puts a fastest-gait row\'s times on the planner\'s time step (not the bisection\'s 0.265185546875)', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const dt = JSON.parse(await planJson(p)).timing.dt_s;
  await p.click('#frontier-run');
  await p.waitForSelector('#frontier tr[data-controller="exact"]', { timeout: 60000 });
  await p.click('#frontier tr[data-controller="preview"] button');
  const applied = JSON.parse(await planJson(p));
  assert.equal(applied.controller.kind, 'preview');
  for (const t of [applied.timing.single_support_s, applied.timing.double_support_s]) {
    assert.ok(Math.abs(t / dt - Math.round(t / dt)) < 1e-9, `${t} is not a multiple of ${dt}`);
    assert.ok(String(t).length <= 5, String(t));
  }
  await ctx.close();
  assertNoProblems();
});

// ---- issue 27, the page: nothing cut, the message bar, step 3's columns, the robot's drawing ----

/** What the page cuts inside `roots` (selectors): every laid-out element that clips its content
 * (overflow other than visible, or paint containment) and has more than its box shows, or an
 * ellipsis; and every table cell whose text runs past its cell (into the next one). */
const cutTexts = (p, roots) => p.evaluate((roots) => {
  const name = (el) => el.id || `${el.closest('[id]')?.id ?? ''} ${el.tagName.toLowerCase()}${el.className ? `.${el.className}` : ''}`;
  const out = [];
  for (const el of document.querySelectorAll(roots.flatMap((r) => [r, `${r} *`]).join(', '))) {
    if (el.matches('canvas, input, select, textarea, option, svg *, .visually-hidden, .visually-hidden *')) continue;
    if (el.getClientRects().length === 0) continue;
    const cs = getComputedStyle(el);
    if (cs.visibility === 'hidden') continue;
    const contained = /paint|content|strict/.test(cs.contain);
    const wide = el.scrollWidth > el.clientWidth + 1;
    const tall = el.scrollHeight > el.clientHeight + 1;
    if (((cs.overflowX !== 'visible' || contained) && wide) || ((cs.overflowY !== 'visible' || contained) && tall)) {
      out.push(`${name(el)} clips (${el.scrollWidth}×${el.scrollHeight} in ${el.clientWidth}×${el.clientHeight})`);
    } else if (cs.textOverflow === 'ellipsis' && wide) {
      out.push(`${name(el)} ends in an ellipsis`);
    } else if (el.matches('th, td') && el.textContent.trim()) {
      // The text's own box, against its cell's (a nowrap header ran into the next column).
      const range = document.createRange();
      range.selectNodeContents(el);
      const t = range.getBoundingClientRect();
      const c = el.getBoundingClientRect();
      if (t.left < c.left - 1 || t.right > c.right + 1) out.push(`${name(el)} "${el.textContent.trim()}" runs past its cell`);
    }
  }
  return out;
}, roots);

test('nothing is cut: a long field error, the verdicts, the summary\'s rows and the tables wrap at 390 and 1280 px; CLS 0', async () => {
  for (const width of [390, 1280]) {
    const ctx = await shiftContext(width);
    const p = await watchedPage(ctx);
    await open(p);
    // The MG996R build on lq_servo: UNSTABLE with advice (the summary's "try" row), and its
    // replay (a moment after the edit) does not walk: the physics verdict's longest kind.
    await importMg996r(p);
    await p.selectOption('#set-controller-kind', 'lq_servo');
    await p.waitForSelector('#compare tbody tr[data-controller="exact"]:not([data-pending])');
    await p.waitForSelector('#sim-verdict[data-verdict]:not([data-verdict=""]):not([data-verdict="walks"])', { timeout: 60000 });
    assert.match(await summary(p, 'verdict'), /^UNSTABLE/);
    assert.ok((await summary(p, 'hint')).length > 40, 'the summary has its "try" row');
    await drawn(p);
    const steps = ['#step-robot', '#step-steps', '#step-walk'];
    assert.deepEqual(await cutTexts(p, steps), [], `${width} px: nothing cut`);
    // The comparison's verdict column on the screen, beside the others.
    const [left, right] = await p.$$eval('#compare tr > :last-child', (cells) =>
      [Math.min(...cells.map((c) => c.getBoundingClientRect().left)), Math.max(...cells.map((c) => c.getBoundingClientRect().right))]);
    assert.ok(left >= 0 && right <= width, `${width} px: the verdict column (${left}–${right} px) is inside the screen`);
    // A long error at a field, in view: shown whole, and it moves nothing.
    await p.locator('#set-robot-thigh_m').scrollIntoViewIfNeeded();
    await drawn(p);
    const before = await p.evaluate(() => window.shifts.length);
    await p.fill('#set-robot-thigh_m', '0');
    await p.waitForSelector('#set-robot-thigh_m-msg.bad');
    const message = await p.textContent('#set-robot-thigh_m-msg');
    assert.ok(message.length > 30, message);
    await drawn(p);
    assert.deepEqual(await cutTexts(p, steps), [], `${width} px: nothing cut with the field's error showing`);
    // The message's own lines: every word of it inside the screen, not under a neighbour.
    const box = await p.$eval('#set-robot-thigh_m-msg', (el) => {
      const r = document.createRange();
      r.selectNodeContents(el);
      const t = r.getBoundingClientRect();
      const hit = document.elementFromPoint(t.left + 2, t.bottom - 4);
      return { left: t.left, right: t.right, mine: el.contains(hit) };
    });
    assert.ok(box.left >= 0 && box.right <= width, `${width} px: the field's message (${box.left}–${box.right} px) is on the screen`);
    assert.ok(box.mine, `${width} px: the message's last line is on top, not under the next field`);
    // The last field of a panel (the table period, under the timing): its error wraps past the
    // panel's edge, not cut there.
    await p.fill('#set-robot-thigh_m', '0.1');
    await p.locator('#set-timing-export_period_s').scrollIntoViewIfNeeded();
    await p.fill('#set-timing-export_period_s', '0.0123');
    await p.waitForSelector('#set-timing-export_period_s-msg.bad');
    await drawn(p);
    assert.deepEqual(await cutTexts(p, steps), [], `${width} px: nothing cut with the last timing field's error showing`);
    await p.fill('#set-timing-export_period_s', '0.01');
    assert.deepEqual((await p.evaluate(() => window.shifts)).slice(before), [], `${width} px: layout shifts with the fields' errors`);
    await ctx.close();
  }
  assertNoProblems();
});

test('the message bar: one short line when empty, a message grows it over the page (nothing moves), a long one whole or scrolled past half the screen', async () => {
  for (const width of [390, 1280]) {
    const ctx = await shiftContext(width);
    const p = await watchedPage(ctx);
    await open(p);
    await p.waitForSelector('#error[hidden]', { state: 'attached' });
    await p.waitForSelector('#status[hidden]', { state: 'attached' });
    const bar = () => p.$eval('#messages', (el) => {
      const r = el.getBoundingClientRect();
      return { top: r.top, height: r.height, bottom: r.bottom, scroll: el.scrollHeight - el.clientHeight };
    });
    const empty = await bar();
    const screen = await p.evaluate(() => window.innerHeight);
    assert.ok(empty.height <= 32, `${width} px: the empty bar is ${empty.height} px high`);
    assert.equal(empty.bottom, screen);
    // The page's end scrolls clear of the empty bar, and no further.
    const pad = await p.evaluate(() => parseFloat(getComputedStyle(document.body).paddingBottom));
    assert.ok(pad >= empty.height && pad <= empty.height + 12, `${width} px: the page's bottom padding ${pad} px for a bar of ${empty.height} px`);
    // A message: the bar grows upward over the page, which does not move.
    await p.locator('#set-robot-com_height_m').scrollIntoViewIfNeeded();
    const editorTop = () => p.$eval('#robot-body', (el) => el.getBoundingClientRect().top);
    const top0 = await editorTop();
    await p.fill('#set-robot-com_height_m', '0');
    await p.waitForSelector('#error:not([hidden])');
    const one = await bar();
    assert.ok(one.height > empty.height && one.bottom === screen, `${width} px: the bar with a message ${JSON.stringify(one)}`);
    assert.equal(await p.$eval('#error', (el) => el.scrollHeight <= el.clientHeight + 1), true, 'the message shown whole');
    assert.equal(one.scroll <= 1, true, 'a short message: the bar does not scroll');
    assert.equal(await editorTop(), top0);
    // A message longer than half the screen: the bar stops at half and scrolls.
    await p.fill('#set-robot-com_height_m', `0.2${'x'.repeat(width === 390 ? 1500 : 6000)}`);
    await p.waitForFunction(() => document.getElementById('error').textContent.length > 1500);
    const long = await bar();
    assert.ok(long.height <= screen / 2 + 1 && long.height >= screen / 2 - 1 && long.scroll > 0, `${width} px: the bar with a long message ${JSON.stringify(long)}`);
    assert.equal(await editorTop(), top0);
    await p.fill('#set-robot-com_height_m', '0.2');
    await p.waitForSelector('#error[hidden]', { state: 'attached' });
    assert.equal((await bar()).height, empty.height);
    assert.deepEqual(await p.evaluate(() => window.shifts), [], `${width} px: layout shifts`);
    await ctx.close();
  }
  assertNoProblems();
});

test('step 3 at 1280 and 1440 px: its two columns end within a fifth of the step\'s height of each other; one column at 390', async () => {
  for (const width of [390, 1280, 1440]) {
    const ctx = await browser.newContext({ viewport: { width, height: 800 } });
    const p = await watchedPage(ctx);
    await open(p);
    await p.waitForSelector('#compare tbody tr[data-controller="exact"]:not([data-pending])');
    await drawn(p);
    const [main, side, body] = await p.evaluate(() => ['#step-walk .step-main', '#step-walk aside', '#step-walk .step-body']
      .map((s) => document.querySelector(s).getBoundingClientRect()).map((r) => ({ left: r.left, bottom: r.bottom, height: r.height })));
    if (width < 1260) {
      assert.ok(Math.abs(main.left - side.left) < 1 && side.bottom > main.bottom, `${width} px: one column (${JSON.stringify([main, side])})`);
    } else {
      // A fifth: one panel (the fastest-gait search's, about 150 px of the step's 1700) more in one
      // column is fine; the step's old 1 200 px blank beside the comparison is not.
      const gap = Math.abs(main.bottom - side.bottom);
      assert.ok(gap < 0.2 * body.height, `${width} px: the columns end ${gap.toFixed(0)} px apart in a step of ${body.height.toFixed(0)} px`);
    }
    await ctx.close();
  }
  assertNoProblems();
});

test('the robot\'s drawing: each length marked with its field\'s label and the plan\'s value, following an edit; the total mass is the sum of the masses', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const fields = await p.evaluate(() => Object.fromEntries(window.playground.core.plan_schema()
    .flatMap((g) => g.fields).map((f) => [f.path, f.label])));
  const lengths = ['robot.shank_m', 'robot.thigh_m', 'robot.hip_width_m', 'robot.ankle_height_m', 'robot.foot_length_m', 'robot.foot_width_m', 'robot.com_height_m'];
  const marked = () => p.$$eval('#robot-drawing-key [data-path]', (items) => items.map((li) => ({
    path: li.dataset.path,
    label: li.querySelector('.label').textContent,
    value: li.querySelector('.value').textContent,
    mark: li.querySelector('.mark').textContent,
  })));
  const plan = JSON.parse(await planJson(p));
  const shown = await marked();
  assert.deepEqual(shown.map((m) => m.path), lengths);
  for (const m of shown) {
    assert.equal(m.label, fields[m.path], m.path);
    const key = m.path.split('.')[1];
    assert.equal(m.value, `${await p.evaluate(([v]) => window.playground.core.shown_number(v, 'm'), [plan.robot[key]])} m`, m.path);
    // Its number is in the drawing, at the length it marks.
    assert.equal(await p.locator(`#robot-drawing svg [data-path="${m.path}"] text`).textContent(), m.mark, m.path);
  }
  // An edit shows in it.
  await p.fill('#set-robot-thigh_m', '0.125');
  await p.waitForFunction(() => document.querySelector('#robot-drawing-key [data-path="robot.thigh_m"] .value').textContent === '0.125 m');
  // The total mass: pelvis + 2 × (hip + knee + ankle), from the core, following an edit.
  const total = async () => {
    const m = JSON.parse(await planJson(p)).robot.mass_kg;
    const sum = m.pelvis + 2 * (m.hip + m.knee + m.ankle);
    const text = await p.textContent('#total-mass');
    assert.ok(Math.abs(Number(text) - sum) < 0.0005, `total ${text} kg, the masses add up to ${sum} kg`);
    return text;
  };
  assert.equal(await total(), '1.400');
  assert.equal(await p.textContent('label[for="total-mass"], #total-mass-label'), await p.evaluate(() => window.playground.core.robot_texts().total_mass + ' [kg]'));
  await p.fill('#set-robot-mass_kg-knee', '0.2');
  await p.waitForFunction(() => document.getElementById('total-mass').textContent === '1.700');
  assert.equal(await total(), '1.700');
  await ctx.close();
  assertNoProblems();
});
