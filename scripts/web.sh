#!/usr/bin/env bash
# The app as a web page.
#   scripts/web.sh build [DIR]    build the site into DIR (default dist/): the wasm module, its
#                                 JavaScript glue and index.html; prints the page's size
#   scripts/web.sh serve [PORT]   serve dist/ on http://127.0.0.1:PORT/ (default 8080)
# The build installs what it needs: the wasm32 target (rustup) and wasm-bindgen-cli at the version
# in Cargo.lock (cargo install).
set -euo pipefail
cd "$(dirname "$0")/.."

build() {
  local out=${1:-dist}
  rustup target list --installed | grep -qx wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown
  local want
  want=$(grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | sed -n 's/^version = "\(.*\)"/\1/p')
  if ! wasm-bindgen --version 2>/dev/null | grep -q " $want\$"; then
    echo "web: installing wasm-bindgen-cli $want"
    # Without --locked: with it, one of its locked dependencies is missing from the registry.
    cargo install wasm-bindgen-cli --version "$want" --quiet
  fi
  cargo build --release --locked --target wasm32-unknown-unknown -p softbody-web
  rm -rf "$out"
  mkdir -p "$out"
  wasm-bindgen --target web --no-typescript --out-dir "$out" \
    target/wasm32-unknown-unknown/release/softbody_web.wasm
  local wasm="$out/softbody_web_bg.wasm"
  # No wasm-opt: Debian 12's binaryen (version 108) breaks wasm-bindgen's externref table (the
  # page fails with "WebAssembly.Table.set(): Argument 1 is invalid"); the module is within the
  # size target without it.
  cp crates/softbody-web/web/index.html "$out/"
  local raw gz br=""
  raw=$(wc -c <"$wasm")
  gz=$(gzip -9 -c "$wasm" | wc -c)
  command -v brotli >/dev/null && br=$(brotli -c -q 11 "$wasm" | wc -c)
  awk -v o="$out" -v r="$raw" -v g="$gz" -v b="$br" 'BEGIN {
    printf "web: built %s: wasm %.2f MB, %.2f MB gzip -9", o, r / 1e6, g / 1e6
    if (b != "") printf ", %.2f MB brotli", b / 1e6
    printf "\n" }'
}

case "${1:-}" in
  build) build "${2:-dist}" ;;
  serve) node crates/softbody-web/web/serve.mjs dist "${2:-8080}" ;;
  *) echo "usage: scripts/web.sh build [DIR] | serve [PORT]" >&2; exit 2 ;;
esac
