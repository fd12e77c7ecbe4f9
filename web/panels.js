// The panels beside the drawings: the status line, the summary with its verdict, the selected
// footprint's fields, the controller comparison and the fastest stable gait. The comparison and
// the frontier search run in a Web Worker (jobs.js): the page stays responsive and shows their
// progress; a result is shown only for the plan it was computed for.
import { frontier_plan, shown_number } from './pkg/zmpwalk.js';
import { frontierBracket, jointWords } from './adapter.js';
import { Cancelled } from './jobs.js';
import { readNumber, schema, showValue, write } from './settings.js';
import { fill, words } from './words.js';

const $ = (id) => document.getElementById(id);

/** The text of a link or stored plan that could not be opened, offered to copy in a dialog
 * beside the page (not modal: the user's plan stays usable behind it). */
export function showUnopened(where, text, message) {
  $('unopened-why').textContent = fill(words('panels').unopened, { where, message });
  $('unopened-text').value = text;
  $('unopened').show();
}

export function wireUnopened() {
  $('unopened-close').addEventListener('click', () => $('unopened').close());
  $('unopened-copy').addEventListener('click', async () => {
    const area = $('unopened-text');
    try {
      await navigator.clipboard.writeText(area.value);
    } catch {
      area.select();
      document.execCommand('copy');
    }
    showStatus(fill(words('panels').copied, { chars: area.value.length }));
  });
}

/** The status line at the bottom: what just happened, or (bad) what was refused. */
export function showStatus(message, bad = false) {
  const el = $('status');
  // Written only where it differs: every edit (each move of a drag) clears it (state.js change).
  write(el, 'textContent', message);
  write(el, 'hidden', !message);
  el.classList.toggle('bad', bad);
}

/** The refused plan's message, or nothing. */
export function showError(error) {
  const err = $('error');
  if (error) {
    err.textContent = error.footprint === null ? error.message
      : fill(words('panels').highlighted, { message: error.message, footprint: error.footprint + 1 });
    // The field's path in the plan JSON, on hover (the message names it in words).
    err.title = error.field ?? '';
    err.hidden = false;
  } else {
    err.hidden = true;
    err.textContent = '';
    err.title = '';
  }
}

/** The schema's field of the controller: its names, and their words. */
const controllerKind = () => schema().flatMap((g) => g.fields).find((f) => f.path === 'controller.kind');
/** A controller's name as the controller choice shows it (the core's words). */
function controllerWords(name) {
  const kind = controllerKind();
  return kind.option_words[kind.options.indexOf(name)];
}

// ---- summary and verdict ----

/** The facts of the CLI summary for the walk shown: the core's rows (their words, marks and
 * keys) under the page's terms; while the edited plan is refused, a row saying so above them
 * and the verdict refused. */
export function showSummary(app) {
  const dl = $('summary');
  dl.replaceChildren();
  const walk = app.walk;
  if (!walk) return;
  const t = words('summary');
  const rows = walk.summary.rows.map((r) => ({ ...r, term: t[r.key] }));
  if (app.error) {
    const verdict = rows.find((r) => r.key === 'verdict');
    verdict.value = walk.verification.verdict === 'stable' ? t.refused_stable : t.refused_unstable;
    verdict.mark = 'bad';
    rows.unshift({ key: 'stale', term: t.stale, value: t.stale_text, mark: 'bad' });
  }
  $('summary-panel').classList.toggle('refused', Boolean(app.error));
  for (const { key, term, value, mark } of rows) {
    const dt = document.createElement('dt');
    dt.textContent = term;
    const dd = document.createElement('dd');
    dd.dataset.key = key;
    dd.textContent = value;
    if (mark) dd.classList.add(mark);
    dl.append(dt, dd);
  }
  showServoLoads(walk.verification);
}

/** A limit and the ratio to it: `–` where there is none (an ideal servo). */
const limitText = (v) => (v === null ? '–' : v.toFixed(3));
const ratioText = (r) => (r === null ? '–' : Number.isFinite(r) ? r.toFixed(2) : '∞');

/** Per joint, the worst first: peak torque against the usable torque, peak speed against the
 * torque–speed line at that sample's torque, and their ratios (over 1: the servo fails). */
