// Work that plans many walks (the controller comparison, the frontier search) runs in a Web
// Worker (worker.js) with the page's own compiled WebAssembly module, so that the page's thread
// stays free to draw and answer input. A `Jobs` owns one worker, started on its first job;
// `cancel()` terminates it (with whatever it was doing) and the next job starts a new one.
import { fill, words } from './words.js';

/** The rejection of a job that `cancel()` ended. */
export class Cancelled extends Error {
  constructor() {
    super('cancelled');
    this.name = 'Cancelled';
  }
}

/** An error thrown in the worker, as the page reads it (a PlanError keeps its fields). */
function rebuilt({ name, message, footprint, field }) {
  const e = new Error(message);
  e.name = name;
  if (footprint !== undefined) e.footprint = footprint;
  if (field !== undefined) e.field = field;
  return e;
}

export class Jobs {
  /** `module`: the page's compiled WebAssembly.Module (sent to each worker, not compiled again). */
  constructor(module) {
    this.module = module;
    this.worker = null;
    this.pending = new Map(); // job id → { resolve, reject, progress }
    this.next = 0;
  }

  /** Runs `job` (a name worker.js knows) with `args`; `progress(p)` gets its progress reports. */
  run(job, args, progress = null) {
    if (!this.worker) this.start();
    const id = this.next++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, progress });
      this.worker.postMessage({ id, job, args });
    });
  }

  start() {
    this.worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
    this.worker.postMessage({ module: this.module });
    this.worker.addEventListener('message', ({ data }) => {
      const job = this.pending.get(data.id);
      if (!job) return;
      if ('progress' in data) {
        job.progress?.(data.progress);
        return;
      }
      this.pending.delete(data.id);
      if ('error' in data) job.reject(rebuilt(data.error));
      else job.resolve(data.result);
    });
    this.worker.addEventListener('error', (e) => {
      // The worker itself failed (it could not load): every job of it fails with that.
      const error = new Error(fill(words('start').worker_failed, { message: e.message }));
      this.stop(error);
    });
  }

  /** Whether a job is running or queued. */
  get busy() {
    return this.pending.size > 0;
  }

  /** Ends the worker and every job of it (they reject with Cancelled). */
  cancel() {
    this.stop(new Cancelled());
  }

  stop(error) {
    this.worker?.terminate();
    this.worker = null;
    for (const job of this.pending.values()) job.reject(error);
    this.pending.clear();
  }
}
