#!/usr/bin/env bash
# Builds the browser page into web/dist: the painterly-web crate for wasm32-unknown-unknown,
# its JavaScript bindings (wasm-bindgen-cli, the version of the wasm-bindgen crate in
# web/Cargo.lock), and, where binaryen's wasm-opt is there (web/node_modules after `npm ci`
# in web/, or on PATH), a size-optimised wasm.
#   rustup target add wasm32-unknown-unknown
#   cargo install wasm-bindgen-cli --version 0.2.130
#   (cd web && npm ci)     # optional: wasm-opt, and the browser test's driver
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
raw=$(du -b dist/painterly_web_bg.wasm | cut -f1)
wasm_opt=node_modules/.bin/wasm-opt
[ -x "$wasm_opt" ] || wasm_opt=$(command -v wasm-opt || true)
if [ -n "$wasm_opt" ]; then
  # The features rustc enables by default for wasm32-unknown-unknown (binaryen 108, Debian
  # 12's, mistranslates their reference types: the page then fails to start; npm's 132 works).
  "$wasm_opt" -Os --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
    --enable-mutable-globals --enable-reference-types --enable-multivalue \
    dist/painterly_web_bg.wasm -o dist/painterly_web_bg.wasm
  echo "web/dist: $("$wasm_opt" --version) -Os: $raw bytes before"
fi
cp index.html dist/
echo "web/dist: $(du -b dist/painterly_web_bg.wasm | cut -f1) bytes of wasm, $(gzip -9 -c dist/painterly_web_bg.wasm | wc -c) gzipped"