function showServoLoads(v) {
  const body = $('servo-loads').tBodies[0];
  body.replaceChildren();
  for (const r of v.servo_worst_first) {
    const tr = body.insertRow();
    tr.dataset.joint = r.joint;
    const failing = v.first_failure?.joint === r.joint;
    tr.classList.toggle('failing', failing);
    const cells = [
      [jointWords(r.joint)],
      [`${r.peak_torque_nm.toFixed(3)} / ${limitText(r.usable_torque_nm)}`],
      [ratioText(r.torque_ratio), r.torque_ratio > 1],
      [`${r.peak_speed_rad_s.toFixed(2)} / ${r.speed_limit_rad_s === null ? '–' : r.speed_limit_rad_s.toFixed(2)}`],
      [ratioText(r.speed_ratio), r.speed_ratio > 1],
    ];
    for (const [text, bad] of cells) {
      const td = tr.insertCell();
      td.textContent = text;
      td.classList.toggle('bad', Boolean(bad));
    }
  }
}


// ---- the selected footprint ----

const SELECTION_FIELDS = { 'sel-x': 'x_m', 'sel-y': 'y_m', 'sel-ss': 'single_support_s', 'sel-ds': 'double_support_s', 'sel-yaw': 'yaw_rad' };
/** The unit each is typed in: the yaw in degrees (the plan holds radians; an absent one is 0). */
const SELECTION_UNITS = { x_m: 'm', y_m: 'm', single_support_s: 's', double_support_s: 's', yaw_rad: '°' };
const DEGREES = 180 / Math.PI;
/** A footprint's value as its field shows it: rounded by the core to what the field means (the
 * millimetre, the millisecond, the tenth of a degree: a generated "0.15000000000000002" is
 * 0.15); an absent time is empty (the timing's). */
const shownText = (key, v) => {
  if (key === 'yaw_rad') return shown_number((v ?? 0) * DEGREES, '°');
  return v === undefined ? '' : shown_number(v, SELECTION_UNITS[key]);
};
/** The path of a footprint's field, as the core's errors write it. */
const footprintPath = (i, key) => `footprints[${i}].${key}`;

/** The selected footprint's fields (disabled while none is selected: the row is always there,
 * so selecting moves nothing), and the line under them: what is wrong with text typed into one
 * (app.typo), else the refused plan's message when it is about this footprint. */
export function showSelection(app) {
  const f = app.selected === null ? null : app.plan.footprints[app.selected];
  write($('selection-title'), 'textContent', f ? fill(words('panels').selection, { number: app.selected + 1, side: f.side }) : words('panels').no_selection);
  let typo = null;
  for (const [id, key] of Object.entries(SELECTION_FIELDS)) {
    const input = $(id);
    // A footprint turns only on a robot with hip yaw joints.
    write(input, 'disabled', !f || (key === 'yaw_rad' && app.plan.robot.hip_yaw !== true));
    const v = f ? shownText(key, f[key]) : '';
    const mistyped = f !== null && app.typo?.field === footprintPath(app.selected, key);
    if (document.activeElement !== input) {
      showValue(input, v);
      if (mistyped) app.typoGone(app.typo.field); // the field shows the plan's value again
    } else if (mistyped) {
      typo = app.typo.message;
    }
    input.classList.toggle('mistyped', typo !== null && mistyped);
  }
  write($('sel-delete'), 'disabled', !f);
  const error = app.error;
  const about = f && error && error.footprint === app.selected;
  const msg = $('selection-msg');
  const text = typo ?? (about ? error.message : f ? '' : words('panels').select);
  write(msg, 'textContent', text);
  write(msg, 'title', text);
  msg.classList.toggle('bad', Boolean(typo || about));
  for (const [id, key] of Object.entries(SELECTION_FIELDS)) {
    const named = about && error.field?.endsWith(`.${key}`);
    $(id).classList.toggle('bad', Boolean(named) || $(id).classList.contains('mistyped'));
  }
}

/** Typing in the selected footprint's fields edits it; a typing session is one undo step. Text
 * the core does not read as a value of the field leaves the footprint as it was before the
 * typing (app.mistyped). */
