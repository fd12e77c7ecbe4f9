// End-to-end tests of the playground's hardware side (web/) in Debian's Chromium, driven by
// playwright-core: the servo settings and loads, the export panel, the calibration and the firmware
// bundle, the physics replay in its worker, the answer and "Make it walk". What they share is in
// page.mjs; playground.test.mjs, run beside this file, has the planner.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs/promises';
import path from 'node:path';
import { ROOT } from './harness.mjs';
import {
  assertNoProblems,
  browser,
  cli,
  cliError,
  cliLine,
  cliRefusal,
  countColour,
  countFrames,
  drawn,
  FAILURE,
  importMg996r,
  numbers,
  open,
  planFile,
  planJson,
  shiftContext,
  summary,
  tmp,
  usePage,
  watchedPage,
} from './page.mjs';

usePage();

// ---- servos (issue 11): the Servo settings, the torque and speed plots, a servo failure ----

/** The default robot with a 2.8 kg pelvis on AX-12A servos: ZMP-stable, too heavy for them. */
const OVERLOADED = Buffer.from(
  JSON.stringify({ robot: { mass_kg: { pelvis: 2.8 }, servo: { preset: 'dynamixel_ax12a' } } }),
).toString('base64url');

const servoPlan = async (p) => JSON.parse(await planJson(p)).robot.servo;

test('the Servo settings: a field re-plans, empty is the preset; a per-joint override enters and leaves the plan', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const preset = await p.evaluate(async () => {
    const { servo_preset } = window.playground.core;
    return servo_preset(window.playground.app.plan.robot.servo.preset);
  });
  // An empty field shows the preset's value (from the core) and is absent from the plan.
  assert.equal(await p.inputValue('#set-robot-servo-stall_torque_nm'), '');
  assert.equal(await p.getAttribute('#set-robot-servo-stall_torque_nm', 'placeholder'), String(Number(preset.stall_torque_nm.toPrecision(4))));
  assert.equal('stall_torque_nm' in (await servoPlan(p)), false);
  const firstLoad = () => p.$eval('#servo-loads tbody tr', (tr) => [tr.dataset.joint, tr.cells[1].textContent]);
  const [worst, loads] = await firstLoad();
  assert.match(loads, new RegExp(` / ${(0.2 * preset.stall_torque_nm).toFixed(3)}$`));

  // A weaker servo for every joint re-plans at once: the verdict names the overloaded joint.
  await p.fill('#set-robot-servo-stall_torque_nm', '0.5');
  assert.equal((await servoPlan(p)).stall_torque_nm, 0.5);
  assert.match(await summary(p, 'verdict'), /^UNSTABLE: the (right|left) [a-z ]+ needs \d+\.\d{3} N·m, more than its servo's usable 0\.100 N·m/);
  // Empty again: the preset's value, the key gone from the plan (never a NaN).
  await p.fill('#set-robot-servo-stall_torque_nm', '');
  await p.press('#set-robot-servo-stall_torque_nm', 'Tab');
  assert.equal('stall_torque_nm' in (await servoPlan(p)), false);
  assert.equal(await summary(p, 'verdict'), 'STABLE');

  // The per-joint table: folded while the plan has no override, its line says so.
  assert.equal(await p.$eval('#servo-joints-box', (d) => d.open), false);
  assert.equal(await p.isVisible('#servo-joints'), false);
  assert.equal(await p.textContent('#servo-joints-box summary'), 'Per joint: none set (empty: the value above)');
  await p.click('#servo-joints-box summary');
  // A row per joint a robot may have, in the joint table's order; the hip yaws' cells are off
  // while the robot has none.
  const joints = await p.$$eval('#servo-joints tbody tr', (rows) => rows.map((r) => r.dataset.joint));
  const all = await p.evaluate(() => window.playground.core.all_joint_names());
  assert.deepEqual(joints, all);
  const walkJoints = await p.evaluate(() => window.playground.app.walk.joints);
  assert.deepEqual(walkJoints, all.filter((j) => !j.endsWith('_hip_yaw')));
  assert.equal(await p.isDisabled('#set-robot-servo-joints-r_hip_yaw-stall_torque_nm'), true);
  // A joint's cell shows the value for all joints, then the override goes into the plan JSON.
  const cell = `#set-robot-servo-joints-${worst}-stall_torque_nm`;
  await p.fill('#set-robot-servo-no_load_speed_rad_s', '5');
  assert.equal(await p.getAttribute(`#set-robot-servo-joints-${worst}-no_load_speed_rad_s`, 'placeholder'), '5');
  assert.equal(await p.getAttribute(cell, 'placeholder'), String(Number(preset.stall_torque_nm.toPrecision(4))));
  await p.fill(cell, '10');
  await p.press(cell, 'Tab');
  assert.deepEqual((await servoPlan(p)).joints, { [worst]: { stall_torque_nm: 10 } });
  assert.equal(await p.textContent('#servo-joints-box summary'), 'Per joint: 1 set (empty: the value above)');
  const row = await p.$eval(`#servo-loads tr[data-joint="${worst}"]`, (tr) => tr.cells[1].textContent);
  assert.match(row, / \/ 2\.000$/);
  // The CLI reads the same plan to the same usable torque.
  const text = cli(['plan', await planFile(p, 'override.json')]);
  const line = text.split('\n').find((l) => l.trim().startsWith(`${worst} `));
  assert.equal(numbers(line)[1], 2);
  // Cleared: no trace of it in the plan.
  await p.fill(cell, '');
  await p.press(cell, 'Tab');
  assert.deepEqual((await servoPlan(p)).joints ?? {}, {});
  // The table stays as the user left it (open), its line back to none.
  assert.equal(await p.$eval('#servo-joints-box', (d) => d.open), true);
  assert.equal(await p.textContent('#servo-joints-box summary'), 'Per joint: none set (empty: the value above)');
  // A refused override marks its cell, from the error's path, and the table's line.
  await p.fill(cell, '-1');
  await p.waitForSelector('#error:not([hidden])');
  assert.deepEqual(await p.$$eval('.settings input.bad', (els) => els.map((el) => el.dataset.path)), [`robot.servo.joints.${worst}.stall_torque_nm`]);
  assert.equal(await p.$eval('#servo-joints-box summary', (el) => el.classList.contains('bad')), true);
  await p.fill(cell, '');
  await p.waitForSelector('#error[hidden]', { state: 'attached' });
  // The preset: ideal has no limits (∞ as the placeholder, no ratios).
  await p.fill('#set-robot-servo-no_load_speed_rad_s', '');
  await p.selectOption('#set-robot-servo-preset', 'ideal');
  assert.equal(await p.getAttribute('#set-robot-servo-stall_torque_nm', 'placeholder'), '∞');
  assert.match(await summary(p, 'servo'), /^ideal, .*no limits/);
  await ctx.close();
  assertNoProblems();
});

