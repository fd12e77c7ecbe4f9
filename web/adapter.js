// The one module that knows the layouts of the typed arrays the binding returns
// (crate/web/src/lib.rs, the table in its module doc): the joint table's columns (the walk's own: 10
// joints, or 12 and the headings with hip yaw), the stick figure's points, the support-polygon
// rows, the multi-mass rows, the joints' loads. Every other module reads a walk through the named
// accessors of `Walk` below and never indexes a raw array.
import { all_joint_names, all_joint_words, figure_points, frontier_bracket, layout as layout_of_arrays, nice_axis, sole_rectangles } from './pkg/zmpwalk.js';

/** The arrays' layouts, from the binding (`layout()`): `polygon_stride` values per row of
 * `support_polygons()` (start_s, end_s, n, then `polygon_vertices` × (x, y)); the column names
 * of a `multibody()` row and of a joint's `calibration()` values; the blocks of a `loads()` row
 * (each one value per joint); `point` values per point of `figure()`; `pose` values per
 * footprint into `sole_rectangles()`, `sole_corners` corners (x, y) per footprint out of it. */
let layout = null;

/** The ground tracks the page draws, by name: the series of their x and y. */
const TRACKS = {
  zmp_ref: ['zmp_ref_x_m', 'zmp_ref_y_m'],
  zmp: ['zmp_x_m', 'zmp_y_m'],
  com: ['pelvis_x_m', 'pelvis_y_m'], // the cart-table COM is the pelvis centre
  multibody: ['multibody_x_m', 'multibody_y_m'],
};

let points = null; // name → offset in a figure row
let allJoints = null;
let jointNames = null; // joint → its name in words

/** Reads the layouts from the binding once, after the module is initialised. */
export function readLayouts() {
  layout = layout_of_arrays();
  points = new Map(figure_points().map((p, i) => [p, layout.point * i]));
  allJoints = all_joint_names();
  const words = all_joint_words();
  jointNames = new Map(allJoints.map((joint, i) => [joint, words[i]]));
}

/** Every joint a robot may have (`r_hip_yaw`, `r_hip_roll`, …): one without hip yaw has them
 * without the yaws. */
export function allJointNames() {
  return allJoints;
}

/** The joint's name in words, the core's: `r_knee` → `right knee`. */
export function jointWords(joint) {
  return jointNames.get(joint);
}

/** The stick-figure point a joint turns about: `r_knee` → `r_knee`, `r_hip_pitch` → `r_hip`. */
export function jointPoint(joint) {
  return [...points.keys()].find((p) => joint === p || joint.startsWith(`${p}_`));
}

/** A round axis over [lo, hi] with at most `maxTicks` steps (nice_axis): { min, max, step }. */
export function niceAxis(lo, hi, maxTicks) {
  const [min, max, step] = nice_axis(lo, hi, maxTicks);
  return { min, max, step };
}

/** The `offset`-th value of each of `rows` rows of `stride` values in `data`: a column of a
 * row-major array. */
export function column(data, stride, offset, rows) {
  const out = new Float64Array(rows);
  for (let i = 0; i < rows; i++) out[i] = data[i * stride + offset];
  return out;
}

/** The default bracket of the fastest-stable-gait search: { min_s, max_s } [s]. */
export function frontierBracket() {
  const [min_s, max_s] = frontier_bracket();
  return { min_s, max_s };
}

/** The sole of each footprint at the robot's foot size, turned by its `yaw_rad` (absent: 0): per
 * footprint its 4 corners [[x, y], …] counter-clockwise from the back right one [m]. */
export function soles(footprints, foot_length_m, foot_width_m) {
  const { pose, sole_corners: corners } = layout;
  const poses = new Float64Array(pose * footprints.length);
  footprints.forEach((f, i) => {
    poses.set([f.x_m, f.y_m, f.yaw_rad ?? 0], pose * i);
  });
  const s = sole_rectangles(poses, foot_length_m, foot_width_m);
  return footprints.map((_, i) =>
    Array.from({ length: corners }, (_, c) => [s[2 * (corners * i + c)], s[2 * (corners * i + c) + 1]]),
  );
}

/** The offset of a joint's load series (`r_knee_torque_nm`, …) in a `loads()` row of the walk's
 * `joints`, or null. */
function loadColumn(joints, name) {
  for (const [k, suffix] of layout.loads.entries()) {
    const j = name.endsWith(`_${suffix}`) ? joints.indexOf(name.slice(0, -suffix.length - 1)) : -1;
    if (j >= 0) return k * joints.length + j;
  }
  return null;
}

/** What the page shows of a planned walk: the numbers copied out of a `PlannedWalk` (which it
 * keeps, for the exports and the plan JSON). */
