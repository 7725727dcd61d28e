#!/usr/bin/env bash
# Builds the browser viewer into a folder to serve (default target/web):
#   bash scripts/build-web.sh [OUT]
#   python3 -m http.server 8000 --bind 127.0.0.1 --directory target/web   # then open http://127.0.0.1:8000/
# Two bundles: OUT/pkg (feature `webgpu`, the light one) and OUT/pkg-gl (feature `webgl`: WebGL2
# for browsers without WebGPU); index.html loads the one the browser can run.
# Needs the wasm32-unknown-unknown target, wasm-bindgen-cli of the same version as the
# wasm-bindgen crate in Cargo.lock, and npm (for binaryen's wasm-opt, installed into
# target/binaryen when missing: Debian's binaryen 108 cannot read current wasm-bindgen output).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-target/web}"
want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if [ -z "$want" ]; then
  echo "build-web: no wasm-bindgen in Cargo.lock" >&2
  exit 1
fi
rustup target list --installed | grep -qx wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown
have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have" != "$want" ]; then
  echo "build-web: installing wasm-bindgen-cli $want (found: ${have:-none})"
  cargo install wasm-bindgen-cli --version "$want"
fi
binaryen=132.0.0
wasm_opt=target/binaryen/node_modules/.bin/wasm-opt
if [ "$("$wasm_opt" --version 2>/dev/null | awk '{print $3}')" != "${binaryen%%.*}" ]; then
  echo "build-web: installing binaryen $binaryen (wasm-opt) from npm into target/binaryen"
  mkdir -p target/binaryen
  npm install --no-audit --no-fund --prefix target/binaryen "binaryen@$binaryen"
fi
wasm=target/wasm32-unknown-unknown/web/snet_viewer.wasm
rm -rf "$out"
mkdir -p "$out"
# The features wasm-bindgen's output uses, as wasm-opt must be told them.
features=(--enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext
  --enable-mutable-globals --enable-reference-types --enable-multivalue)
for kind in pkg pkg-gl; do
  flags=(--no-default-features --features webgpu)
  [ "$kind" = pkg-gl ] && flags=(--no-default-features --features webgl)
  cargo build --profile web --target wasm32-unknown-unknown -p snet-viewer --lib "${flags[@]}"
  wasm-bindgen --target web --no-typescript --remove-name-section --remove-producers-section \
    --out-dir "$out/$kind" "$wasm"
  # The optimiser runs beside the next build.
  "$wasm_opt" -Oz "${features[@]}" "$out/$kind/snet_viewer_bg.wasm" -o "$out/$kind/opt.wasm" &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
cp crates/snet-viewer/web/index.html "$out/"
for kind in pkg pkg-gl; do
  before=$(stat -c %s "$out/$kind/snet_viewer_bg.wasm")
  mv "$out/$kind/opt.wasm" "$out/$kind/snet_viewer_bg.wasm"
  after=$(stat -c %s "$out/$kind/snet_viewer_bg.wasm")
  gz=$(gzip -9 -c "$out/$kind/snet_viewer_bg.wasm" | wc -c)
  js=$(stat -c %s "$out/$kind/snet_viewer.js")
  echo "build-web: $out/$kind: wasm $after bytes (before wasm-opt $before, gzip -9 $gz), js $js bytes"
done
