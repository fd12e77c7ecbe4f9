// The page's first script (a classic one, deferred, so it runs before app.js and once the document
// is parsed): starts compiling the WebAssembly, whose bytes index.html preloads, while app.js is
// still arriving. main.js awaits the compiled module; the workers (jobs.js) get the same one.
self.zmpwalkCompiling = WebAssembly.compileStreaming(fetch('pkg/zmpwalk_bg.wasm'));
