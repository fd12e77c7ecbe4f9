#!/usr/bin/env bash
# The one test command: formatting, lints, docs, every test, and the WebAssembly build.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n== %s\n' "$*"; }

step "cargo fmt --check"
cargo fmt --check

step "cargo clippy (native, all targets)"
cargo clippy --locked --all-targets -- -D warnings

step "cargo clippy (wasm32 library)"
cargo clippy --locked --target wasm32-unknown-unknown --lib -- -D warnings

step "cargo doc"
RUSTDOCFLAGS="-D warnings" cargo doc --locked --no-deps

step "cargo test (native)"
cargo test --locked

step "wasm32 build"
cargo build --locked --release --target wasm32-unknown-unknown --lib
