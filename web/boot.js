// The page's first script (a classic one, deferred, so it runs before app.js and once the document
// is parsed): starts compiling the WebAssembly, whose bytes index.html preloads, while app.js is
// still arriving. main.js awaits the compiled module; the workers (jobs.js) get the same one.
self.zmpwalkCompiling = WebAssembly.compileStreaming(fetch('pkg/zmpwalk_bg.wasm'));
// DOMContentLoaded comes after the deferred scripts (app.js too) have run, at a time that varies;
// main.js adds the page's fields in a task after the event's (main.js says why): resolved from a
// timeout, not in the listener, whose promise reactions would run inside the event's task.
self.zmpwalkParsed = new Promise((resolve) =>
  document.addEventListener('DOMContentLoaded', () => setTimeout(resolve), { once: true }));