test('the torque and speed plots: the loads of loads.csv, with the usable torque and the speed limit', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 }, acceptDownloads: true });
  const p = await watchedPage(ctx);
  await open(p);
  // The series the plots draw are loads.csv's columns.
  const { csv, series } = await p.evaluate(async () => {
    const walk = window.playground.app.walk;
    const csv = (await window.playground.files()).export_file(walk.planned.plan_json(), 'loads.csv');
    const names = csv.split('\n')[0].split(',').slice(1);
    return { csv, series: Object.fromEntries(names.map((n) => [n, Array.from(walk.series(n))])) };
  });
  const [header, ...lines] = csv.trim().split('\n');
  header.split(',').slice(1).forEach((name, c) => {
    lines.forEach((line, i) => {
      const printed = Number(line.split(',')[c + 1]);
      assert.ok(Math.abs(series[name][i] - printed) <= 1e-9 * Math.max(1, Math.abs(printed)), `${name}[${i}]`);
    });
  });
  // The limits are drawn dashed in the failure colour: they go with an ideal servo.
  await drawn(p);
  const withLimits = await countColour(p, 'plots', FAILURE);
  await p.selectOption('#set-robot-servo-preset', 'ideal');
  await drawn(p);
  const ideal = await countColour(p, 'plots', FAILURE);
  assert.ok(withLimits - ideal > 200, `limit lines: ${withLimits} then ${ideal} pixels`);
  await ctx.close();
  assertNoProblems();
});

test('a robot its servos cannot carry: the failing joint named, marked in the plots and the figure; the comparison\'s torque column', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p, `#plan=${OVERLOADED}`);
  const text = cli(['plan', await planFile(p, 'overloaded.json')]);
  const cliVerdict = cliLine(text, 'verdict');
  const failure = await p.evaluate(() => window.playground.app.walk.verification.first_failure);
  assert.match(failure.cause, /^(torque|speed)_limit$/);
  // The page says the CLI's words (issue 28), the joint in words (issue 27: `r_knee` was jargon).
  const words = failure.joint.replace(/^r_/, 'right ').replace(/^l_/, 'left ').replaceAll('_', ' ');
  const verdict = await summary(p, 'verdict');
  assert.equal(verdict, cliVerdict);
  assert.ok(verdict.startsWith(`UNSTABLE: the ${words} `), verdict);
  assert.ok(verdict.includes(`at t = ${failure.t_s.toFixed(3)} s, footprint ${failure.footprint + 1} `), verdict);
  assert.match(await summary(p, 'hint'), /stronger servo/);
  // The ZMP itself stays inside: it is the servos that fail.
  assert.match(await summary(p, 'margin'), /inside the support area/);
  // The servo table: worst first as the CLI prints it, the failing joint marked.
  const rows = await p.$$eval('#servo-loads tbody tr', (trs) => trs.map((tr) => [tr.dataset.joint, tr.classList.contains('failing')]));
  const cliOrder = text.split('\n').filter((l) => /^ {2}[rl]_/.test(l)).map((l) => l.trim().split(/\s+/)[0]);
  assert.deepEqual(rows.map(([j]) => j), cliOrder);
  assert.deepEqual(rows.filter(([, f]) => f).map(([j]) => j), [failure.joint]);
  // Marked on the plots (a line through every panel and a dot on the overloaded value) and in
  // the stick figure (the joint ringed); neither with ideal servos.
  await drawn(p);
  const plots = await countColour(p, 'plots', FAILURE);
  const figure = await countColour(p, 'figure', FAILURE);
  assert.ok(figure > 60, `failing joint in the figure: ${figure} pixels`);
  // The comparison's worst torque ratio: over 1 for every controller, marked.
  await p.waitForSelector('#compare tbody tr[data-controller="exact"]:not([data-pending])');
  const ratios = await p.$$eval('#compare tbody tr', (trs) => trs.map((tr) => [tr.cells[4].textContent, tr.cells[4].classList.contains('bad')]));
  const expected = await p.evaluate(async () => {
    const { compare_controllers } = window.playground.core;
    return compare_controllers(window.playground.planJson()).map((r) => r.worst_torque_ratio.toFixed(2));
  });
  assert.deepEqual(ratios.map(([t]) => t), expected);
  assert.ok(ratios.every(([t, bad]) => Number(t) > 1 && bad), JSON.stringify(ratios));
  await p.evaluate(() => window.scrollTo(0, 0));
  await p.selectOption('#set-robot-servo-preset', 'ideal');
  await drawn(p);
  assert.equal(await countColour(p, 'figure', FAILURE), 0, 'no joint ringed');
  assert.ok(plots - (await countColour(p, 'plots', FAILURE)) > 400, 'failure and limits gone from the plots');
  await p.waitForFunction(() => [...document.querySelectorAll('#compare tbody tr')].every((tr) => tr.cells[4]?.textContent === '–'));
  await ctx.close();
  assertNoProblems();
});

