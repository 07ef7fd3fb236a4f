#!/usr/bin/env bash
# Runs every test. Installs what is missing (wasm target, wasm-bindgen-cli at
# the Cargo.lock version, npm devDependencies, Debian's chromium and driver):
#  1. host tests: unit, golden thesis tables, invariants, CLI;
#  2. the validation and accuracy reports are current;
#  3. the wasm boundary under wasm-bindgen-test, in Node and headless Chromium;
#  4. the page: dist/ is built and driven end to end in headless Chromium;
#  5. a smoke run of each benchmark (bench/run.sh does the measuring);
#  6. every fuzz target over its corpus (scripts/fuzz.sh --replay), then
#     30 s of exploring each (a crash fails the run).
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
ensure_wasm_target
ensure_wasm_bindgen
ensure_node_modules
ensure_chromium

log=$(mktemp)
trap 'rm -f "$log"' EXIT

echo "== layers: crate dependencies and module cycles (ARCHITECTURE.md)"
python3 scripts/layers.py

echo "== cargo test (host)"
# The lab's research probes (crates/lab/examples) are development tools: built
# here so they keep compiling, not run.
cargo test --release --workspace --all-targets --exclude ecoroute-lab 2>&1 | tee -a "$log"
cargo test --release -p ecoroute-lab --lib --tests 2>&1 | tee -a "$log"
cargo build --release -p ecoroute-lab --examples

echo "== validation report is current"
cargo run --release --quiet --example validation -- --check docs/validation.md

echo "== accuracy report is current"
cargo run --release --quiet --example accuracy -- --check docs/accuracy.md

echo "== wasm boundary (wasm-bindgen-test: Node, then headless Chromium)"
cargo test --profile wasm --target wasm32-unknown-unknown -p ecoroute-wasm-route --test wasm_node 2>&1 | tee -a "$log"
cargo test --profile wasm-diagnose --target wasm32-unknown-unknown -p ecoroute-wasm-diagnose --test wasm_node 2>&1 | tee -a "$log"
CHROMEDRIVER=/usr/bin/chromedriver cargo test --profile wasm --target wasm32-unknown-unknown -p ecoroute-wasm-route --test wasm_browser 2>&1 | tee -a "$log"

echo "== build dist/ and test the page end to end"
bash scripts/build.sh
node --test --test-concurrency=1 tests/e2e/ 2>&1 | tee "$log.e2e"
echo "== smoke run of every benchmark (not timed tests: bench/run.sh measures)"
cargo bench --bench model -- --test 2>&1 | tail -3
cargo build --release --bin ecoroute
python3 bench/cli.py --bin target/release/ecoroute --out target/bench-smoke-cli.json --repeats 1 > /dev/null
node bench/browser/bench.mjs --out target/bench-smoke-browser.json --quick --repeats 1 > /dev/null
bash bench/fastsim/run.sh --out target/bench-smoke-fastsim.json --quick > /dev/null
python3 bench/report.py --criterion target/criterion --browser target/bench-smoke-browser.json --fastsim target/bench-smoke-fastsim.json --cli target/bench-smoke-cli.json --out target/bench-smoke-performance.md --quick

echo "== fuzz corpora replayed once (deterministic), then 30 s of exploring per target"
bash scripts/fuzz.sh --replay 2>&1 | grep '^fuzz:'
bash scripts/fuzz.sh 30 2>&1 | grep '^fuzz:'

e2e_pass=$(awk '/^# pass /{print $3}' "$log.e2e" | tail -1)
e2e_fail=$(awk '/^# fail /{print $3}' "$log.e2e" | tail -1)
rm -f "$log.e2e"

passed=$( (grep -Eo 'test result: [a-zA-Z]+\. [0-9]+ passed' "$log" || true) | awk '{s+=$4} END {print s+0}')
failed=$( (grep -Eo '[0-9]+ passed; [0-9]+ failed' "$log" || true) | awk '{s+=$3} END {print s+0}')
echo "summary: $((passed + ${e2e_pass:-0})) passed, $((failed + ${e2e_fail:-0})) failed"
[ "${e2e_fail:-1}" = "0" ]
