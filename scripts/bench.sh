#!/usr/bin/env bash
# Benchmarks (numbers, not tests): every pipeline stage natively, the pipeline inside headless
# Chromium, the page's drag-to-repaint latency and the .wasm size. See docs/engineering.md, Performance.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/build-web.sh
cargo run --locked --release -p zmpwalk-cli --example bench
node bench/browser.mjs
