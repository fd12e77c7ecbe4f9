// The top-view footprint editor: draws the footprints (sole rectangles from Rust, turned by
// their yaw) with a heading arrow each, the ZMP reference, the model ZMP, the multi-mass ZMP, the
// COM path, the robot's hips and heading at the current time, the support area of the current
// phase and the verdict with its first failure (where the multi-mass ZMP fails, on the support
// area it fails), with a physics replay of the plan (sim.js) the simulated pelvis path and the
// soles where they really landed, and turns mouse gestures into edits of the plan
// (app.addFootprint / moveFootprint / rotateFootprint / select / commit). A click never changes
// the plan: on a foot it selects it, on the ground it deselects. Adding a footprint is a gesture
// of its own, a double-click on the ground: it works with a mouse, a touchpad and a touch screen
// alike (no key to hold), and a stray click cannot add a footprint the plan then refuses. With
// hip yaw joints (robot.hip_yaw) each footprint has a rotate handle at its arrow's tip: dragging
// it turns the footprint to face the pointer. On a touch screen the same gestures are taps and
// one finger's drags, and two fingers pinch to zoom (and pan with their midpoint).
// World frame: x forward to the right of the screen, y left upwards; view = centre + px per metre.
import { editor_hints } from './pkg/zmpwalk.js';
import { soles } from './adapter.js';
import { COLORS, LEGEND_LINE, axis, ticks, tickLabel, fitCanvas, legend, legendLines } from './draw.js';
import { fill, words } from './words.js';

const DRAG_THRESHOLD_PX = 4;
/** A heading arrow's length, of the foot length; the rotate handle sits at its tip. */
const ARROW = 0.75;
/** The rotate handle's radius and the distance a press may miss it by [px]. */
const HANDLE_PX = 5;
const HANDLE_HIT_PX = 9;
/** The least room between a sole and the top view's sides and bottom when the view follows the
 * plan [px]; at the top the legend's lines come first. */
const FOLLOW_MARGIN_PX = 16;
/** The view's scale range [px per m]. */
const MIN_SCALE = 40;
const MAX_SCALE = 20000;

/** The editor's hint (the core's words) in `el`, for the pointer the page has: a touch screen's
 * gestures where the primary pointer is coarse, else the mouse's and the keyboard's. */
export function showEditorHint(el) {
  const coarse = matchMedia('(pointer: coarse)');
  const show = () => {
    const hints = editor_hints();
    // `*…*` in bold, `[…]` a key.
    const parts = (coarse.matches ? hints.touch : hints.mouse).split(/(\*[^*]+\*|\[[^\]]+\])/);
    el.replaceChildren(...parts.map((part) => {
      if (!/^[*[]/.test(part)) return part;
      const b = document.createElement(part[0] === '*' ? 'b' : 'kbd');
      b.textContent = part.slice(1, -1);
      return b;
    }));
  };
  show();
  coarse.addEventListener('change', show);
}

export class Editor {
  constructor(canvas, app) {
    this.canvas = canvas;
    this.app = app;
    this.view = { cx: 0.2, cy: 0, scale: 1200 };
    this.gesture = null;
    /** The pointers on the canvas (pointerId → [x, y] px): a second one starts a pinch. */
    this.pointers = new Map();
    canvas.addEventListener('pointerdown', (e) => this.down(e));
    canvas.addEventListener('pointermove', (e) => this.move(e));
    canvas.addEventListener('pointerup', (e) => this.up(e));
    canvas.addEventListener('pointercancel', (e) => this.cancel(e));
    canvas.addEventListener('dblclick', (e) => this.doubleClick(e));
    canvas.addEventListener('wheel', (e) => this.wheel(e), { passive: false });
  }

  /** Centres and scales the view on a ground area [x_min, x_max, y_min, y_max] (m). */
  fit([x0, x1, y0, y1]) {
    const w = this.canvas.clientWidth;
    const h = this.canvas.clientHeight;
    const margin = 0.06;
    this.view.cx = (x0 + x1) / 2;
    this.view.cy = (y0 + y1) / 2;
    this.view.scale = Math.min(w / (x1 - x0 + 2 * margin), h / (y1 - y0 + 2 * margin));
  }

