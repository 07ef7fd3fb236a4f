#!/usr/bin/env bash
# Fuzzes every parser and the simulation with libFuzzer (cargo-fuzz), each for
# SECONDS (default 60), starting from and adding to the corpora in
# fuzz/corpus/. Prints the executions per target; fails on any crash (the
# input is left in fuzz/artifacts/<target>/).
#   bash scripts/fuzz.sh [SECONDS]   explore for SECONDS per target
#   bash scripts/fuzz.sh --replay    run every corpus input once (deterministic; CI)
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${1:-60}"
mode=(-max_total_time="$secs")
if [ "$secs" = "--replay" ]; then
  mode=(-runs=0)
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
  echo "== installing cargo-fuzz"
  cargo install cargo-fuzz --version 0.13.2
fi
# cargo-fuzz needs nightly-only flags (sanitizers); the one stable toolchain
# here accepts them with RUSTC_BOOTSTRAP.
export RUSTC_BOOTSTRAP=1
cargo fuzz build -O --fuzz-dir fuzz
total=0
for t in route_csv gpx route_json vehicle_json simulate measured_csv calibrated_state; do
  out=$(cargo fuzz run -O --fuzz-dir fuzz "$t" "fuzz/corpus/$t" -- "${mode[@]}" -max_len=20000 -rss_limit_mb=2048 -timeout=10 2>&1) || { echo "$out" | tail -30; echo "fuzz: $t crashed"; exit 1; }
  runs=$(echo "$out" | awk '/^Done [0-9]+ runs/ {print $2}' | tail -1)
  [ -n "$runs" ] || runs=$(ls "fuzz/corpus/$t" | wc -l)
  echo "fuzz: $t: ${runs:-0} executions (${secs}), no crash"
  total=$((total + ${runs:-0}))
done
echo "fuzz: ${total} executions in all, no crash"
