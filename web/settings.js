// The settings forms, built from the core's schema of the plan (plan_schema(): crate/src/plan/
// schema.rs), so a setting added there appears here by itself: one fieldset per group, in the
// form of the group's step (the robot's groups first, the timing with the footprints, …), one
// labelled input per field (a text input for a number, a select for an enum, a checkbox for a
// boolean). Other panels add inputs of their own plan fields through `wire` (export.js: the
// calibration table).
// Every change re-plans at once (app.change), and a whole typing session is one undo step. The
// field a refused plan names (its error's `field`, a dotted path) is marked, and its message
// shown in the line reserved under it (which otherwise shows degrees beside radians). A number
// is typed with a decimal point or a decimal comma, and a unit of its field's quantity if the
// user likes ("10cm", "5°": readNumber, the core's); other text never enters the
// plan. An optional field
// (a change to a preset: the servo's numbers) left empty is absent from the plan, and shows the
// value it then takes as its placeholder. The servo group adds a table of per-joint overrides
// (robot.servo.joints.NAME.FIELD) of the fields in JOINT_FIELDS, folded while the plan has none.
import { plan_schema, read_number, servo_preset } from './pkg/zmpwalk.js';
import { allJointNames, jointWords } from './adapter.js';
import { degrees } from './draw.js';
import { fill, words } from './words.js';

/** The servo fields the per-joint table has a column for (the ones that decide the checks). */
const JOINT_FIELDS = ['stall_torque_nm', 'no_load_speed_rad_s'];
const SERVO = 'robot.servo';

let groups = null;
/** The core's schema of the plan (plan_schema(), read once): the groups, each with its fields. */
export const schema = () => (groups ??= plan_schema());

/** A number as typed into a field of `unit` (the core's read_number: a decimal point or comma,
 * an exponent, a unit of the field's quantity: "10cm" in a field in m is 0.1); `NaN` for an empty
 * field (the core then says it is empty, with the field's range); throws the core's refusal of
 * any other text (its message says why). */
export function readNumber(text, unit) {
  return text.trim() === '' ? NaN : read_number(text, unit);
}

export function get(obj, path) {
  return path.split('.').reduce((o, key) => o?.[key], obj);
}

/** Sets the value at `path`, making the objects on the way; `undefined` removes the key and
 * then every object on the way that it left empty (a cleared override leaves no trace). */
function set(obj, path, value) {
  const keys = path.split('.');
  const last = keys.pop();
  const chain = [obj];
  for (const key of keys) {
    const o = chain.at(-1);
    if (value === undefined && !(key in o)) return;
    o[key] ??= {};
    chain.push(o[key]);
  }
  if (value !== undefined) {
    chain.at(-1)[last] = value;
    return;
  }
  delete chain.at(-1)[last];
  for (let i = keys.length; i > 0 && Object.keys(chain[i]).length === 0; i--) delete chain[i - 1][keys[i - 1]];
}

/** A number as a placeholder: 4 significant digits (below 0.01 3 digits, exponential, so that it fits);
 * `null` (no limit, the ideal servo) is ∞. */
function shown(v) {
  if (v === null) return '∞';
  return v !== 0 && Math.abs(v) < 0.01 ? v.toExponential(2) : String(Number(v.toPrecision(4)));
}

/** What an optional servo field is when left empty: the value of the level above (the fields
 * for all joints for a joint's field), else the preset's (from the core, servo_preset). */
function inherited(plan, path) {
  const key = path.split('.').at(-1);
  if (path !== `${SERVO}.${key}`) {
    const all = get(plan, `${SERVO}.${key}`);
    if (typeof all === 'number') return all;
  }
  const name = get(plan, `${SERVO}.preset`);
  if (!presets.has(name)) presets.set(name, servo_preset(name));
  return presets.get(name)[key];
}
const presets = new Map(); // name → servo_preset(name)

/** A field's value as its input shows it. */
function valueText(v) {
  return v === null || v === undefined || Number.isNaN(v) ? '' : String(v);
}

/** Shows `v` in a text input or select, writing it only where it differs: a value written into
 * a field on the page is work for the browser's autofill too. */
export function showValue(input, v) {
  write(input, 'value', valueText(v));
}

/** Sets `el[key]` only where it differs: the page shows every plan (each edit, each pause of a
 * drag), and a write, even of the same text, makes the browser style and lay the element out again
 * (and, into a field, run its autofill's tracker). */
export function write(el, key, v) {
  if (el[key] !== v) el[key] = v;
}

/** The input of a schema field, showing the field's default until a plan is shown (`show`
 * then writes only what differs: a value written into a field on the page is work for the
 * browser's autofill too). */
