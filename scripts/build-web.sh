#!/usr/bin/env bash
# Builds the playground's WebAssembly into web/pkg/ (git-ignored), and the physics module
# (crate/physics-web: rapier3d, fetched only when the user simulates) into web/pkg-physics/:
# `wasm-pack build --target web` (the library for wasm32 and wasm-bindgen's ES-module glue for a
# page without a bundler, the command the user guide's "Using the module from another page"
# gives), at the size-tuned `wasm-release` profile, then binaryen's wasm-opt -Oz over the module
# (from npm, `scripts/setup.sh node`; wasm-pack's own wasm-opt is off in Cargo.toml, it would
# download binaryen); and the page's modules bundled into web/app.js (esbuild, from npm). Used by
# serve.sh, test.sh and bench.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

wasm_opt=node_modules/.bin/wasm-opt
for tool in "$wasm_opt" node_modules/.bin/esbuild; do
    if [ ! -x "$tool" ]; then
        echo "build-web.sh: $tool is missing; run scripts/setup.sh node" >&2
        exit 1
    fi
done
if ! command -v wasm-pack >/dev/null; then
    echo "build-web.sh: wasm-pack is missing; run scripts/setup.sh wasm-pack" >&2
    exit 1
fi

planner() {
    # --no-pack: no package.json, README or LICENSE copies in the page's folder. The planner's
    # module is crate/web, the core without the physics replay (rapier3d), which is the page's
    # second module (crate/physics-web), fetched only when the user simulates. --out-name: the
    # page imports zmpwalk.js and zmpwalk_bg.wasm.
    # In its own target folder (target/wasm32 unless $WASM_TARGET_DIR says another), so that it
    # can build while a native build runs in target/ (scripts/test.sh).
    CARGO_TARGET_DIR=${WASM_TARGET_DIR:-$PWD/target/wasm32} wasm-pack build crate/web --target web \
        --profile wasm-release --no-pack --out-dir ../../web/pkg --out-name zmpwalk -- --locked
    # After wasm-bindgen, which reads the module's descriptors. wasm-opt drops the name section
    # (no -g); --strip-producers drops the toolchain's producers section. The features are those
    # rustc's wasm32-unknown-unknown target enables. --converge repeats -Oz while the module shrinks
    # (docs/engineering.md, Module size). --low-memory-unused lets it fold constant addresses into
    # the loads and stores: nothing lives in the lowest 1 KB (rustc puts the 1 MB stack first, below
    # the data at 1 MB, and the stack never grows down to its last kilobyte).
    # --one-caller-inline-max-function-size=0: no function is inlined into its only caller for being
    # called once (binaryen's default inlines every such function, whatever its size, loops and
    # all).
    # That inlining made one function of each stage: the controllers, both IKs and the margins in
    # one. The browser compiles a function whole on its first call, and its optimising tier
    # recompiles it whole once hot, so the first walk compiled the controllers and the 12-DOF IK it
    # does not run, and recompiled them in the background while the page drew. Without it the module
    # is smaller and the first walk is drawn sooner (docs/engineering.md, Module size, First drawn
    # walk: the figures).
    "$wasm_opt" -Oz --converge --one-caller-inline-max-function-size=0 --low-memory-unused --strip-producers \
        --enable-bulk-memory --enable-nontrapping-float-to-int \
        --enable-sign-ext --enable-reference-types --enable-multivalue --enable-mutable-globals \
        web/pkg/zmpwalk_bg.wasm -o web/pkg/zmpwalk_bg.wasm
    # The glue without its JSDoc blocks: wasm-bindgen copies the binding's doc comments into it
    # (crate/web/src/lib.rs keeps them, rustdoc shows them), a large part of its size
    # (docs/engineering.md, Module size).
    node -e 'const fs = require("fs"); const f = process.argv[1];
    fs.writeFileSync(f, fs.readFileSync(f, "utf8").replace(/^[ \t]*\/\*\*[\s\S]*?\*\/[ \t]*\n/gm, ""));' web/pkg/zmpwalk.js
    # The glue is an ES module; without the package.json that --no-pack leaves out (wasm-pack's has
    # the same line), node would read it as CommonJS.
    echo '{ "type": "module" }' >web/pkg/package.json
}

physics() {
    # The page's physics module, the same way: its own workspace (rapier3d patched, without its soft
    # bodies: crate/physics-web/Cargo.toml), the same profile and wasm-opt flags but one -Oz pass
    # (--converge doubles wasm-opt's time here for a module barely smaller: docs/engineering.md, The
    # page's physics module).
    bash scripts/patch-rapier.sh
    wasm-pack build crate/physics-web --target web --profile wasm-release --no-pack \
        --out-dir ../../web/pkg-physics -- --locked
    "$wasm_opt" -Oz --strip-producers --enable-bulk-memory --enable-nontrapping-float-to-int \
        --enable-sign-ext --enable-reference-types --enable-multivalue --enable-mutable-globals \
        web/pkg-physics/zmpwalk_physics_web_bg.wasm -o web/pkg-physics/zmpwalk_physics_web_bg.wasm
}

# The two modules build side by side, in their own target folders: each ends in steps that keep
# one core busy (the link with LTO into one codegen unit, wasm-opt), which the other's build
# fills. Each one's output is printed when both are done.
logs=$(mktemp -d)
planner >"$logs/planner" 2>&1 &
planner_pid=$!
physics >"$logs/physics" 2>&1 &
physics_pid=$!
planner_status=0
wait "$planner_pid" || planner_status=$?
physics_status=0
wait "$physics_pid" || physics_status=$?
cat "$logs/planner" "$logs/physics"
rm -r "$logs"
if [ "$planner_status" -ne 0 ] || [ "$physics_status" -ne 0 ]; then
    echo "build-web.sh: a module did not build (planner: exit $planner_status," \
        "physics: exit $physics_status; their output above)" >&2
    exit 1
fi
echo "web/pkg/zmpwalk_bg.wasm: $(wc -c <web/pkg/zmpwalk_bg.wasm) bytes"
for f in web/pkg-physics/zmpwalk_physics_web_bg.wasm web/pkg-physics/zmpwalk_physics_web.js; do
    echo "$f: $(wc -c <"$f") bytes, $(gzip -9 -c "$f" | wc -c) gzipped"
done

# The page's script: its modules and the glue bundled into web/app.js (scripts/bundle.mjs,
# esbuild).
node scripts/bundle.mjs
echo "web/app.js: $(wc -c <web/app.js) bytes, $(gzip -9 -c web/app.js | wc -c) gzipped"
# The example programs the page puts into the firmware bundle (crate/src/export/bundle.rs),
# at their repository paths under web/.
rm -rf web/examples
mkdir -p web/examples
cp -r examples/firmware web/examples/

