// The page's state: the plan being edited (a plain object in the plan JSON format), the walk it
// plans to, the selection and the time, undo / redo, and the plan's persistence. Each edit
// re-plans at once; a valid plan is kept in localStorage and in the URL (#plan=base64url of its
// JSON), so a reload or a shared link opens the same walk; the undo / redo stacks are kept next
// to it (the newest UNDO_KEPT of each), so Undo survives a reload. Nothing the user made is
// replaced silently: a link or stored plan that cannot be opened leaves the stored plan alone,
// and its text is offered to copy (view.unopened); a link that opens puts the stored plan on the
// undo stack. What the state shows is the view's business: it calls the `view` hooks given to
// it (main.js). The state is written only through its methods: what other modules must not set
// (the start-up phase, the time and the player, the drag's frames, the physics replay) is read
// through getters.
import { delete_footprint, plan_walk } from './pkg/zmpwalk.js';
import { Walk } from './adapter.js';
import { Simulation } from './sim.js';
import { fill, words } from './words.js';

export const STORAGE_KEY = 'zmpwalk.plan';
/** The undo / redo stacks: { undo: [plan JSON, …], redo: [plan JSON, …] }. */
export const UNDO_KEY = 'zmpwalk.undo';
/** The text of the last link or stored plan that could not be opened. */
export const UNOPENED_KEY = 'zmpwalk.unopened';
const HASH_PREFIX = '#plan=';
const UNDO_LIMIT = 200;
/** Entries of each stack kept in localStorage (a plan's JSON is a few kB). */
const UNDO_KEPT = 50;

/** The page's start-up, in order (main.js): the page is built with no plan yet; the first plan
 * is opened (planned, saved and shown: the first two steps); its walk is drawn and the page is
 * the user's (every step shown). Entering a phase marks it (performance.mark `zmpwalk:<phase>`:
 * the benchmark and the tests read them). */
const PHASES = ['loading', 'opened', 'ready'];

/** Footprints are placed to the millimetre. */
function snap(v) {
  return Math.round(v * 1000) / 1000;
}

/** And turned to the milliradian, toward 0 (a heading stays within ±π). */
function snapYaw(v) {
  return Math.trunc(v * 1000) / 1000;
}

/** A refused plan's error as the page keeps it: the message and what it names. */
function refusal(e) {
  return { message: e.message, footprint: e.footprint ?? null, field: e.field ?? null };
}

export class State {
  #phase = PHASES[0];
  #typo = null;
  #t = 0;
  #playing = false;
  #speed = 1;
  // A footprint drag event not drawn yet: its frame repaints only the top view (frame.js).
  #dragPending = false;
  // A frame drew the top view alone: the plots, the figures and the panels are owed.
  #restPending = false;
  #sim;

  /**
   * `view`: { shown() (the plan or its walk changed: show the panels), loaded() (a new plan was
   * opened), committed(json) (a valid plan was saved), undoChanged(), draw() (repaint),
   * status(message, bad), unopened(where, text, message), replayed() (the physics replay
   * started, ended or failed), moved() (a footprint drag event is handled: probes.js) }.
   */
  constructor(view) {
    this.view = view;
    this.plan = null; // the plan being edited (may be refused)
    this.walk = null; // the last valid walk (adapter.js Walk)
    this.error = null; // { message, footprint, field } of the refused plan being edited
    this.selected = null;
    this.undoStack = [];
    this.redoStack = [];
    this.#sim = new Simulation(this, () => view.replayed());
  }

  /** The physics replay of the plan on screen (sim.js), and the answers it keeps. */
  get sim() {
    return this.#sim;
  }

  /** Where the start-up is (PHASES). */
  get phase() {
    return this.#phase;
  }

