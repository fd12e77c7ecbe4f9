#!/usr/bin/env bash
# The modules of the core and of the physics replay import each other without a cycle: they read
# as the pipeline, each stage above the ones it uses. cargo-modules (rust-analyzer's view of every
# `use`) writes the graph of a library's modules; graphviz's `acyclic -n` checks it, and `sccmap`
# shows each cycle's imports when there is one. Run by scripts/test.sh; `scripts/setup.sh
# modules` installs both.
set -euo pipefail
cd "$(dirname "$0")/.."

mkdir -p target
for package in zmpwalk zmpwalk-physics; do
    graph=target/modules-$package.dot
    cargo modules dependencies -p "$package" --lib --no-fns --no-types --no-traits --no-externs \
        --no-sysroot --no-owns --layout dot >"$graph"
    if ! acyclic -n "$graph"; then
        echo "modules.sh: $package's modules import each other in a cycle; the imports within each:" >&2
        sccmap "$graph" 2>/dev/null | grep -oE '"[^"]+" -> "[^"]+"' >&2
        exit 1
    fi
    echo "modules.sh: $package: $(grep -c -- '->' "$graph") imports between its modules, no cycle"
done
