// The physics replay's worker (sim.js): the page's second WebAssembly module (web/pkg-physics,
// crate/physics-web, rapier3d), fetched and compiled here on the first Simulate only, never on
// the page's first load. One message per run, `{ plan }` (the plan JSON text); the module posts
// `{ type: 'progress', fraction }` itself while it steps, then this answers one
// `{ type: 'result', result }` (its typed arrays transferred) or `{ type: 'error', message }`.
// Cancelling is the page's `worker.terminate()`.
import init, { simulate } from './pkg-physics/zmpwalk_physics_web.js';

const ready = init();

self.addEventListener('message', async ({ data }) => {
  try {
    await ready;
    const result = simulate(data.plan);
    self.postMessage({ type: 'result', result }, [result.samples.buffer, ...(result.figure ? [result.figure.buffer] : [])]);
  } catch (e) {
    self.postMessage({ type: 'error', message: e.message });
  }
});