  #enter(phase) {
    this.#phase = phase;
    performance.mark(`zmpwalk:${phase}`);
  }

  /** { message, footprint: null, field } of text typed into a field that is not a value of it
   * (the plan holds the field's value from before), or null: the status line shows it first. */
  get typo() {
    return this.#typo;
  }

  /** The time shown [s]. */
  get t() {
    return this.#t;
  }

  /** Whether the players play. */
  get playing() {
    return this.#playing;
  }

  /** The players' speed, of real time. */
  get speed() {
    return this.#speed;
  }

  /** Whether a footprint drag event waits for its frame. */
  get dragPending() {
    return this.#dragPending;
  }

  /** Whether a frame drew the top view alone, leaving the rest to draw. */
  get restPending() {
    return this.#restPending;
  }

  /** The exported row at the current time. */
  row() {
    if (!this.walk) return 0;
    const k = Math.round(this.t / this.walk.summary.export_period_s);
    return Math.min(this.walk.rows - 1, Math.max(0, k));
  }

  planJson() {
    return JSON.stringify(this.plan);
  }

  /** Applies an edit to the plan and re-plans; `undo` records the state before it. */
  change(mutate, { undo = true, persist = true } = {}) {
    this.view.status(''); // what the last action said is not about the edited plan
    if (undo) this.pushUndo();
    mutate(this.plan);
    this.replan();
    if (persist) this.commit();
  }

  /** Text typed into the field at `path` is not a value of it (`message`, the core's refusal),
   * or is one again (`message` null). `restore` (or null) gives the plan back the field's value
   * from before the typing: what the page calls invalid never enters the plan, and the status
   * line says what the field says. `show`: show the panels (not when an edit follows). */
  mistyped(path, message, restore, show = true) {
    if (message !== null) this.#typo = { message, footprint: null, field: path };
    else this.typoGone(path);
    if (restore) this.change(restore, { undo: false, persist: false });
    else if (show) this.view.shown();
  }

  /** The field at `path` shows the plan's value again: the text typed into it is gone. */
  typoGone(path) {
    if (this.#typo?.field === path) this.#typo = null;
  }

  /** Ends an edit: a valid plan is saved to localStorage and the URL, and replayed under physics
   * once no newer edit comes for a moment (sim.js). */
  commit() {
    if (this.error) return;
    this.sim.schedule(this.#save());
  }

  /** Saves the plan (valid) to localStorage and the URL; returns its JSON. */
  #save() {
    const json = this.planJson();
    save(json, this.view);
    this.saveUndo();
    this.view.committed(json);
    return json;
  }

  select(index) {
    this.selected = index;
    this.view.shown();
    this.requestDraw();
  }

  /** Adds a footprint at (x, y), of the other side than the last and at its heading. */
  addFootprint(x, y) {
    const last = this.plan.footprints.at(-1);
    const side = last?.side === 'left' ? 'right' : 'left';
    const f = { side, x_m: snap(x), y_m: snap(y) };
    if (last?.yaw_rad) f.yaw_rad = last.yaw_rad;
    this.change((plan) => plan.footprints.push(f));
    this.select(this.plan.footprints.length - 1);
  }

  /** Turns a footprint to `yaw` [rad] while its handle is dragged; `first` opens the drag's undo
   * step. */
  rotateFootprint(index, yaw, first) {
    this.#dragPending = true;
    this.change((plan) => (plan.footprints[index].yaw_rad = snapYaw(yaw)), { undo: first, persist: false });
  }

  /** Moves a footprint while it is dragged; `first` opens the drag's undo step. */
  moveFootprint(index, x, y, first) {
    this.view.moved();
    this.#dragPending = true;
    this.change(
      (plan) => {
        plan.footprints[index].x_m = snap(x);
        plan.footprints[index].y_m = snap(y);
      },
      { undo: first, persist: false },
    );
  }

  deleteSelected() {
    const i = this.selected;
    if (i === null || i >= this.plan.footprints.length) return;
    // The core's deletion keeps the sides alternating (a pair of steps goes, the later ones
    // move back), so deleting in the middle leaves a plan that plans.
    this.change((plan) => {
      plan.footprints = delete_footprint(plan.footprints, i);
    });
    this.select(null);
  }

  setTime(t) {
    const duration = this.walk ? this.walk.summary.duration_s : 0;
    this.#t = Math.min(duration, Math.max(0, t));
    this.requestDraw();
  }

  /** While playing, `seconds` of real time went by: the time goes on at the speed, and from the
   * start again after the walk's end. */
  advance(seconds) {
    const t = this.#t + seconds * this.#speed;
    this.#t = t > this.walk.summary.duration_s ? 0 : t;
  }

  /** Plays, or pauses; returns whether it plays. */
  togglePlaying() {
    this.#playing = !this.#playing;
    return this.#playing;
  }

  setSpeed(speed) {
    this.#speed = speed;
  }

  /** A frame drew the top view alone (the rest waits for a frame without drag input); returns
   * whether it drew a drag event. */
  topDrawn() {
    this.#restPending = true;
    const drag = this.#dragPending;
    this.#dragPending = false;
    return drag;
  }

  /** A frame draws the rest; returns whether an earlier frame drew the top view alone (the
   * panels, which a drag leaves behind, are then shown first). */
  restDrawn() {
    const owed = this.#restPending;
    this.#restPending = false;
    return owed;
  }

  requestDraw() {
    this.view.draw();
  }

  /** Plans the edited plan; a refused one keeps the last valid walk and records why. */
  replan() {
    try {
      this.adopt(plan_walk(this.planJson()));
      this.error = null;
    } catch (e) {
      this.error = refusal(e);
    }
    // While a footprint is dragged the panels wait for a frame without new input (frame.js).
    if (!this.#dragPending) this.view.shown();
    this.setTime(this.#t);
  }

  adopt(planned) {
    this.walk?.free();
    this.walk = new Walk(planned);
  }

  /** Opens a planned walk as the plan being edited (at start, on import); the caller commits it. */
  load(planned) {
    this.plan = JSON.parse(planned.plan_json());
    this.adopt(planned);
    this.error = null;
    this.selected = null;
    this.#t = 0;
    this.view.shown();
    this.view.loaded(); // after shown(): the view's layout is then done once
    this.requestDraw();
  }

  /** Opens plan JSON from a file or a link; a refused one leaves the plan alone, says why and
   * returns the error. */
  importText(text, name) {
    let planned;
    try {
      planned = plan_walk(text);
    } catch (e) {
      this.view.status(fill(words('state').import_refused, { name, message: e.message }), true);
      return e;
    }
    this.pushUndo();
    this.load(planned);
    this.commit();
    this.view.status(fill(words('state').imported, { name }));
    return null;
  }

  /** The plan to open at start: the link's, else the stored one, else the default walk. A link
   * that cannot be opened leaves the stored plan to open; a stored plan that cannot be opened is
   * kept aside (UNOPENED_KEY); either way the text is offered to copy and the status says why.
   * A link that opens is an edit: the stored plan goes on the undo stack. The plan opened is
   * saved; it is not an edit, so its replay waits for the first edit (or a button): the first
   * load fetches no physics. */
  open(defaultJson) {
    const messages = [];
    this.readUndo(messages);
    const stored = localStorage.getItem(STORAGE_KEY);
    let planned = null;
    let storedPlanned = null;
    if (stored !== null) {
      try {
        storedPlanned = plan_walk(stored);
      } catch (e) {
        this.unopened(words('state').storage, stored, e);
        messages.push(fill(words('state').stored_unopened, { message: e.message }));
      }
    }
    if (location.hash.startsWith(HASH_PREFIX)) {
      const raw = location.hash.slice(HASH_PREFIX.length);
      let text = raw;
      try {
        text = decodeHash(raw);
        planned = plan_walk(text);
      } catch (e) {
        this.unopened(words('state').link_where, text, e);
        const t = words('state');
        messages.unshift(fill(storedPlanned ? t.link_unopened_stored : t.link_unopened, { message: e.message }));
      }
    }
    if (planned && storedPlanned) {
      if (JSON.stringify(JSON.parse(planned.plan_json())) !== JSON.stringify(JSON.parse(storedPlanned.plan_json()))) {
        this.undoStack.push(JSON.stringify(JSON.parse(stored)));
        this.redoStack = [];
        messages.push(words('state').link_opened);
      }
      storedPlanned.free();
      storedPlanned = null;
    }
    this.load(planned ?? storedPlanned ?? plan_walk(defaultJson));
    this.#save();
    this.view.undoChanged();
    if (messages.length) this.view.status(messages.join(' '), true);
    this.#enter('opened');
  }

  /** The first plan's walk is drawn: the page is the user's, every panel shown. */
  ready() {
    this.#enter('ready');
    this.view.shown();
  }

  /** Keeps the text of a plan that could not be opened and offers it to copy. */
  unopened(where, text, error) {
    try {
      localStorage.setItem(UNOPENED_KEY, text);
    } catch {
      // The dialog still offers it.
    }
    this.view.unopened(where, text, error.message);
  }

  /** A plan put into the URL by hand or by another tab: opened as an import. */
  openLinked() {
    if (!location.hash.startsWith(HASH_PREFIX)) return;
    const raw = location.hash.slice(HASH_PREFIX.length);
    let json;
    try {
      json = decodeHash(raw);
    } catch (e) {
      this.unopened(words('state').link_where, raw, e);
      this.view.status(fill(words('state').link_unread, { message: e.message }), true);
      return;
    }
    if (json === this.planJson()) return;
    const refused = this.importText(json, words('state').link);
    if (refused) this.unopened(words('state').link_where, json, refused);
  }

  // ---- undo / redo ----

  /** The stacks kept in localStorage; a stack that cannot be read is dropped with a message. */
  readUndo(messages) {
    const text = localStorage.getItem(UNDO_KEY);
    if (text === null) return;
    try {
      const kept = JSON.parse(text);
      const plans = (a) => Array.isArray(a) && a.every((p) => typeof p === 'string' && Array.isArray(JSON.parse(p)?.footprints));
      if (!plans(kept?.undo) || !plans(kept?.redo)) throw new Error(words('state').not_lists);
      this.undoStack = kept.undo;
      this.redoStack = kept.redo;
    } catch (e) {
      localStorage.removeItem(UNDO_KEY);
      messages.push(fill(words('state').history_unread, { message: e.message }));
    }
  }

  saveUndo() {
    try {
      localStorage.setItem(UNDO_KEY, JSON.stringify({ undo: this.undoStack.slice(-UNDO_KEPT), redo: this.redoStack.slice(-UNDO_KEPT) }));
    } catch (e) {
      this.view.status(fill(words('state').history_unkept, { message: e.message }));
    }
  }

  pushUndo() {
    this.undoStack.push(this.planJson());
    if (this.undoStack.length > UNDO_LIMIT) this.undoStack.shift();
    this.redoStack = [];
    this.view.undoChanged();
  }

  undo() {
    this.restore(this.undoStack, this.redoStack);
  }

  redo() {
    this.restore(this.redoStack, this.undoStack);
  }

  restore(from, to) {
    if (from.length === 0) return;
    this.view.status('');
    to.push(this.planJson());
    this.plan = JSON.parse(from.pop());
    if (this.selected !== null && this.selected >= this.plan.footprints.length) this.selected = null;
    this.replan();
    this.commit();
    if (this.error) this.saveUndo(); // commit keeps only a valid plan
    this.view.undoChanged();
  }
}

// ---- persistence: localStorage and the URL ----

function encodeHash(json) {
  const bytes = new TextEncoder().encode(json);
  let bin = '';
  for (const b of bytes) bin += String.fromCharCode(b);
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function decodeHash(text) {
  const b64 = text.replace(/-/g, '+').replace(/_/g, '/');
  const bin = atob(b64 + '='.repeat((4 - (b64.length % 4)) % 4));
  return new TextDecoder('utf-8', { fatal: true }).decode(Uint8Array.from(bin, (c) => c.charCodeAt(0)));
}

function save(json, view) {
  try {
    localStorage.setItem(STORAGE_KEY, json);
  } catch (e) {
    view.status(fill(words('state').plan_unkept, { message: e.message }));
  }
  history.replaceState(null, '', HASH_PREFIX + encodeHash(json));
}
