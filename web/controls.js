// The page's controls outside the drawings and the panels: the steps' bar, the downloads, import
// (file picker, drop, a plan in the link), the keyboard, the footprint generator and the player.
import { arc_footprints, export_file_names, generate_footprints, generated_distance_m, generator_texts, read_number, shown_number, steps_for_distance, turn_footprints } from './pkg/zmpwalk.js';
import { showStatus } from './panels.js';
import { fill, words } from './words.js';

const $ = (id) => document.getElementById(id);

let filesModule;

/** The page's second module (web/pkg-physics, crate/physics-web), instantiated on this thread on
 * the first download: the export files' code (`export_file`, `firmware_bundle`, each from the
 * plan JSON, the CLI's bytes) lives there, not in the planner's module the first load fetches.
 * (The physics replay's worker instantiates the same module for itself.) While it comes, the
 * status line says so for `what` (the file asked for). A failed fetch is tried again on the
 * next download. */
export function files(what = 'Export') {
  if (!filesModule) {
    const note = fill(words('downloads').fetching, { what });
    showStatus(note);
    filesModule = import('./pkg-physics/zmpwalk_physics_web.js')
      .then(async (m) => {
        await m.default();
        if ($('status').textContent === note) showStatus('');
        return m;
      })
      .catch((e) => {
        filesModule = undefined;
        throw e;
      });
  }
  return filesModule;
}

