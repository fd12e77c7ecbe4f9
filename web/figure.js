// The stick figure: side (x–z, seen from the robot's right) and front (y–z, seen from ahead)
// views of the pelvis, hips, knees, ankles and soles as the IK solves them, and the model ZMP
// on the ground, at the current time. Each view follows the pelvis; both share one scale. The
// joint whose servo fails first is ringed in red. Drawn twice (main.js): in step 1 beside the
// robot's fields and in step 3 under Simulate. With a physics replay of the plan (sim.js) the
// simulated robot (its points from Rust, crate/src/physics/figure.rs) is drawn over a ghost of
// the planned one, at the same time. The views are the world's axes: a robot with hip yaw that
// turns shows its hips and soles turning in them, and its heading in words.
import { COLORS, axis, degrees, fitCanvas, ticks, tickLabel } from './draw.js';
import { jointPoint, jointWords } from './adapter.js';
import { fill, words } from './words.js';

export class Figure {
  constructor(canvas, app) {
    this.canvas = canvas;
    this.app = app;
  }

  draw() {
    const { ctx, w, h } = fitCanvas(this.canvas);
    ctx.clearRect(0, 0, w, h);
    const walk = this.app.walk;
    if (!walk) return;
    const k = this.app.row();
    const { summary } = walk;
    const p = (name) => walk.point(name, k);
    const sim = this.app.sim.current;
    const simPoint = sim?.hasFigure ? (name) => sim.point(name, sim.sample(k)) : null;
    const top = 18;
    const ground = h - 24;
    const scale = (ground - top) / (summary.bounds.height_m + 0.02);
    const failure = walk.verification.first_failure;
    const failing = failure?.joint ? jointPoint(failure.joint) : null;
    const views = [
      { title: words('figure').side, axis: 0, left: 0 },
      { title: words('figure').front, axis: 1, left: w / 2 },
    ];
    for (const v of views) {
      const vw = w / 2;
      const centre = p('pelvis')[v.axis];
      // Front view: seen from ahead, the robot's left (+y) is on the viewer's right.
      const sx = (q) => v.left + vw / 2 + (q[v.axis] - centre) * scale;
      const sy = (q) => ground - q[2] * scale;
      ctx.save();
      ctx.beginPath();
      ctx.rect(v.left, 0, vw, h);
      ctx.clip();
      this.drawGround(ctx, v, vw, ground, centre, scale);
      // The planned robot, as a ghost under the simulated one when there is one.
      this.drawBody(ctx, v, p, sx, sy, simPoint ? 0.3 : 1);
      if (simPoint) this.drawBody(ctx, v, simPoint, sx, sy, 1);
      if (failing) {
        const q = p(failing);
        ctx.strokeStyle = COLORS.bad;
        ctx.fillStyle = COLORS.bad;
        ctx.lineWidth = 2;
        ctx.beginPath();
        ctx.arc(sx(q), sy(q), 5, 0, 2 * Math.PI);
        ctx.fill();
        ctx.beginPath();
        ctx.arc(sx(q), sy(q), 9, 0, 2 * Math.PI);
        ctx.stroke();
      }
      const zmp = p('zmp');
      ctx.fillStyle = COLORS.zmp;
      ctx.beginPath();
      ctx.moveTo(sx(zmp), sy(zmp) - 1);
      ctx.lineTo(sx(zmp) - 6, sy(zmp) + 9);
      ctx.lineTo(sx(zmp) + 6, sy(zmp) + 9);
      ctx.closePath();
      ctx.fill();
      ctx.fillStyle = COLORS.text;
      ctx.font = '600 11px system-ui, sans-serif';
      ctx.textAlign = 'left';
      ctx.fillText(v.title, v.left + 6, 12);
      ctx.restore();
    }
    ctx.strokeStyle = COLORS.grid;
    ctx.beginPath();
    ctx.moveTo(w / 2 + 0.5, 0);
    ctx.lineTo(w / 2 + 0.5, h);
    ctx.stroke();
    // The key, beside the front view's title where it fits, else under it (a narrow screen).
    const key = words('figure').key;
    ctx.font = '600 11px system-ui, sans-serif';
    const titleEnd = w / 2 + 6 + ctx.measureText(views[1].title).width;
    ctx.font = '11px system-ui, sans-serif';
    const y = titleEnd + 8 < w - 6 - ctx.measureText(key).width ? 12 : 26;
    ctx.fillStyle = COLORS.axis;
    ctx.textAlign = 'right';
    ctx.fillText(key, w - 6, y);
    if (simPoint) {
      ctx.fillStyle = COLORS.fall;
      ctx.fillText(sim.fall && k >= sim.rows - 1 ? fill(words('figure').fell, { t: sim.fall.t_s.toFixed(3) }) : words('figure').simulated, w - 6, h - 4);
    }
    if (walk.has('pelvis_yaw_rad')) {
      ctx.fillStyle = COLORS.text;
      ctx.textAlign = 'left';
      ctx.fillText(fill(words('figure').heading, { angle: degrees(walk.series('pelvis_yaw_rad')[k]) }), 6, 26);
      ctx.textAlign = 'right';
    }
    if (failing) {
      ctx.fillStyle = COLORS.bad;
      ctx.font = '600 11px system-ui, sans-serif';
      ctx.fillText(fill(words('figure')[failure.cause], { joint: jointWords(failure.joint) }), w - 6, y + 14);
    }
  }