test('the default walk and the overloaded robot at 390, 1280 and 1440 px: nothing wider than the screen', async () => {
  for (const [name, hash] of [['default', ''], ['servo-failure', `#plan=${OVERLOADED}`]]) {
    for (const width of [390, 1280, 1440]) {
      const ctx = await browser.newContext({ viewport: { width, height: 900 } });
      const p = await watchedPage(ctx);
      await open(p, hash);
      await p.waitForSelector('#compare tbody tr[data-controller="exact"]:not([data-pending])');
      await drawn(p);
      assert.equal(await p.evaluate(() => document.documentElement.scrollWidth), width, `${name} at ${width} px: no horizontal scroll`);
      const wide = await p.$$eval('section, fieldset, table', (els) =>
        els.filter((el) => el.scrollWidth > el.clientWidth + 1).map((el) => el.id || el.dataset.group || el.tagName));
      assert.deepEqual(wide, [], `${name} at ${width} px: nothing overflows its box`);
      await ctx.close();
    }
  }
  assertNoProblems();
});

/** The CLI summary's flash fit of `board` (its name as the summary prints it): whether it fits,
 * and its words (the line without the label column and the board's kept bytes after). */
function cliFit(summaryText, board) {
  const line = summaryText.split('\n').find((l) => l.includes(` the ${board}: the table takes `));
  assert.ok(line, `no flash fit of ${board} in\n${summaryText}`);
  const words = line.slice(18).replace(/ \([^()]*(\([^()]*\)[^()]*)*\)$/, '');
  return [!words.startsWith('does NOT fit'), words];
}

test('the export panel: board and servo are plan fields (undo, storage); the flash fit is the board\'s, as the CLI says', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const exported = async () => JSON.parse(await planJson(p)).export;
  const fit = () => p.textContent('#flash-fit');
  const expectFit = async (name) => {
    const [fits, words] = cliFit(cli(['plan', await planFile(p, 'fit.json')]), name);
    assert.equal(await fit(), `Flash: ${words}`);
    assert.equal(await p.getAttribute('#flash-fit', 'class') === 'bad', !fits);
  };
  assert.equal((await exported()).board, 'arduino_uno');
  await expectFit('Arduino Uno (ATmega328P)');
  await p.selectOption('#set-export-board', 'arduino_mega');
  assert.equal((await exported()).board, 'arduino_mega');
  await expectFit('Arduino Mega 2560 (ATmega2560)');
  await p.selectOption('#set-export-board', 'dspic30f6014');
  await expectFit('dsPIC30F6014');
  await p.selectOption('#set-export-board', 'generic_c');
  const bytes = Number(cli(['plan', await planFile(p, 'generic.json')]).match(/(\d+) bytes of flash \(budget/)[1]);
  assert.equal(await fit(), `Flash: the table takes ${bytes} bytes; with generic C your board's flash decides`);
  // Undo and storage are the settings' own.
  await p.click('#undo');
  assert.equal((await exported()).board, 'dspic30f6014');
  await p.reload();
  await p.waitForSelector('body[data-ready="true"]');
  assert.equal((await exported()).board, 'dspic30f6014');
  assert.equal(await p.inputValue('#set-export-board'), 'dspic30f6014');
  // A table too long for the Uno: reported in the panel as the CLI reports it.
  await p.selectOption('#set-export-board', 'arduino_uno');
  await p.fill('#set-timing-export_period_s', '0.005');
  await p.press('#set-timing-export_period_s', 'Tab');
  await expectFit('Arduino Uno (ATmega328P)');
  assert.match(await fit(), /does NOT fit/);
  await p.fill('#set-timing-export_period_s', '0.01');
  await p.press('#set-timing-export_period_s', 'Tab');

  // The servo: its units are the calibration's; Dynamixel servos are no RC servos for the sketch.
  assert.equal(await p.getAttribute('#set-export-servo-joints-r_knee-zero', 'placeholder'), '1500');
  await p.selectOption('#set-export-format', 'servo');
  await p.selectOption('#set-export-servo-preset', 'dynamixel_ax');
  assert.deepEqual((await exported()).servo.preset, 'dynamixel_ax');
  assert.equal(await p.getAttribute('#set-export-servo-joints-r_knee-zero', 'placeholder'), '512');
  assert.equal(await p.getAttribute('#set-export-servo-joints-r_knee-max', 'placeholder'), '1023');
  assert.match(await p.textContent('#calibration tr.check[data-joint="r_knee"] td'), /within 0 … 1023$/);
  const refusal = cliRefusal(['plan', await planFile(p, 'dynamixel.json'), '--bundle', path.join(tmp, 'no.zip')]);
  assert.equal(await p.textContent('#export-msg'), refusal);
  assert.match(refusal, /dynamixel_ax servos take positions over their serial bus/);
  assert.equal(await p.isDisabled('#bundle'), true);
  await p.selectOption('#set-export-board', 'generic_c');
  assert.equal(await p.textContent('#export-msg'), '');
  assert.equal(await p.isDisabled('#bundle'), false);
  await ctx.close();
  assertNoProblems();
});