  /** After an edit (never during a gesture: a dragged foot stays under the pointer), the view
   * follows the plan: when a sole reaches outside it, the view pans the least that brings every
   * sole in with room around it, and zooms out only when they do not fit at the user's scale.
   * An edit that leaves every sole in view moves nothing. `top` is the room the legend takes
   * [px]. */
  follow(top) {
    const { footprints, robot } = this.app.plan;
    const key = JSON.stringify([footprints, robot.foot_length_m, robot.foot_width_m]);
    if (this.gesture || key === this.followed) return;
    this.followed = key;
    const corners = this.soles().flat();
    const [w, h] = [this.canvas.clientWidth, this.canvas.clientHeight];
    const out = ([x, y]) => {
      const [sx, sy] = this.toScreen(x, y);
      return sx < 0 || sx > w || sy < 0 || sy > h;
    };
    if (!corners.some(out)) return;
    const m = FOLLOW_MARGIN_PX;
    // Per axis: the soles' extent [lo, hi] (m), the view's size and the room at each end [px].
    const axes = [
      { lo: Math.min(...corners.map((c) => c[0])), hi: Math.max(...corners.map((c) => c[0])), size: w, room: [m, m] },
      { lo: Math.min(...corners.map((c) => c[1])), hi: Math.max(...corners.map((c) => c[1])), size: h, room: [m, top] },
    ];
    const scale = Math.min(this.view.scale, ...axes.map((a) => (a.size - a.room[0] - a.room[1]) / (a.hi - a.lo)));
    // The centre within the span that shows [lo, hi] with its room at each end (screen y points
    // down: the top of the view is the y axis's high end).
    const centre = (c, a) => {
      const least = a.hi - (a.size / 2 - a.room[1]) / scale;
      const most = a.lo + (a.size / 2 - a.room[0]) / scale;
      return Math.min(most, Math.max(least, c));
    };
    this.view = { cx: centre(this.view.cx, axes[0]), cy: centre(this.view.cy, axes[1]), scale };
  }

  toScreen(x, y) {
    const { cx, cy, scale } = this.view;
    return [this.canvas.clientWidth / 2 + (x - cx) * scale, this.canvas.clientHeight / 2 - (y - cy) * scale];
  }

  toWorld(px, py) {
    const { cx, cy, scale } = this.view;
    return [cx + (px - this.canvas.clientWidth / 2) / scale, cy - (py - this.canvas.clientHeight / 2) / scale];
  }

  /** Sole corners of every footprint of the plan being edited. */
  soles() {
    const { footprints, robot } = this.app.plan;
    return soles(footprints, robot.foot_length_m, robot.foot_width_m);
  }

  /** Index of the topmost footprint whose sole contains the world point, or null. A sole's
   * corners go counter-clockwise: the point is inside when it is left of every edge. */
  hit(x, y) {
    const s = this.soles();
    const left = (a, b) => (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) >= 0;
    for (let i = s.length - 1; i >= 0; i--) {
      if (s[i].every((c, k) => left(c, s[i][(k + 1) % s[i].length]))) return i;
    }
    return null;
  }

  /** Whether the footprints can turn: the robot has hip yaw joints. */
  turnable() {
    return this.app.plan.robot.hip_yaw === true;
  }

  /** A footprint's heading arrow: its tip in world coordinates (the rotate handle's centre). */
  arrowTip(f) {
    const yaw = f.yaw_rad ?? 0;
    const len = ARROW * this.app.plan.robot.foot_length_m;
    return [f.x_m + len * Math.cos(yaw), f.y_m + len * Math.sin(yaw)];
  }

