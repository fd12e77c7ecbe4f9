// The one answer at the top of the page (issue 26): will the user's robot walk? The physics
// replay of the plan on its own servos (sim.js runs it in its worker a moment after each edit,
// and keeps the answer with the plan, so a reload shows it), in the physics module's words
// (crate/src/physics/answer.rs: the verdict, what it means, what usually causes it, the why —
// ZMP margin, servo loads, first failure — and the advice). Where it does not walk, or the
// planner's checks fail, "Make it walk" searches the nearest plan that does (`zmpwalk fix`) in a
// worker of its own, with its progress and a Cancel; a plan found goes in only on "Apply", as an
// edit (undoable). Every sentence shown comes from Rust: the physics module's, or the planner
// module's `answer_texts()` (crate/web/src/lib.rs) while there is no answer to show. Every line has
// a reserved place: an answer, a search and its result move nothing on the page.
import { answer_texts } from './pkg/zmpwalk.js';

const $ = (id) => document.getElementById(id);

let words = null;
/** The planner module's words for the panel (read once). */
const texts = () => (words ??= answer_texts());

export class AnswerPanel {
  constructor(app) {
    this.app = app;
    this.worker = null;
    // The last search: { plan (the plan JSON searched), status, line, tried, candidates,
    // result (the module's, once it ends), applied (the plan JSON its Apply made) }.
    this.search = null;
    $('answer-run').addEventListener('click', () => app.sim.run());
    $('fix-run').addEventListener('click', () => this.fix());
    $('fix-cancel').addEventListener('click', () => this.cancel());
    $('fix-apply').addEventListener('click', () => this.apply());
  }

  /** The answer for the plan on screen, or why there is none yet; and the search's state. */
  show() {
    const { app } = this;
    const sim = app.sim;
    const t = texts();
    const answer = sim.answer;
    let text;
    if (app.error) text = t.refused;
    else if (answer) text = answer.headline;
    else if (sim.pending) text = t.replaying;
    else if (sim.failure) text = `${t.failed} ${sim.failure}`;
    else text = t.not_yet;
    const headline = $('answer-headline');
    const verdict = answer?.verdict ?? '';
    // Shown again on every change of the plan (and while a footprint is dragged): the DOM is
    // touched only when what it shows changes.
    const key = [text, verdict, ...(answer?.lines ?? [])].join('\n');
    if (key !== this.shownKey) {
      this.shownKey = key;
      headline.textContent = text;
      headline.dataset.verdict = verdict;
      // The lines after the headline: what it means, what usually causes it, the why, the advice.
      $('answer-lines').replaceChildren(...(answer ? answer.lines.slice(1) : []).map((line) => {
        const li = document.createElement('li');
        li.textContent = line;
        return li;
      }));
    }
    headline.classList.toggle('bad', Boolean(app.error || sim.failure));
    $('answer-run').hidden = Boolean(answer || sim.pending || app.error);
    this.showFix();
  }

  /** Whether "Make it walk" is offered: the answer is not "walks", or the planner's checks fail. */
  get offered() {
    const { app } = this;
    if (app.error || !app.walk) return false;
    const answer = app.sim.answer;
    return (answer !== null && answer.verdict !== 'walks') || app.walk.verification.verdict !== 'stable';
  }

  /** Whether the last search was of another plan than the one on screen (and is not what its
   * Apply made). */
  get stale() {
    const s = this.search;
    const json = this.app.planJson();
    return Boolean(s) && s.plan !== json && s.applied !== json;
  }

  showFix() {
    const s = this.search;
    const searching = this.worker !== null;
    $('fix-run').hidden = !(this.offered || searching);
    $('fix-run').disabled = searching;
    $('fix-cancel').hidden = !searching;
    const bar = $('fix-progress');
    bar.hidden = !searching;
    if (s?.candidates) {
      bar.max = s.candidates;
      bar.value = s.tried;
    } else {
      bar.removeAttribute('value');
    }
    const stale = this.stale;
    const applied = Boolean(s) && s.applied === this.app.planJson();
    $('fix-panel').classList.toggle('stale', stale);
    let status = s?.status ?? '';
    if (!searching && stale) status = texts().fix_stale;
    else if (!searching && applied) status = texts().fix_applied;
    $('fix-status').textContent = status;
    $('fix-line').textContent = s?.line ?? '';
    // Apply while the plan searched is on screen (again, after an Undo of the Apply).
    $('fix-apply').hidden = !s?.result?.plan_json || stale || applied;
    // Every candidate tried, under the search's conclusion (opened by the user).
    const tried = $('fix-tried');
    tried.hidden = !s?.result;
    $('fix-tried-summary').textContent = texts().fix_tried;
    $('fix-tried-list').replaceChildren(...(s?.result?.tried ?? []).map((c) => {
      const li = document.createElement('li');
      li.textContent = c.text;
      return li;
    }));
  }

  /** Searches the nearest plan that walks, from the plan on screen, in a new worker. */
  fix() {
    const plan = this.app.planJson();
    this.worker?.terminate();
    const worker = new Worker(new URL('./sim-worker.js', import.meta.url), { type: 'module' });
    this.worker = worker;
    this.search = { plan, status: texts().loading, line: '', tried: 0, candidates: 0, result: null };
    const s = this.search;
    worker.addEventListener('message', ({ data }) => {
      if (data.type === 'start') {
        s.status = data.text;
        s.candidates = data.candidates;
      } else if (data.type === 'candidate') {
        s.status = data.status;
        s.line = data.text;
        s.tried = data.tried;
        s.candidates = data.candidates;
      } else {
        this.ended(worker);
        if (data.type === 'error') {
          s.status = data.message;
        } else {
          s.result = data.result;
          s.status = data.result.text;
          const found = data.result.found;
          s.line = found === null ? data.result.tried.at(-1)?.text ?? '' : data.result.tried[found].text;
        }
      }
      this.showFix();
    });
    worker.addEventListener('error', (e) => {
      this.ended(worker);
      s.status = `${texts().failed} ${e.message}`;
      this.showFix();
    });
    worker.postMessage({ job: 'fix', plan });
    this.showFix();
  }

  ended(worker) {
    worker.terminate();
    if (this.worker === worker) this.worker = null;
  }

  cancel() {
    this.worker?.terminate();
    this.worker = null;
    if (this.search) this.search.status = texts().fix_cancelled;
    this.showFix();
  }

  /** Puts the plan found in, as an edit: Undo brings back the plan searched. */
  apply() {
    const s = this.search;
    if (!s?.result?.plan_json || this.stale) return;
    const found = JSON.parse(s.result.plan_json);
    this.app.change((plan) => {
      for (const key of Object.keys(plan)) delete plan[key];
      Object.assign(plan, found);
    });
    s.applied = this.app.planJson();
    this.app.view.status(texts().fix_applied);
    this.show();
  }
}