test('the calibration table: an out-of-range zero shows the failing value in its row, fixing it clears it; CLS 0', async () => {
  for (const width of [390, 1280]) {
    const ctx = await shiftContext(width);
    const p = await watchedPage(ctx);
    await open(p);
    await p.waitForSelector('#compare tbody tr[data-controller="exact"]:not([data-pending])');
    const failing = () => p.$$eval('#calibration tr.check td.bad', (tds) => tds.map((td) => td.parentElement.dataset.joint));
    await p.selectOption('#set-export-format', 'servo');
    assert.deepEqual(await failing(), []);
    // The right knee's zero 300 us up: its highest command passes the servo's 2500 us.
    const zero = '#set-export-servo-joints-r_knee-zero';
    assert.equal(await p.getAttribute(zero, 'placeholder'), '1500');
    await p.fill(zero, '1800');
    await p.press(zero, 'Tab');
    assert.deepEqual(await failing(), ['r_knee']);
    const text = await p.textContent('#calibration tr.check[data-joint="r_knee"] td');
    const [, shown, at] = text.match(/^commands (\d+\.\d) at t = (\d+\.\d{3}) s, above max 2500$/);
    // The value is the knee's largest command (the planned angle with the servo's give,
    // r_knee_cmd_rad) in pulse width: 1800 us + 2000 us / pi per rad.
    const { knee, t } = await p.evaluate(() => {
      const walk = window.playground.app.walk;
      const q = walk.series('r_knee_cmd_rad');
      let k = 0;
      for (let i = 1; i < q.length; i++) if (q[i] > q[k]) k = i;
      return { knee: q[k], t: walk.series('t_s')[k] };
    });
    assert.ok(Math.abs(Number(shown) - (1800 + (2000 / Math.PI) * knee)) <= 0.05, `${shown} for ${knee} rad`);
    assert.equal(at, t.toFixed(3));
    assert.equal(await p.getAttribute('#calibration tr[data-joint="r_knee"]:not(.check)', 'class'), 'failing');
    // The panel says why gait.h cannot be made, as the CLI does; nothing to download.
    assert.equal(await p.textContent('#export-msg'), cliRefusal(['plan', await planFile(p, 'knee.json')]));
    assert.match(await p.textContent('#export-msg'), /the right knee at t = /);
    assert.equal(await p.isDisabled('#bundle'), true);
    // Both ends out of range: the longest check, whole in its row on a phone too (issue 27: it
    // was cut with an ellipsis).
    const [min, max] = ['min', 'max'].map((k) => `#set-export-servo-joints-r_knee-${k}`);
    const check = '#calibration tr.check[data-joint="r_knee"] td';
    for (const [field, value] of [[max, '2600'], [min, '2500']]) {
      await p.fill(field, value);
      await p.press(field, 'Tab');
    }
    assert.match(await p.textContent(check), /below min 2500; \d+\.\d at t = \d+\.\d{3} s, above max 2600$/);
    assert.ok(await p.$eval(check, (td) => td.scrollHeight <= td.clientHeight + 1 && getComputedStyle(td).textOverflow !== 'ellipsis'),
      `${width} px: the check is whole`);
    for (const field of [min, max]) {
      await p.fill(field, '');
      await p.press(field, 'Tab');
    }
    // Fixed: the row is clear, the bundle back.
    await p.fill(zero, '');
    await p.press(zero, 'Tab');
    assert.deepEqual(await failing(), []);
    assert.match(await p.textContent('#calibration tr.check[data-joint="r_knee"] td'), /^commands \d+\.\d … \d+\.\d, within 500 … 2500$/);
    assert.equal(await p.textContent('#export-msg'), '');
    assert.equal(await p.isDisabled('#bundle'), false);
    assert.equal(JSON.parse(await planJson(p)).export.servo.joints?.r_knee, undefined);
    // A sign that is not ±1 is refused by the plan: its cell marked, its row says it.
    const sign = '#set-export-servo-joints-l_knee-sign';
    await p.fill(sign, '2');
    await p.waitForSelector('#error:not([hidden])');
    assert.equal(await p.evaluate(() => window.playground.app.error.field), 'export.servo.joints.l_knee.sign');
    assert.equal(await p.getAttribute(sign, 'class'), 'bad');
    assert.deepEqual(await failing(), ['l_knee']);
    assert.equal(await p.textContent('#calibration tr.check[data-joint="l_knee"] td'), 'left knee sign: must be 1 or -1, got 2');
    await p.fill(sign, '-1');
    await p.press(sign, 'Tab');
    await p.waitForSelector('#error[hidden]', { state: 'attached' });
    assert.equal(JSON.parse(await planJson(p)).export.servo.joints.l_knee.sign, -1);
    // The comparison of the new plan arrives.
    await p.waitForSelector('#compare-panel:not(.stale) #compare tbody tr[data-controller="exact"]:not([data-pending])');
    assert.deepEqual(await p.evaluate(() => window.shifts), [], `${width} px: layout shifts`);
    await ctx.close();
  }
  assertNoProblems();
});

test('the firmware bundle downloads byte for byte as the CLI\'s --bundle, for every board', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 }, acceptDownloads: true });
  const p = await watchedPage(ctx);
  await open(p);
  for (const board of ['arduino_uno', 'arduino_mega', 'generic_c', 'dspic30f6014']) {
    await p.selectOption('#set-export-board', board);
    if (board === 'arduino_mega') {
      // The servo format with a trim: the calibration goes into the bundle's gait.h.
      await p.selectOption('#set-export-format', 'servo');
      await p.fill('#set-export-servo-joints-r_hip_roll-zero', '1520');
      await p.press('#set-export-servo-joints-r_hip_roll-zero', 'Tab');
    }
    const [download] = await Promise.all([p.waitForEvent('download'), p.click('#bundle')]);
    assert.equal(download.suggestedFilename(), `zmpwalk-${board}.zip`);
    const saved = path.join(tmp, `page-${board}.zip`);
    await download.saveAs(saved);
    const fromCli = path.join(tmp, `cli-${board}.zip`);
    cli(['plan', await planFile(p, `bundle-${board}.json`), '--bundle', fromCli]);
    const [a, b] = await Promise.all([fs.readFile(saved), fs.readFile(fromCli)]);
    assert.ok(a.length > 1000, `${board}: ${a.length} bytes`);
    assert.ok(a.equals(b), `${board}: the page's ${a.length} bytes differ from the CLI's ${b.length}`);
    assert.match(await p.textContent('#status'), new RegExp(`^Downloaded the firmware bundle for ${board} \\(${a.length} bytes\\)\\.$`));
  }
  await ctx.close();
  assertNoProblems();
});