  /** Index of the topmost footprint whose rotate handle is at the screen point, or null. */
  hitHandle(px, py) {
    if (!this.turnable()) return null;
    const { footprints } = this.app.plan;
    for (let i = footprints.length - 1; i >= 0; i--) {
      const [hx, hy] = this.toScreen(...this.arrowTip(footprints[i]));
      if (Math.hypot(hx - px, hy - py) <= HANDLE_HIT_PX) return i;
    }
    return null;
  }

  down(e) {
    if (e.button !== 0) return;
    this.canvas.focus();
    this.canvas.setPointerCapture(e.pointerId);
    this.pointers.set(e.pointerId, [e.offsetX, e.offsetY]);
    if (this.pointers.size === 2) {
      this.pinch();
      return;
    }
    if (this.pointers.size > 2) return;
    const [x, y] = this.toWorld(e.offsetX, e.offsetY);
    const handle = this.hitHandle(e.offsetX, e.offsetY);
    const index = handle ?? this.hit(x, y);
    const f = index === null ? null : this.app.plan.footprints[index];
    this.gesture = {
      start: [e.offsetX, e.offsetY],
      moved: false,
      editing: false,
      index,
      rotating: handle !== null,
      grab: f ? [x - f.x_m, y - f.y_m] : null,
      view: { ...this.view },
    };
    if (index !== null) this.app.select(index);
  }

  /** A second finger down: the gesture becomes a pinch (a drag of the first ends here, as it
   * was). The ground point under the fingers' midpoint stays under it; their spread zooms. */
  pinch() {
    if (this.gesture?.editing) this.endEdit();
    this.canvas.classList.remove('dragging');
    const [a, b] = [...this.pointers.values()];
    const mid = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
    this.gesture = { pinch: { at: this.toWorld(...mid), spread: Math.hypot(a[0] - b[0], a[1] - b[1]), scale: this.view.scale } };
  }

  move(e) {
    if (this.pointers.has(e.pointerId)) this.pointers.set(e.pointerId, [e.offsetX, e.offsetY]);
    const g = this.gesture;
    if (g?.pinch) {
      if (this.pointers.size !== 2) return;
      const [a, b] = [...this.pointers.values()];
      const spread = Math.hypot(a[0] - b[0], a[1] - b[1]);
      this.zoom(g.pinch.scale * (spread / Math.max(1, g.pinch.spread)), g.pinch.at, (a[0] + b[0]) / 2, (a[1] + b[1]) / 2);
      return;
    }
    if (!g) {
      const [x, y] = this.toWorld(e.offsetX, e.offsetY);
      const cursor = this.hitHandle(e.offsetX, e.offsetY) !== null ? 'alias' : this.hit(x, y) === null ? '' : 'grab';
      this.canvas.style.cursor = cursor;
      return;
    }
    const dx = e.offsetX - g.start[0];
    const dy = e.offsetY - g.start[1];
    if (!g.moved && Math.hypot(dx, dy) < DRAG_THRESHOLD_PX) return;
    g.moved = true;
    if (g.index !== null) {
      this.canvas.classList.add('dragging');
      const [x, y] = this.toWorld(e.offsetX, e.offsetY);
      if (g.rotating) {
        const f = this.app.plan.footprints[g.index];
        this.app.rotateFootprint(g.index, Math.atan2(y - f.y_m, x - f.x_m), !g.editing);
      } else {
        this.app.moveFootprint(g.index, x - g.grab[0], y - g.grab[1], !g.editing);
      }
      g.editing = true;
    } else {
      this.view.cx = g.view.cx - dx / this.view.scale;
      this.view.cy = g.view.cy + dy / this.view.scale;
      this.app.requestDraw();
    }
  }

  /** The end of a footprint's drag: the plan saved (the drag is one undo step), and the drawings
   * it left behind off screen painted. */
  endEdit() {
    this.app.commit();
    this.app.requestDraw();
  }

  /** Whether a footprint is being dragged (main.js then paints only the drawings on screen). */
  get dragging() {
    return this.gesture?.editing === true;
  }

