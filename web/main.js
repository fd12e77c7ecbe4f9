// The playground's start-up and wiring: the order is written once, in start() below. JS owns the
// DOM, events and animation frames; every number comes from the Rust core through
// ./pkg/zmpwalk.js (crate/web/src/lib.rs). The page loads them as one script, app.js, which
// scripts/bundle.mjs bundles from this module and its imports, after index.html's inline script
// (it starts compiling the .wasm before app.js arrives). The modules:
//   adapter.js   the typed-array layouts of the binding, read through named accessors
//   state.js     the page's state, its one owner: the start-up phase, the plan, its walk, the
//                time, the drag's frames, the physics replay, undo / redo, persistence
//                (localStorage and the URL)
//   panels.js    status, summary and verdict, the selection, comparison, fastest stable gait
//   jobs.js      the Web Worker (worker.js) that runs the comparison and the frontier search
//   frame.js     the frame loop
//   controls.js  downloads, import, keyboard, generator, player
//   editor.js, plots.js, figure.js, draw.js   the drawings; settings.js the settings forms (from
//                the core's schema, each group in its step's form)
//   export.js    step 4: the board, the calibration table, the flash fit, the firmware bundle
//   probes.js    latency probes, made only with the benchmark flag (?bench)
//   sim.js       the physics replay: Simulate, its worker (sim-worker.js, the second module,
//                web/pkg-physics, fetched on the first run), the verdict and the result drawn;
//                a moment after each edit it replays the new plan, and keeps its answer
//   answer.js    the one answer at the top (the replay's, in Rust's words) and Make it walk
//   robot.js     step 1: the drawing of what each length is, and the total mass
import * as core from './pkg/zmpwalk.js';
import { readLayouts } from './adapter.js';
import { State } from './state.js';
import { Comparison, Frontier, showError, showSelection, showStatus, showSummary, showUnopened, wireSelection, wireUnopened } from './panels.js';
import { Jobs } from './jobs.js';
import { FrameLoop } from './frame.js';
import { buildDownloads, files, showDownloads, showGeneratorSteps, showTime, showUndo, showWalked, wireGenerator, wireImport, wireKeys, wirePath, wirePlayer } from './controls.js';
import { Editor, showEditorHint } from './editor.js';
import { Figure } from './figure.js';
import { Plots } from './plots.js';
import { Settings } from './settings.js';
import { ExportPanel } from './export.js';
import { createProbes } from './probes.js';
import { AnswerPanel } from './answer.js';
import { RobotDrawing } from './robot.js';
import { fitted } from './draw.js';
import { fill, words } from './words.js';

performance.mark('zmpwalk:script');

const $ = (id) => document.getElementById(id);

// The page is built in a task after DOMContentLoaded's: Chromium's autofill reads every field
// the page has in that task (a forced layout each; traced: before the first frame), and fields
// added later in a task of its own, after it. This module runs before the event, so the listener
// is in time.
const parsed = new Promise((resolve) => document.addEventListener('DOMContentLoaded', () => setTimeout(resolve), { once: true }));

/** The start-up, in this order: the module, after DOMContentLoaded's task; the page built
 * (every panel and form, hidden until then: style.css); the frame loop started and the first
 * plan opened (state.js: planned, saved, shown); once the first frame has drawn its walk, the
 * page is ready: steps 3 and 4 filled and shown (`body[data-ready]`, style.css), and
 * window.playground for the tests and the benchmark. */
