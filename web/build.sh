#!/usr/bin/env bash
# Builds the browser page into web/dist: the painterly-web crate for wasm32-unknown-unknown,
# its JavaScript bindings (wasm-bindgen-cli, the version of the wasm-bindgen crate in
# web/Cargo.lock), and, where binaryen's wasm-opt is installed, a size-optimised wasm.
#   rustup target add wasm32-unknown-unknown
#   cargo install wasm-bindgen-cli --version 0.2.130
#   web/build.sh && python3 -m http.server --directory web/dist 8080
set -euo pipefail
cd "$(dirname "$0")"
want=$(grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | sed -n 's/^version = "\(.*\)"/\1/p')
have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}') || true
if [ "$have" != "$want" ]; then
  echo "web/build.sh: needs wasm-bindgen-cli $want (found '${have:-none}'):" >&2
  echo "  cargo install wasm-bindgen-cli --version $want" >&2
  exit 1
fi
cargo build --release --target wasm32-unknown-unknown --target-dir ../target
rm -rf dist
mkdir -p dist
wasm-bindgen --target web --no-typescript --out-dir dist \
  ../target/wasm32-unknown-unknown/release/painterly_web.wasm
if command -v wasm-opt >/dev/null; then
  wasm-opt -Os --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
    --enable-mutable-globals dist/painterly_web_bg.wasm -o dist/painterly_web_bg.wasm
fi
cp index.html dist/
echo "web/dist: $(du -b dist/painterly_web_bg.wasm | cut -f1) bytes of wasm"
