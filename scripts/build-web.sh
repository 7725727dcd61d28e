#!/usr/bin/env bash
# Builds the browser viewer into a folder to serve (default target/web):
#   bash scripts/build-web.sh [OUT]
#   python3 -m http.server 8000 --bind 127.0.0.1 --directory target/web   # then open http://127.0.0.1:8000/
# Needs the wasm32-unknown-unknown target and wasm-bindgen-cli of the same version as the
# wasm-bindgen crate in Cargo.lock (installed here when missing). No wasm-opt: Debian's binaryen
# produces a broken bundle (see ARCHITECTURE.md).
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
cargo build --profile web --target wasm32-unknown-unknown -p snet-viewer --lib
rm -rf "$out"
mkdir -p "$out/pkg"
wasm-bindgen --target web --no-typescript --remove-name-section --remove-producers-section --out-dir "$out/pkg" \
  target/wasm32-unknown-unknown/web/snet_viewer.wasm
cp crates/snet-viewer/web/index.html "$out/"
wasm=$(stat -c %s "$out/pkg/snet_viewer_bg.wasm")
js=$(stat -c %s "$out/pkg/snet_viewer.js")
echo "build-web: $out (wasm $wasm bytes, js $js bytes)"