/** Offers `data` (text or bytes) as a file named `name`. */
export function download(name, data, type) {
  const url = URL.createObjectURL(new Blob([data], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** The steps' bar: a link goes to its step without changing the URL (whose #plan= holds the
 * plan), and the keyboard focus goes with it. */
export function wirePath() {
  for (const a of document.querySelectorAll('#path a')) {
    a.addEventListener('click', (e) => {
      e.preventDefault();
      const title = document.getElementById(a.hash.slice(1)).querySelector('.step-title');
      title.tabIndex = -1;
      title.focus({ preventScroll: true });
      // Its title just below the bar (which is sticky, one or two lines high).
      const below = document.getElementById('path').offsetHeight + 6;
      window.scrollTo({ top: window.scrollY + title.getBoundingClientRect().top - below });
    });
  }
}

/** One button per export file of the core (crate/src/export: File::ALL, the list the CLI
 * writes, gait.h among them), so a new export file appears here by itself; and the plan itself. */
export function buildDownloads(app) {
  const box = $('downloads');
  for (const name of export_file_names()) {
    const button = document.createElement('button');
    button.type = 'button';
    button.textContent = fill(words('downloads').download, { name });
    button.dataset.file = name;
    button.addEventListener('click', async () => {
      const type = name.endsWith('.json') ? 'application/json' : name.endsWith('.csv') ? 'text/csv' : 'text/plain';
      // The walk shown when the button is pressed, whatever is edited while the module comes.
      const plan = app.walk.planned.plan_json();
      let text;
      try {
        // The firmware files can be refused (a value outside the format's range, a table over
        // the flash budget): say why instead of downloading.
        text = (await files(name)).export_file(plan, name);
      } catch (e) {
        showStatus(fill(words('downloads').file_failed, { name, message: e.message }), true);
        return;
      }
      download(name, text, type);
    });
    box.append(button);
  }
  const plan = document.createElement('button');
  plan.type = 'button';
  plan.textContent = fill(words('downloads').download, { name: 'plan.json' });
  plan.addEventListener('click', () => download('plan.json', app.walk.planned.plan_json(), 'application/json'));
  box.append(plan);
}

/** The downloads are the walk shown: while the edited plan is refused that is not the plan on
 * screen, so they are off, and the line under them (reserved) says why. */
export function showDownloads(app) {
  for (const b of $('downloads').querySelectorAll('button')) b.disabled = Boolean(app.error);
  const note = $('downloads-note');
  note.textContent = app.error
? words('downloads').off : words('downloads').on;
  note.classList.toggle('bad', Boolean(app.error));
}

export function wireImport(app) {
  const input = $('import');
  input.addEventListener('change', async () => {
    const file = input.files[0];
    if (file) app.importText(await file.text(), file.name);
    input.value = '';
  });
  const hint = $('drop-hint');
  document.addEventListener('dragover', (e) => {
    e.preventDefault();
    hint.hidden = false;
  });
  document.addEventListener('dragleave', (e) => {
    if (e.relatedTarget === null) hint.hidden = true;
  });
  document.addEventListener('drop', async (e) => {
    e.preventDefault();
    hint.hidden = true;
    const file = e.dataTransfer.files[0];
    if (file) app.importText(await file.text(), file.name);
  });
  window.addEventListener('hashchange', () => app.openLinked());
}

export function wireKeys(app) {
  document.addEventListener('keydown', (e) => {
    const tag = e.target.tagName;
    if (tag === 'INPUT' || tag === 'SELECT' || tag === 'TEXTAREA') return;
    const mod = e.ctrlKey || e.metaKey;
    if (mod && e.key.toLowerCase() === 'z') {
      e.preventDefault();
      if (e.shiftKey) app.redo();
      else app.undo();
    } else if (mod && e.key.toLowerCase() === 'y') {
      e.preventDefault();
      app.redo();
    } else if (e.key === 'Delete' || e.key === 'Backspace') {
      if (app.selected !== null) {
        e.preventDefault();
        app.deleteSelected();
      }
    } else if (e.key === 'Escape') {
      app.select(null);
    }
  });
  $('undo').addEventListener('click', () => app.undo());
  $('redo').addEventListener('click', () => app.redo());
}

export function showUndo(app) {
  $('undo').disabled = app.undoStack.length === 0;
  $('redo').disabled = app.redoStack.length === 0;
}

/** The generator's fields that the direction uses: a turn in place its angle (not the steps, the
 * stride or the distance), an arc its radius; the others are disabled. */
function showGenerator() {
  const value = $('gen-direction').value;
  const kind = value.includes('-') ? value.split('-')[0] : null;
  $('gen-angle').disabled = kind !== 'turn';
  $('gen-radius').disabled = kind !== 'arc';
  for (const id of ['gen-steps', 'gen-stride', 'gen-distance']) $(id).disabled = kind === 'turn';
}

/** The generator's steps as the plan walks them (the summary's): a plan opened (a reload, an
 * import) shows its own count, not the page's default. */
export function showGeneratorSteps(app) {
  if (!app.walk) return;
  $('gen-steps').value = String(app.walk.summary.steps);
  $('generator').dataset.by = 'steps';
  showGeneratedDistance();
}

/** How far, how long and how many steps the plan on screen walks (the core's words). */
export function showWalked(app) {
  if (app.walk) $('walked').textContent = app.walk.summary.walked;
}

// As the settings read a number (the core's read_number: "5 cm" is 0.05 in a field in m).
const number = (id, unit) => read_number($(id).value, unit);
/** A straight walk's direction of the generator's: an arc's is forward, bent afterwards. */
const straight = () => ($('gen-direction').value.startsWith('arc') ? 'forward' : $('gen-direction').value);

/** The distance field shows what the steps and stride give (it is the generator's input only once
 * typed in); a value the core cannot read leaves it as it was. */
function showGeneratedDistance() {
  if ($('gen-direction').value.startsWith('turn')) return;
  try {
    const d = generated_distance_m(Number($('gen-steps').value), number('gen-stride', 'm'), number('gen-width', 'm'), straight());
    $('gen-distance').value = shown_number(d, 'm');
  } catch {
    // Said at "Replace footprints", where the generator reads its fields.
  }
}

/** Typed in, the distance sets the steps: the fewest of at most the stride that walk it. */
function showDistanceSteps() {
  try {
    const [steps] = steps_for_distance(number('gen-distance', 'm'), number('gen-stride', 'm'), number('gen-width', 'm'), straight());
    $('gen-steps').value = String(steps);
  } catch {
    // As above.
  }
}

export function wireGenerator(app, editor) {
  const form = $('generator');
  const texts = generator_texts();
  $('gen-stride').title = texts.stride;
  $('gen-distance').title = texts.distance;
  $('gen-direction').addEventListener('change', () => {
    showGenerator();
    form.dataset.by === 'distance' ? showDistanceSteps() : showGeneratedDistance();
  });
  showGenerator();
  for (const id of ['gen-steps', 'gen-stride', 'gen-width']) {
    $(id).addEventListener('input', () => {
      if (id === 'gen-steps') form.dataset.by = 'steps';
      form.dataset.by === 'distance' ? showDistanceSteps() : showGeneratedDistance();
    });
  }
  $('gen-distance').addEventListener('input', () => {
    form.dataset.by = 'distance';
    showDistanceSteps();
  });
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    let footprints;
    try {
      const width = number('gen-width', 'm');
      let [steps, stride] = [Number($('gen-steps').value), number('gen-stride', 'm')];
      // A typed distance: its steps, with the stride that walks it exactly.
      if (form.dataset.by === 'distance') [steps, stride] = steps_for_distance(number('gen-distance', 'm'), stride, width, straight());
      const direction = $('gen-direction').value;
      const [kind, turn] = direction.split('-');
      // The robot of the plan (the generators check its soles and hip yaw limits), without the
      // footprints being replaced: they may be the reason the plan is refused.
      const robot = JSON.stringify({ ...app.plan, footprints: undefined });
      if (kind === 'turn') {
        footprints = turn_footprints(robot, (number('gen-angle', '°') * Math.PI) / 180, turn, width);
      } else if (kind === 'arc') {
        footprints = arc_footprints(robot, steps, stride, number('gen-radius', 'm'), turn, width);
      } else {
        footprints = generate_footprints(steps, stride, width, direction);
      }
    } catch (err) {
      showStatus(fill(words('downloads').generator_failed, { message: err.message }), true);
      return;
    }
    app.change((plan) => (plan.footprints = footprints));
    showStatus(fill(words('downloads').generated, { footprints: footprints.length, steps: footprints.length - 2 }));
    app.select(null);
    if (app.walk && !app.error) editor.fit(app.walk.summary.bounds.ground_m);
  });
  $('fit-view').addEventListener('click', () => {
    if (app.walk) editor.fit(app.walk.summary.bounds.ground_m);
    app.requestDraw();
  });
}

/** The players (step 1's under the figure, step 3's under the physics replay): each plays and
 * scrubs the page's one time. */
export function wirePlayer(app) {
  const plays = document.querySelectorAll('.player .play');
  for (const play of plays) {
    play.addEventListener('click', () => {
      const playing = app.togglePlaying();
      for (const b of plays) b.textContent = playing ? 'Pause' : 'Play';
    });
  }
  for (const scrub of document.querySelectorAll('.player .scrub')) {
    scrub.addEventListener('input', (e) => app.setTime(Number(e.target.value) * app.walk.summary.export_period_s));
  }
  $('speed').addEventListener('change', (e) => app.setSpeed(Number(e.target.value)));
}

/** The time controls of the players, at the current time. */
export function showTime(app) {
  for (const scrub of document.querySelectorAll('.player .scrub')) {
    scrub.max = String(app.walk ? app.walk.rows - 1 : 0);
    scrub.value = String(app.row());
  }
  for (const time of document.querySelectorAll('.player .time')) time.value = `${app.t.toFixed(2)} s`;
}