// ---- the physics replay (sim.js, sim-worker.js, the second module web/pkg-physics) ----

/** Presses Simulate and waits for the physics verdict; resolves to its text. */
async function simulated(p) {
  await p.click('#sim-run');
  await p.waitForSelector('#sim-verdict[data-verdict]:not([data-verdict=""])', { timeout: 60000 });
  return p.textContent('#sim-verdict');
}

test('the physics module is not fetched on the first load; Simulate runs it in a worker with progress, the verdict beside the ZMP one, the page drawing meanwhile, no layout shift', async () => {
  const ctx = await shiftContext(1280);
  const p = await watchedPage(ctx);
  const requests = [];
  p.on('request', (r) => requests.push(new URL(r.url()).pathname));
  await open(p);
  await drawn(p);
  // Start-up is over once the first comparison has come (it waits for the first walk drawn).
  await p.waitForSelector('#compare-panel:not(.stale) #compare tbody tr[data-controller="exact"]:not([data-pending])');
  const physics = (list) => list.filter((u) => u.includes('pkg-physics') || u.includes('sim-worker'));
  assert.deepEqual(physics(requests), [], 'the first load fetches no physics');
  assert.equal(await p.textContent('#sim-verdict'), 'not simulated yet: press Simulate');
  assert.equal(await p.isDisabled('#sim-downloads button[data-file="sim.csv"]'), true);

  await p.evaluate(() => {
    window.simProgress = [];
    const bar = document.getElementById('sim-progress');
    new MutationObserver(() => bar.value > 0 && window.simProgress.push(bar.value)).observe(bar, { attributes: true });
  });
  await countFrames(p, 'sim-progress');
  const verdict = await simulated(p);
  assert.ok(physics(requests).some((u) => u.endsWith('zmpwalk_physics_web_bg.wasm')), `fetched on Simulate: ${physics(requests)}`);
  // The CLI's verdict for the same plan: WALKS (user guide, "Does it walk under physics?").
  const cliVerdict = cliLine(cli(['simulate', await planFile(p, 'sim-plan.json')]), 'verdict');
  assert.equal(cliVerdict, 'WALKS');
  assert.equal(verdict, 'WALKS');
  assert.equal(await p.textContent('#sim-zmp-verdict'), 'STABLE');
  const progress = await p.evaluate(() => window.simProgress);
  assert.ok(progress.length >= 3 && progress.every((v, i) => i === 0 || v >= progress[i - 1]), `progress ${progress}`);
  // The joints' loads, as the CLI prints them (10 rows, peak / stall).
  assert.equal(await p.locator('#sim-joints tbody tr').count(), 10);
  // The stick figure of every sample, from the module (crate/src/physics/figure.rs): its pelvis is
  // the sample's (sim.csv's pelvis columns), at the first and the last sample.
  const pelvis = await p.evaluate(() => {
    const sim = window.playground.app.sim.current;
    return [0, sim.rows - 1].map((k) => [sim.point('pelvis', k), ['x', 'y', 'z'].map((a) => sim.series(`pelvis_${a}_m`)[k])]);
  });
  for (const [figure, columns] of pelvis) assert.deepEqual(figure, columns);
  // The page drew while the worker replayed the walk (thousands of physics steps).
  const frames = await p.evaluate(() => window.frames);
  assert.ok(frames >= 3, `${frames} frames drawn while the simulation ran`);
  assert.deepEqual(await p.evaluate(() => window.shifts), [], 'layout shifts');
  await ctx.close();
  assertNoProblems();
});

/** A digest of a canvas's pixels, to tell two drawings apart. */
const canvasDigest = (p, id) => p.evaluate((id) => {
  const c = document.getElementById(id);
  const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let hash = 0;
  for (let i = 0; i < d.length; i += 4) hash = (hash * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) >>> 0;
  return hash;
}, id);

test('the physics replay is watched where it is asked for: a figure under Simulate draws the simulated robot, its time follows Play', async () => {
  // Issue 27: the replay played only in step 1's figure, 1 200 px above the Simulate button.
  for (const [width, height] of [[1280, 800], [390, 844]]) {
    const ctx = await browser.newContext({ viewport: { width, height } });
    const p = await watchedPage(ctx);
    await open(p);
    // The Simulate button just above the status line: the least scroll that shows it.
    await p.evaluate(() => {
      document.getElementById('sim-run').scrollIntoView({ block: 'end' });
      window.scrollBy(0, document.getElementById('messages').offsetHeight + 4);
    });
    // What shows between the steps' bar and the status line, in page pixels.
    const shown = (id) => p.evaluate((id) => {
      const r = document.getElementById(id).getBoundingClientRect();
      return { top: r.top, bottom: r.bottom, from: document.getElementById('path').getBoundingClientRect().bottom, to: document.getElementById('messages').getBoundingClientRect().top };
    }, id);
    const button = await shown('sim-run');
    assert.ok(button.top >= button.from && button.bottom <= button.to, `${width} px: the button in view ${JSON.stringify(button)}`);
    assert.equal(await simulated(p), 'WALKS');
    await drawn(p);
    const figure = await shown('sim-figure');
    assert.ok(figure.top >= figure.from - 1 && figure.bottom <= figure.to + 1, `${width} px: the replay's figure in view ${JSON.stringify(figure)}`);
    // The simulated robot is drawn (its caption, in the replay's colour), over the planned one.
    const FALL = [0x7b, 0x1f, 0xa2];
    assert.ok((await countColour(p, 'sim-figure', FALL)) > 20, `${width} px: the simulated robot's caption drawn`);
    assert.ok((await countColour(p, 'sim-figure', [0xc0, 0x39, 0x2b])) > 100, `${width} px: a right leg drawn`);
    // Its Play plays the page's time: the figure moves, both players show the time.
    const before = await canvasDigest(p, 'sim-figure');
    await p.click('#sim-player .play');
    await p.waitForFunction(() => window.playground.app.t > 1);
    await p.click('#sim-player .play');
    assert.equal(await p.evaluate(() => window.playground.app.playing), false);
    await drawn(p);
    assert.notEqual(await canvasDigest(p, 'sim-figure'), before, `${width} px: the figure follows the time`);
    const t = await p.evaluate(() => window.playground.app.t.toFixed(2));
    assert.equal(await p.textContent('#sim-player .time'), `${t} s`);
    assert.equal(await p.textContent('#time'), `${t} s`);
    assert.equal(await p.textContent('#play'), 'Play');
    assert.equal(await p.inputValue('#sim-player .scrub'), String(await p.evaluate(() => window.playground.app.row())));
    await ctx.close();
  }
  assertNoProblems();
});