function input(field) {
  if (field.kind === 'enum') {
    const select = document.createElement('select');
    field.options.forEach((option, i) => select.add(new Option(field.option_words[i], option, option === field.default, option === field.default)));
    return select;
  }
  const el = document.createElement('input');
  if (field.kind === 'boolean') {
    el.type = 'checkbox';
    el.checked = field.default === true;
    return el;
  }
  // Text, not type="number": a number input drops "0,12" (or reads it as 12); the core says
  // what is out of range.
  el.type = 'text';
  el.inputMode = 'decimal';
  el.value = valueText(field.default);
  return el;
}

/** What the field's tooltip says: its meaning, allowed values and default. */
function describe(field) {
  const unit = field.unit ? ` ${field.unit}` : '';
  let range = '';
  if (field.min !== null || field.max !== null) {
    const lo = field.min === null ? '' : `${field.min_exclusive ? '>' : '≥'} ${field.min}${unit}`;
    const hi = field.max === null ? '' : `≤ ${field.max}${unit}`;
    range = `; ${[lo, hi].filter(Boolean).join(', ')}`;
  }
  return `${field.path}: ${field.doc}${range}; default ${field.default}${unit}`;
}

export class Settings {
  /** Builds each group's fieldset in its form: `forms`, the form of each group (by its id);
   * `default` takes a group not named. */
  constructor(forms, app) {
    this.app = app;
    this.fields = []; // { field, input }
    this.joints = null; // the per-joint table's { box, summary, set: overrides shown }
    this.typing = false; // an undo step is open for the field being typed in
    for (const form of new Set(Object.values(forms))) form.addEventListener('submit', (e) => e.preventDefault());
    for (const group of schema()) {
      const form = forms[group.id] ?? forms.default;
      const fieldset = document.createElement('fieldset');
      fieldset.dataset.group = group.id;
      const legend = document.createElement('legend');
      legend.textContent = group.legend;
      fieldset.append(legend);
      for (const field of group.fields) {
        const id = `set-${field.path.replaceAll('.', '-')}`;
        const lab = document.createElement('label');
        lab.htmlFor = id;
        lab.textContent = field.unit ? `${field.label} [${field.unit}]` : field.label;
        const el = input(field);
        el.id = id;
        el.dataset.path = field.path;
        el.title = describe(field);
        const msg = document.createElement('p');
        msg.className = 'field-msg';
        msg.id = `${id}-msg`;
        el.setAttribute('aria-describedby', msg.id);
        const box = document.createElement('div');
        box.className = 'field';
        box.append(lab, el, msg);
        fieldset.append(box);
        this.wire({ field, input: el, msg, typo: null });
      }
      if (group.id === 'servo') fieldset.append(this.jointTable(group));
      if (group.note) {
        const note = document.createElement('p');
        note.className = 'note';
        note.textContent = group.note;
        fieldset.append(note);
      }
      form.append(fieldset);
    }
  }

  /** Listens to an input; `entry`: { field (a schema field: path, kind, optional), input, msg
   * (the line under it, none in a table), typo: null, placeholder (plan) (the value an empty
   * optional field takes, shown; by default the servo preset's) }. */
  wire(entry) {
    const { field, input: el } = entry;
    el.addEventListener('input', () => this.edit(entry));
    el.addEventListener('change', () => {
      // The value as the plan holds it ("0,12" shows as 0.12 once typed); text it refused goes
      // with its message once the field is left (the plan kept the value from before it).
      const v = get(this.app.plan, field.path);
      if (el.type === 'text' && entry.typo !== null) {
        entry.typo = null;
        showValue(el, v ?? field.default);
        this.app.mistyped(field.path, null, null);
      } else if (el.type === 'text' && Number.isFinite(v)) el.value = String(v);
      this.commit();
    });
    this.fields.push(entry);
  }

  /** The per-joint overrides: a row per joint a robot may have (the table's joint order), a
   * column per field of JOINT_FIELDS, each cell the optional field
   * `robot.servo.joints.NAME.FIELD`; a hip yaw's only while the robot has hip yaw joints. */
  jointTable(group) {
    const table = document.createElement('table');
    table.id = 'servo-joints';
    table.setAttribute('aria-label', words('settings').joints);
    const columns = JOINT_FIELDS.map((key) => group.fields.find((f) => f.path === `${SERVO}.${key}`));
    const head = table.createTHead().insertRow();
    const th = (row, text) => {
      const cell = document.createElement('th');
      cell.textContent = text;
      row.append(cell);
      return cell;
    };
    th(head, words('settings').joint).scope = 'col';
    for (const f of columns) th(head, `${f.label} [${f.unit}]`).scope = 'col';
    const body = table.createTBody();
    const hipYaw = { path: 'robot.hip_yaw', values: [true] };
    for (const joint of allJointNames()) {
      const row = body.insertRow();
      row.dataset.joint = joint;
      th(row, jointWords(joint)).scope = 'row';
      for (const template of columns) {
        const field = {
          ...template,
          path: `${SERVO}.joints.${joint}.${template.path.split('.').at(-1)}`,
          applies: joint.endsWith('_hip_yaw') ? hipYaw : template.applies,
        };
        const el = input(field);
        el.id = `set-${field.path.replaceAll('.', '-')}`;
        el.dataset.path = field.path;
        el.title = fill(words('settings').joint_field, { path: field.path, joint, label: field.label });
        el.setAttribute('aria-label', `${joint} ${field.label} [${field.unit}]`);
        this.wire({ field, input: el, msg: null, typo: null });
        row.insertCell().append(el);
      }
    }
    // Closed while the plan has no override (most robots have one servo model): the first
    // screen is then shorter, and its first layout does without the table's 24 fields.
    const box = document.createElement('details');
    box.id = 'servo-joints-box';
    const summary = document.createElement('summary');
    box.append(summary, table);
    this.joints = { box, summary, set: 0 };
    return box;
  }

