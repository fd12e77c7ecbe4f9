#!/usr/bin/env bash
# The one test command: formatting, lints, docs, native tests (with the firmware examples on
# simulated microcontrollers, tests/mcu.rs: `scripts/setup.sh firmware` installs the tools), the
# MuJoCo cross-check of the physics replay (tests/mujoco/crosscheck.py, `scripts/setup.sh mujoco`),
# the WebAssembly build, the binding's tests in headless Chromium, the page's end-to-end tests and the
# user guide (scripts/book.sh check: links, paths). The native tests include tests/generated.rs, which
# fails while a generated file (the guide's settings table, a seed, an example plan) is stale.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n== %s\n' "$*"; }

# What a fresh machine lacks, installed first (each part of setup.sh checks before it installs), so
# that this one command is all a newcomer or CI runs.
bash scripts/setup.sh

step "cargo fmt --check (the package and the page's physics module)"
cargo fmt --all --check
(cd crate/physics-web && cargo fmt --check)

step "the physics module's Cargo.lock pins the root's versions (the CLI and the page replay the same code)"
node -e '
const fs = require("fs");
const versions = (file) => {
  const m = new Map();
  for (const block of fs.readFileSync(file, "utf8").split("[[package]]").slice(1)) {
    const [, name] = /name = "([^"]+)"/.exec(block);
    const [, version] = /version = "([^"]+)"/.exec(block);
    m.set(name, [...(m.get(name) ?? []), version]);
  }
  return m;
};
const root = versions("Cargo.lock");
const stray = [...versions("crate/physics-web/Cargo.lock")]
  .filter(([name, vs]) => root.has(name) && vs.some((v) => !root.get(name).includes(v)))
  .map(([name, vs]) => `${name} ${vs} (root: ${root.get(name)})`);
if (stray.length) {
  console.error(`crate/physics-web/Cargo.lock differs from Cargo.lock: ${stray.join("; ")}`);
  process.exit(1);
}
'

step "cargo clippy (native, all targets)"
cargo clippy --locked --all-targets -- -D warnings

step "cargo clippy (wasm32 library and its browser test)"
cargo clippy --locked --target wasm32-unknown-unknown --lib --test web -- -D warnings
# The physics module is a workspace of its own, with rapier3d patched (scripts/patch-rapier.sh).
bash scripts/patch-rapier.sh
(cd crate/physics-web &&
    cargo clippy --locked --target wasm32-unknown-unknown --all-targets -- -D warnings)

step "cargo doc"
RUSTDOCFLAGS="-D warnings" cargo doc --locked --no-deps

step "the user guide (docs/book): mdbook with its links and paths checked"
bash scripts/book.sh check

step "cargo test (native)"
cargo test --locked

step "MuJoCo cross-check: the six plans in rapier (zmpwalk simulate) and in MuJoCo (robot.xml)"
cargo build --locked --release --bin zmpwalk
.venv-mujoco/bin/python tests/mujoco/crosscheck.py target/release/zmpwalk test-output/mujoco

step "the page's WebAssembly (wasm-pack build, wasm-opt: web/pkg)"
bash scripts/build-web.sh

step "wasm-pack test: the binding in headless Chromium"
# Builds every test target for wasm32 (the native-only ones compile to nothing) and runs
# tests/web.rs in Debian's chromium through its chromedriver (never a downloaded driver). The
# planner's module as the page builds it (feature `web`, without the CLI's physics).
wasm-pack test --headless --chrome --chromedriver "$(command -v chromedriver)" -- --locked \
    --no-default-features --features web

step "wasm-pack test: the page's physics module in headless Chromium (the native sim.csv digest)"
# (No `-- --locked` after a package path: wasm-pack hands it to the test runner, which refuses it.)
WASM_BINDGEN_TEST_TIMEOUT=300 wasm-pack test --headless --chrome \
    --chromedriver "$(command -v chromedriver)" crate/physics-web

step "end-to-end: the playground in headless Chromium (playwright-core)"
node --test tests/e2e/