  up(e) {
    this.pointers.delete(e.pointerId);
    const g = this.gesture;
    if (!g) return;
    this.gesture = null;
    // A pinch ends with its first finger up; the other's drag does nothing.
    if (g.pinch) return;
    this.canvas.classList.remove('dragging');
    // Where a click ended, to the fraction of a pixel (a dblclick event's offsets are whole).
    this.clickAt = g.moved ? null : [e.offsetX, e.offsetY];
    if (g.editing) {
      this.endEdit();
    } else if (!g.moved && g.index === null && this.app.selected !== null) {
      this.app.select(null);
    }
  }

  /** A double-click on the ground adds a footprint there. */
  doubleClick(e) {
    const [x, y] = this.toWorld(...(this.clickAt ?? [e.offsetX, e.offsetY]));
    if (this.hit(x, y) === null) this.app.addFootprint(x, y);
  }

  cancel(e) {
    this.pointers.delete(e.pointerId);
    if (this.gesture?.editing) this.endEdit();
    this.gesture = null;
    this.canvas.classList.remove('dragging');
  }

  wheel(e) {
    e.preventDefault();
    const factor = Math.exp(-e.deltaY * 0.0015);
    this.zoom(this.view.scale * factor, this.toWorld(e.offsetX, e.offsetY), e.offsetX, e.offsetY);
  }

  /** The view at `scale` (within its range) with the ground point `at` at the screen point
   * (px, py). */
  zoom(scale, [x, y], px, py) {
    this.view.scale = Math.min(MAX_SCALE, Math.max(MIN_SCALE, scale));
    this.view.cx = x - (px - this.canvas.clientWidth / 2) / this.view.scale;
    this.view.cy = y + (py - this.canvas.clientHeight / 2) / this.view.scale;
    this.app.requestDraw();
  }

  draw() {
    const { ctx, w, h } = fitCanvas(this.canvas);
    ctx.clearRect(0, 0, w, h);
    this.follow((this.legendY ?? 12) + FOLLOW_MARGIN_PX);
    // The grid (below) and the legend and scale bar (on top) change only with the view; they are
    // drawn once into off-screen layers, so that a drag repaints only what moves.
    const { under, over } = this.layers(w, h);
    ctx.drawImage(under, 0, 0, w, h);
    const walk = this.app.walk;
    const k = this.app.row();
    this.drawFootprints(ctx);
    if (walk) this.drawSupport(ctx, walk, k);
    if (walk) this.drawPaths(ctx, walk, k);
    const sim = this.app.sim.current;
    if (sim) this.drawSim(ctx, sim, k);
    if (walk) this.drawRobot(ctx, walk, k);
    this.drawHeadings(ctx);
    this.drawLabels(ctx);
    if (walk) this.drawVerdict(ctx, walk, w);
    ctx.drawImage(over, 0, 0, w, h);
    if (this.app.error && walk) {
      ctx.fillStyle = COLORS.bad;
      ctx.font = '600 12px system-ui, sans-serif';
      ctx.textAlign = 'right';
      ctx.fillText(words('legend').refused, w - 10, this.legendY + 20);
    }
  }

  /** The view-dependent layers, redrawn when the canvas size or the view changes. */
  layers(w, h) {
    const key = [this.canvas.width, this.canvas.height, this.view.cx, this.view.cy, this.view.scale].join();
    if (this.layerKey !== key) {
      const dpr = this.canvas.width / w;
      const layer = () => {
        const c = document.createElement('canvas');
        c.width = this.canvas.width;
        c.height = this.canvas.height;
        const cx = c.getContext('2d');
        cx.setTransform(dpr, 0, 0, dpr, 0, 0);
        return [c, cx];
      };
      const [under, u] = layer();
      const [over, o] = layer();
      const t = words('legend');
      const entries = [
        { color: COLORS.zmpRef, label: t.zmp_ref, dash: [5, 3] },
        { color: COLORS.zmp, label: t.zmp },
        { color: COLORS.multibody, label: t.multibody },
        { color: COLORS.com, label: t.com },
        { color: COLORS.supportEdge, label: t.support },
        { color: COLORS.text, label: t.hips },
        { color: COLORS.right, label: t.right_foot },
        { color: COLORS.left, label: t.left_foot },
      ];
      // The middle of the legend's last line (it takes two or three on a phone): what is drawn
      // under it starts below.
      this.legendY = 12 + (legendLines(o, w - 20, entries) - 1) * LEGEND_LINE;
      const step = this.drawGrid(u, w, h);
      legend(o, 10, 12, entries, w - 20);
      this.drawScaleBar(o, w, h, step);
      this.cachedLayers = { under, over };
      this.layerKey = key;
    }
    return this.cachedLayers;
  }