export function wireSelection(app) {
  let editing = false;
  let before; // the field's value before the typing session
  for (const [id, key] of Object.entries(SELECTION_FIELDS)) {
    const input = $(id);
    input.addEventListener('input', () => {
      const i = app.selected;
      if (i === null) return;
      const path = footprintPath(i, key);
      if (!editing) before = app.plan.footprints[i][key];
      const put = (v) => (plan) => {
        if (v === undefined) delete plan.footprints[i][key];
        else plan.footprints[i][key] = v;
      };
      let value;
      try {
        const optional = key.endsWith('support_s');
        const typed = optional && input.value.trim() === '' ? undefined : readNumber(input.value, SELECTION_UNITS[key]);
        value = key === 'yaw_rad' && typed !== undefined ? typed / DEGREES : typed;
      } catch (e) {
        app.mistyped(path, e.message, app.plan.footprints[i][key] === before ? null : put(before));
        return;
      }
      app.mistyped(path, null, null, false);
      app.change(put(value), { undo: !editing, persist: false });
      editing = true;
    });
    input.addEventListener('change', () => {
      editing = false;
      app.commit();
      const f = app.selected === null ? undefined : app.plan.footprints[app.selected];
      if (f) input.value = shownText(key, f[key]); // "0,05" shows as 0.05 once typed
      if (f) app.mistyped(footprintPath(app.selected, key), null, null);
    });
  }
  $('sel-delete').addEventListener('click', () => app.deleteSelected());
}

// ---- the controller comparison ----

/** `lq_servo`, `preview` and `exact` on the current footprints, computed in a worker a moment
 * after each edit ends (not while typing or dragging). */
export class Comparison {
  static DELAY_MS = 200;

  constructor(app, jobs) {
    this.app = app;
    this.jobs = jobs;
    this.timer = null;
    this.shownFor = null; // the plan JSON of the rows shown
    // A row per controller from the start (the controllers the schema lists), so that the
    // results, when they come, move nothing below the table.
    this.show(controllerKind().options.map((controller) => ({ controller, pending: true })));
  }

  /** Compares the plan `json` after a short delay (a newer plan replaces it). */
  schedule(json, delay = Comparison.DELAY_MS) {
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.run(json), delay);
  }

  async run(json) {
    if (json === this.shownFor) return;
    if (this.jobs.busy) this.jobs.cancel(); // a comparison of an older plan is not wanted any more
    this.showProgress(true);
    let rows;
    try {
      rows = await this.jobs.run('compare', { plan: json });
    } catch (e) {
      if (!(e instanceof Cancelled)) this.showProgress(false);
      return; // cancelled for a newer plan, or refused (its error is shown already)
    }
    this.showProgress(false);
    this.shownFor = json;
    this.show(rows);
  }

  showProgress(running) {
    $('compare-progress').hidden = !running;
  }

  show(rows) {
    const body = $('compare').tBodies[0];
    body.replaceChildren();
    const mm1 = (v) => (v * 1e3).toFixed(1);
    for (const r of rows) {
      const tr = body.insertRow();
      tr.dataset.controller = r.controller;
      tr.insertCell().textContent = controllerWords(r.controller);
      if (r.error || r.pending) {
        const td = tr.insertCell();
        td.colSpan = 5;
        td.className = r.error ? 'refused' : 'pending';
        td.textContent = r.error ? fill(words('panels').compare_refused, { message: r.error }) : words('panels').comparing;
        td.title = td.textContent;
        if (r.pending) tr.dataset.pending = '';
        continue;
      }
      tr.insertCell().textContent = `${mm1(r.max_zmp_error_m[0])} / ${mm1(r.max_zmp_error_m[1])}`;
      const margin = tr.insertCell();
      margin.textContent = mm1(r.min_support_margin_m);
      margin.classList.toggle('bad', r.min_support_margin_m < 0);
      tr.insertCell().textContent = r.peak_joint_speed_rad_s.toFixed(2);
      const torque = tr.insertCell();
      torque.textContent = r.worst_torque_ratio === null ? '–' : r.worst_torque_ratio.toFixed(2);
      torque.classList.toggle('bad', r.worst_torque_ratio > 1);
      const verdict = tr.insertCell();
      verdict.textContent = r.verdict_text;
      verdict.classList.toggle('bad', !r.stable);
    }
    this.showState();
  }

  /** Dims the table while it is not the edited plan's; marks the plan's controller. */
  showState() {
    const app = this.app;
    if (!app.plan) return; // before the first plan is open
    const stale = Boolean(app.error) || this.shownFor !== app.planJson();
    $('compare-panel').classList.toggle('stale', stale);
    for (const tr of $('compare').tBodies[0].rows) {
      tr.classList.toggle('current', tr.dataset.controller === app.plan.controller.kind);
    }
  }
}

// ---- fastest stable gait (frontier) ----

/** Per controller the shortest stable single support, searched in a worker on the button, with
 * its progress and a Cancel; a row's Apply puts it into the plan. */