  /** The legs, soles and pelvis of a figure whose points `p(name)` gives, at `alpha`. */
  drawBody(ctx, v, p, sx, sy, alpha) {
    // Seen from the right, the left leg is the far one: drawn first and faded.
    for (const side of ['l', 'r']) {
      const color = side === 'l' ? COLORS.left : COLORS.right;
      const faded = v.axis === 0 && side === 'l';
      const chain = [`${side}_hip`, `${side}_knee`, `${side}_ankle`].map(p);
      const sole = v.axis === 0 ? [`${side}_heel`, `${side}_toe`].map(p) : [`${side}_sole_right`, `${side}_sole_left`].map(p);
      ctx.globalAlpha = alpha * (faded ? 0.5 : 1);
      ctx.strokeStyle = color;
      ctx.lineWidth = 4;
      ctx.lineCap = 'round';
      ctx.lineJoin = 'round';
      ctx.beginPath();
      chain.forEach((q, i) => (i === 0 ? ctx.moveTo(sx(q), sy(q)) : ctx.lineTo(sx(q), sy(q))));
      ctx.stroke();
      ctx.lineWidth = 3;
      ctx.beginPath();
      ctx.moveTo(sx(sole[0]), sy(sole[0]));
      ctx.lineTo(sx(chain[2]), sy(chain[2]));
      ctx.lineTo(sx(sole[1]), sy(sole[1]));
      ctx.closePath();
      ctx.stroke();
      ctx.fillStyle = '#fff';
      for (const q of chain) {
        ctx.beginPath();
        ctx.arc(sx(q), sy(q), 2.5, 0, 2 * Math.PI);
        ctx.fill();
        ctx.stroke();
      }
      ctx.globalAlpha = 1;
    }
    ctx.globalAlpha = alpha;
    // Pelvis: the line between the hips, and the COM at its centre.
    const [rh, lh, pelvis] = [p('r_hip'), p('l_hip'), p('pelvis')];
    ctx.strokeStyle = COLORS.text;
    ctx.lineWidth = 4;
    ctx.beginPath();
    ctx.moveTo(sx(rh), sy(rh));
    ctx.lineTo(sx(lh), sy(lh));
    ctx.stroke();
    ctx.fillStyle = COLORS.com;
    ctx.beginPath();
    ctx.arc(sx(pelvis), sy(pelvis), 5, 0, 2 * Math.PI);
    ctx.fill();
    ctx.globalAlpha = 1;
  }

  /** Ground line with metric ticks, so the motion shows against it. */
  drawGround(ctx, v, vw, ground, centre, scale) {
    const lo = centre - vw / 2 / scale;
    const hi = centre + vw / 2 / scale;
    const a = axis(lo, hi, Math.max(2, Math.floor(vw / 50)));
    ctx.strokeStyle = COLORS.axis;
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(v.left, ground + 0.5);
    ctx.lineTo(v.left + vw, ground + 0.5);
    ctx.stroke();
    ctx.fillStyle = COLORS.axis;
    ctx.font = '10px system-ui, sans-serif';
    ctx.textAlign = 'center';
    for (const t of ticks(a)) {
      const x = v.left + vw / 2 + (t - centre) * scale;
      ctx.beginPath();
      ctx.moveTo(x, ground);
      ctx.lineTo(x, ground + 4);
      ctx.stroke();
      ctx.fillText(tickLabel(t, a.step), x, ground + 14);
    }
    ctx.textAlign = 'right';
    ctx.fillText(v.axis === 0 ? 'x [m]' : 'y [m]', v.left + vw - 4, ground - 4);
  }
}
