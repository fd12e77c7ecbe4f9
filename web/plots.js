// Time plots (the paper's Figs. 4, 5, 12–17): x and y of the ZMP reference, the model ZMP, the
// multi-mass ZMP and the COM, the joint angles (degrees beside radians), the joints' torques
// with the servos' usable torque and their speeds with the torque–speed line of the most loaded
// joint (the failing one when a servo fails), and the support margins of both ZMPs with the
// required margin, against time, with the time cursor shared with the animation and the first
// failure of the verdict marked; with a physics replay of the plan (sim.js) two more panels, the
// simulated joints' torques with their stall torque and the pelvis's roll and pitch with the tilt
// threshold, and the fall marked through every panel. The curves are drawn once per plan into an off-screen canvas;
// each frame adds the cursor.
import { COLORS, Frame, LEGEND_LINE, axis, curve, degrees, fitCanvas, legend, legendLines, ticks } from './draw.js';
import { jointWords } from './adapter.js';
import { fill, words } from './words.js';

const JOINT_COLORS = {
  hip_yaw: '#e377c2', // only with hip yaw joints
  hip_roll: '#1f77b4',
  hip_pitch: '#ff7f0e',
  knee: '#2ca02c',
  ankle_pitch: '#9467bd',
  ankle_roll: '#8c564b',
};
const LEFT_DASH = [5, 3];

/** The colours of the walk's joints (one leg's, without the side). */
const jointColors = (walk) => Object.entries(JOINT_COLORS).filter(([joint]) => walk.joints.includes(`r_${joint}`));
const LIMIT_DASH = [4, 3];


/** The largest value, and ±it as a plot range (a little wider; 1 when all are 0). */
function symmetric(values) {
  const m = Math.max(0, ...values) * 1.08 || 1;
  return [-m, m];
}

export class Plots {
  constructor(canvas, app) {
    this.canvas = canvas;
    this.app = app;
    this.cache = null; // the curves of `cacheFor` (a walk) at the canvas's size
    this.cacheFor = null;
    this.cacheSim = null; // the physics result drawn into the cache, or null
    this.frames = [];
    const scrub = (e) => {
      const frame = this.frames.find((f) => f.contains(e.offsetX, e.offsetY)) || this.frames[0];
      if (frame) this.app.setTime(frame.x(e.offsetX));
    };
    canvas.addEventListener('pointerdown', (e) => {
      canvas.setPointerCapture(e.pointerId);
      this.scrubbing = true;
      scrub(e);
    });
    canvas.addEventListener('pointermove', (e) => this.scrubbing && scrub(e));
    canvas.addEventListener('pointerup', () => (this.scrubbing = false));
  }

  draw() {
    const { ctx, w, h } = fitCanvas(this.canvas);
    const walk = this.app.walk;
    ctx.clearRect(0, 0, w, h);
    if (!walk) return;
    const dpr = window.devicePixelRatio || 1;
    const sim = this.app.sim.current;
    if (this.cacheFor !== walk || this.cacheSim !== sim || this.cache.width !== this.canvas.width || this.cache.height !== this.canvas.height) {
      this.cacheFor = walk;
      this.cacheSim = sim;
      this.cache = document.createElement('canvas');
      this.cache.width = this.canvas.width;
      this.cache.height = this.canvas.height;
      const c = this.cache.getContext('2d');
      c.setTransform(dpr, 0, 0, dpr, 0, 0);
      this.drawCurves(c, w, h, walk, sim);
    }
    ctx.drawImage(this.cache, 0, 0, w, h);
    const t = this.app.t;
    ctx.save();
    ctx.strokeStyle = COLORS.cursor;
    ctx.lineWidth = 1;
    for (const f of this.frames) {
      const x = Math.round(f.px(t)) + 0.5;
      ctx.beginPath();
      ctx.moveTo(x, f.rect.top);
      ctx.lineTo(x, f.rect.top + f.rect.height);
      ctx.stroke();
    }
    ctx.restore();
  }