test('Cancel ends the simulation and leaves the page usable; the next Simulate starts anew', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  await p.click('#sim-run');
  await p.waitForFunction(() => /^Simulating: \d+ %/.test(document.getElementById('sim-status').textContent), null, { timeout: 60000 });
  assert.equal(await p.isDisabled('#sim-run'), true);
  await p.click('#sim-cancel');
  assert.equal(await p.textContent('#sim-status'), 'Simulation cancelled.');
  assert.equal(await p.isEnabled('#sim-run'), true);
  assert.equal(await p.textContent('#sim-verdict'), 'not simulated yet: press Simulate');
  // The page still plans: an edit re-plans at once.
  await p.fill('#gen-steps', '5');
  await p.click('#generator button[type="submit"]');
  assert.equal(await summary(p, 'footprints'), '7 (5 steps)');
  assert.equal(await simulated(p), 'WALKS');
  await ctx.close();
  assertNoProblems();
});

test('a plan edit marks the simulation stale: not drawn, no downloads; undo brings it back', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  await simulated(p);
  const simDrawn = () => p.evaluate(() => window.playground.app.sim.current !== null);
  assert.equal(await simDrawn(), true);
  await p.fill('#gen-steps', '5');
  await p.click('#generator button[type="submit"]');
  await p.waitForSelector('#sim-panel.stale');
  assert.match(await p.textContent('#sim-verdict'), /the plan has changed since the last simulation/);
  assert.equal(await p.isDisabled('#sim-downloads button[data-file="sim.csv"]'), true);
  assert.equal(await simDrawn(), false);
  await p.click('#undo');
  await p.waitForSelector('#sim-panel:not(.stale)');
  assert.equal(await p.textContent('#sim-verdict'), 'WALKS');
  assert.equal(await simDrawn(), true);
  await ctx.close();
  assertNoProblems();
});

test('the simulation\'s downloads (sim.csv, sim.json, robot.xml, robot.urdf) equal the CLI\'s bytes (native and wasm32 replay the same), for a walk and a fall', async () => {
  for (const controller of ['default', 'lq_servo']) {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 }, acceptDownloads: true });
    const p = await watchedPage(ctx);
    await open(p);
    if (controller !== 'default') {
      await p.evaluate((c) => window.playground.app.change((plan) => (plan.controller.kind = c)), controller);
    }
    const verdict = await simulated(p);
    const cliOut = path.join(tmp, `sim-${controller}`);
    const planPath = await planFile(p, `sim-${controller}.json`);
    const cliText = cli(['simulate', planPath, '--out', cliOut]);
    // The same words (issue 28: the page composed its own, "0.612 rad (35.1°) > 0.500 rad").
    assert.equal(verdict, cliLine(cliText, 'verdict'));
    // The robot models come from `plan --out`, into the same folder.
    cli(['plan', planPath, '--out', cliOut]);
    for (const name of ['sim.csv', 'sim.json', 'robot.xml', 'robot.urdf']) {
      const [download] = await Promise.all([p.waitForEvent('download'), p.click(`#sim-downloads button[data-file="${name}"]`)]);
      assert.equal(download.suggestedFilename(), name);
      const saved = path.join(tmp, `page-${controller}-${name}`);
      await download.saveAs(saved);
      const [fromPage, fromCli] = await Promise.all([fs.readFile(saved), fs.readFile(path.join(cliOut, name))]);
      assert.ok(fromPage.length > 500, `${name}: ${fromPage.length} bytes`);
      assert.ok(fromPage.equals(fromCli), `${controller} ${name}: the page's ${fromPage.length} bytes differ from the CLI's ${fromCli.length}`);
    }
    await ctx.close();
  }
  assertNoProblems();
});

