// What each of the robot's lengths is, beside its fields: a drawing (SVG) of a leg from the side
// and the hips from the front, each length marked with a number, and the list of the numbers with
// each field's label (the core's schema) and the plan's value, following every edit. A sketch,
// not to scale: the stick figure above it is the robot to scale. And the robot's total mass (the
// core's sum, total_mass), among the masses' fields, to check against a scale.
import { robot_texts, shown_number, total_mass } from './pkg/zmpwalk.js';
import { get, schema, write } from './settings.js';

const SVG = 'http://www.w3.org/2000/svg';
const MASSES = 'robot.mass_kg';

/** The lengths marked, in their number's order: where each is drawn (the drawing's viewBox is
 * 400 × 230, ground at y 200; the side view left of x 200, the front view right of it), as a
 * dimension line from `a` to `b` beside what it measures, its number at the line's middle, and
 * the thin lines that tie its ends to what it measures (`ties`). */
const LENGTHS = [
  { path: 'robot.shank_m', a: [90, 171], b: [128, 110], ties: [] },
  { path: 'robot.thigh_m', a: [128, 98], b: [90, 34], ties: [] },
  { path: 'robot.hip_width_m', a: [250, 20], b: [350, 20], ties: [[250, 33, 250, 16], [350, 33, 350, 16]] },
  { path: 'robot.ankle_height_m', a: [24, 200], b: [24, 165], ties: [[73, 165, 20, 165]] },
  { path: 'robot.foot_length_m', a: [40, 216], b: [150, 216], ties: [[40, 202, 40, 220], [150, 202, 150, 220]] },
  { path: 'robot.foot_width_m', a: [330, 216], b: [370, 216], ties: [[330, 202, 330, 220], [370, 202, 370, 220]] },
  { path: 'robot.com_height_m', a: [186, 200], b: [186, 40], ties: [[88, 40, 190, 40]] },
];

function svg(name, attrs, parent) {
  const el = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
  parent?.append(el);
  return el;
}

/** The robot itself, in lines: the side view's sole, leg and pelvis, the front view's. */
function body(root) {
  const g = svg('g', { class: 'robot' }, root);
  svg('line', { x1: 0, y1: 200, x2: 400, y2: 200, class: 'ground' }, g);
  // Side: sole, ankle, knee (bent forward), hip at the pelvis.
  svg('rect', { x: 40, y: 192, width: 110, height: 8, class: 'sole' }, g);
  svg('polyline', { points: '80,192 80,165 118,104 80,40', class: 'leg' }, g);
  svg('circle', { cx: 80, cy: 40, r: 7, class: 'pelvis' }, g);
  for (const [x, y] of [[80, 165], [118, 104]]) svg('circle', { cx: x, cy: y, r: 3, class: 'joint' }, g);
  // Front: the pelvis between the hips, two legs, two soles.
  svg('line', { x1: 250, y1: 40, x2: 350, y2: 40, class: 'leg' }, g);
  svg('circle', { cx: 300, cy: 40, r: 7, class: 'pelvis' }, g);
  for (const x of [250, 350]) {
    svg('polyline', { points: `${x},40 ${x},165 ${x},192`, class: 'leg' }, g);
    svg('rect', { x: x - 20, y: 192, width: 40, height: 8, class: 'sole' }, g);
    for (const y of [40, 104, 165]) svg('circle', { cx: x, cy: y, r: 3, class: 'joint' }, g);
  }
}

export class RobotDrawing {
  /** Builds the drawing into `panel` and the total mass into the masses' fieldset (the settings'
   * forms are built). */
  constructor(panel) {
    const texts = robot_texts();
    const fields = new Map(schema().flatMap((g) => g.fields).map((f) => [f.path, f]));
    const title = document.createElement('h2');
    title.id = 'robot-drawing-title';
    title.textContent = texts.title;
    panel.setAttribute('aria-labelledby', title.id);
    const views = document.createElement('div');
    views.className = 'views';
    for (const text of [texts.side, texts.front]) views.append(Object.assign(document.createElement('span'), { textContent: text }));
    const root = svg('svg', { viewBox: '0 0 400 230', role: 'img', 'aria-label': texts.drawing });
    body(root);
    const key = document.createElement('ol');
    key.id = 'robot-drawing-key';
    this.lengths = LENGTHS.map((length, i) => {
      const field = fields.get(length.path);
      const mark = String(i + 1);
      const g = svg('g', { 'data-path': length.path, class: 'dimension' }, root);
      const hint = svg('title', {}, g);
      for (const [x1, y1, x2, y2] of length.ties) svg('line', { x1, y1, x2, y2, class: 'tie' }, g);
      const [[x1, y1], [x2, y2]] = [length.a, length.b];
      svg('line', { x1, y1, x2, y2 }, g);
      const [x, y] = [(x1 + x2) / 2, (y1 + y2) / 2];
      svg('circle', { cx: x, cy: y, r: 8 }, g);
      svg('text', { x, y }, g).textContent = mark;
      const li = document.createElement('li');
      li.dataset.path = length.path;
      const span = (cls, text) => Object.assign(document.createElement('span'), { className: cls, textContent: text });
      const value = span('value', '');
      li.append(span('mark', mark), span('label', field.label), value);
      key.append(li);
      return { field, hint, value };
    });
    panel.append(title, views, root, key);
    // The total, a line of the masses' fieldset like its fields, before the group's note.
    const masses = document.querySelector(`fieldset[data-group="masses"]`);
    const box = document.createElement('div');
    box.className = 'field total-mass';
    const label = document.createElement('label');
    label.htmlFor = 'total-mass';
    label.textContent = `${texts.total_mass} [kg]`;
    this.total = document.createElement('output');
    this.total.id = 'total-mass';
    label.title = this.total.title = texts.total_mass_doc;
    box.append(label, this.total);
    masses.insertBefore(box, masses.querySelector('.note'));
    this.shownMasses = null;
  }

  /** Shows the plan's lengths and total mass (a field left out of the plan: its default). */
  show(plan) {
    for (const { field, hint, value } of this.lengths) {
      const text = `${shown_number(get(plan, field.path) ?? field.default, field.unit)} ${field.unit}`;
      write(value, 'textContent', text);
      write(hint, 'textContent', `${field.label}: ${text}`);
    }
    const masses = get(plan, MASSES) ?? {};
    const key = JSON.stringify(masses);
    if (key === this.shownMasses) return;
    this.shownMasses = key;
    write(this.total, 'textContent', total_mass(masses).shown);
  }
}