async function start() {
  // Compiling since index.html's inline script ran; the workers (jobs.js) get this compiled module.
  const module = await self.zmpwalkCompiling;
  await core.default({ module_or_path: module });
  await parsed;
  performance.mark('zmpwalk:module');
  readLayouts();

  const probes = new URLSearchParams(location.search).has('bench') ? createProbes() : null;
  const app = new State({
    shown() {
      settings.show(app.plan, app.error);
      drawing.show(app.plan);
      showSelection(app);
      // After the fields, which drop a typo they no longer show.
      showError(app.typo ?? app.error);
      showWalked(app);
      answer.show();
      // Steps 3 and 4, below the first screen, from the first drawn walk on (style.css).
      if (app.phase !== 'ready') return;
      comparison.showState();
      frontier.showState();
      exportPanel.show();
      showSummary(app);
      showDownloads(app);
      app.sim.show();
    },
    loaded: () => {
      editor.fit(app.walk.summary.bounds.ground_m);
      showGeneratorSteps(app);
    },
    // The first comparison waits for the first walk to be drawn (its worker starting would take
    // a core from the first frame).
    committed: (json) => loop.firstWalk.then(() => comparison.schedule(json)),
    undoChanged: () => showUndo(app),
    draw: () => loop.request(),
    status: showStatus,
    unopened: showUnopened,
    replayed: () => answer.show(),
    moved: () => probes?.moved(),
  });
  const answer = new AnswerPanel(app);
  const editor = new Editor($('editor'), app);
  const plots = new Plots($('plots'), app);
  const figure = new Figure($('figure'), app);
  // The same figure under Simulate (step 3), where the physics replay is asked for.
  const simFigure = new Figure($('sim-figure'), app);
  // Each group of the schema in the form of its step (a group not named here: the third step's).
  const settings = new Settings({
    geometry: $('robot-body'),
    masses: $('robot-body'),
    joint_limits: $('robot-body'),
    servo: $('robot-servos'),
    timing: $('steps-settings'),
    export: $('export-settings'),
    stabilizer: $('stabilizer-settings'),
    default: $('walk-settings'),
  }, app);
  const exportPanel = new ExportPanel(app, settings);
  const comparison = new Comparison(app, new Jobs(module));
  const frontier = new Frontier(app, new Jobs(module));
  const drawing = new RobotDrawing($('robot-drawing'));
  showEditorHint($('editor-hint'));
  // While a footprint is dragged, the plots and the stick figures are painted only while on
  // screen: the frames between two moves of a drag in the top view (the second step) repainted
  // the third step's plots, off screen, and the next move waited behind them (docs/engineering.md,
  // Performance). All are painted once the drag ends (editor.js); one coming into view meanwhile
  // in the next frames. Each counts as on screen until the observer (below) first reports.
  const drawings = [plots, figure, simFigure];
  const onScreen = new Set(drawings.map((d) => d.canvas));
  const loop = new FrameLoop(
    app,
    () => editor.draw(),
    (afterDrag) => {
      if (afterDrag) app.view.shown();
      for (const d of drawings) if (!editor.dragging || onScreen.has(d.canvas)) d.draw();
      showTime(app);
    },
    probes,
  );
  buildDownloads(app);
  wirePath();
  wireUnopened();
  wireSelection(app);
  wirePlayer(app);
  wireKeys(app);
  wireGenerator(app, editor);
  wireImport(app);
  document.body.dataset.built = 'true';
  performance.mark('zmpwalk:built');

  // The first frame asked for before the plan opens: it then starts as soon as this task ends,
  // ahead of the tasks that fell due meanwhile, without waiting for the next vsync (traced).
  loop.start();
  app.open(core.default_plan_json());
  // A drawing is redrawn when its canvas changes size from the size it was drawn at (the plots and
  // the figures are drawn anyway while the rest is pending: the first plan's are).
  const resized = new ResizeObserver((entries) => {
    const stale = (c) => !fitted(c) && (c === editor.canvas || !app.restPending);
    if (entries.some((e) => stale(e.target))) loop.request();
  });
  for (const d of [editor, ...drawings]) resized.observe(d.canvas);
  // The status line, fixed at the bottom and opaque, hides what is behind it. Only a drawing that
  // comes into view during a drag can be behind the plan (outside a drag every one is painted),
  // so only then is a frame asked for.
  const seen = new IntersectionObserver((entries) => {
    for (const e of entries) e.isIntersecting ? onScreen.add(e.target) : onScreen.delete(e.target);
    if (editor.dragging && entries.some((e) => e.isIntersecting)) loop.request();
  }, { rootMargin: `0px 0px -${$('messages').offsetHeight}px 0px` });
  for (const d of drawings) seen.observe(d.canvas);
  await loop.firstWalk;
  app.ready();
  // A handle for the console, the end-to-end tests and the benchmark.
  window.playground = {
    app,
    editor,
    probes,
    /** The page's binding (./pkg/zmpwalk.js), initialised: the page is one bundled script. */
    core,
    /** The second module, for the export files (controls.js). */
    files,
    /** Client (page) coordinates of a ground point, for driving the editor with a mouse. */
    clientPoint(x, y) {
      const [px, py] = editor.toScreen(x, y);
      const r = editor.canvas.getBoundingClientRect();
      return [r.left + editor.canvas.clientLeft + px, r.top + editor.canvas.clientTop + py];
    },
    planJson: () => app.planJson(),
  };
  document.body.dataset.ready = 'true';
}

/** Why the page could not start, in the module's words when it got as far as loading it. */
const started = (message) => {
  try {
    return fill(words('start').failed, { message });
  } catch {
    return message;
  }
};

start().catch((e) => {
  const err = $('error');
  err.textContent = started(e.message);
  err.hidden = false;
  throw e;
});
