#!/usr/bin/env bash
# Builds the playground's WebAssembly into web/pkg/ (git-ignored): the library for wasm32 and
# wasm-bindgen's ES-module glue for a page without a bundler. Used by serve.sh and test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo build --locked --profile wasm-release --target wasm32-unknown-unknown --lib
wasm-bindgen --target web --remove-name-section --remove-producers-section --out-dir web/pkg \
    target/wasm32-unknown-unknown/wasm-release/zmpwalk.wasm
echo "web/pkg/zmpwalk_bg.wasm: $(wc -c <web/pkg/zmpwalk_bg.wasm) bytes"
