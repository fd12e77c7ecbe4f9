// The playground's start and wiring. JS owns the DOM, events and animation frames; every number
// comes from the Rust core through ./pkg/zmpwalk.js (crate/web/src/lib.rs). The page loads them as
// one script, app.js, which scripts/build-web.sh bundles from this module and its imports, after
// index.html's inline script (it starts compiling the .wasm before app.js arrives). The modules:
//   adapter.js   the typed-array layouts of the binding, read through named accessors
//   state.js     the plan, its walk, undo / redo, persistence (localStorage and the URL)
//   panels.js    status, summary and verdict, the selection, comparison, fastest stable gait
//   jobs.js      the Web Worker (worker.js) that runs the comparison and the frontier search
//   frame.js     the frame loop
//   controls.js  downloads, import, keyboard, generator, player
//   editor.js, plots.js, figure.js, draw.js   the drawings; settings.js the settings forms (from
//                the core's schema, each group in its step's form)
//   export.js    step 4: the board, the calibration table, the flash fit, the firmware bundle
//   probes.js    latency probes, installed only with the benchmark flag (?bench)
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
import { install as installProbes } from './probes.js';
import { Simulation } from './sim.js';
import { AnswerPanel } from './answer.js';
import { RobotDrawing } from './robot.js';

const BENCH = new URLSearchParams(location.search).has('bench');
/** A timing mark for the benchmark (bench/browser.mjs), with its flag only. */
const mark = (name) => BENCH && performance.mark(`zmpwalk:${name}`);
mark('script');

const $ = (id) => document.getElementById(id);

async function start() {
  // Compiling since index.html's inline script ran; the workers (jobs.js) get this compiled module.
  const module = await self.zmpwalkCompiling;
  await core.default({ module_or_path: module });
  // The fields are added in a task after DOMContentLoaded's (index.html): Chromium's autofill reads
  // the page's fields in that task, after its listeners (traced: often before the first frame),
  // and fields added later in a task of its own, a while after them. The event comes after this module has run; the module is often ready before it.
  await self.zmpwalkParsed;
  mark('ready');
  readLayouts();

  let editor, plots, figure, simFigure, settings, exportPanel, comparison, frontier, loop, answer, drawing;
  let below = false; // steps 3 and 4 are built and shown (after the first frame)
  // The plan opened at start is not an edit: its replay waits for the first edit (or a button),
  // so the first load fetches no physics.
  let opened = false;
  const app = new State({
    shown() {
      settings.show(app.plan, app.error);
      drawing.show(app.plan);
      showSelection(app);
      // After the fields, which drop a typo they no longer show.
      showError(app.typo ?? app.error);
      showWalked(app);
      answer?.show();
      if (!below) return;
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
    // Not on the first view: the first comparison waits for the first walk to be drawn (its
    // worker starting would take a core from the first frame).
    committed(json) {
      loop.firstWalk.then(() => comparison.schedule(json));
      // The replay of the plan the edit made, once no newer edit has come for a moment.
      if (opened) app.sim.schedule(json);
    },
    undoChanged: () => showUndo(app),
    draw: () => loop.request(),
    status: showStatus,
    unopened: showUnopened,
  });
  app.sim = new Simulation(app);
  answer = new AnswerPanel(app);
  editor = new Editor($('editor'), app);
  plots = new Plots($('plots'), app);
  figure = new Figure($('figure'), app);
  // The same figure under Simulate (step 3), where the physics replay is asked for.
  simFigure = new Figure($('sim-figure'), app);
  // Each group of the schema in the form of its step (a group not named here: the third step's).
  settings = new Settings({
    geometry: $('robot-body'),
    masses: $('robot-body'),
    joint_limits: $('robot-body'),
    servo: $('robot-servos'),
    timing: $('steps-settings'),
    export: $('export-settings'),
    default: $('walk-settings'),
  }, app);
  comparison = new Comparison(app, new Jobs(module));
  frontier = new Frontier(app, new Jobs(module));
  // While a footprint is dragged, the plots and the stick figure are painted only while on
  // screen: the frames between two moves of a drag in the top view (the second step) repainted
  // the third step's plots, off screen, and the next move waited behind them (docs/engineering.md,
  // Performance). All are painted once the drag ends
  // (editor.js); one coming into view meanwhile in the next frames. Both count as on screen
  // until the observer (below) first reports.
  const drawings = [plots, figure, simFigure];
  const onScreen = new Set(drawings.map((d) => d.canvas));
  loop = new FrameLoop(
    app,
    () => editor.draw(),
    (afterDrag) => {
      if (afterDrag) app.view.shown();
      for (const d of drawings) if (!editor.dragging || onScreen.has(d.canvas)) d.draw();
      showTime(app);
    },
  );
  buildDownloads(app);
  wirePath();
  wireUnopened();
  wireSelection(app);
  wirePlayer(app);
  wireKeys(app);
  wireGenerator(app, editor);
  wireImport(app);
  // The forms of the first two steps (the first screen): built before the first plan opens, and
  // the page shown once they are (style.css: nothing shown moves when they are built). Shown
  // before the plan opens, in the same task (no frame between): the page's one layout before the
  // first frame (the top view's fit) then includes it, where showing it after the fit made the
  // first frame restyle the whole page. Steps 3 and 4 (below the first screen, not laid out until
  // then: style.css) get theirs after the first frame, and their panels are filled from then on:
  // half the page's fields, which Chromium's autofill also reads in a task of its own, a while
  // after fields are added.
  const firstSteps = (form) => form.closest('#step-robot, #step-steps') !== null;
  settings.build(firstSteps);
  showEditorHint($('editor-hint'));
  drawing = new RobotDrawing($('robot-drawing'));
  mark('forms');
  document.body.dataset.built = 'true';
  // The first frame asked for before the plan opens: the frame then starts as soon as this task
  // ends, ahead of the tasks that fell due meanwhile (Chromium's autofill reading the new fields)
  // and without waiting for the next vsync.
  loop.start();
  app.open(core.default_plan_json());
  mark('opened');
  showUndo(app);
  // A drawing is redrawn when its canvas changes size (not on every change of the page's height).
  const resized = new ResizeObserver(() => loop.request());
  for (const d of [editor, ...drawings]) resized.observe(d.canvas);
  const probes = BENCH ? installProbes(app, loop) : null;
  await loop.firstWalk;
  // Set up once the first frame has laid the page out: the status line, fixed at the bottom and
  // opaque, hides what is behind it. Only a drawing that comes into view during a drag can be
  // behind the plan (outside a drag every one is painted), so only then is a frame asked for.
  const seen = new IntersectionObserver((entries) => {
    for (const e of entries) e.isIntersecting ? onScreen.add(e.target) : onScreen.delete(e.target);
    if (editor.dragging && entries.some((e) => e.isIntersecting)) loop.request();
  }, { rootMargin: `0px 0px -${$('messages').offsetHeight}px 0px` });
  for (const d of drawings) seen.observe(d.canvas);
  settings.build((form) => !firstSteps(form));
  exportPanel = new ExportPanel(app, settings);
  below = true;
  app.view.shown();
  document.body.dataset.below = 'true';
  // The plan opened is saved (localStorage, the URL) once it is on screen, not before.
  app.commit();
  opened = true;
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

start().catch((e) => {
  const err = $('error');
  err.textContent = `The playground could not start: ${e.message}`;
  err.hidden = false;
  throw e;
});
