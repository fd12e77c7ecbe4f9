// Latency probes, made only with the benchmark flag (`?bench` in the URL, as bench/browser.mjs
// opens the page): without it none of this runs.
//
// - The first drawn walk: the mark `zmpwalk:first-walk` at the end of the first frame that
//   paints the top view with a walk (its style, layout and paint included); its startTime is
//   measured from the navigation's start. `zmpwalk:top-view` marks when that frame's script
//   has drawn the top view (main.js marks `zmpwalk:script`, `zmpwalk:module` and `zmpwalk:built`
//   before it, the state its phases: state.js PHASES).
// - Drag-to-repaint: from the oldest footprint-drag event not yet drawn to the end of the frame
//   that draws it, measured from the handler's start (`latency_ms`) and from the event's
//   timeStamp (`latency_from_event_ms`, which adds the time the browser held the event).
//
// "The end of a frame": frame.js afterFrame, a user-blocking task posted from the frame callback,
// run after that frame's style, layout and paint.

import { afterFrame } from './frame.js';

export const FIRST_WALK = 'zmpwalk:first-walk';
const SAMPLES = 1000; // latencies kept

/** The probes: the latencies measured, `moved()` for the state (a footprint drag event is
 * handled) and the frame loop's hooks (frame.js FrameLoop). */
export function createProbes() {
  let stamp = 0; // timeStamp of the pointer event being handled
  document.addEventListener('pointermove', (e) => (stamp = e.timeStamp), { capture: true });
  let input = null; // { handled, stamp } of the oldest drag event not yet drawn
  const probes = {
    latency_ms: [],
    latency_from_event_ms: [],
    moved() {
      input ??= { handled: performance.now(), stamp };
    },
    walkFrame() {
      performance.mark('zmpwalk:top-view');
    },
    walkDrawn() {
      performance.mark(FIRST_WALK);
    },
    dragFrame() {
      const drawn = input;
      input = null;
      if (!drawn) return;
      afterFrame(() => {
        const now = performance.now();
        for (const [list, since] of [
          [probes.latency_ms, drawn.handled],
          [probes.latency_from_event_ms, drawn.stamp],
        ]) {
          list.push(now - since);
          if (list.length > SAMPLES) list.shift();
        }
      });
    },
  };
  return probes;
}