export class Walk {
  // The binding's arrays, private: read through the accessors below.
  #table;
  #figure;
  #margins;
  #phases;
  #polygons;
  #mb;
  #loads;
  #figureRow;
  #columns; // name → index in a table row
  #width;
  #cache = new Map(); // series by name
  #calibration = null;
  #exportError = undefined;

  constructor(planned) {
    this.planned = planned;
    const names = planned.table_columns();
    this.#width = names.length;
    this.#columns = new Map(names.map((c, i) => [c, i]));
    /** The walk's joints (`r_hip_roll`, …; `r_hip_yaw` first with hip yaw), in the table's (and
     * `peak_joint_speed_rad_s`'s) order. */
    this.joints = names.map((c) => c.replace(/_rad$/, '')).filter((n) => allJoints.includes(n));
    this.summary = planned.summary();
    this.verification = planned.verification();
    this.rows = this.summary.export_samples;
    this.#table = planned.table();
    this.#figure = planned.figure();
    this.#margins = planned.margins();
    this.#phases = planned.phases();
    this.#polygons = planned.support_polygons();
    this.#mb = planned.multibody();
    this.#loads = planned.loads();
    this.#figureRow = layout.point * points.size;
  }

  /** The calibration check per joint (the table's joint order): { lowest, lowest_t_s, highest,
   * highest_t_s, min, max, lowest_fits, highest_fits (booleans), zero, sign } (the layout's). */
  calibration() {
    if (!this.#calibration) {
      const c = this.planned.calibration();
      this.#calibration = this.joints.map((_, j) => {
        const names = layout.calibration;
        const row = Object.fromEntries(names.map((name, k) => [name, c[j * names.length + k]]));
        row.lowest_fits = row.lowest_fits === 1;
        row.highest_fits = row.highest_fits === 1;
        return row;
      });
    }
    return this.#calibration;
  }

  /** Why gait.h or the firmware bundle cannot be made (a PlanError with its `field`), or null. */
  exportError() {
    if (this.#exportError === undefined) this.#exportError = this.planned.export_error() ?? null;
    return this.#exportError;
  }

  /** Releases the Rust side. */
  free() {
    this.planned.free();
  }

  /** A time series, one value per exported row: a table column (`t_s`, `r_knee_rad`, …,
   * `zmp_x_m`), `margin_m` (the model ZMP's support margin), the multi-mass ZMP's
   * `multibody_x_m`, `multibody_y_m`, `multibody_margin_m`, or a joint's load (loads.csv):
   * `r_knee_torque_nm`, `r_knee_speed_rad_s` and `r_knee_speed_limit_rad_s` (the torque–speed
   * line at that torque, Infinity for an ideal servo). Copied out once per walk. */
  series(name) {
    let s = this.#cache.get(name);
    if (!s) {
      s = this.#extract(name);
      this.#cache.set(name, s);
    }
    return s;
  }

  #extract(name) {
    if (name === 'margin_m') return this.#margins;
    const [data, stride, offset] =
      layout.multibody.includes(name) ? [this.#mb, layout.multibody.length, layout.multibody.indexOf(name)]
      : loadColumn(this.joints, name) !== null ? [this.#loads, layout.loads.length * this.joints.length, loadColumn(this.joints, name)]
      : [this.#table, this.#width, this.#column(name)];
    return column(data, stride, offset, this.rows);
  }

  #column(name) {
    const c = this.#columns.get(name);
    if (c === undefined) throw new Error(`the joint table has no column ${name}`);
    return c;
  }

  /** Whether the joint table has the column `name` (`pelvis_yaw_rad` only with hip yaw). */
  has(name) {
    return this.#columns.has(name);
  }

  /** The x and y series of a ground track: `zmp_ref`, `zmp`, `com` or `multibody`. */
  track(name) {
    const names = TRACKS[name];
    if (!names) throw new Error(`no track named ${name}`);
    return names.map((n) => this.series(n));
  }

  /** A stick-figure point (`pelvis`, `r_knee`, …, `zmp`) at a row: [x, y, z] [m]. */
  point(name, i) {
    const o = i * this.#figureRow + points.get(name);
    const f = this.#figure;
    return [f[o], f[o + 1], f[o + 2]];
  }

  /** The support phase a row stands on (an index for `supportPolygon`). */
  phase(i) {
    return this.#phases[i];
  }

  /** The support polygon of a phase: its vertices [[x, y], …] counter-clockwise [m]. */
  supportPolygon(phase) {
    const p = this.#polygons;
    const o = phase * layout.polygon_stride;
    return Array.from({ length: p[o + 2] }, (_, v) => [p[o + 3 + 2 * v], p[o + 4 + 2 * v]]);
  }
}
