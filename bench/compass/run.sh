#!/usr/bin/env bash
# ecoroute and RouteE Compass 0.18.0 side by side on downtown Denver, in one
# run: 200 seeded origin–destination pairs, a BEV (Compass' 2017 Bolt, our
# leaf-2013) and a conventional car (Compass' 2016 Camry, our camry-2018).
# Writes bench/compass/results.json and prints the table of docs/routing.md.
#
#     bench/compass/run.sh            # about a minute on 2 cores
set -euo pipefail
cd "$(dirname "$0")/../.."
python3 -c 'import nrel.routee.compass, requests' 2>/dev/null || python3 -m pip install --quiet 'nrel-routee-compass==0.18.0' requests
CARGO_BUILD_JOBS=${CARGO_BUILD_JOBS:-1} cargo build --release -q -p ecoroute-routing --example bench_pairs
python3 bench/compass/bench.py "$@"