test('the physics module, called as the page calls it: the replay\'s layouts, its refusals in the planner\'s error shape and the CLI\'s words, a refused export, fix', async () => {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await watchedPage(ctx);
  await open(p);
  const plan = JSON.parse(await planJson(p));
  const withSim = (sim) => JSON.stringify({ ...plan, sim: { ...plan.sim, ...sim } });
  // The knee's servo zero at 1800 us takes its highest command past the servo's max.
  const overloaded = JSON.stringify({ ...plan, export: { ...plan.export, format: 'servo', servo: { ...plan.export.servo, joints: { r_knee: { zero: 1800 } } } } });
  const plans = { refused: withSim({ dt_s: 0.002 }), unstepped: withSim({ dt_s: 0.0003 }), overloaded };
  const got = await p.evaluate(async (plans) => {
    const m = await window.playground.files();
    const thrown = (call) => {
      try {
        call();
        return null;
      } catch (e) {
        return { name: e.name, field: e.field ?? null, message: e.message };
      }
    };
    const sim = m.simulate(window.playground.planJson());
    const width = sim.columns.length;
    const rows = sim.samples.length / width;
    const contact = sim.columns.indexOf('r_contact');
    const contacts = Array.from({ length: rows }, (_, k) => sim.samples[k * width + contact]);
    const fixed = m.fix(window.playground.planJson());
    return {
      verdict: sim.verdict,
      csvRows: sim.sim_csv.trimEnd().split('\n').length - 1,
      rows,
      figure: [sim.figure.length, rows * sim.figure_points.length * sim.point],
      swing: [contacts.some((c) => c === sim.contact_off), contacts.some((c) => c !== sim.contact_off)],
      refused: thrown(() => m.simulate(plans.refused)),
      unstepped: thrown(() => m.simulate(plans.unstepped)),
      unknownFile: thrown(() => m.export_file(plans.refused, 'gait.c')),
      export: thrown(() => m.export_file(plans.overloaded, 'gait.h')),
      bundle: thrown(() => m.firmware_bundle(plans.overloaded, '')),
      shortBundle: thrown(() => m.firmware_bundle(JSON.stringify({ ...JSON.parse(plans.overloaded), export: { ...JSON.parse(plans.overloaded).export, board: 'generic_c', format: 'q15' } }), 'a\0b\0c\0')),
      fix: { found: fixed.found, tried: fixed.tried.map((t) => t.text), text: fixed.text, same: fixed.plan_json === window.playground.app.walk.planned.plan_json() },
    };
  }, plans);
  // The samples, the figure and the contact codes in the layouts the result gives.
  assert.equal(got.verdict, 'walks');
  assert.equal(got.rows, got.csvRows);
  assert.equal(got.figure[0], got.figure[1]);
  assert.deepEqual(got.swing, [true, true]);
  // Refused by the replay: the planner's error shape, the CLI's message and field.
  for (const key of ['refused', 'unstepped']) {
    const file = path.join(tmp, `physics-${key}.json`);
    await fs.writeFile(file, plans[key]);
    const cliSaid = cliError(['simulate', file]);
    assert.deepEqual(got[key], { name: 'PlanError', field: cliSaid.field, message: cliSaid.message }, key);
  }
  assert.equal(got.refused.field, 'sim.dt_s');
  assert.match(got.unstepped.message, /does not divide the table period/);
  assert.equal(got.unknownFile.message, 'no export file named "gait.c"');
  // An export the core refuses: both calls throw the CLI's message.
  const file = path.join(tmp, 'physics-overloaded.json');
  await fs.writeFile(file, overloaded);
  const cliSaid = cliError(['plan', file]);
  assert.equal(got.export.message, cliSaid.message);
  assert.equal(got.bundle.message, cliSaid.message);
  assert.equal(got.shortBundle.message, 'firmware bundle for generic_c: 3 example files given, the board takes 4');
  // The default walk needs no fix: the first candidate, the plan as it is, in the CLI's words.
  const planPath = await planFile(p, 'physics-fix.json');
  const cliLines = cli(['fix', planPath]).trimEnd().split('\n');
  // (The CLI's lines: what it searches, each candidate tried after its count, what it found.)
  const tried = cliLines.slice(1, -1).map((l) => l.replace(/^\s*\d+\/\d+ /, ''));
  assert.deepEqual(got.fix, { found: 0, tried, text: cliLines.at(-1), same: true });
  assert.match(tried[0], /^as planned \(size 0\.000\): walks/);
  await ctx.close();
  assertNoProblems();
});

// ---- the one answer and "Make it walk" (issue 26) ----

/** The answer as the page shows it: the headline and the lines under it. */
const answerShown = (p) => p.evaluate(() => [
  document.getElementById('answer-headline').textContent,
  ...[...document.querySelectorAll('#answer-lines li')].map((li) => li.textContent),
]);

/** The planner module's words for the answer panel (crate/web/src/lib.rs). */
const answerTexts = (p) => p.evaluate(() => window.playground.core.answer_texts());

/** The answer lines `zmpwalk simulate` (or `plan`) prints for a plan: under the label `answer`,
 * up to the line that offers `zmpwalk fix`. */
function cliAnswer(text) {
  const lines = text.split('\n');
  const first = lines.findIndex((l) => l.startsWith('answer'.padEnd(18)));
  assert.ok(first >= 0, `no answer in\n${text}`);
  const answer = [];
  for (const l of lines.slice(first)) {
    if (answer.length && !l.startsWith(' '.repeat(18))) break;
    answer.push(l.slice(18));
  }
  return answer.filter((l) => !l.startsWith('zmpwalk fix '));
}

