#!/usr/bin/env bash
# Writes target/rapier3d-no-soft-bodies: crates.io's rapier3d source, the version the root
# Cargo.lock pins, with crate/physics-web/rapier3d-no-soft-bodies.patch applied (the page's
# physics module builds it; crate/physics-web/Cargo.toml says why). Does nothing when the patched
# copy is there for this patch and this version. Run by build-web.sh and test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

patch_file=crate/physics-web/rapier3d-no-soft-bodies.patch
out=target/rapier3d-no-soft-bodies
# The source cargo keeps for the locked rapier3d (fetched if it is not there yet).
source_dir=$(cargo metadata --locked --format-version 1 |
    node -e 'let s = ""; process.stdin.on("data", (d) => (s += d)).on("end", () => {
        const p = JSON.parse(s).packages.find((p) => p.name === "rapier3d");
        console.log(require("path").dirname(p.manifest_path)); });')
stamp="$(basename "$source_dir") $(sha256sum "$patch_file" | cut -d' ' -f1)"
if [ -f "$out/.zmpwalk-patch" ] && [ "$(cat "$out/.zmpwalk-patch")" = "$stamp" ]; then
    exit 0
fi
rm -rf "$out"
mkdir -p target
cp -r "$source_dir" "$out"
git apply --unsafe-paths --directory="$out" "$patch_file"
echo "$stamp" >"$out/.zmpwalk-patch"
echo "patch-rapier.sh: $out ($(basename "$source_dir") with $patch_file)"