  /** The per-joint table's line: how many overrides the plan has; opened when the plan comes to
   * have some (a plan opened with them, the first one typed), left as the user put it otherwise;
   * marked when the error names one of its fields (opening it then would move the page). */
  showJoints(plan, bad) {
    const joints = get(plan, `${SERVO}.joints`) ?? {};
    const set = Object.values(joints).reduce((n, j) => n + JOINT_FIELDS.filter((key) => j[key] !== undefined).length, 0);
    const { box, summary } = this.joints;
    if (set > 0 && this.joints.set === 0) box.open = true;
    this.joints.set = set;
    const text = fill(words('settings').set, { set: set === 0 ? words('settings').none : set });
    write(summary, 'textContent', text);
    summary.classList.toggle('bad', bad?.startsWith(`${SERVO}.joints.`) ?? false);
  }

  /** A typed value enters the plan at once. Text the core's read_number refuses (readNumber)
   * does not: the plan gets back the field's value from before the typing, and the
   * field and the status line say why (app.mistyped). */
  edit(entry) {
    const { field, input } = entry;
    if (!this.typing) entry.before = get(this.app.plan, field.path);
    let value;
    try {
      if (field.kind === 'boolean') value = input.checked;
      else if (field.kind === 'enum') value = input.value;
      else if (field.optional && input.value.trim() === '') value = undefined; // optional: the preset's
      else value = readNumber(input.value, field.unit);
      entry.typo = null;
    } catch (e) {
      entry.typo = e.message;
    }
    if (entry.typo) {
      const before = entry.before;
      this.app.mistyped(field.path, entry.typo, get(this.app.plan, field.path) === before ? null : (plan) => set(plan, field.path, before));
      return;
    }
    this.app.mistyped(field.path, null, null, false);
    this.app.change((plan) => set(plan, field.path, value), { undo: !this.typing, persist: false });
    this.typing = true;
    if (field.kind === 'boolean' || field.kind === 'enum') this.commit(); // one click, one edit
  }

  commit() {
    this.typing = false;
    this.app.commit();
  }

  /** Shows the plan's values (except in the field being typed in), enables the fields that
   * apply to it, and marks the field `error` names (a prefix: a joint-limit pair is one field). */
  show(plan, error) {
    // An index is written `[1]` in an error's path and `.1` in the schema's (joint-limit pairs).
    const bad = error?.field?.replace(/\[(\d+)\]/g, '.$1') ?? null;
    for (const entry of this.fields) {
      const { field, input, msg } = entry;
      // A field the plan leaves out is at its default (the hip yaw's are written only when not).
      const v = get(plan, field.path) ?? field.default;
      if (field.kind === 'boolean') {
        write(input, 'checked', v === true);
      } else if (document.activeElement !== input) {
        showValue(input, v);
        entry.typo = null;
        this.app.typoGone(field.path);
      }
      if (field.optional) {
        // Of a value the page has none of (a joint the robot does not have), none shown.
        const p = entry.placeholder ? entry.placeholder(plan) : inherited(plan, field.path);
        write(input, 'placeholder', entry.placeholder && p === null ? '' : shown(p));
      }
      const applies = field.applies;
      write(input, 'disabled', applies !== null && !applies.values.includes(get(plan, applies.path)));
      const named = bad !== null && (field.path === bad || field.path.startsWith(`${bad}.`));
      const text = entry.typo ?? (named ? error.message : field.unit === 'rad' && Number.isFinite(v) ? `= ${degrees(v)}` : '');
      input.classList.toggle('bad', named || entry.typo !== null);
      if (msg) {
        write(msg, 'textContent', text);
        write(msg, 'title', text);
        msg.classList.toggle('bad', named || entry.typo !== null);
      } else {
        // A table cell has no line of its own: its tooltip says it.
        input.dataset.hint ??= input.title;
        write(input, 'title', text || input.dataset.hint);
      }
    }
    if (this.joints) this.showJoints(plan, bad);
  }
}
