#!/usr/bin/env bash
# One command for every benchmark: native (criterion), the command as a whole
# process, the page in headless Chromium, and FASTSim side by side; writes
# docs/performance.md.
#   bash bench/run.sh           # full run (several minutes)
#   bash bench/run.sh --quick   # short run (smoke; numbers are rough)
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
quick=""
[ "${1:-}" = "--quick" ] && quick=1
mkdir -p target/bench

echo "== native benchmarks (criterion)"
# The load average around the native run, for the report (a shared machine).
load() { cut -d' ' -f1 /proc/loadavg; }
echo "native_start $(load)" > target/bench/load.txt
if [ -n "$quick" ]; then
  cargo bench --bench model -- --warm-up-time 0.1 --measurement-time 0.3 --sample-size 10 2>&1 | tee target/bench/criterion.log
else
  cargo bench --bench model 2>&1 | tee target/bench/criterion.log
fi

echo "native_end $(load)" >> target/bench/load.txt

echo "== the command as a whole process (simulate of the UDDS x1000 cycle CSV)"
cargo build --release --bin ecoroute
python3 bench/cli.py --bin target/release/ecoroute --out target/bench/cli.json ${quick:+--repeats 3}

echo "== the page in headless Chromium"
ensure_chromium
bash scripts/build.sh
node bench/browser/bench.mjs --out target/bench/browser.json ${quick:+--quick}

echo "== FASTSim, same cycles"
bash bench/fastsim/run.sh --out target/bench/fastsim.json ${quick:+--quick}

python3 bench/report.py --criterion target/criterion --browser target/bench/browser.json \
  --fastsim target/bench/fastsim.json --cli target/bench/cli.json --load target/bench/load.txt --out docs/performance.md ${quick:+--quick}
echo "== wrote docs/performance.md"
