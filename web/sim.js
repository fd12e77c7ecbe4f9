// The physics replay on the page (issue 12): the joint table played on the servos in rapier3d,
// as `zmpwalk simulate` does. The physics is the page's second WebAssembly module
// (web/pkg-physics, crate/physics-web): its worker (sim-worker.js) fetches it on the first
// Simulate, never on the page's first load. The run shows its progress (posted by the module
// itself) and can be cancelled (the worker is terminated; the next run starts a new one). The
// result is kept with the plan it was run on and shown only while that is the plan on screen:
// after an edit it is marked stale and the drawings leave it out. The drawings read it through
// `app.sim.current` (figure.js, plots.js, editor.js); every number in it comes from Rust.
import { answer_texts } from './pkg/zmpwalk.js';
import { column, jointWords } from './adapter.js';
import { download } from './controls.js';
import { fill, words } from './words.js';

const $ = (id) => document.getElementById(id);

/** One replay's result: the module's summary and its samples, read by column name (the columns
 * of sim.csv, `columns`). A fall ends the replay, so it may have fewer samples than the table
 * has rows; sample k is the table's row k. */
export class SimResult {
  #samples;
  #columns;
  #width;
  #cache = new Map();
  #figure;
  #points;
  #figureRow;
  #contactOff;

  constructor(result, plan) {
    this.plan = plan; // the plan JSON it was run on
    this.verdict = result.verdict;
    this.verdict_text = result.verdict_text;
    this.first_failure = result.first_failure;
    this.failures = result.failures;
    this.joints = result.joints;
    this.final_pelvis_m = result.final_pelvis_m;
    this.planned_pelvis_m = result.planned_pelvis_m;
    this.sim_csv = result.sim_csv;
    this.sim_json = result.sim_json;
    this.answer = result.answer; // { verdict, headline, lines, … }: the answer, in Rust's words
    this.robot_xml = result.robot_xml;
    this.robot_urdf = result.robot_urdf;
    this.#samples = result.samples;
    this.#width = result.columns.length;
    this.#columns = new Map(result.columns.map((c, i) => [c, i]));
    this.rows = this.#samples.length / this.#width;
    // The simulated stick figure per sample (crate/src/physics/figure.rs): `figure_points` ×
    // [x, y, z] [m].
    this.#figure = result.figure ?? null;
    this.#points = new Map((result.figure_points ?? []).map((p, i) => [p, result.point * i]));
    this.#figureRow = result.point * this.#points.size;
    this.#contactOff = result.contact_off;
  }

  /** Whether the result has the simulated stick figure. */
  get hasFigure() {
    return this.#figure !== null;
  }

  /** A point of the simulated stick figure (`pelvis`, `r_knee`, `l_toe`, …) at sample `k`:
   * [x, y, z] [m]. */
  point(name, k) {
    const o = k * this.#figureRow + this.#points.get(name);
    const f = this.#figure;
    return [f[o], f[o + 1], f[o + 2]];
  }