export class Frontier {
  constructor(app, jobs) {
    this.app = app;
    this.jobs = jobs;
    // The plans the table shown holds for: the searched plan and the plans made by applying its
    // rows (their frontier is the same).
    this.searched = null; // Set of plan JSON
    const { min_s, max_s } = frontierBracket();
    $('frontier-min').value = String(min_s);
    $('frontier-max').value = String(max_s);
    $('frontier-form').addEventListener('submit', (e) => {
      e.preventDefault();
      this.run();
    });
    $('frontier-cancel').addEventListener('click', () => this.jobs.cancel());
  }

  status(message, bad = false) {
    const el = $('frontier-status');
    el.textContent = message;
    el.hidden = !message;
    el.classList.toggle('bad', bad);
  }

  running(on) {
    $('frontier-run').disabled = on;
    $('frontier-cancel').hidden = !on;
    $('frontier-progress').hidden = !on;
  }

  /** What the search has done: walks planned per controller, the bar over all of them. */
  progress({ controller, index, controllers, trial, trials_max, probe }) {
    const bar = $('frontier-progress');
    bar.max = controllers;
    bar.value = index + Math.min(trial, trials_max) / trials_max;
    this.status(fill(words('panels').search_progress, {
      controller, number: index + 1, controllers, trial, time: probe.single_support_s.toFixed(3), result: probe.result,
    }));
  }

  async run() {
    const json = this.app.planJson();
    this.running(true);
    this.status(words('panels').searching);
    $('frontier-progress').removeAttribute('value'); // indeterminate until the first walk
    let rows;
    try {
      rows = await this.jobs.run(
        'frontier',
        { plan: json, min_s: Number($('frontier-min').value), max_s: Number($('frontier-max').value) },
        (p) => this.progress(p),
      );
    } catch (e) {
      this.status(e instanceof Cancelled ? words('panels').search_cancelled : e.message, !(e instanceof Cancelled));
      return;
    } finally {
      this.running(false);
    }
    this.searched = new Set([json]);
    const trials = rows.reduce((n, r) => n + r.trials, 0);
    this.status(fill(words('panels').searched, { trials }));
    this.show(rows);
  }

  show(rows) {
    const table = $('frontier');
    const body = table.tBodies[0];
    body.replaceChildren();
    for (const r of rows) {
      const tr = body.insertRow();
      tr.dataset.controller = r.controller;
      tr.insertCell().textContent = controllerWords(r.controller);
      const p = r.fastest;
      const cells = p ? [p.single_support_s.toFixed(3), p.double_support_s.toFixed(3), (p.min_margin_m * 1e3).toFixed(3)] : ['–', '–', '–'];
      for (const text of cells) tr.insertCell().textContent = text;
      const apply = tr.insertCell();
      // Below the numbers: the nearest time that is not stable, in the CLI's words.
      const note = body.insertRow().insertCell();
      note.colSpan = 5;
      note.className = 'note';
      note.textContent = p && r.nearest_not_stable ? fill(words('panels').faster, { note: r.note }) : r.note;
      note.classList.toggle('bad', !p);
      if (p) {
        const b = document.createElement('button');
        b.type = 'button';
        b.textContent = 'Apply';
        b.title = fill(words('panels').use, { controller: r.controller, single: p.single_support_s.toFixed(3) });
        b.addEventListener('click', () => this.apply(r.controller, p));
        apply.append(b);
      }
    }
    table.hidden = false;
    this.showState();
  }

  /** Puts a row's controller and timing into the plan (the core rescales it as the search did). */
  apply(controller, probe) {
    let next;
    try {
      next = JSON.parse(frontier_plan(this.app.planJson(), controller, probe.single_support_s));
    } catch (e) {
      this.status(e.message, true);
      return;
    }
    this.app.change((plan) => Object.assign(plan, next));
    this.searched.add(this.app.planJson());
    this.showState();
    showStatus(fill(words('panels').applied, { controller, single: probe.single_support_s.toFixed(3), double: probe.double_support_s.toFixed(3) }));
  }

  /** Dims the table and disables "Apply" once the plan is not the one searched. */
  showState() {
    if (!this.searched) return;
    const app = this.app;
    const stale = !this.searched.has(app.planJson());
    $('frontier-panel').classList.toggle('stale', stale);
    for (const b of $('frontier').querySelectorAll('button')) b.disabled = stale;
    for (const tr of $('frontier').querySelectorAll('tr[data-controller]')) {
      tr.classList.toggle('current', !stale && tr.dataset.controller === app.plan.controller.kind);
    }
    $('frontier-stale').hidden = !stale;
  }
}
