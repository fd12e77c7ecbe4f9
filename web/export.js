// Step 4, "Into your robot": the board, the number format and the servo (the schema's export
// group, which settings.js puts into this panel's form), the flash fit of the board, the
// calibration table and the firmware bundle. The calibration table edits each joint's zero,
// sign and limits of the `servo` format (export.servo.joints.NAME: plan fields, through the
// settings' inputs, so undo, storage and the refused-field marks are theirs); below each joint
// the core says what the walk commands it (PlannedWalk.calibration), the value that fails when
// one does. The bundle is made by the core (the second module's firmware_bundle, the CLI's
// --bundle; controls.js files()) from the example files it names, fetched from examples/ beside
// the page (build-web.sh copies them there).
import { allJointNames, jointWords } from './adapter.js';
import { download, files } from './controls.js';
import { showStatus } from './panels.js';
import { fill, words } from './words.js';

const $ = (id) => document.getElementById(id);

/** The columns of the calibration table: the keys of a joint's servo override. */
const COLUMNS = [
  { key: 'zero', kind: 'number' },
  { key: 'sign', kind: 'integer' },
  { key: 'min', kind: 'integer' },
  { key: 'max', kind: 'integer' },
];
/** A code as the check shows it: one decimal (it is the code before rounding). */
const code = (v) => v.toFixed(1);

export class ExportPanel {
  constructor(app, settings) {
    this.app = app;
    this.texts = new Map(); // example path → its text, once fetched
    const body = $('calibration').tBodies[0];
    this.checks = new Map(); // joint → the cell under its row
    // A row per joint a robot may have; a hip yaw's only while the robot has one.
    const hipYaw = { path: 'robot.hip_yaw', values: [true] };
    allJointNames().forEach((joint) => {
      const row = body.insertRow();
      row.dataset.joint = joint;
      const th = document.createElement('th');
      th.scope = 'row';
      th.textContent = jointWords(joint);
      row.append(th);
      for (const c of COLUMNS) {
        const path = `export.servo.joints.${joint}.${c.key}`;
        const applies = joint.endsWith('_hip_yaw') ? hipYaw : null;
        const field = { path, kind: c.kind, optional: true, label: c.key, unit: '', applies };
        const input = document.createElement('input');
        input.type = 'text';
        input.inputMode = 'decimal';
        input.autocomplete = 'off'; // it shows the plan (index.html, <main>)
        input.id = `set-${path.replaceAll('.', '-')}`;
        input.dataset.path = path;
        input.title = fill(words('export').field, { path, doc: words('export')[c.key] });
        input.setAttribute('aria-label', `${jointWords(joint)} ${c.key}`);
        settings.wire({ field, input, msg: null, typo: null, placeholder: () => this.calibration(joint)?.[c.key] ?? null });
        row.insertCell().append(input);
      }
      const check = body.insertRow();
      check.className = 'check';
      check.dataset.joint = joint;
      const cell = check.insertCell();
      cell.colSpan = 1 + COLUMNS.length;
      this.checks.set(joint, cell);
    });
    $('bundle').addEventListener('click', () => this.downloadBundle());
  }

  /** The walk's calibration check of `joint`, or null before the first walk and for a joint
   * the walk's robot does not have. */
  calibration(joint) {
    const walk = this.app.walk;
    const j = walk ? walk.joints.indexOf(joint) : -1;
    return j < 0 ? null : walk.calibration()[j];
  }

  show() {
    const app = this.app;
    const walk = app.walk;
    if (!walk) return;
    const s = walk.summary;
    const fit = s.board_flash === null ? null : s.flash[s.board_flash];
    const flash = $('flash-fit');
    flash.textContent = s.flash_text;
    flash.title = flash.textContent;
    flash.classList.toggle('bad', Boolean(fit && !fit.fits));

    // Per joint: a refused value of its own (the plan's error names it), else what the walk
    // commands, the end that fails marked with its value.
    const error = app.error;
    allJointNames().forEach((joint) => {
      const c = this.calibration(joint);
      const cell = this.checks.get(joint);
      if (!c) {
        cell.textContent = words('export').no_hip_yaw;
        cell.title = cell.textContent;
        cell.classList.remove('bad');
        cell.parentElement.previousElementSibling.classList.remove('failing');
        return;
      }
      const own = error?.field?.startsWith(`export.servo.joints.${joint}`);
      let text;
      if (own) {
        // The core's message names the joint and which of its fields.
        text = error.message;
      } else {
        const t = words('export');
        const fails = [
          c.lowest_fits ? '' : fill(t.below, { command: code(c.lowest), t: c.lowest_t_s.toFixed(3), min: c.min }),
          c.highest_fits ? '' : fill(t.above, { command: code(c.highest), t: c.highest_t_s.toFixed(3), max: c.max }),
        ].filter(Boolean);
        text = fails.length ? fill(t.fail, { fails: fails.join('; ') })
          : fill(t.within, { lowest: code(c.lowest), highest: code(c.highest), min: c.min, max: c.max });
      }
      const bad = own || !(c.lowest_fits && c.highest_fits);
      cell.textContent = text;
      cell.title = text;
      cell.classList.toggle('bad', bad);
      cell.parentElement.previousElementSibling.classList.toggle('failing', bad);
    });

    const refused = walk.exportError();
    const msg = $('export-msg');
    msg.textContent = error
      ? words('export').refused
      : refused ? `${refused.message}` : '';
    msg.classList.toggle('bad', Boolean(error || refused));
    $('bundle').disabled = Boolean(error || refused);
  }

  /** Fetches the example files the bundle of the current walk takes (once each). */
  async examples() {
    for (;;) {
      const paths = Array.from(this.app.walk.planned.firmware_examples());
      const missing = paths.filter((p) => !this.texts.has(p));
      if (missing.length === 0) return paths.map((p) => this.texts.get(p));
      await Promise.all(missing.map(async (p) => {
        const response = await fetch(p);
        if (!response.ok) throw new Error(`${p}: ${response.status} ${response.statusText}`);
        this.texts.set(p, await response.text());
      }));
      // The walk may have changed meanwhile (another board): look again.
    }
  }

  async downloadBundle() {
    const app = this.app;
    let bytes;
    let plan;
    try {
      const module = await files(words('export').bundle);
      const texts = await this.examples();
      // The walk whose board those texts are for (read in the same task).
      plan = app.walk.planned.plan_json();
      bytes = module.firmware_bundle(plan, texts.map((t) => `${t}\0`).join(''));
    } catch (e) {
      showStatus(fill(words('export').bundle_failed, { message: e.message }), true);
      return;
    }
    const board = JSON.parse(plan).export.board;
    download(`zmpwalk-${board}.zip`, bytes, 'application/zip');
    showStatus(fill(words('export').downloaded, { board, bytes: bytes.length }));
  }
}
