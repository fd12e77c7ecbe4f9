// The settings form: one labelled input per plan field; every change re-plans at once
// (app.change), and a whole typing session is one undo step.
//
// A field is [path, label, kind, enabled]: kind is the number input's step, an array of options
// (a select) or CHECKBOX (a boolean); `enabled(plan)`, if given, says when the field applies.

const JOINTS = ['hip_roll', 'hip_pitch', 'knee', 'ankle_pitch', 'ankle_roll'];
const CHECKBOX = 'checkbox';

/** Enabled only for these controllers. */
const only = (...kinds) => (plan) => kinds.includes(plan.controller?.kind);

const GROUPS = [
  {
    legend: 'Robot geometry',
    fields: [
      ['robot.shank_m', 'shank l1 [m]', 0.005],
      ['robot.thigh_m', 'thigh l2 [m]', 0.005],
      ['robot.hip_width_m', 'hip width l3 [m]', 0.005],
      ['robot.ankle_height_m', 'ankle height [m]', 0.005],
      ['robot.foot_length_m', 'foot length [m]', 0.005],
      ['robot.foot_width_m', 'foot width [m]', 0.005],
      ['robot.com_height_m', 'COM height zc [m]', 0.005],
    ],
  },
  {
    legend: 'Masses',
    note: 'Point masses at the pelvis and at each hip, knee and ankle; the cart-table model puts the COM at the pelvis centre, the verification uses them all.',
    fields: [
      ['robot.mass_kg.pelvis', 'pelvis [kg]', 0.05],
      ['robot.mass_kg.hip', 'each hip [kg]', 0.01],
      ['robot.mass_kg.knee', 'each knee [kg]', 0.01],
      ['robot.mass_kg.ankle', 'each ankle [kg]', 0.01],
    ],
  },
  {
    legend: 'Timing',
    fields: [
      ['timing.single_support_s', 'single support [s]', 0.05],
      ['timing.double_support_s', 'double support [s]', 0.05],
      ['timing.start_s', 'stand before [s]', 0.1],
      ['timing.end_s', 'stand after [s]', 0.1],
      ['timing.step_height_m', 'step height [m]', 0.005],
      ['timing.dt_s', 'planner dt [s]', 0.001],
      ['timing.export_period_s', 'table period Tc [s]', 0.005],
    ],
  },
  {
    legend: 'Controller',
    fields: [
      ['controller.kind', 'COM generator', ['lq_servo', 'preview', 'exact']],
      ['controller.qe', 'qe (ZMP error weight)', 'any', only('lq_servo', 'preview')],
      ['controller.r', 'r (input weight)', 'any', only('lq_servo', 'preview')],
      ['controller.preview_s', 'preview horizon [s]', 0.1, only('preview')],
      ['controller.lead_s', 'lead [s]', 0.05, only('lq_servo')],
    ],
    note: 'lq_servo: the paper (no preview, lags); preview: Kajita 2003; exact: the ZMP equation solved over the walk.',
  },
  {
    legend: 'Verification',
    fields: [
      ['verify.min_margin_m', 'required margin [m]', 0.001],
      ['verify.multibody_correction', 'multi-body correction', CHECKBOX],
      ['verify.correction_passes', 'correction passes', 1, (plan) => plan.verify?.multibody_correction === true],
    ],
    note: 'Stable when the multi-mass ZMP (every point mass) keeps this margin inside the support area; the correction runs the controller again on its error (Kajita 2003).',
  },
  {
    legend: 'Firmware export (gait.h)',
    fields: [
      ['export.format', 'number format', ['q15', ...Array.from({ length: 15 }, (_, n) => `q${n}`), 'servo']],
      ['export.servo.preset', 'servo preset', ['rc_pwm_us', 'dynamixel_ax', 'dynamixel_x', 'kondo_ics']],
      ['export.flash_budget_bytes', 'flash budget [bytes]', 1024],
    ],
    note: 'q15: angle/π as Q15; qN: radians with N fraction bits; servo: the preset\'s units (per-joint zero and sign in the plan JSON).',
  },
  {
    legend: 'Joint limits [rad]',
    fields: JOINTS.flatMap((j) => [
      [`robot.joint_limits_rad.${j}.0`, `${j.replace('_', ' ')} lower`, 0.05],
      [`robot.joint_limits_rad.${j}.1`, `${j.replace('_', ' ')} upper`, 0.05],
    ]),
  },
];

function get(obj, path) {
  return path.split('.').reduce((o, key) => o?.[key], obj);
}

function set(obj, path, value) {
  const keys = path.split('.');
  const last = keys.pop();
  keys.reduce((o, key) => o[key], obj)[last] = value;
}

export class Settings {
  constructor(form, app) {
    this.form = form;
    this.app = app;
    this.inputs = new Map();
    this.typing = false; // an undo step is open for the field being typed in
    for (const group of GROUPS) {
      const fieldset = document.createElement('fieldset');
      const legend = document.createElement('legend');
      legend.textContent = group.legend;
      fieldset.append(legend);
      for (const [path, label, kind, enabled] of group.fields) {
        const id = `set-${path.replaceAll('.', '-')}`;
        const lab = document.createElement('label');
        lab.htmlFor = id;
        lab.textContent = label;
        let input;
        if (Array.isArray(kind)) {
          input = document.createElement('select');
          for (const option of kind) input.add(new Option(option, option));
        } else if (kind === CHECKBOX) {
          input = document.createElement('input');
          input.type = 'checkbox';
        } else {
          input = document.createElement('input');
          input.type = 'number';
          input.step = String(kind);
        }
        input.id = id;
        input.dataset.path = path;
        input.addEventListener('input', () => this.edit(path, input));
        input.addEventListener('change', () => this.commit());
        fieldset.append(lab, input);
        this.inputs.set(path, { input, enabled });
      }
      if (group.note) {
        const note = document.createElement('p');
        note.className = 'note';
        note.textContent = group.note;
        fieldset.append(note);
      }
      form.append(fieldset);
    }
    form.addEventListener('submit', (e) => e.preventDefault());
  }

  edit(path, input) {
    const choice = input.tagName === 'SELECT' || input.type === 'checkbox'; // one click, one edit
    let value;
    if (input.type === 'checkbox') value = input.checked;
    else if (input.tagName === 'SELECT') value = input.value;
    else value = input.value === '' ? NaN : Number(input.value);
    this.app.change((plan) => set(plan, path, value), { undo: !this.typing, persist: false });
    this.typing = true;
    if (choice) this.commit();
  }

  commit() {
    this.typing = false;
    this.app.commit();
  }

  /** Shows the plan's values (except in the field being typed in) and marks the refused field. */
  show(plan, errorMessage) {
    for (const [path, { input, enabled }] of this.inputs) {
      const v = get(plan, path);
      if (input.type === 'checkbox') input.checked = v === true;
      else if (document.activeElement !== input) {
        input.value = v === null || v === undefined || Number.isNaN(v) ? '' : String(v);
      }
      input.disabled = enabled !== undefined && !enabled(plan);
      const field = path.replace(/\.\d$/, ''); // a joint-limit pair is one field in messages
      input.classList.toggle('bad', Boolean(errorMessage && errorMessage.includes(`${field}:`)));
    }
  }
}
