#!/usr/bin/env bash
# Builds the static site into dist/: the model as WebAssembly plus the page.
# dist/ works from any static host (and offline once opened).
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
ensure_wasm_target
ensure_wasm_bindgen
ensure_node_modules

# Two modules, one crate each: the route comparison (crates/wasm-route, loaded
# with the page) and the diagnosis view (crates/wasm-diagnose, loaded when that
# view is first opened), so the first load stays small. The diagnosis module is
# built for speed, the route module for size (the profiles in Cargo.toml and
# docs/performance.md).
# The route module as a cdylib alone: its manifest also lists rlib (its
# wasm-bindgen tests link it), and a lib built as both is not fully
# link-time optimized (154 KB gzipped as both, 138 KB alone). The diagnosis
# module (opt-level 3 for the model and the diagnosis, "s" for the rest:
# Cargo.toml) is built as both: alone it is larger (docs/decisions.md).
cargo rustc --profile wasm --target wasm32-unknown-unknown -p ecoroute-wasm-route --lib --crate-type cdylib
cargo build --profile wasm-diagnose --target wasm32-unknown-unknown -p ecoroute-wasm-diagnose
rm -rf dist
mkdir -p dist/pkg dist/pkg-diagnose
wasm-bindgen --target web --no-typescript --out-name ecoroute --out-dir dist/pkg target/wasm32-unknown-unknown/wasm/ecoroute_wasm_route.wasm
wasm-bindgen --target web --no-typescript --out-name ecoroute --out-dir dist/pkg-diagnose target/wasm32-unknown-unknown/wasm-diagnose/ecoroute_wasm_diagnose.wasm
# npm's binaryen, never Debian's (v108 writes wasm that fails to load).
wasm_features="--strip-debug --strip-producers --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext --enable-mutable-globals"
node_modules/.bin/wasm-opt -Oz --converge $wasm_features dist/pkg/ecoroute_bg.wasm -o dist/pkg/ecoroute_bg.wasm
node_modules/.bin/wasm-opt -O3 $wasm_features dist/pkg-diagnose/ecoroute_bg.wasm -o dist/pkg-diagnose/ecoroute_bg.wasm
cp -r web/. dist/
# The bundled routes the page offers (listed in web/routes/index.json) come
# from routes/, the one copy in the repository.
for f in $(grep -o '"file": "[^"]*"' web/routes/index.json | cut -d'"' -f4); do
  found=
  for d in routes/demo routes/thesis routes/cycles; do
    if [ -f "$d/$f" ]; then cp "$d/$f" dist/routes/; found=1; break; fi
  done
  [ -n "$found" ] || { echo "web/routes/index.json lists $f, which is in none of routes/demo, routes/thesis, routes/cycles" >&2; exit 1; }
done
# The road network of the routes panel's map (docs/routing.md, "In the page").
mkdir -p dist/routes/networks
cp routes/networks/denver.json routes/networks/denver-places.json dist/routes/networks/
# The vehicle presets the page offers (web/presets/index.json) are data, not
# code: fetched like the routes, from presets/, the one copy (the CLI compiles
# the same files in); bundled into one file so the page needs one request.
node -e '
  const fs = require("fs");
  const files = JSON.parse(fs.readFileSync("web/presets/index.json", "utf8")).presets;
  const all = files.map((f) => ({ file: "presets/" + f, text: fs.readFileSync("presets/" + f, "utf8") }));
  fs.writeFileSync("dist/presets/all.json", JSON.stringify({ presets: all }));
'
echo "== dist/ built: $(du -sh dist | cut -f1); wasm $(wc -c < dist/pkg/ecoroute_bg.wasm) bytes, gzipped $(gzip -9c dist/pkg/ecoroute_bg.wasm | wc -c) bytes; diagnosis module $(wc -c < dist/pkg-diagnose/ecoroute_bg.wasm) bytes, gzipped $(gzip -9c dist/pkg-diagnose/ecoroute_bg.wasm | wc -c) bytes"