  drawGrid(ctx, w, h) {
    const [x0, y1] = this.toWorld(0, 0);
    const [x1, y0] = this.toWorld(w, h);
    const ax = axis(x0, x1, Math.max(2, Math.floor(w / 60)));
    const ay = { ...axis(y0, y1, Math.max(2, Math.floor(h / 60))), step: ax.step };
    ay.min = Math.floor(y0 / ax.step) * ax.step;
    ay.max = Math.ceil(y1 / ax.step) * ax.step;
    ctx.save();
    ctx.lineWidth = 1;
    ctx.font = '10px system-ui, sans-serif';
    ctx.fillStyle = COLORS.axis;
    for (const t of ticks(ax)) {
      const [px] = this.toScreen(t, 0);
      ctx.strokeStyle = Math.abs(t) < ax.step / 2 ? COLORS.gridMajor : COLORS.grid;
      ctx.beginPath();
      ctx.moveTo(Math.round(px) + 0.5, 0);
      ctx.lineTo(Math.round(px) + 0.5, h);
      ctx.stroke();
      ctx.textAlign = 'left';
      ctx.fillText(tickLabel(t, ax.step), px + 2, h - 4);
    }
    for (const t of ticks(ay)) {
      const [, py] = this.toScreen(0, t);
      ctx.strokeStyle = Math.abs(t) < ax.step / 2 ? COLORS.gridMajor : COLORS.grid;
      ctx.beginPath();
      ctx.moveTo(0, Math.round(py) + 0.5);
      ctx.lineTo(w, Math.round(py) + 0.5);
      ctx.stroke();
      ctx.textAlign = 'right';
      ctx.fillText(tickLabel(t, ax.step), w - 4, py - 2);
    }
    ctx.fillStyle = COLORS.text;
    ctx.textAlign = 'left';
    ctx.fillText('x [m] →', 6, h - 16);
    ctx.fillText('↑ y [m]', 6, this.legendY + 18);
    ctx.restore();
    return ax.step;
  }