  drawCurves(ctx, w, h, walk, sim) {
    const { summary, verification } = walk;
    const failure = verification.first_failure;
    const b = summary.bounds;
    const t = words('plots');
    const l = words('legend');
    const left = 58;
    const right = 10;
    const ticksH = 16;
    const titleH = 14;
    const servo = verification.servo;
    const usable = [...new Set(servo.usable_torque_nm.filter((u) => u !== null))];
    // The joint whose speed limit is drawn: the failing joint, else the most loaded one.
    const limiting = failure?.joint ?? verification.servo_worst_first[0].joint;
    const speedLimit = walk.series(`${limiting}_speed_limit_rad_s`);
    const hasSpeedLimit = speedLimit.every(Number.isFinite);
    const stall = sim ? [...new Set(sim.joints.map((j) => j.limit_nm).filter((l) => l !== null))] : [];
    const maxTilt = this.app.plan.sim.max_pelvis_tilt_rad;
    const simPanels = sim ? [
      { range: symmetric([...sim.joints.map((j) => j.peak_torque_nm), ...stall]), title: t.sim_torque, sim: 'torque_nm' },
      {
        range: symmetric([maxTilt, ...['roll', 'pitch'].flatMap((a) => Array.from(sim.series(`pelvis_${a}_rad`), Math.abs))]),
        title: t.pelvis,
        sim: 'tilt',
      },
    ] : [];
    const panelH = (h - titleH) / (6 + simPanels.length);
    const tAxis = axis(0, summary.duration_s, Math.max(4, Math.floor((w - left) / 55)));
    const time = walk.series('t_s');
    const panels = [
      { range: b.x_m, title: t.x, axis: 'x' },
      { range: b.y_m, title: t.y, axis: 'y' },
      { range: b.joints_rad, title: t.angle, load: 'rad', degrees: true },
      { range: b.torque_nm, title: t.torque, load: 'torque_nm' },
      { range: b.speed_rad_s, title: t.speed, load: 'speed_rad_s' },
      { range: b.margin_m, title: t.margin, margins: true },
      ...simPanels,
    ];
    const fall = sim?.fall;
    const simTime = sim?.series('t_s');
    const fallEntry = fall ? [{ color: COLORS.fall, label: fill(l.falls, { t: fall.t_s.toFixed(3) }), dash: [2, 2] }] : [];
    // Each panel's legend, above it, in as many lines as the width needs.
    const legends = panels.map((p) => {
      if (p.sim === 'torque_nm') {
        return [
          { color: COLORS.axis, label: t.simulated },
          ...(stall.length ? [{ color: COLORS.bad, label: fill(t.stall, { torques: stall.map((u) => u.toFixed(3)).join(', ') }), dash: LIMIT_DASH }] : []),
          ...fallEntry,
        ];
      } else if (p.sim) {
        return [
          { color: COLORS.right, label: t.roll },
          { color: COLORS.left, label: t.pitch },
          { color: COLORS.bad, label: fill(t.threshold, { rad: maxTilt.toFixed(3) }), dash: LIMIT_DASH },
          ...fallEntry,
        ];
      } else if (p.axis) {
        return [
          { color: COLORS.zmpRef, label: `${l.zmp_ref} ${p.axis}`, dash: [5, 3] },
          { color: COLORS.zmp, label: `${l.zmp} ${p.axis}` },
          { color: COLORS.multibody, label: `${l.multibody} ${p.axis}` },
          { color: COLORS.com, label: `${l.com} ${p.axis}` },
        ];
      } else if (p.margins) {
        return [
          { color: COLORS.zmp, label: t.zmp_margin },
          { color: COLORS.multibody, label: t.multibody_margin },
          { color: COLORS.bad, label: t.required_margin, dash: [4, 3] },
          ...(failure ? [{ color: COLORS.bad, label: fill(l.failure, { t: failure.t_s.toFixed(3) }), dash: [6, 3] }] : []),
        ];
      } else if (p.load === 'rad') {
        return [
          ...jointColors(walk).map(([joint, color]) => ({ color, label: joint.replace('_', ' ') })),
          { color: COLORS.axis, label: t.right_leg },
          { color: COLORS.axis, label: t.left_leg, dash: LEFT_DASH },
        ];
      } else {
        // Short labels: one line on a phone too, where it fits.
        const failing = failure?.joint ? [{ color: COLORS.bad, label: fill(t.fails, { joint: jointWords(failure.joint) }) }] : [];
        const limits = p.load === 'torque_nm'
          ? usable.length ? [{ color: COLORS.bad, label: fill(t.usable, { torques: usable.map((u) => u.toFixed(3)).join(', ') }), dash: LIMIT_DASH }] : []
          : hasSpeedLimit ? [{ color: COLORS.bad, label: fill(t.limit, { joint: jointWords(limiting) }), dash: LIMIT_DASH }] : [];
        return [...limits, ...(limits.length ? failing : [{ color: COLORS.axis, label: t.ideal }])];
      }
    });
    this.frames = panels.map((p, n) => {
      const legendH = 6 + LEGEND_LINE * legendLines(ctx, w - left - right, legends[n]);
      const top = n * panelH + legendH;
      const rect = { left, top, width: w - left - right, height: panelH - legendH - ticksH };
      const frame = new Frame(rect, tAxis, axis(p.range[0], p.range[1], Math.max(3, Math.floor(rect.height / 20))));
      frame.legendH = legendH;
      return frame;
    });
    panels.forEach((p, n) => {
      const f = this.frames[n];
      f.drawAxes(ctx, n === panels.length - 1 ? t.time : '', p.title);
      if (p.degrees) {
        // Degrees beside the radians: each tick's angle at the right edge.
        ctx.save();
        ctx.font = '10px system-ui, sans-serif';
        ctx.fillStyle = COLORS.axis;
        ctx.textAlign = 'right';
        for (const t of ticks(f.yAxis)) ctx.fillText(degrees(t), f.rect.left + f.rect.width - 2, f.py(t) - 2);
        ctx.restore();
      }
      ctx.save();
      ctx.beginPath();
      ctx.rect(f.rect.left, f.rect.top, f.rect.width, f.rect.height);
      ctx.clip();
      // A series (one value per row) against time.
      const series = (values, color, lw, dash = []) => {
        ctx.strokeStyle = color;
        ctx.lineWidth = lw;
        ctx.setLineDash(dash);
        curve(ctx, f, time, values);
        ctx.setLineDash([]);
      };
      if (p.sim) {
        // The physics replay: against its own samples' times (it stops at a fall).
        const limitLine = (v) => {
          ctx.strokeStyle = COLORS.bad;
          ctx.lineWidth = 1.2;
          ctx.setLineDash(LIMIT_DASH);
          for (const sign of [1, -1]) {
            const y = Math.round(f.py(sign * v)) + 0.5;
            ctx.beginPath();
            ctx.moveTo(f.rect.left, y);
            ctx.lineTo(f.rect.left + f.rect.width, y);
            ctx.stroke();
          }
          ctx.setLineDash([]);
        };
        const simSeries = (values, color, lw, dash = []) => {
          ctx.strokeStyle = color;
          ctx.lineWidth = lw;
          ctx.setLineDash(dash);
          curve(ctx, f, simTime, values);
          ctx.setLineDash([]);
        };
        if (p.sim === 'torque_nm') {
          for (const u of stall) limitLine(u);
          for (const side of ['r', 'l']) {
            for (const [joint, color] of jointColors(walk)) {
              simSeries(sim.series(`${side}_${joint}_torque_nm`), color, 1.3, side === 'l' ? LEFT_DASH : []);
            }
          }
        } else {
          limitLine(maxTilt);
          simSeries(sim.series('pelvis_roll_rad'), COLORS.right, 1.5);
          simSeries(sim.series('pelvis_pitch_rad'), COLORS.left, 1.5);
        }
      } else if (p.axis) {
        const a = p.axis === 'x' ? 0 : 1;
        series(walk.track('zmp_ref')[a], COLORS.zmpRef, 2, [5, 3]);
        series(walk.track('zmp')[a], COLORS.zmp, 1.5);
        series(walk.track('multibody')[a], COLORS.multibody, 1.5);
        series(walk.track('com')[a], COLORS.com, 1.5);
      } else if (p.margins) {
        // The required margin: the verdict wants the multi-mass ZMP above this line.
        const y = Math.round(f.py(verification.min_margin_m)) + 0.5;
        ctx.strokeStyle = COLORS.bad;
        ctx.lineWidth = 1;
        ctx.setLineDash([4, 3]);
        ctx.beginPath();
        ctx.moveTo(f.rect.left, y);
        ctx.lineTo(f.rect.left + f.rect.width, y);
        ctx.stroke();
        ctx.setLineDash([]);
        series(walk.series('margin_m'), COLORS.zmp, 1.5);
        series(walk.series('multibody_margin_m'), COLORS.multibody, 1.5);
        if (failure) {
          ctx.beginPath();
          ctx.arc(f.px(failure.t_s), f.py(failure.margin_m), 4, 0, 2 * Math.PI);
          ctx.fillStyle = COLORS.bad;
          ctx.fill();
        }
      } else {
        // ± a limit, dashed.
        const limit = (values) => {
          ctx.strokeStyle = COLORS.bad;
          ctx.lineWidth = 1.2;
          ctx.setLineDash(LIMIT_DASH);
          for (const sign of [1, -1]) curve(ctx, f, time, values.map((v) => sign * v));
          ctx.setLineDash([]);
        };
        if (p.load === 'torque_nm') {
          for (const u of usable) limit(time.map(() => u));
        } else if (p.load === 'speed_rad_s' && hasSpeedLimit) {
          limit(speedLimit);
        }
        for (const side of ['r', 'l']) {
          for (const [joint, color] of jointColors(walk)) {
            const name = `${side}_${joint}`;
            const lw = p.load !== 'rad' && name === failure?.joint ? 2.6 : 1.3;
            series(walk.series(`${name}_${p.load}`), color, lw, side === 'l' ? LEFT_DASH : []);
          }
        }
        // The overloaded value at the servo's first failure.
        const over = { torque_limit: 'torque_nm', speed_limit: 'speed_rad_s' }[failure?.cause];
        if (over === p.load) {
          ctx.beginPath();
          ctx.arc(f.px(failure.t_s), f.py(failure[over]), 4, 0, 2 * Math.PI);
          ctx.fillStyle = COLORS.bad;
          ctx.fill();
        }
      }
      if (failure) {
        // The first failure of the verdict, through every panel.
        const fx = Math.round(f.px(failure.t_s)) + 0.5;
        ctx.strokeStyle = COLORS.bad;
        ctx.lineWidth = 2;
        ctx.setLineDash([6, 3]);
        ctx.beginPath();
        ctx.moveTo(fx, f.rect.top);
        ctx.lineTo(fx, f.rect.top + f.rect.height);
        ctx.stroke();
        ctx.setLineDash([]);
      }
      if (fall) {
        // The physics replay's fall, through every panel.
        const fx = Math.round(f.px(fall.t_s)) + 0.5;
        ctx.strokeStyle = COLORS.fall;
        ctx.lineWidth = 2;
        ctx.setLineDash([2, 2]);
        ctx.beginPath();
        ctx.moveTo(fx, f.rect.top);
        ctx.lineTo(fx, f.rect.top + f.rect.height);
        ctx.stroke();
        ctx.setLineDash([]);
      }
      ctx.restore();
      legend(ctx, left, f.rect.top - f.legendH + LEGEND_LINE / 2 + 2, legends[n], w - left - right);
    });
  }
}