  /** A column of sim.csv over the samples (`t_s`, `pelvis_x_m`, `r_knee_torque_nm`, `l_contact`
   * as 0 flat, 1 tilted, 2 off, …). */
  series(name) {
    let s = this.#cache.get(name);
    if (!s) {
      const c = this.#columns.get(name);
      if (c === undefined) throw new Error(`sim.csv has no column ${name}`);
      s = column(this.#samples, this.#width, c, this.rows);
      this.#cache.set(name, s);
    }
    return s;
  }

  /** The sample shown at table row `k` (the last one once the replay has stopped at a fall). */
  sample(k) {
    return Math.min(k, this.rows - 1);
  }

  /** Where the soles really landed: per touchdown (a sole on the floor at the first sample, or
   * after a sample off it) its side and the sole's centre then, `{ side, k, x_m, y_m }`. */
  landings() {
    if (!this.landed) {
      this.landed = [];
      for (const side of ['r', 'l']) {
        const contact = this.series(`${side}_contact`);
        const [xs, ys] = ['x', 'y'].map((a) => this.series(`${side}_sole_${a}_m`));
        const yaws = this.series(`${side}_sole_yaw_rad`);
        for (let k = 0; k < this.rows; k++) {
          if (contact[k] !== this.#contactOff && (k === 0 || contact[k - 1] === this.#contactOff)) {
            this.landed.push({ side, k, x_m: xs[k], y_m: ys[k], yaw_rad: yaws[k] });
          }
        }
      }
    }
    return this.landed;
  }

  /** The failure that ended the replay (a fall), or null. */
  get fall() {
    return this.verdict === 'falls' ? this.first_failure : null;
  }
}


/** The answers kept in localStorage, newest first: [{ plan, answer }] (the plan JSON it is of
 * and the physics module's answer). A reload shows the answer of the plan it opens. */
export const ANSWERS_KEY = 'zmpwalk.answers';
/** Answers kept in localStorage (each with its plan's JSON, a few kB). */
const ANSWERS_KEPT = 12;
/** Replays kept in memory, for undo and redo (each with its samples). */
const RESULTS_KEPT = 8;
/** How long after an edit the replay of the plan it made starts [ms]: a newer edit meanwhile
 * takes its place. */
export const REPLAY_DELAY_MS = 1000;

/** The kept answers; an entry that cannot be read is dropped. */
function storedAnswers() {
  try {
    const kept = JSON.parse(localStorage.getItem(ANSWERS_KEY) ?? '[]');
    return Array.isArray(kept) ? kept.filter((e) => typeof e?.plan === 'string' && Array.isArray(e?.answer?.lines)) : [];
  } catch {
    return [];
  }
}

export class Simulation {
  /** `changed()` is called when a replay starts, ends or fails (answer.js shows the answer). */
  constructor(app, changed) {
    this.app = app;
    this.changed = changed;
    this.worker = null;
    this.runningFor = null; // the plan JSON of the replay running
    this.timer = null;
    this.scheduledFor = null; // the plan JSON whose replay waits for its edit to settle
    this.results = new Map(); // plan JSON → SimResult, the newest last
    this.failed = null; // { plan, message } of the last replay that could not run
    this.stored = storedAnswers(); // as in localStorage
    $('sim-run').addEventListener('click', () => {
      this.run();
      this.reveal();
    });
    $('sim-cancel').addEventListener('click', () => this.cancel());
    for (const b of $('sim-downloads').querySelectorAll('button')) {
      b.addEventListener('click', () => this.download(b.dataset.file));
    }
  }

  /** The result for the plan on screen, or null (none yet, another plan's, or a refused edit). */
  get current() {
    return this.app.error ? null : this.results.get(this.app.planJson()) ?? null;
  }

  /** The answer for the plan on screen (the physics module's: `{ verdict, headline, lines, … }`),
   * from its replay or kept from an earlier visit; null when there is none. */
  get answer() {
    if (this.app.error) return null;
    const r = this.current;
    if (r) return r.answer;
    const json = this.app.planJson();
    return this.stored.find((e) => e.plan === json)?.answer ?? null;
  }

  /** Whether the replay of the plan on screen is waiting for its edit to settle or running. */
  get pending() {
    const json = this.app.planJson();
    return !this.app.error && (this.runningFor === json || this.scheduledFor === json);
  }

  /** The message of the last replay of the plan on screen that could not run, or null. */
  get failure() {
    return !this.app.error && this.failed?.plan === this.app.planJson() ? this.failed.message : null;
  }

  /** After an edit ends on the plan `json`: a replay of another plan that is running is not
   * wanted any more; this plan's starts once no newer edit has come for a moment, unless it has
   * an answer already. */
  schedule(json) {
    clearTimeout(this.timer);
    this.scheduledFor = null;
    if (this.runningFor !== null && this.runningFor !== json) this.stop();
    if (this.runningFor === json || this.answer) {
      this.changed();
      return;
    }
    this.scheduledFor = json;
    this.timer = setTimeout(() => {
      this.scheduledFor = null;
      // Not a plan being dragged or typed since, nor a refused one.
      if (!this.app.error && this.app.planJson() === json && !this.answer) this.run();
      else this.changed();
    }, REPLAY_DELAY_MS);
    this.changed();
  }

  status(message, bad = false) {
    const el = $('sim-status');
    el.textContent = message;
    el.classList.toggle('bad', bad);
  }

  running(on) {
    $('sim-run').disabled = on;
    $('sim-cancel').hidden = !on;
    $('sim-progress').hidden = !on;
  }

  /** Replays the plan on screen in a new worker (a running one is ended). */
  run() {
    const plan = this.app.planJson();
    clearTimeout(this.timer);
    this.scheduledFor = null;
    this.worker?.terminate();
    this.worker = new Worker(new URL('./sim-worker.js', import.meta.url), { type: 'module' });
    this.runningFor = plan;
    const bar = $('sim-progress');
    bar.removeAttribute('value'); // indeterminate while the module loads
    this.running(true);
    this.status(answer_texts().loading);
    const t0 = performance.now();
    const worker = this.worker;
    worker.addEventListener('message', ({ data }) => {
      if (data.type === 'progress') {
        bar.value = data.fraction;
        this.status(fill(words('sim').progress, { percent: Math.round(100 * data.fraction) }));
        return;
      }
      this.ended(worker);
      if (data.type === 'error') {
        this.failed = { plan, message: data.message };
        this.status(data.message, true);
        this.changed();
        return;
      }
      this.keep(new SimResult(data.result, plan));
      const seconds = ((performance.now() - t0) / 1000).toFixed(1);
      this.status(fill(words('sim').done, { steps: data.result.steps, seconds }));
      this.show();
      this.app.requestDraw();
      this.changed();
    });
    worker.addEventListener('error', (e) => {
      this.ended(worker);
      this.failed = { plan, message: fill(words('sim').worker_failed, { message: e.message }) };
      this.status(this.failed.message, true);
      this.changed();
    });
    worker.postMessage({ job: 'simulate', plan });
    this.changed();
  }