  drawScaleBar(ctx, w, h, step) {
    const len = step * this.view.scale;
    const x = w - 24 - len;
    const y = h - 22;
    ctx.save();
    ctx.strokeStyle = COLORS.text;
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x, y - 4);
    ctx.lineTo(x, y);
    ctx.lineTo(x + len, y);
    ctx.lineTo(x + len, y - 4);
    ctx.stroke();
    ctx.fillStyle = COLORS.text;
    ctx.font = '11px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.fillText(`${tickLabel(step, step)} m`, x + len / 2, y - 6);
    ctx.restore();
  }

  drawSupport(ctx, walk, k) {
    ctx.save();
    this.tracePolygon(ctx, walk, walk.phase(k));
    ctx.fillStyle = COLORS.support;
    ctx.fill();
    ctx.strokeStyle = COLORS.supportEdge;
    ctx.lineWidth = 2.5;
    ctx.stroke();
    ctx.restore();
  }

  /** A path around the support polygon of a phase. */
  tracePolygon(ctx, walk, phase) {
    ctx.beginPath();
    walk.supportPolygon(phase).forEach(([x, y], i) => {
      const [sx, sy] = this.toScreen(x, y);
      if (i === 0) ctx.moveTo(sx, sy);
      else ctx.lineTo(sx, sy);
    });
    ctx.closePath();
  }

  drawFootprints(ctx) {
    const { footprints } = this.app.plan;
    const s = this.soles();
    const bad = this.app.error?.footprint;
    ctx.save();
    footprints.forEach((f, i) => {
      const color = f.side === 'left' ? COLORS.left : COLORS.right;
      ctx.beginPath();
      s[i].forEach(([x, y], c) => {
        const [sx, sy] = this.toScreen(x, y);
        if (c === 0) ctx.moveTo(sx, sy);
        else ctx.lineTo(sx, sy);
      });
      ctx.closePath();
      ctx.globalAlpha = 0.55;
      ctx.fillStyle = i === bad ? COLORS.bad : color;
      ctx.fill();
      ctx.globalAlpha = 1;
      ctx.lineWidth = i === this.app.selected ? 3 : 1.5;
      ctx.strokeStyle = i === bad ? COLORS.bad : i === this.app.selected ? COLORS.text : color;
      ctx.setLineDash(i === bad ? [4, 3] : []);
      ctx.stroke();
      ctx.setLineDash([]);
    });
    ctx.restore();
  }

  /** Each footprint's heading arrow, and with hip yaw its rotate handle at the tip. */
  drawHeadings(ctx) {
    const turnable = this.turnable();
    ctx.save();
    ctx.lineWidth = 1.5;
    this.app.plan.footprints.forEach((f, i) => {
      const color = f.side === 'left' ? COLORS.left : COLORS.right;
      const yaw = f.yaw_rad ?? 0;
      const [cx, cy] = this.toScreen(f.x_m, f.y_m);
      const [tx, ty] = this.toScreen(...this.arrowTip(f));
      // Screen y points down: the arrow's screen angle is −yaw.
      const head = (a) => [tx - 6 * Math.cos(-yaw + a), ty - 6 * Math.sin(-yaw + a)];
      ctx.strokeStyle = color;
      ctx.beginPath();
      ctx.moveTo(cx, cy);
      ctx.lineTo(tx, ty);
      ctx.moveTo(...head(0.5));
      ctx.lineTo(tx, ty);
      ctx.lineTo(...head(-0.5));
      ctx.stroke();
      if (turnable) {
        ctx.beginPath();
        ctx.arc(tx, ty, HANDLE_PX, 0, 2 * Math.PI);
        ctx.fillStyle = i === this.app.selected ? color : '#fff';
        ctx.fill();
        ctx.stroke();
      }
    });
    ctx.restore();
  }

  /** The robot at the current time: the line between its hips and the pelvis's heading. */
  drawRobot(ctx, walk, k) {
    const [rh, lh, pelvis] = ['r_hip', 'l_hip', 'pelvis'].map((p) => walk.point(p, k));
    const yaw = walk.has('pelvis_yaw_rad') ? walk.series('pelvis_yaw_rad')[k] : 0;
    const len = ARROW * this.app.plan.robot.foot_length_m;
    const [ax, ay] = this.toScreen(pelvis[0], pelvis[1]);
    const [bx, by] = this.toScreen(pelvis[0] + len * Math.cos(yaw), pelvis[1] + len * Math.sin(yaw));
    ctx.save();
    ctx.strokeStyle = COLORS.text;
    ctx.lineWidth = 3;
    ctx.lineCap = 'round';
    ctx.beginPath();
    ctx.moveTo(...this.toScreen(rh[0], rh[1]));
    ctx.lineTo(...this.toScreen(lh[0], lh[1]));
    ctx.moveTo(ax, ay);
    ctx.lineTo(bx, by);
    ctx.stroke();
    ctx.restore();
  }

  /** Footprint numbers, on top of the paths. */
  drawLabels(ctx) {
    ctx.save();
    ctx.font = '600 12px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.lineWidth = 3;
    ctx.strokeStyle = 'rgba(255, 255, 255, 0.85)';
    this.app.plan.footprints.forEach((f, i) => {
      const [cx, cy] = this.toScreen(f.x_m, f.y_m);
      const dy = f.side === 'left' ? 12 : -12; // beside the ZMP point at the foot's centre
      ctx.fillStyle = f.side === 'left' ? COLORS.left : COLORS.right;
      // Numbered from 1, as the core's messages name footprints ("footprint 1").
      ctx.strokeText(String(i + 1), cx, cy + dy);
      ctx.fillText(String(i + 1), cx, cy + dy);
    });
    ctx.restore();
  }

  drawPaths(ctx, walk, k) {
    // Tracks mapped with the screen position of the world origin taken once: toScreen reads the
    // canvas size, and per point that costs more than the stroke while a footprint is dragged.
    const [ox, oy] = this.toScreen(0, 0);
    const scale = this.view.scale;
    const path = ([xs, ys], color, dash, lineWidth) => {
      ctx.strokeStyle = color;
      ctx.lineWidth = lineWidth;
      ctx.setLineDash(dash);
      ctx.beginPath();
      ctx.moveTo(ox + xs[0] * scale, oy - ys[0] * scale);
      for (let i = 1; i < xs.length; i++) ctx.lineTo(ox + xs[i] * scale, oy - ys[i] * scale);
      ctx.stroke();
      ctx.setLineDash([]);
    };
    const dot = ([xs, ys], color, r) => {
      ctx.beginPath();
      ctx.arc(ox + xs[k] * scale, oy - ys[k] * scale, r, 0, 2 * Math.PI);
      ctx.fillStyle = color;
      ctx.fill();
      ctx.strokeStyle = '#fff';
      ctx.lineWidth = 1.5;
      ctx.stroke();
    };
    const [zmpRef, zmp, multibody, com] = ['zmp_ref', 'zmp', 'multibody', 'com'].map((t) => walk.track(t));
    ctx.save();
    path(zmpRef, COLORS.zmpRef, [5, 3], 2);
    path(zmp, COLORS.zmp, [], 1.5);
    path(multibody, COLORS.multibody, [], 1.5);
    path(com, COLORS.com, [], 2);
    dot(zmpRef, COLORS.zmpRef, 4);
    dot(zmp, COLORS.zmp, 4);
    dot(multibody, COLORS.multibody, 4);
    dot(com, COLORS.com, 5);
    ctx.restore();
  }

  /** The physics replay: each sole where it touched down (outlined, at the robot's foot size)
   * and the simulated pelvis path up to the replay's end, with the pelvis at row `k`. */
  drawSim(ctx, sim, k) {
    const { robot } = this.app.plan;
    const landings = sim.landings();
    const rects = soles(landings, robot.foot_length_m, robot.foot_width_m);
    ctx.save();
    ctx.lineWidth = 1.5;
    ctx.setLineDash([3, 2]);
    landings.forEach((l, i) => {
      ctx.strokeStyle = l.side === 'l' ? COLORS.left : COLORS.right;
      ctx.beginPath();
      rects[i].forEach(([x, y], c) => {
        const [sx, sy] = this.toScreen(x, y);
        if (c === 0) ctx.moveTo(sx, sy);
        else ctx.lineTo(sx, sy);
      });
      ctx.closePath();
      ctx.stroke();
    });
    ctx.setLineDash([]);
    const [xs, ys] = [sim.series('pelvis_x_m'), sim.series('pelvis_y_m')];
    ctx.strokeStyle = COLORS.sim;
    ctx.lineWidth = 2;
    ctx.beginPath();
    for (let i = 0; i < xs.length; i++) {
      const [sx, sy] = this.toScreen(xs[i], ys[i]);
      if (i === 0) ctx.moveTo(sx, sy);
      else ctx.lineTo(sx, sy);
    }
    ctx.stroke();
    const j = sim.sample(k);
    const [px, py] = this.toScreen(xs[j], ys[j]);
    ctx.beginPath();
    ctx.arc(px, py, 5, 0, 2 * Math.PI);
    ctx.fillStyle = COLORS.sim;
    ctx.fill();
    ctx.strokeStyle = '#fff';
    ctx.stroke();
    const fall = sim.fall;
    if (fall) {
      const [fx, fy] = this.toScreen(xs.at(-1), ys.at(-1));
      ctx.strokeStyle = COLORS.fall;
      ctx.lineWidth = 2.5;
      ctx.beginPath();
      ctx.moveTo(fx - 7, fy - 7);
      ctx.lineTo(fx + 7, fy + 7);
      ctx.moveTo(fx + 7, fy - 7);
      ctx.lineTo(fx - 7, fy + 7);
      ctx.stroke();
    }
    legend(ctx, 10, 44, [
      { color: COLORS.sim, label: words('legend').sim_pelvis },
      { color: COLORS.axis, label: words('legend').soles, dash: [3, 2] },
      ...(fall ? [{ color: COLORS.fall, label: fill(words('legend').falls, { t: fall.t_s.toFixed(3) }) }] : []),
    ]);
    ctx.restore();
  }

  /** The verdict (top right) and, for an unstable walk, its first failure: the support area it
   * fails on (dashed) and a marker at the multi-mass ZMP there, with its time. */
  drawVerdict(ctx, walk, w) {
    const f = walk.verification.first_failure;
    const dpr = this.canvas.width / w;
    if (!this.app.error) {
      const text = walk.summary.verdict_headline;
      const b = this.textBox('verdict', text, f ? COLORS.bad : COLORS.good, dpr);
      ctx.drawImage(b.canvas, w - 4 - b.w, this.legendY + 10, b.w, b.h);
    }
    if (!f) return;
    ctx.save();
    this.tracePolygon(ctx, walk, walk.verification.failure_phase);
    ctx.strokeStyle = COLORS.bad;
    ctx.lineWidth = 2;
    ctx.setLineDash([6, 4]);
    ctx.stroke();
    ctx.setLineDash([]);
    const [x, y] = this.toScreen(f.zmp_m[0], f.zmp_m[1]);
    ctx.beginPath();
    ctx.arc(x, y, 9, 0, 2 * Math.PI);
    ctx.moveTo(x - 13, y);
    ctx.lineTo(x + 13, y);
    ctx.moveTo(x, y - 13);
    ctx.lineTo(x, y + 13);
    ctx.stroke();
    ctx.beginPath();
    ctx.arc(x, y, 4, 0, 2 * Math.PI);
    ctx.fillStyle = COLORS.bad;
    ctx.fill();
    ctx.restore();
    const b = this.textBox('failure', fill(words('legend').failure, { t: f.t_s.toFixed(3) }), COLORS.bad, dpr);
    ctx.drawImage(b.canvas, x + 10, y - 28, b.w, b.h);
  }

  /** A line of bold text on a white box, drawn once per slot and text into a small off-screen
   * canvas: while a footprint is dragged the top view repaints every frame, and text is slow. */
  textBox(slot, text, color, dpr) {
    this.boxes ??= new Map();
    const key = `${text}|${color}|${dpr}`;
    const cached = this.boxes.get(slot);
    if (cached?.key === key) return cached;
    const font = '600 12px system-ui, sans-serif';
    const canvas = document.createElement('canvas');
    const c = canvas.getContext('2d');
    c.font = font;
    const w = Math.ceil(c.measureText(text).width) + 10;
    const h = 17;
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
    c.setTransform(dpr, 0, 0, dpr, 0, 0);
    c.fillStyle = 'rgba(255, 255, 255, 0.9)';
    c.fillRect(0, 0, w, h);
    c.font = font;
    c.fillStyle = color;
    c.fillText(text, 5, 13);
    const box = { key, canvas, w, h };
    this.boxes.set(slot, box);
    return box;
  }
}
