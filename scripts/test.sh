#!/usr/bin/env bash
# The one test command: formatting, the module graphs (no import cycle, scripts/modules.sh), lints,
# docs, the native tests of every crate (with the firmware examples on simulated microcontrollers,
# tests/mcu.rs: `scripts/setup.sh firmware` installs the tools; and tests/generated.rs, which fails
# while a generated file is stale), the MuJoCo cross-check of the physics replay
# (tests/mujoco/crosscheck.py, `scripts/setup.sh mujoco`), the WebAssembly build, the planner
# module's tests in headless Chromium, the page's end-to-end tests (the physics module's calls
# among them) and the user guide (scripts/book.sh check: links, paths).
set -euo pipefail
cd "$(dirname "$0")/.."

# Each step's start, in minutes and seconds since the command began: where the time goes.
step() { printf '\n== [%d:%02d] %s\n' $((SECONDS / 60)) $((SECONDS % 60)) "$*"; }

# What a fresh machine lacks, installed first (each part of setup.sh checks before it installs), so
# that this one command is all a newcomer or CI runs.
bash scripts/setup.sh

step "cargo fmt --check (the workspace and the page's physics module)"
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

# Alone: beside a cargo build it takes several times as long.
step "the modules of the core and the physics replay import each other without a cycle"
bash scripts/modules.sh

# Two lanes from here to the end, side by side: the native one (target/) and the WebAssembly one
# (the planner's module in target/wasm32, the physics module in its workspace's
# crate/physics-web/target), which ends with the end-to-end tests. They share no artifact but a
# few host build scripts and the CLI, and each has stretches that keep one core busy (a link with
# LTO, the test binaries, wasm-opt, MuJoCo) that the other fills. Each lane's output is printed
# when both are done, in order.
export WASM_TARGET_DIR="$PWD/target/wasm32"

# The CLI that the native lane's `cargo test` builds is the one the end-to-end tests compare the
# page with (the dev profile keeps IEEE arithmetic: the release binary's numbers, and rapier3d and
# its maths are optimised in it, Cargo.toml), not a second build. The native lane says when it is
# built (this file), so that the WebAssembly lane can start the end-to-end tests while the native
# tests and MuJoCo still run: they leave a core idle.
export ZMPWALK_CLI=target/debug/zmpwalk
CLI_BUILT=test-output/cli-built
rm -f "$CLI_BUILT"

native() {
    step "cargo clippy (native, all targets)"
    cargo clippy --locked --workspace --all-targets -- -D warnings

    step "cargo doc (the core and the physics replay, which the user guide links to)"
    RUSTDOCFLAGS="-D warnings" cargo doc --locked --no-deps -p zmpwalk -p zmpwalk-physics

    step "the user guide (docs/book): mdbook with its links and paths checked"
    bash scripts/book.sh check

    step "cargo test (native): the build"
    cargo test --locked --no-run
    touch "$CLI_BUILT"

    step "cargo test (native)"
    cargo test --locked

    step "MuJoCo cross-check: the plans in rapier (zmpwalk simulate) and in MuJoCo (robot.xml)"
    .venv-mujoco/bin/python tests/mujoco/crosscheck.py target/debug/zmpwalk test-output/mujoco
}

web() {
    step "cargo clippy (wasm32: the core, the binding layer, the planner's module and its browser test)"
    # The core and the binding layer are linted as the planner's module builds them: clippy lints
    # every member of the workspace it compiles.
    CARGO_TARGET_DIR=$WASM_TARGET_DIR cargo clippy --locked --target wasm32-unknown-unknown \
        -p zmpwalk-web --lib --test web -- -D warnings
    # The physics module is a workspace of its own, with rapier3d patched (scripts/patch-rapier.sh).
    bash scripts/patch-rapier.sh
    (cd crate/physics-web &&
        cargo clippy --locked --target wasm32-unknown-unknown --all-targets -- -D warnings)

    step "the page's WebAssembly (wasm-pack build, wasm-opt: web/pkg)"
    bash scripts/build-web.sh

    step "wasm-pack test: the page's planner module in headless Chromium"
    # crate/web/tests/web.rs in Debian's chromium through its chromedriver (never a downloaded
    # driver). (No `-- --locked` after a package path: wasm-pack hands it to the test runner,
    # which refuses it.)
    CARGO_TARGET_DIR=$WASM_TARGET_DIR wasm-pack test --headless --chrome \
        --chromedriver "$(command -v chromedriver)" crate/web

    step "end-to-end: the playground in headless Chromium (playwright-core)"
    while [ ! -e "$CLI_BUILT" ]; do
        if ! kill -0 "$native_pid" 2>/dev/null; then
            echo "test.sh: the native lane ended before it built the CLI" >&2
            return 1
        fi
        sleep 1
    done
    # Its two files side by side, each with its own Chromium (node's default runs one file at a
    # time on two cores).
    node --test --test-concurrency=2 tests/e2e/
}

mkdir -p test-output
native >test-output/lane-native.log 2>&1 &
native_pid=$!
web >test-output/lane-web.log 2>&1 &
web_pid=$!
trap 'kill "$native_pid" "$web_pid" 2>/dev/null || true' EXIT
native_status=0
wait "$native_pid" || native_status=$?
web_status=0
wait "$web_pid" || web_status=$?
cat test-output/lane-native.log test-output/lane-web.log
if [ "$native_status" -ne 0 ] || [ "$web_status" -ne 0 ]; then
    echo "test.sh: a lane failed (native: exit $native_status, WebAssembly: exit $web_status;" \
        "its output above)" >&2
    exit 1
fi

step "done"
