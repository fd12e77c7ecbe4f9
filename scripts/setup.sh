#!/usr/bin/env bash
# Installs what building and testing zmpwalk needs, from the package registries only.
# Idempotent: each step checks first. Used by .ci/run and by scripts/serve.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n== setup: %s\n' "$*"; }

step "Rust components and the wasm32 target"
rustup component add rustfmt clippy >/dev/null
rustup target list --installed | grep -qx wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown

step "Debian packages (C compiler)"
missing=()
command -v cc >/dev/null || missing+=(gcc libc6-dev)
if [ ${#missing[@]} -gt 0 ]; then
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
fi
echo "ok"
