// Canvas helpers shared by the editor, the plots and the stick figure: device-pixel sizing,
// colours, and drawing an axis whose round ticks come from Rust (nice_axis).
import { niceAxis } from './adapter.js';

export const COLORS = {
  right: '#c0392b',
  left: '#2471a3',
  zmpRef: '#e67e22',
  zmp: '#1e8449',
  multibody: '#0097a7', // the multi-mass ZMP (verification)
  com: '#6c3483',
  support: 'rgba(30, 132, 73, 0.16)',
  supportEdge: 'rgba(30, 132, 73, 0.7)',
  grid: '#eceef1',
  gridMajor: '#d5d9de',
  axis: '#59636e',
  text: '#1f2328',
  bad: '#e00000', // a refused footprint, the first failure of the verdict
  good: '#1a7f37',
  cursor: '#111',
  fall: '#7b1fa2', // the physics replay's fall (sim.js)
  sim: '#111', // the simulated robot: its pelvis path, its soles, its stick figure
};

/** Whether the canvas's pixels are those of its box on screen (as fitCanvas last made them). */
export function fitted(canvas) {
  const dpr = window.devicePixelRatio || 1;
  return canvas.width === Math.round(canvas.clientWidth * dpr) && canvas.height === Math.round(canvas.clientHeight * dpr);
}

/** Sizes the canvas's backing store to its CSS box at the device pixel ratio. */
export function fitCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth;
  const h = canvas.clientHeight;
  if (!fitted(canvas)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  return { ctx, w, h };
}

/** Round ticks over [lo, hi]: { min, max, step } from Rust. */
export function axis(lo, hi, maxTicks) {
  return niceAxis(lo, hi, maxTicks);
}

/** Tick values of an axis (min, min + step, … max). */
export function ticks(a) {
  const n = Math.round((a.max - a.min) / a.step);
  return Array.from({ length: n + 1 }, (_, i) => a.min + i * a.step);
}

/** A tick label with as many decimals as the step needs. */
export function tickLabel(v, step) {
  const decimals = Math.max(0, Math.ceil(-Math.log10(step) - 1e-9));
  return (Math.abs(v) < step / 2 ? 0 : v).toFixed(decimals);
}

/** Strokes the curve of `ys` against `xs` (equal-length arrays) in a frame. */
export function curve(ctx, frame, xs, ys) {
  // The frame's linear maps, written out: this runs for every point of every curve.
  const { left, top, width, height } = frame.rect;
  const [x0, y0] = [frame.xAxis.min, frame.yAxis.min];
  const kx = width / (frame.xAxis.max - x0);
  const ky = height / (frame.yAxis.max - y0);
  ctx.beginPath();
  ctx.moveTo(left + (xs[0] - x0) * kx, top + height - (ys[0] - y0) * ky);
  for (let i = 1; i < xs.length; i++) ctx.lineTo(left + (xs[i] - x0) * kx, top + height - (ys[i] - y0) * ky);
  ctx.stroke();
}