  /** Simulate pressed: the replay's figure and player under the button are scrolled into view
   * when the status line hides them, by the least that shows them, the button kept in view. */
  reveal() {
    const hidden = $('sim-player').getBoundingClientRect().bottom + 6 - $('messages').getBoundingClientRect().top;
    const above = $('sim-run').getBoundingClientRect().top - $('path').getBoundingClientRect().bottom;
    if (hidden > 0) window.scrollBy(0, Math.min(hidden, above));
  }

  /** The replay in `worker` has ended. */
  ended(worker) {
    worker.terminate();
    if (this.worker !== worker) return;
    this.worker = null;
    this.runningFor = null;
    this.running(false);
  }

  /** Keeps a replay's result in memory and its answer in localStorage. */
  keep(result) {
    this.results.delete(result.plan);
    this.results.set(result.plan, result);
    while (this.results.size > RESULTS_KEPT) this.results.delete(this.results.keys().next().value);
    if (this.failed?.plan === result.plan) this.failed = null;
    this.stored = [{ plan: result.plan, answer: result.answer }, ...this.stored.filter((e) => e.plan !== result.plan)]
      .slice(0, ANSWERS_KEPT);
    try {
      localStorage.setItem(ANSWERS_KEY, JSON.stringify(this.stored));
    } catch {
      // Full: the answer is still shown, only a reload will not have it.
    }
  }

  /** Ends the replay running, if any. */
  stop() {
    this.worker?.terminate();
    this.worker = null;
    this.runningFor = null;
    this.running(false);
  }

  cancel() {
    clearTimeout(this.timer);
    this.scheduledFor = null;
    this.stop();
    this.status(words('sim').cancelled);
    this.changed();
  }

  download(name) {
    const r = this.current;
    if (!r) return;
    // The physics module's files: the replay's, and the robot models it was built from.
    const text = { 'sim.csv': r.sim_csv, 'sim.json': r.sim_json, 'robot.xml': r.robot_xml, 'robot.urdf': r.robot_urdf }[name];
    const type = name.endsWith('.csv') ? 'text/csv' : name.endsWith('.json') ? 'application/json' : 'application/xml';
    download(name, text, type);
  }

  /** The verdict card (the ZMP verdict beside the physics one), the joints' loads and the
   * downloads, for the plan on screen: a result of another plan is marked stale. */
  show() {
    const walk = this.app.walk;
    if (!walk) return;
    const zmp = $('sim-zmp-verdict');
    const stable = walk.verification.verdict === 'stable';
    const t = words('sim');
    zmp.textContent = this.app.error ? t.refused : walk.summary.verdict_headline;
    zmp.className = this.app.error || !stable ? 'bad' : 'good';
    const r = this.current;
    const stale = this.results.size > 0 && !r;
    $('sim-panel').classList.toggle('stale', stale);
    const phys = $('sim-verdict');
    phys.textContent = r ? r.verdict_text : stale ? t.stale : t.not_yet;
    phys.className = r ? (r.verdict === 'walks' ? 'good' : 'bad') : '';
    phys.dataset.verdict = r ? r.verdict : '';
    const body = $('sim-joints').tBodies[0];
    body.replaceChildren();
    for (const j of r ? r.joints : []) {
      const tr = body.insertRow();
      tr.dataset.joint = j.name;
      const atLimit = j.time_at_limit_s > 0;
      const cells = [
        jointWords(j.name),
        `${j.peak_torque_nm.toFixed(3)} / ${j.limit_nm === null ? '–' : j.limit_nm.toFixed(3)}`,
        j.limit_nm === null ? '–' : `${j.time_at_limit_s.toFixed(3)}`,
      ];
      cells.forEach((text, i) => {
        const td = tr.insertCell();
        td.textContent = text;
        td.classList.toggle('bad', i === 2 && atLimit);
      });
    }
    for (const b of $('sim-downloads').querySelectorAll('button')) b.disabled = !r;
  }
}
