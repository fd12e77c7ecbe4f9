#!/usr/bin/env bash
# The playground: installs what is missing (wasm32 target, the matching wasm-bindgen CLI,
# wasm-pack, wasm-opt, esbuild, mdbook), builds the page's WebAssembly, the user guide and the
# rustdoc, and serves web/ at http://127.0.0.1:8080/: the guide at /book/, the rustdoc at /doc/
# (Ctrl+C stops it).
# PORT=8081 scripts/serve.sh serves on another port.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh toolchain wasm-bindgen wasm-pack node book
bash scripts/build-web.sh
bash scripts/book.sh serve
# esbuild's server: web/ as it is on disk, and app.js bundled again from the modules on the first
# request after an edit of web/*.js (a reload shows it; the .wasm needs build-web.sh again).
exec node scripts/bundle.mjs --serve "${PORT:-8080}"
