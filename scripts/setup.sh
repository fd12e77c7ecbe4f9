#!/usr/bin/env bash
# Installs what building and testing zmpwalk needs, from the package registries only.
# Idempotent: each step checks first. Used by .ci/run (all parts) and by scripts/serve.sh.
#
#   scripts/setup.sh                                         every part
#   scripts/setup.sh toolchain wasm-bindgen wasm-pack node book   only these parts (what
#                                                                 serving the page needs)
#
# Parts: toolchain (Rust components, wasm32 target, C compiler, python3), wasm-bindgen (the CLI
# of the exact version in Cargo.lock), wasm-pack (builds the page's module, runs the binding's
# browser tests), browser (Debian chromium + chromium-driver), node (node_modules from
# package-lock.json: playwright-core for the page's tests, binaryen's wasm-opt for its .wasm,
# esbuild for its one script),
# firmware (Debian gcc-avr, avr-libc, simavr with libsimavr-dev, arduino-core-avr and
# arduino-mk, gcc-arm-none-eabi with newlib, qemu-system-arm: the microcontroller tests,
# tests/mcu.rs), mujoco (MuJoCo from PyPI in the venv .venv-mujoco: the physics cross-check,
# tests/mujoco/crosscheck.py), book (mdbook and mdbook-linkcheck from crates.io: the user guide,
# scripts/book.sh), modules (cargo-modules from crates.io and Debian graphviz: the check that the
# core's modules have no import cycle, scripts/modules.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n== setup: %s\n' "$*"; }

apt_updated=false
apt_install() {
    if [ "$apt_updated" = false ]; then
        apt-get update
        apt_updated=true
    fi
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "$@"
}

