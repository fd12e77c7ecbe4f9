// The page's script: web/main.js, its imports and wasm-bindgen's glue bundled by esbuild into
// web/app.js (git-ignored), minified, with a source map for the browser's developer tools. The
// build fails when the page's modules import each other in a cycle.
//   node scripts/bundle.mjs              writes web/app.js (scripts/build-web.sh)
//   node scripts/bundle.mjs --serve PORT serves web/ at 127.0.0.1:PORT, app.js rebuilt from the
//                                        modules on each request after an edit (scripts/serve.sh)
// One request instead of nineteen: over HTTP/1.1 the browser fetches six at a time, and the
// modules came in four waves. The workers (worker.js, sim-worker.js) and the physics module stay
// files of their own, loaded when used.
import * as esbuild from 'esbuild';

const options = {
  entryPoints: ['web/main.js'],
  bundle: true,
  minify: true,
  sourcemap: true,
  format: 'esm',
  external: ['./pkg-physics/*'],
  outfile: 'web/app.js',
  logLevel: 'warning',
  metafile: true,
};

/** An import cycle among the bundle's modules (esbuild's metafile: each input's imports), as
 * the list of modules around it, or null. */
function importCycle({ inputs }) {
  const state = new Map(); // module → 'open' while on the path, 'done' once every import is
  const path = [];
  const visit = (m) => {
    if (state.get(m) === 'done') return null;
    if (state.get(m) === 'open') return [...path.slice(path.indexOf(m)), m];
    state.set(m, 'open');
    path.push(m);
    for (const { path: next } of inputs[m]?.imports ?? []) {
      const cycle = inputs[next] ? visit(next) : null;
      if (cycle) return cycle;
    }
    path.pop();
    state.set(m, 'done');
    return null;
  };
  for (const m of Object.keys(inputs)) {
    const cycle = visit(m);
    if (cycle) return cycle;
  }
  return null;
}

if (process.argv[2] === '--serve') {
  const ctx = await esbuild.context(options);
  const { port } = await ctx.serve({ servedir: 'web', host: '127.0.0.1', port: Number(process.argv[3]) });
  console.log(`serving the playground at http://127.0.0.1:${port}/ (Ctrl+C to stop)`);
} else {
  const { metafile } = await esbuild.build(options);
  const cycle = importCycle(metafile);
  if (cycle) {
    console.error(`bundle.mjs: the page's modules import each other in a cycle: ${cycle.join(' -> ')}`);
    process.exit(1);
  }
}
