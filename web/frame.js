// The frame loop: one requestAnimationFrame callback that advances the animation and repaints
// what changed. A change repaints the top view in its frame and the rest (the plots, the stick
// figure, the panels) in the next one; while a footprint is dragged each frame repaints only the
// top view, which follows the pointer within the frame, and the rest waits for a frame without
// new input. Whether a drag event or the rest waits for a frame is the state's (state.js).

/** Runs `f` after the current frame has been rendered: a task posted from the frame callback
 * runs after that frame's style, layout and paint. A user-blocking task where the browser has
 * them (scheduler.postTask): it runs before the tasks of lower priority that fell due meanwhile
 * (Chromium's autofill reading the page's fields often lands there), which a message
 * waits behind. */
export function afterFrame(f) {
  if (globalThis.scheduler?.postTask) {
    scheduler.postTask(f, { priority: 'user-blocking' });
    return;
  }
  const channel = new MessageChannel();
  channel.port1.onmessage = () => {
    channel.port1.close();
    f();
  };
  channel.port2.postMessage(null);
}

export class FrameLoop {
  #firstWalkDrawn; // resolves firstWalk; null once called
  /**
   * `drawTop()` paints the top view, `drawRest(afterDrag)` everything else (with the panels
   * when drag frames left them behind). `firstWalk` resolves once the first frame that painted
   * a walk in the top view is on screen. `hooks` (probes.js, with the benchmark flag only): {
   * dragFrame() after a frame that drew drag input, walkFrame() when the first frame with a walk
   * has drawn the top view, walkDrawn() once that frame is on screen }.
   */
  constructor(app, drawTop, drawRest, hooks = null) {
    this.app = app;
    this.drawTop = drawTop;
    this.drawRest = drawRest;
    this.hooks = hooks;
    this.dirty = true;
    this.last = null;
    this.tick = (now) => this.frame(now);
    this.firstWalk = new Promise((resolve) => (this.#firstWalkDrawn = resolve));
  }

  request() {
    this.dirty = true;
  }

  start() {
    requestAnimationFrame(this.tick);
  }

  frame(now) {
    const app = this.app;
    if (app.playing && app.walk) {
      if (this.last !== null) app.advance((now - this.last) / 1000);
      this.last = now;
      this.dirty = true;
    } else {
      this.last = null;
    }
    if (this.dirty) {
      this.dirty = false;
      this.drawTop();
      if (app.walk && this.#firstWalkDrawn) {
        this.hooks?.walkFrame();
        const drawn = this.#firstWalkDrawn;
        this.#firstWalkDrawn = null;
        afterFrame(() => {
          this.hooks?.walkDrawn();
          drawn();
        });
      }
      // Outside the animation the rest waits for the next frame: a new plan's plots, figure and
      // panels are a frame's work of their own, so that no frame (one task on the page's thread)
      // does both. While dragging it waits for a frame without new input.
      if (app.playing && !app.dragPending) this.drawRest(app.restDrawn());
      else if (app.topDrawn()) this.hooks?.dragFrame();
    } else if (app.restPending) {
      this.drawRest(app.restDrawn());
    }
    requestAnimationFrame(this.tick);
  }
}