toolchain() {
    step "Rust components and the wasm32 target"
    rustup component add rustfmt clippy >/dev/null
    rustup target list --installed | grep -qx wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown

    step "Debian packages (C compiler, python3)"
    local missing=()
    command -v cc >/dev/null || missing+=(gcc libc6-dev)
    command -v python3 >/dev/null || missing+=(python3)
    if [ ${#missing[@]} -gt 0 ]; then apt_install "${missing[@]}"; fi
    echo "ok"
}

wasm_bindgen() {
    # The CLI must be the exact version of the wasm-bindgen crate in Cargo.lock (a schema string
    # is checked). `--locked` is left out on purpose: a dependency version it pins is missing
    # from the registry.
    step "wasm-bindgen CLI"
    local want have
    want=$(cargo pkgid --locked wasm-bindgen | sed 's/.*@//')
    have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
    if [ "$have" != "$want" ]; then
        cargo install wasm-bindgen-cli --version "$want"
    fi
    wasm-bindgen --version
}

wasm_pack() {
    # This version, from crates.io. It finds the wasm-bindgen CLI above on PATH (else it would
    # download one); its own wasm-opt download is turned off in Cargo.toml.
    step "wasm-pack"
    local want=0.15.1 have
    have=$(wasm-pack --version 2>/dev/null | awk '{print $2}' || true)
    if [ "$have" != "$want" ]; then
        cargo install wasm-pack --version "$want"
    fi
    wasm-pack --version
}

browser() {
    step "Debian chromium and chromium-driver"
    local missing=()
    command -v chromium >/dev/null || missing+=(chromium)
    command -v chromedriver >/dev/null || missing+=(chromium-driver)
    if [ ${#missing[@]} -gt 0 ]; then apt_install "${missing[@]}"; fi
    chromium --version 2>/dev/null
}

node_modules() {
    step "node packages (npm ci: playwright-core, binaryen, esbuild)"
    local missing=()
    command -v node >/dev/null || missing+=(nodejs)
    command -v npm >/dev/null || missing+=(npm)
    if [ ${#missing[@]} -gt 0 ]; then apt_install "${missing[@]}"; fi
    local pkg want have stale=false
    for pkg in playwright-core binaryen esbuild; do
        want=$(node -p "require('./package.json').devDependencies['$pkg']")
        have=$(node -p "require('./node_modules/$pkg/package.json').version" 2>/dev/null || true)
        [ "$have" = "$want" ] || stale=true
    done
    if [ "$stale" = true ]; then
        npm ci --no-audit --no-fund
    fi
    node -p "['playwright-core', 'binaryen', 'esbuild'].map((p) => p + ' ' + require('./node_modules/' + p + '/package.json').version).join(', ')"
}

firmware() {
    step "Debian microcontroller toolchains (avr-gcc, simavr, arduino-mk, arm-none-eabi-gcc, qemu)"
    local missing=()
    command -v avr-gcc >/dev/null || missing+=(gcc-avr)
    [ -f /usr/lib/avr/include/avr/io.h ] || missing+=(avr-libc)
    command -v simavr >/dev/null || missing+=(simavr)
    [ -f /usr/include/simavr/sim_avr.h ] || missing+=(libsimavr-dev)
    [ -d /usr/share/arduino/hardware/arduino/avr/cores ] || missing+=(arduino-core-avr)
    [ -f /usr/share/arduino/Arduino.mk ] || missing+=(arduino-mk)
    command -v arm-none-eabi-gcc >/dev/null || missing+=(gcc-arm-none-eabi)
    [ -f /usr/lib/arm-none-eabi/newlib/rdimon.specs ] || missing+=(libnewlib-arm-none-eabi)
    command -v qemu-system-arm >/dev/null || missing+=(qemu-system-arm)
    command -v make >/dev/null || missing+=(make)
    if [ ${#missing[@]} -gt 0 ]; then apt_install "${missing[@]}"; fi
    avr-gcc --version | head -n 1
    arm-none-eabi-gcc --version | head -n 1
}

mujoco() {
    # This version, from PyPI, in a venv of the project's own (gitignored); numpy comes with it.
    step "MuJoCo in .venv-mujoco (pip)"
    local want=4.1.0 have
    python3 -c 'import ensurepip' 2>/dev/null || apt_install python3-venv
    [ -x .venv-mujoco/bin/python ] || python3 -m venv .venv-mujoco
    have=$(.venv-mujoco/bin/python -c 'import mujoco; print(mujoco.__version__)' 2>/dev/null || true)
    if [ "$have" != "$want" ]; then
        .venv-mujoco/bin/pip install --quiet --disable-pip-version-check "mujoco==$want"
    fi
    .venv-mujoco/bin/python -c 'import mujoco, numpy; print("mujoco", mujoco.__version__, "numpy", numpy.__version__)'
}

book() {
    # These versions, from crates.io: mdbook-linkcheck 0.7.7, its last release, reads the renderer
    # context of mdbook 0.4, not 0.5's.
    step "mdbook and mdbook-linkcheck"
    local tool want have
    for tool in mdbook@0.4.52 mdbook-linkcheck@0.7.7; do
        want=${tool#*@}
        have=$("${tool%@*}" --version 2>/dev/null | awk '{print $2}' | sed 's/^v//' || true)
        [ "$have" = "$want" ] || cargo install --locked "$tool"
    done
    mdbook --version
    mdbook-linkcheck --version
}

modules() {
    # This version, from crates.io: the last one that builds with Rust 1.95.
    step "cargo-modules and graphviz"
    local want=0.27.0 have
    have=$(cargo-modules --version 2>/dev/null | awk '{print $2}' || true)
    [ "$have" = "$want" ] || cargo install --locked cargo-modules --version "$want"
    command -v acyclic >/dev/null || apt_install graphviz
    cargo-modules --version
}

parts=("$@")
[ ${#parts[@]} -gt 0 ] || parts=(toolchain wasm-bindgen wasm-pack browser node firmware mujoco book modules)
for part in "${parts[@]}"; do
    case "$part" in
        toolchain) toolchain ;;
        wasm-bindgen) wasm_bindgen ;;
        wasm-pack) wasm_pack ;;
        browser) browser ;;
        node) node_modules ;;
        firmware) firmware ;;
        mujoco) mujoco ;;
        book) book ;;
        modules) modules ;;
        *) echo "setup.sh: unknown part '$part' (toolchain, wasm-bindgen, wasm-pack, browser, node, firmware, mujoco, book, modules)" >&2; exit 2 ;;
    esac
done