test('the answer: replayed after an edit without Simulate, in the CLI\'s words; kept with the plan through a reload, never shown for another', async () => {
  const ctx = await shiftContext(1280);
  const p = await watchedPage(ctx);
  const requests = [];
  p.on('request', (r) => requests.push(new URL(r.url()).pathname));
  await open(p);
  const t = await answerTexts(p);
  assert.equal(await p.textContent('#answer-headline'), t.not_yet);
  // An edit, and nothing pressed: the replay comes a moment later, in the physics worker.
  await p.fill('#gen-steps', '5');
  await p.click('#generator button[type="submit"]');
  assert.equal(await p.textContent('#answer-headline'), t.replaying);
  await p.waitForSelector('#answer-headline[data-verdict="walks"]', { timeout: 60000 });
  assert.equal(await p.evaluate(() => window.playground.app.sim.current !== null), true);
  const shown = await answerShown(p);
  // The CLI's answer for the same plan, line for line.
  assert.deepEqual(shown, cliAnswer(cli(['simulate', await planFile(p, 'answer-plan.json')])));
  assert.match(shown[0], /^WALKS on its \w+ servos/);
  assert.ok(shown.some((l) => l.startsWith('ZMP: ')) && shown.some((l) => l.startsWith('servos: ')), shown.join('\n'));
  // Walks and stable: nothing to fix.
  assert.equal(await p.isVisible('#fix-run'), false);
  await p.evaluate(() => window.scrollTo(0, 0));
  // A reload shows it from storage: no replay, no physics fetched.
  requests.length = 0;
  await p.reload();
  await p.waitForSelector('body[data-ready="true"]');
  assert.deepEqual(await answerShown(p), shown);
  await drawn(p);
  assert.deepEqual(requests.filter((u) => u.includes('pkg-physics') || u.includes('sim-worker')), [], 'a reload replays nothing');
  // Another plan (undo back to the default walk) never shows it: its own replay comes instead.
  await p.click('#undo');
  assert.equal(await p.textContent('#answer-headline'), t.replaying);
  assert.equal(await p.$$eval('#answer-lines li', (lis) => lis.length), 0);
  // A newer edit cancels the replay running and replays its own plan.
  await p.waitForFunction(() => window.playground.app.sim.runningFor !== null, null, { timeout: 10000 });
  await p.click('#redo');
  assert.deepEqual(await answerShown(p), shown, 'the redone plan has its answer kept');
  assert.equal(await p.evaluate(() => window.playground.app.sim.runningFor), null, 'the replay of the undone plan was ended');
  assert.deepEqual(await p.evaluate(() => window.shifts), [], 'layout shifts');
  await ctx.close();
  assertNoProblems();
});

test('Make it walk on the MG996R build: Cancel stops the search; the change found is the CLI\'s, Apply puts it in (undoable), stable, and the answer walks', async () => {
  // One search (the longest job of the page), at 1280 px; the panel it leaves is then looked at
  // at 390 and 1440 px as well.
  const ctx = await shiftContext(1280);
  const p = await watchedPage(ctx);
  await open(p);
  const t = await answerTexts(p);
  await importMg996r(p);
  const imported = await planJson(p);
  assert.match(await summary(p, 'verdict'), /^UNSTABLE/);
  // The planner's checks fail: the way to yes is offered.
  await p.waitForSelector('#fix-run', { state: 'visible' });
  await p.waitForSelector('#answer-headline:not([data-verdict=""])', { timeout: 60000 });
  // Cancel: the worker ends, the plan is unchanged, nothing to apply.
  await p.click('#fix-run');
  await p.waitForFunction(() => /^tried \d+ of \d+$/.test(document.getElementById('fix-status').textContent), null, { timeout: 60000 });
  assert.equal(await p.isVisible('#fix-cancel'), true);
  await p.click('#fix-cancel');
  assert.equal(await p.textContent('#fix-status'), t.fix_cancelled);
  assert.equal(await p.isVisible('#fix-apply'), false);
  assert.equal(await p.isEnabled('#fix-run'), true);
  assert.equal(await p.evaluate(() => document.getElementById('fix-progress').hidden), true);
  assert.equal(await planJson(p), imported);
  await p.click('#fix-run');
  await p.waitForFunction(() => /^tried \d+ of \d+$/.test(document.getElementById('fix-status').textContent), null, { timeout: 60000 });
  assert.ok((await p.textContent('#fix-line')).length > 0, 'the last candidate\'s line');
  await p.evaluate(() => window.scrollTo(0, 0));
  await p.waitForSelector('#fix-apply', { state: 'visible', timeout: 120000 });
  // The change found: the COM height and the usable torque fraction, as the CLI finds it.
  const cliFound = cli(['fix', path.join(ROOT, 'examples', 'plans', 'mg996r_build.json')])
    .split('\n').find((l) => l.startsWith('found '));
  assert.equal(await p.textContent('#fix-status'), cliFound);
  const line = await p.textContent('#fix-line');
  assert.match(line, /pelvis height \(the centre of mass\), zc: 0\.2 → [\d.]+ \([+\d.]+ %\); usable torque: 0\.2 → [\d.]+ .*: walks/);
  assert.equal(await planJson(p), imported, 'nothing changes before Apply');
  await p.evaluate(() => window.scrollTo(0, 0));
  await p.click('#fix-apply');
  assert.equal(await summary(p, 'verdict'), 'STABLE');
  assert.equal(await p.textContent('#fix-status'), t.fix_applied);
  await p.waitForSelector('#answer-headline[data-verdict="walks"]', { timeout: 60000 });
  assert.equal(await p.isVisible('#fix-run'), false);
  await p.evaluate(() => window.scrollTo(0, 0));
  const applied = JSON.parse(await planJson(p));
  assert.ok(applied.robot.com_height_m > 0.2 && applied.verify.torque_fraction > 0.2, JSON.stringify(applied.verify));
  // Undoable like any edit; the change found can then be applied again.
  await p.click('#undo');
  assert.equal(await planJson(p), imported);
  assert.equal(await p.textContent('#fix-status'), cliFound);
  assert.equal(await p.isVisible('#fix-apply'), true);
  assert.deepEqual(await p.evaluate(() => window.shifts), [], 'layout shifts');
  // The change found and its Apply, at the narrow and the wide layout: nothing runs past the
  // page, and the panel's texts are those of the search.
  for (const width of [1280, 390, 1440]) {
    await p.setViewportSize({ width, height: 900 });
    await p.waitForFunction((w) => document.documentElement.clientWidth === w, width);
    assert.equal(await p.evaluate(() => document.documentElement.scrollWidth), width, `${width} px: no horizontal scroll`);
    assert.equal(await p.isVisible('#fix-apply'), true, `${width} px: Apply`);
    assert.equal(await p.textContent('#fix-status'), cliFound);
    assert.equal(await p.textContent('#fix-line'), line);
  }
  await ctx.close();
  assertNoProblems();
});