/** A plot frame: rectangle in pixels plus the data axes, with metre/second → pixel maps. */
export class Frame {
  constructor(rect, xAxis, yAxis) {
    this.rect = rect;
    this.xAxis = xAxis;
    this.yAxis = yAxis;
  }
  px(x) {
    const { left, width } = this.rect;
    return left + ((x - this.xAxis.min) / (this.xAxis.max - this.xAxis.min)) * width;
  }
  py(y) {
    const { top, height } = this.rect;
    return top + height - ((y - this.yAxis.min) / (this.yAxis.max - this.yAxis.min)) * height;
  }
  /** Data x of a pixel column. */
  x(px) {
    const { left, width } = this.rect;
    return this.xAxis.min + ((px - left) / width) * (this.xAxis.max - this.xAxis.min);
  }
  contains(px, py) {
    const r = this.rect;
    return px >= r.left && px <= r.left + r.width && py >= r.top && py <= r.top + r.height;
  }
  /** Grid, tick labels and axis titles. */
  drawAxes(ctx, xTitle, yTitle) {
    const r = this.rect;
    ctx.save();
    ctx.font = '11px system-ui, sans-serif';
    ctx.lineWidth = 1;
    ctx.fillStyle = COLORS.axis;
    ctx.strokeStyle = COLORS.grid;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    for (const t of ticks(this.xAxis)) {
      const x = Math.round(this.px(t)) + 0.5;
      ctx.beginPath();
      ctx.moveTo(x, r.top);
      ctx.lineTo(x, r.top + r.height);
      ctx.stroke();
      if (xTitle !== null) ctx.fillText(tickLabel(t, this.xAxis.step), x, r.top + r.height + 3);
    }
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (const t of ticks(this.yAxis)) {
      const y = Math.round(this.py(t)) + 0.5;
      ctx.strokeStyle = Math.abs(t) < this.yAxis.step / 2 ? COLORS.gridMajor : COLORS.grid;
      ctx.beginPath();
      ctx.moveTo(r.left, y);
      ctx.lineTo(r.left + r.width, y);
      ctx.stroke();
      ctx.fillText(tickLabel(t, this.yAxis.step), r.left - 4, y);
    }
    ctx.strokeStyle = COLORS.axis;
    ctx.strokeRect(r.left + 0.5, r.top + 0.5, r.width, r.height);
    ctx.fillStyle = COLORS.text;
    if (xTitle) {
      ctx.textAlign = 'right';
      ctx.textBaseline = 'top';
      ctx.fillText(xTitle, r.left + r.width, r.top + r.height + 15);
    }
    ctx.save();
    ctx.translate(r.left - 40, r.top + r.height / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    ctx.fillText(yTitle, 0, 0);
    ctx.restore();
    ctx.restore();
  }
}

const LEGEND_FONT = '11px system-ui, sans-serif';
/** Height of a line of a legend [px]. */
export const LEGEND_LINE = 14;

/** Where each legend entry goes from (x, y) within `width`: a new line when the next one would
 * not fit (so a legend is never cut on a narrow screen). [{ entry, x, line }] */
function legendLayout(ctx, x, width, entries) {
  ctx.save();
  ctx.font = LEGEND_FONT;
  let at = x;
  let line = 0;
  const out = entries.map((entry) => {
    const w = 20 + ctx.measureText(entry.label).width;
    if (at > x && at + w > x + width) {
      at = x;
      line++;
    }
    const placed = { entry, x: at, line };
    at += w + 6;
    return placed;
  });
  ctx.restore();
  return out;
}

/** The lines a legend takes within `width`. */
export function legendLines(ctx, width, entries) {
  return 1 + Math.max(0, ...legendLayout(ctx, 0, width, entries).map((p) => p.line));
}

/** A legend at (x, y) (the middle of its first line) within `width`: colour swatches and names,
 * in as many lines as it needs; dashed entries draw a dashed swatch. */
export function legend(ctx, x, y, entries, width = Infinity) {
  ctx.save();
  ctx.font = LEGEND_FONT;
  ctx.textBaseline = 'middle';
  ctx.textAlign = 'left';
  for (const { entry, x: ex, line } of legendLayout(ctx, x, width, entries)) {
    const { color, label, dash } = entry;
    const ey = y + line * LEGEND_LINE;
    ctx.strokeStyle = color;
    ctx.lineWidth = 2;
    ctx.setLineDash(dash || []);
    ctx.beginPath();
    ctx.moveTo(ex, ey);
    ctx.lineTo(ex + 16, ey);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = COLORS.text;
    ctx.fillText(label, ex + 20, ey);
  }
  ctx.restore();
}

/** An angle in degrees, shown beside its radians: `-57.3°`. */
export function degrees(rad) {
  return `${((rad * 180) / Math.PI).toFixed(1)}°`;
}
